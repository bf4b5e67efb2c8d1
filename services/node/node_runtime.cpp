#include "node_runtime.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>

#include <csignal>
#include <cstdlib>
#include <cstring>

namespace tauguard::node {

ProcessOptions processOptions(int& argc, char** argv) {
  ProcessOptions o;
  o.dds = dds::ddsOptions(argc, argv);
  o.realtime = realtimeOptions(argc, argv);
  return o;
}

std::string processOptionsHelp() {
  return std::string(dds::ddsOptionsHelp()) + realtimeOptionsHelp();
}
namespace {
std::atomic<bool> g_stop{false};
extern "C" void onSignal(int) {
  g_stop.store(true);
}
}  // namespace

void installStopHandlers() {
  struct sigaction sa {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}
bool stopRequested() {
  return g_stop.load();
}
void requestStop() {
  g_stop.store(true);
}

void setupLogging(const std::string& process, const std::string& level) {
  std::string lvl = level;
  if (lvl.empty())
    if (const char* e = std::getenv("TAUGUARD_LOG_LEVEL"); e && *e) lvl = e;
  if (lvl.empty()) lvl = "info";
  auto logger = spdlog::stderr_color_mt(process);
  logger->set_pattern("[%H:%M:%S.%e] [%n] [%^%l%$] %v");
  const auto parsed = spdlog::level::from_str(lvl);
  if (parsed == spdlog::level::off && lvl != "off")
    throw std::invalid_argument("--log-level: unknown level '" + lvl + "'");
  logger->set_level(parsed);
  spdlog::set_default_logger(logger);
}

LatencyReporter::LatencyReporter(dds::Participant& participant, const std::string& process,
                                 double interval_s)
    : writer_(participant, "latency_report"),
      process_(process),
      interval_ns_(static_cast<std::int64_t>(interval_s * 1e9)),
      start_ns_(monotonicNs()),
      next_ns_(start_ns_ + interval_ns_) {
  std::strncpy(report_.process().data(), process.c_str(), report_.process().size() - 1);
}

void LatencyReporter::publishNow(std::int64_t now_ns, latency::StageLatencies& stages,
                                 const ReportCounters& c) {
  next_ns_ = now_ns;
  maybePublish(now_ns, stages, c);
  writer_.waitForAcknowledgments(std::chrono::milliseconds(500));
}

bool LatencyReporter::maybePublish(std::int64_t now_ns, latency::StageLatencies& stages,
                                   const ReportCounters& c) {
  if (now_ns < next_ns_) return false;
  next_ns_ = now_ns + interval_ns_;
  report_.uptime_ns(now_ns - start_ns_);
  report_.n_stages(static_cast<std::uint32_t>(stages.size()));
  for (int s = 0; s < stages.size(); ++s) {
    auto& st = report_.stages()[static_cast<std::size_t>(s)];
    std::memset(st.name().data(), 0, st.name().size());
    std::strncpy(st.name().data(), stages.name(s).c_str(), st.name().size() - 1);
    const auto& h = stages.histogram(s);
    st.count(h.count());
    st.p50_us(h.quantileUs(0.5));
    st.p99_us(h.quantileUs(0.99));
    st.max_us(h.maxUs());
    st.over_1ms(h.countAbove(1000.0));
  }
  report_.deadline_missed_requested(c.deadline_missed_requested);
  report_.deadline_missed_offered(c.deadline_missed_offered);
  report_.samples_invalid(c.samples_invalid);
  report_.samples_received(c.samples_received);
  report_.samples_lost(c.samples_lost);
  report_.samples_foreign(c.samples_foreign);
  report_.cycles(c.cycles);
  report_.overruns(c.overruns);
  report_.mode(c.mode);
  writer_.write(report_);
  stages.reset();
  return true;
}

}  // namespace tauguard::node
