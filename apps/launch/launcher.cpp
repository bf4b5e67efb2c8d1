#include "apps/launch/launcher.hpp"
#include "services/common/paths.hpp"

#include <signal.h>
#include <unistd.h>

#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <thread>

#include "services/node/node_runtime.hpp"

namespace tauguard::launch {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::string ProcessExit::describe() const {
  std::string s = name + " exited with code " + std::to_string(code);
  if (code > 128) s += " (signal " + std::to_string(code - 128) + ")";
  s += " (log " + log + ")";
  if (!tail.empty()) s += ", its last lines:\n" + tail;
  return s;
}

Launcher::Launcher(SystemOptions options) : options_(std::move(options)) {
  bin_dir_ = options_.bin_dir.empty() ? node::executableDir() : options_.bin_dir;
  if (options_.log_dir.empty()) {
    log_dir_ = (fs::temp_directory_path() /
                ("tauguard-" + std::to_string(::getpid()) + "-" + std::to_string(options_.domain)))
                   .string();
  } else {
    log_dir_ = options_.log_dir;
  }
  fs::create_directories(log_dir_);
}

Launcher::~Launcher() {
  stopAll();
}

std::size_t Launcher::start(const ProcessSpec& spec) {
  const std::string program = spec.program.empty() ? spec.name : spec.program;
  const std::string exe =
      !program.empty() && program[0] == '/' ? program : bin_dir_ + "/tauguard_" + program;
  if (!fs::exists(exe))
    throw std::runtime_error(
        exe + " not found (build it, or give the folder of the tauguard_* programs)");
  std::vector<std::string> argv = spec.args;
  argv.insert(argv.begin(), exe);
  if (spec.dds) {
    argv.insert(argv.end(), {"--domain", std::to_string(options_.domain)});
    if (!options_.security_dir.empty())
      argv.insert(argv.end(), {"--security", options_.security_dir});
  }
  if (spec.realtime)
    argv.insert(argv.end(), options_.realtime_args.begin(), options_.realtime_args.end());
  if (const auto p = options_.prefixes.find(spec.name); p != options_.prefixes.end())
    argv.insert(argv.begin(), p->second.begin(), p->second.end());
  specs_.push_back(spec);
  const std::string log =
      (fs::path(log_dir_) / ((spec.log_name.empty() ? spec.name : spec.log_name) + ".log"))
          .string();
  children_.push_back(node::spawnProcess(spec.name, argv, log));
  stopped_.push_back(false);
  return children_.size() - 1;
}

std::string Launcher::logPath(std::size_t i) const {
  const ProcessSpec& s = specs_.at(i);
  return (fs::path(log_dir_) / ((s.log_name.empty() ? s.name : s.log_name) + ".log")).string();
}

std::string Launcher::path(const std::string& file) const {
  return (fs::path(log_dir_) / file).string();
}

std::string Launcher::logTail(std::size_t i, int lines) const {
  std::ifstream in(logPath(i));
  std::deque<std::string> last;
  std::string line;
  while (std::getline(in, line)) {
    last.push_back("  | " + line);
    if (static_cast<int>(last.size()) > lines) last.pop_front();
  }
  std::string s;
  for (const auto& l : last) s += l + "\n";
  return s;
}

ProcessExit Launcher::exitOf(std::size_t i) const {
  return {children_.at(i).name, children_.at(i).exit_code, logPath(i), logTail(i)};
}

int Launcher::stop(std::size_t i, int signal) {
  stopped_.at(i) = true;
  return node::stopProcess(children_.at(i), signal, options_.stop_timeout);
}

std::vector<ProcessExit> Launcher::stopAll() {
  std::vector<ProcessExit> failed;
  for (std::size_t k = children_.size(); k-- > 0;) {
    node::ChildProcess& c = children_[k];
    if (c.pid > 0 && c.exit_code < 0) stop(k, SIGINT);
    if (c.exit_code != 0) failed.push_back(exitOf(k));
  }
  return failed;
}

std::optional<ProcessExit> Launcher::died(std::optional<std::size_t> except) {
  for (std::size_t k = 0; k < children_.size(); ++k) {
    if (except && *except == k) continue;
    if (stopped_[k]) continue;
    node::ChildProcess& c = children_[k];
    if (c.exit_code >= 0 || node::waitProcess(c, std::chrono::milliseconds(0))) return exitOf(k);
  }
  return std::nullopt;
}

bool RunOutcome::ok() const {
  return ((end == End::DriverFinished && driver_code == 0) || end == End::DurationReached) &&
         failed_stop.empty();
}

std::string RunOutcome::describe() const {
  std::string s;
  switch (end) {
    case End::DriverFinished:
      s = "the bridge ran its steps (code " + std::to_string(driver_code) + ")";
      break;
    case End::DurationReached:
      s = "the run reached its duration";
      break;
    case End::StopRequested:
      s = "stopped on request";
      break;
    case End::TimedOut:
      s = "the run did not end in time";
      break;
    case End::ProcessDied:
      s = "a process died during the run: " + (died ? died->describe() : std::string("?"));
      break;
    case End::DiscoveryFailed:
      s = "the services were not discovered in time (DDS discovery failed)";
      break;
  }
  for (const auto& f : failed_stop)
    if (!(end == End::ProcessDied && died && f.name == died->name)) {
      s += '\n';
      s += f.describe();
    }
  return s;
}

RunOutcome runSystem(Launcher& l, node::SystemRecorder& rec, const RunPlan& plan,
                     const std::function<void()>& on_tick) {
  return runSystem(
      l, [&]() -> node::SystemRecorder& { return rec; },
      [&](int reporting, std::chrono::milliseconds timeout, const std::function<bool()>& abort) {
        const auto until = Clock::now() + timeout;
        while (Clock::now() < until) {
          const auto slice =
              std::min<Clock::duration>(until - Clock::now(), std::chrono::milliseconds(100));
          if (rec.waitForReportWriters(
                  reporting, std::chrono::duration_cast<std::chrono::milliseconds>(slice)) &&
              rec.obstacleWriters() >= plan.obstacle_sources)
            return true;
          if (abort()) return false;
        }
        return false;
      },
      plan, on_tick);
}

RunOutcome runSystem(Launcher& l, const std::function<node::SystemRecorder&()>& recorder,
                     const DiscoveryWait& discover, const RunPlan& plan,
                     const std::function<void()>& on_tick) {
  const auto t0 = Clock::now();
  RunOutcome out;
  auto finish = [&] {
    out.failed_stop =
        l.stopAll();  // every process that did not end with code 0, the driver included
    out.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
    return out;
  };
  int reporting = 0;
  for (const auto& s : plan.services) {
    l.start(s);
    reporting += s.reports_latency;
  }
  // Discovery: the recorder matched the latency_report writer of every reporting service.
  if (reporting > 0) {
    const bool found = discover(reporting, plan.discovery_timeout, [&] {
      if (auto d = l.died()) {
        out.end = RunOutcome::End::ProcessDied;
        out.died = d;
        return true;
      }
      if (node::stopRequested()) {
        out.end = RunOutcome::End::StopRequested;
        return true;
      }
      return false;
    });
    if (!found) {
      if (!out.died && out.end != RunOutcome::End::StopRequested)
        out.end = RunOutcome::End::DiscoveryFailed;
      return finish();
    }
  }
  if (plan.ready) {
    const auto until = Clock::now() + plan.discovery_timeout;
    bool ready = plan.ready();
    for (; !ready && Clock::now() < until; ready = plan.ready()) {
      if (auto d = l.died()) {
        out.end = RunOutcome::End::ProcessDied;
        out.died = d;
        return finish();
      }
      if (node::stopRequested()) {
        out.end = RunOutcome::End::StopRequested;
        return finish();
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    if (!ready)
      std::fprintf(stderr, "launcher: %s: not within %.0f s; the driver starts without it\n",
                   plan.ready_what.c_str(),
                   std::chrono::duration<double>(plan.discovery_timeout).count());
  }
  node::SystemRecorder& rec = recorder();  // after the discovery wait: it may have recreated it
  const std::size_t driver = l.start(plan.driver);
  const auto driver_start = Clock::now();
  // The run's wall limit counts from the driver's first recorded state: before it,
  // the driver is discovering its subscribers (a stalled handshake costs it a participant
  // recreation, 30 s each, docs/security.md), and it gets the services' discovery bound for
  // that on top.
  auto after = [](Clock::time_point t, double s) {
    return s > 0 ? t + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s))
                 : Clock::time_point::max();
  };
  bool running = false;
  auto wall_limit = plan.max_wall_s > 0
                        ? after(driver_start + plan.discovery_timeout, plan.max_wall_s)
                        : Clock::time_point::max();
  const auto duration_end = after(driver_start, plan.duration_s);
  auto next_tick = driver_start + plan.tick;
  Clock::time_point driver_last_running = driver_start;
  for (;;) {
    const auto now = Clock::now();
    if (on_tick && now >= next_tick) {
      on_tick();
      next_tick += plan.tick;
    }
    if (node::waitProcess(l.child(driver), std::chrono::milliseconds(0))) {
      out.end = RunOutcome::End::DriverFinished;
      out.driver_code = l.child(driver).exit_code;
      break;
    }
    driver_last_running = now;
    if (!running && rec.inspect([](const auto& sessions) { return !sessions.empty(); })) {
      running = true;
      wall_limit = after(now, plan.max_wall_s);
    }
    if (auto d = l.died(driver)) {
      out.end = RunOutcome::End::ProcessDied;
      out.died = d;
      break;
    }
    if (node::stopRequested()) {
      out.end = RunOutcome::End::StopRequested;
      break;
    }
    if (now >= duration_end) {
      out.end = RunOutcome::End::DurationReached;
      break;
    }
    if (now >= wall_limit) {
      out.end = RunOutcome::End::TimedOut;
      break;
    }
    // Blocks on the recorder's condition variable until the next tick, the end, or 100 ms (the
    // processes are looked at again then).
    const auto wake =
        std::min({next_tick, duration_end, wall_limit, now + std::chrono::milliseconds(100)});
    rec.waitFor([](const std::vector<node::RecordedSession>&) { return false; },
                std::chrono::duration_cast<std::chrono::milliseconds>(wake - now) +
                    std::chrono::milliseconds(1));
  }
  if (out.end == RunOutcome::End::DriverFinished && out.driver_code != 0) {
    out.end = RunOutcome::End::ProcessDied;
    out.died = l.exitOf(driver);
  }
  if (out.end == RunOutcome::End::DriverFinished) {
    // The last samples in flight: the last state and its command, the driver's final report.
    const auto settle = Clock::now() + plan.settle_timeout;
    if (plan.last_state) {
      const std::uint64_t last = *plan.last_state;
      rec.waitFor(
          [&](const std::vector<node::RecordedSession>& s) {
            return !s.empty() && s.back().states.count(last) &&
                   (s.back().commands.empty() || s.back().commands.count(last));
          },
          std::chrono::duration_cast<std::chrono::milliseconds>(settle - Clock::now()));
    }
    if (plan.driver.reports_latency)
      rec.waitForReportAfter(
          plan.driver.name, driver_last_running,
          std::chrono::duration_cast<std::chrono::milliseconds>(settle - Clock::now()));
  }
  return finish();
}

std::string joinNumbers(const std::vector<double>& v) {
  std::string s;
  char buf[40];
  for (std::size_t k = 0; k < v.size(); ++k) {
    std::snprintf(buf, sizeof buf, "%.17g", v[k]);
    if (k) s += ',';
    s += buf;
  }
  return s;
}

dds::DdsOptions recorderOptions(int domain, const std::string& security_dir) {
  dds::DdsOptions o;
  o.domain_id = domain;
  o.profiles_file = configDir() + "/dds_profiles.xml";
  o.security_dir = security_dir;
  o.security_identity = "monitor";
  return o;
}

}  // namespace tauguard::launch
