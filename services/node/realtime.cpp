#include "realtime.hpp"

#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <sstream>

#include <spdlog/spdlog.h>

#include "services/common/cli_args.hpp"
#include "services/node/cpu_affinity.hpp"

namespace tauguard::node {

namespace {

int parsePriority(const std::string& text, const std::string& from) {
  char* end = nullptr;
  const long v = std::strtol(text.c_str(), &end, 10);
  const int max = sched_get_priority_max(SCHED_FIFO);
  if (text.empty() || *end != '\0' || v < 0 || v > max)
    throw std::invalid_argument(from + ": SCHED_FIFO priority must be an integer in 0.." +
                                std::to_string(max) + " (0: normal scheduling), got '" + text +
                                "'");
  return static_cast<int>(v);
}

std::string systemReason(int err) {
  std::string reason = std::strerror(err);
  if (err == EPERM)
    reason +=
        " (needs root, CAP_SYS_NICE/CAP_IPC_LOCK, or an rtprio/memlock limit; in a container: "
        "--cap-add SYS_NICE --cap-add IPC_LOCK)";
  return reason;
}

}  // namespace

RealtimeOptions realtimeOptions(int& argc, char** argv) {
  RealtimeOptions o;
  if (const char* e = std::getenv("TAUGUARD_RT_PRIORITY"); e && *e)
    o.fifo_priority = parsePriority(e, "TAUGUARD_RT_PRIORITY");
  if (const char* e = std::getenv("TAUGUARD_LOCK_MEMORY"); e && *e) {
    const std::string v = e;
    if (v != "0" && v != "1")
      throw std::invalid_argument("TAUGUARD_LOCK_MEMORY: must be 0 or 1, got '" + v + "'");
    o.lock_memory = v == "1";
  }
  if (const char* e = std::getenv("TAUGUARD_CPUS"); e && *e) o.cpus = parseCpuList(e, "TAUGUARD_CPUS");
  consumeOptions(argc, argv, [&](const std::string& a, auto value) {
    if (a == "--rt-priority")
      o.fifo_priority = parsePriority(value(), "--rt-priority");
    else if (a == "--lock-memory")
      o.lock_memory = true;
    else if (a == "--cpus")
      o.cpus = parseCpuList(value(), "--cpus");
    else
      return false;
    return true;
  });
  return o;
}

const char* realtimeOptionsHelp() {
  return "Real-time options (also from the environment; applied before DDS starts, so Fast DDS's "
         "threads inherit them):\n"
         "  --rt-priority N   SCHED_FIFO at priority N, 1..99 (TAUGUARD_RT_PRIORITY; default 0 = "
         "normal scheduling)\n"
         "  --lock-memory     mlockall: no page faults in the loop (TAUGUARD_LOCK_MEMORY=1)\n"
         "  --cpus LIST       run only on these CPUs, e.g. 1 or 0,1 (TAUGUARD_CPUS)\n"
         "  A refusal by the kernel (e.g. no CAP_SYS_NICE) is an error, not a silent fallback.\n";
}

std::vector<std::string> realtimeArguments(const RealtimeOptions& o) {
  std::vector<std::string> args;
  if (o.fifo_priority > 0)
    args.insert(args.end(), {"--rt-priority", std::to_string(o.fifo_priority)});
  if (o.lock_memory) args.push_back("--lock-memory");
  if (!o.cpus.empty()) {
    std::string list;
    for (int c : o.cpus) {
      if (!list.empty()) list.push_back(',');
      list.append(std::to_string(c));
    }
    args.insert(args.end(), {"--cpus", list});
  }
  return args;
}

void applyRealtime(const RealtimeOptions& o) {
  if (!o.cpus.empty())
    if (const int err = setCpuAffinity(o.cpus); err != 0)
      throw std::runtime_error("--cpus: sched_setaffinity failed: " + systemReason(err));
  if (o.lock_memory && mlockall(MCL_CURRENT | MCL_FUTURE) != 0)
    throw std::runtime_error("--lock-memory: mlockall failed: " + systemReason(errno));
  if (o.fifo_priority > 0) {
    sched_param p{};
    p.sched_priority = o.fifo_priority;
    if (sched_setscheduler(0, SCHED_FIFO, &p) != 0)
      throw std::runtime_error("--rt-priority " + std::to_string(o.fifo_priority) +
                               ": sched_setscheduler(SCHED_FIFO) failed: " + systemReason(errno));
  }
  spdlog::info("scheduling: {}", describeScheduling());
}

std::string describeScheduling() {
  std::ostringstream s;
  const int policy = sched_getscheduler(0);
  sched_param p{};
  sched_getparam(0, &p);
  s << (policy == SCHED_FIFO ? "SCHED_FIFO" : policy == SCHED_RR ? "SCHED_RR" : "SCHED_OTHER");
  if (policy == SCHED_FIFO || policy == SCHED_RR) s << " priority " << p.sched_priority;
  if (const std::vector<int> cpus = allowedCpus(); !cpus.empty()) {
    s << ", CPUs";
    for (int c : cpus) s << ' ' << c;
  }
  return s.str();
}

}  // namespace tauguard::node
