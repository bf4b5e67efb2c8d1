#include "node_runtime.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <cstdlib>
#include <cstring>
#include <algorithm>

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

void writeReadyFile(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp);
    f << text;
    if (!f) throw std::runtime_error(tmp + ": cannot write the ready file");
  }
  std::filesystem::rename(tmp, path);
}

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
  // The last report of a stopping process: given time to reach a reader whose receive thread is
  // busy (a flood from an intruder, a loaded machine); bounded, only at exit.
  writer_.waitForAcknowledgments(std::chrono::seconds(5));
}

void LatencyReporter::watch(std::function<dds::PinStatus()> status) {
  Watched w;
  w.status = std::move(status);
  watched_.push_back(std::move(w));
}

void LatencyReporter::alarm(Watched& w, const dds::PinStatus& now, double interval_s) {
  const char* topic = now.topic.data();
  if (now.dropped > w.last.dropped)
    spdlog::warn(
        "ALERT {}: {} sample(s) of writers other than the legitimate one dropped in the last "
        "{:.0f} "
        "s ({} in all, {} writer(s)); newest from participant '{}', writer {}",
        topic, now.dropped - w.last.dropped, interval_s, now.dropped, now.dropping_writers,
        now.intruder_participant.data(), now.intruder_guid.data());
  const bool changed = !w.reported || now.state != w.last.state ||
                       std::strcmp(now.pinned_guid.data(), w.last.pinned_guid.data()) != 0;
  if (changed) {
    if (now.state == dds::PinState::Ambiguous)
      spdlog::error(
          "ALERT {}: two writers claim to be the legitimate one (participant '{}', writer {} among "
          "them): none is trusted until one leaves or the operator names it with --trust-writer "
          "{}=GUID",
          topic, now.intruder_participant.data(), now.intruder_guid.data(), topic);
    else if (now.state == dds::PinState::Pinned && now.pinned_guid[0] != '\0')
      spdlog::info("{}: accepting writer {} of participant '{}'", topic, now.pinned_guid.data(),
                   now.pinned_participant.data());
    else if (now.state == dds::PinState::NoWriter && w.reported &&
             w.last.state != dds::PinState::NoWriter)
      spdlog::warn("{}: the legitimate writer is gone", topic);
  }
  w.reported = true;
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
  report_.obstacles_overspeed(c.obstacles_overspeed);
  report_.observer_copies_dropped(c.observer_copies_dropped);
  report_.mode(c.mode);
  // The pinned streams: totals, the newest intruder of any, the worst pin state.
  std::uint64_t intruder_samples = 0;
  std::uint32_t intruder_writers = 0;
  std::uint8_t pin = 0;
  const dds::PinStatus* newest = nullptr;
  // States answered in this interval while a pinned stream had no writer at its start and at its
  // end (the stream named): not the last states before its writer's process stopped.
  const std::uint64_t answered = c.cycles - std::min(c.cycles, last_cycles_);
  last_cycles_ = c.cycles;
  std::memset(report_.stream_without_writer().data(), 0, report_.stream_without_writer().size());
  for (Watched& w : watched_) {
    const dds::PinStatus now = w.status();
    const bool had_none = w.reported && w.last.state == dds::PinState::NoWriter;
    alarm(w, now, static_cast<double>(interval_ns_) * 1e-9);
    const bool without = answered > 0 && had_none && now.state == dds::PinState::NoWriter;
    if (without && report_.stream_without_writer()[0] == '\0')
      std::memcpy(report_.stream_without_writer().data(), now.topic.data(),
                  std::min(report_.stream_without_writer().size() - 1, now.topic.size()));
    if (without && !w.answering_without_writer)
      spdlog::warn(
          "ALERT: {} state(s) answered in the last {:.0f} s with no legitimate writer of {} "
          "matched (its process down, or a stalled DDS handshake with it: docs/security.md)",
          answered, static_cast<double>(interval_ns_) * 1e-9, now.topic.data());
    w.answering_without_writer = without;
    intruder_samples += now.dropped;
    intruder_writers += static_cast<std::uint32_t>(now.dropping_writers);
    pin = std::max(pin, static_cast<std::uint8_t>(now.state));
    w.last = now;
    if (now.dropped > 0 && (!newest || now.intruder_ns > newest->intruder_ns)) newest = &w.last;
  }
  report_.intruder_samples(intruder_samples);
  report_.intruder_writers(intruder_writers);
  report_.writer_pin(pin);
  if (newest) {
    std::memcpy(report_.intruder_topic().data(), newest->topic.data(),
                report_.intruder_topic().size());
    std::memcpy(report_.intruder_participant().data(), newest->intruder_participant.data(),
                report_.intruder_participant().size());
    std::memcpy(report_.intruder_guid().data(), newest->intruder_guid.data(),
                report_.intruder_guid().size());
  }
  writer_.write(report_);
  stages.reset();
  return true;
}

}  // namespace tauguard::node
