// tauguard_monitor: subscribes to everything and shows, once a second, the rates, the
// end-to-end latency, deadline misses, dropped/invalid samples, active pairs, the minimum
// distance, the controller mode and the law's faults (a FAULT line while commands carry
// law_faults: the safe torque, level b dropped). --json prints one JSON object per second instead
// of the table; --csv FILE records every controller_status sample; --duration S stops after S
// seconds. Obstacle sources (topic `obstacles`: name, age of their last set, obstacle count,
// SILENT once a set is older than its lifetime) and the environment pairs (contact_pairs'
// environment class, the controller's environment pairs in controller_status) are rows too.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <fstream>
#include <iostream>
#include <algorithm>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>
#include <thread>

#include "idl/tauguard_msgsPubSubTypes.h"
#include "services/common/cli_args.hpp"
#include "services/common/json_writer.hpp"
#include "services/dds/endpoints.hpp"
#include "services/dds/stall_recovery.hpp"
#include "services/node/identity.hpp"
#include "services/node/law_faults.hpp"
#include "services/node/node_runtime.hpp"

using namespace tauguard;

namespace {

constexpr const char* kUsage =
    "usage: tauguard_monitor [--json] [--csv FILE] [--duration S] [--expect P1,P2,...] "
    "[--stall-bound S]\n"
    "                        [--expect-sources N] [--ready-file FILE] [--log-level L] [DDS "
    "options]\n";

const char* contactsName(int c) {
  return c == 0 ? "fresh" : c == 1 ? "aged" : "none";
}
const char* bridgeModeName(int m) {
  return m == 0 ? "running" : m == 1 ? "SAFE" : "ramping";
}

struct TopicRate {
  std::uint64_t count = 0, last_count = 0;
  double rate = 0;
  std::uint64_t last_seq = 0, gaps = 0, restarts = 0;
  bool seen = false;
  void sample(std::uint64_t seq) {
    if (seen && seq > last_seq + 1) gaps += seq - last_seq - 1;
    if (seen && seq < last_seq) ++restarts;  // the bridge restarted (seq starts again at 0)
    seen = true;
    last_seq = seq;
    ++count;
  }
  void tick(double dt) {
    rate = static_cast<double>(count - last_count) / dt;
    last_count = count;
  }
};

/// An obstacle source as the monitor last heard it.
struct ObstacleSource {
  std::int64_t received_ns = 0;  ///< local clock
  std::uint32_t obstacles = 0;
  std::uint64_t seq = 0, sets = 0;
  double lifetime_s = 0;
};

/// The ALERT row of a process whose pinned control streams (services/dds/writer_pin.hpp) saw
/// other writers, or had no writer while it answered states: empty when there is nothing to say.
std::string pinAlert(const std::string& process, const msg::LatencyReport& r) {
  std::string a;
  if (r.writer_pin() == 2)
    a = process + ": two writers claim a control stream, none is trusted (--trust-writer " +
        std::string(r.intruder_topic().data()) + "=GUID chooses)";
  if (r.intruder_samples() > 0) {
    if (!a.empty()) a += "; ";
    a += process + " dropped " + std::to_string(r.intruder_samples()) + " sample(s) of " +
         std::to_string(r.intruder_writers()) +
         " writer(s) other than the legitimate one; newest " + r.intruder_topic().data() +
         " from participant '" + r.intruder_participant().data() + "', writer " +
         r.intruder_guid().data();
  }
  if (r.stream_without_writer()[0] != '\0') {
    if (!a.empty()) a += "; ";
    a += process + " answers states with no legitimate writer of " +
         std::string(r.stream_without_writer().data()) +
         " matched (its process down, or a stalled DDS handshake with it: docs/security.md)";
  }
  return a;
}

}  // namespace

/// The monitor's participant and readers, recreated together when an expected process has not
/// reported to them within the stall bound (services/dds/stall_recovery.hpp).
struct MonitorReaders {
  static constexpr auto Observers = tauguard::dds::Partition::Observers;
  explicit MonitorReaders(const tauguard::dds::DdsOptions& o)
      : participant(o, "monitor"),
        // The 1 kHz streams from the observers' copies (services/dds/observer_copy.hpp).
        states(participant, "joint_state", "monitor.joint_state", Observers),
        commands(participant, "torque_command", "monitor.torque_command", Observers),
        pairs(participant, "contact_pairs", "monitor.contact_pairs", Observers),
        status(participant, "controller_status", "monitor.controller_status", Observers),
        reports(participant, "latency_report"),
        obstacle_sets(participant, "obstacles"),
        robot_desc(participant, "robot_description"),
        collision_desc(participant, "collision_description", "robot_description"),
        controller_desc(participant, "controller_description", "robot_description"),
        created_ns(node::monotonicNs()) {}
  tauguard::dds::Participant participant;
  tauguard::dds::Reader<msg::JointState, msg::JointStatePubSubType> states;
  tauguard::dds::Reader<msg::TorqueCommand, msg::TorqueCommandPubSubType> commands;
  tauguard::dds::Reader<msg::ContactPairs, msg::ContactPairsPubSubType> pairs;
  tauguard::dds::Reader<msg::ControllerStatus, msg::ControllerStatusPubSubType> status;
  tauguard::dds::Reader<msg::LatencyReport, msg::LatencyReportPubSubType> reports;
  tauguard::dds::Reader<msg::ObstacleSet, msg::ObstacleSetPubSubType> obstacle_sets;
  // The start-up exchange: kept after their writers left (a process that refused to run).
  tauguard::dds::Reader<msg::RobotDescription, msg::RobotDescriptionPubSubType> robot_desc;
  tauguard::dds::Reader<msg::CollisionDescription, msg::CollisionDescriptionPubSubType>
      collision_desc;
  tauguard::dds::Reader<msg::ControllerDescription, msg::ControllerDescriptionPubSubType>
      controller_desc;
  std::int64_t created_ns;
  std::set<std::string> reported;  ///< the processes whose latency_report reached these readers
  /// The most obstacle sources matched at once: a source that has since stopped was heard (a
  /// stall is one never matched, not one gone).
  int sources_seen = 0;
};

/// Whether \p process reported to \p ep and the readers of its observer copies matched their
/// writers: the collision server's contact_pairs, the controller's torque_command and
/// controller_status, a bridge's joint_state (other processes publish no copy).
bool seesProcess(const MonitorReaders& ep, const std::string& process) {
  if (!ep.reported.count(process)) return false;
  if (process == "collision_server") return ep.pairs.matched() > 0;
  if (process == "controller") return ep.commands.matched() > 0 && ep.status.matched() > 0;
  if (process == "sim_bridge" || process == "robot_bridge") return ep.states.matched() > 0;
  return true;
}

int main(int argc, char** argv) {
  bool json = false;
  std::string csv_path, log_level, ready_file;
  double duration = -1, stall_bound_s = 30;
  std::vector<std::string> expect;
  int expect_sources = 0;
  bool gave_up = false;
  node::ProcessOptions options;
  try {
    options = node::processOptions(argc, argv);
    ArgReader args(argc, argv);
    while (args.next()) {
      const std::string& a = args.arg();
      if (args.isHelp()) {
        std::cout << kUsage
                  << "Watches a running tauguard system over DDS: topic rates, end-to-end latency "
                     "(the bridge's\n"
                     "latency_report: state stamp -> command received, on the bridge's clock), "
                     "per-process stage\n"
                     "latencies p50/p99/max, deadline misses, dropped/invalid samples, active "
                     "pairs, minimum distance\n"
                     "and controller mode, refreshed once a second. The 1 kHz streams are read "
                     "from the observers'\n"
                     "copies (partition tauguard_observers, docs/dds.md): the monitor adds no send "
                     "to the loop.\n"
                     "Processes that disagree (services/node/identity.hpp: the bridge's, the "
                     "collision server's and the\n"
                     "controller's robot; the controller's reach max(d0, z2) against the server's "
                     "reporting distance)\n"
                     "are shown as MISMATCH lines (\"mismatches\" in JSON), a controller's refusal "
                     "to run too.\n"
                     "A process whose latency_report is older than 2.5 s is shown SILENT "
                     "(\"silent\": true in JSON):\n"
                     "that is how an outage of a process shows; a bridge restart shows in "
                     "\"restarts\" (seq back to 0).\n"
                     "Law faults (torque_command.law_faults: M(q) not positive definite -> safe "
                     "torque; the impedance's\n"
                     "damping undefined -> level b dropped) show as a FAULT line for every second "
                     "in which a command\n"
                     "carried one, with the controller's cycle counts since its start "
                     "(\"law_faults\" in JSON).\n"
                     "Samples of writers other than a control stream's legitimate one (dropped "
                     "by the process, docs/dds.md)\n"
                     "show as an ALERT line per process with the newest intruder's participant "
                     "name and writer GUID\n"
                     "(\"alerts\" in JSON, and intruder_* fields per process); so does a process "
                     "that answers states while\n"
                     "one of them has no legitimate writer (its process down, or a stalled "
                     "handshake: stream_without_writer).\n"
                     "Obstacle sources (topic `obstacles`, docs/obstacles.md) are rows with their "
                     "name, the age of their\n"
                     "last set and its obstacle count; a source whose last set is older than its "
                     "lifetime (the receivers\n"
                     "have dropped it) is shown SILENT. The environment pairs are a row: those "
                     "the collision server reports\n"
                     "(count, overflow, smallest distance, live sources, expired sets) and those "
                     "the controller uses\n"
                     "(count, largest activation). Obstacles the controller saw faster than "
                     "environment.max_obstacle_speed\n"
                     "(its latency_report's obstacles_overspeed) show as a WARNING line.\n"
                     "  --json        one JSON object per second (keys: t, rates, gaps, restarts, "
                     "bridge_mode, processes\n"
                     "                [process, report_age_s, silent, counters, stages], "
                     "mismatches, law_faults [now,\n"
                     "                seen, commands, commands_with_faults (this second), "
                     "inertia_fault_cycles,\n"
                     "                impedance_fault_cycles, fault_cycles (since the controller "
                     "started)], controller,\n"
                     "                obstacle_sources [source, age_s, obstacles, seq, sets, "
                     "lifetime_s, silent],\n"
                     "                environment [pairs_reported, pairs_reported_max, "
                     "reports_with_pairs (the most\n"
                     "                reported in one contact_pairs, and the reports with any, "
                     "since the start), overflow,\n"
                     "                min_distance, live_sources, expired_sets, expired_source, "
                     "pairs_used, max_activation;\n"
                     "                null when not seen])\n"
                     "  --csv FILE    record every controller_status sample (t_s, seq, "
                     "min_distance, n_pairs, a_1..a_3,\n"
                     "                r_sec, tau_sec_norm, tau_sec_proj_norm, contacts, mode, "
                     "law_faults)\n"
                     "  --duration S  stop after S seconds (default: until SIGINT/SIGTERM)\n"
                     "  --expect P1,P2,...  processes that must report (latency_report): one that "
                     "has not reported to\n"
                     "                the monitor's participant within the stall bound means a "
                     "stalled DDS Security\n"
                     "                handshake (docs/security.md): the participant and its "
                     "readers are made anew,\n"
                     "                4 participants at most (each logged); default: none "
                     "expected\n"
                     "  --expect-sources N  obstacle sources that must be heard (the monitor's "
                     "obstacles reader matched\n"
                     "                N writers), recovered within the stall bound like --expect's "
                     "processes\n"
                     "  --stall-bound S  that bound (default 30)\n"
                     "  --ready-file FILE  once every --expect'ed process has reported and the "
                     "readers of its observer\n"
                     "                copies matched (the monitor sees its streams), write FILE "
                     "(their names, one a line):\n"
                     "                a launcher waits for it before the loop starts (tauguard "
                     "demo); with --expect-sources\n"
                     "                also those sources; needs --expect or --expect-sources\n\n"
                  << node::processOptionsHelp();
        return 0;
      } else if (a == "--json")
        json = true;
      else if (a == "--csv")
        csv_path = args.value();
      else if (a == "--duration") {
        duration = args.number();
        if (!(duration > 0)) throw UsageError("--duration must be > 0 (seconds)");
      } else if (a == "--expect") {
        expect = splitList(args.value());
        if (expect.empty()) throw UsageError("--expect needs process names (e.g. controller)");
      } else if (a == "--expect-sources") {
        expect_sources = static_cast<int>(args.whole());
        if (expect_sources < 1) throw UsageError("--expect-sources must be >= 1");
      } else if (a == "--stall-bound")
        stall_bound_s = args.seconds(3600.0);
      else if (a == "--ready-file")
        ready_file = args.value();
      else if (a == "--log-level")
        log_level = args.value();
      else
        args.unknown();
    }
    if (!ready_file.empty() && expect.empty() && expect_sources == 0)
      throw UsageError(
          "--ready-file needs --expect or --expect-sources (the processes or sources to see "
          "first)");
  } catch (const std::exception& e) {
    std::cerr << "monitor: " << e.what() << "\n" << kUsage;
    return 2;
  }
  try {
    node::setupLogging("monitor", log_level);
    node::installStopHandlers();
    node::applyRealtime(options.realtime);
    // --expect: a process that has not reported to this participant within the stall bound
    // means a stalled DDS Security handshake (docs/security.md, Limits): the participant and its
    // readers are made anew (a new GUID, a new handshake with every peer), at most 4 in all.
    tauguard::dds::StallPolicy stall;
    stall.bound = std::chrono::milliseconds(std::lround(stall_bound_s * 1e3));
    tauguard::dds::Recreatable<MonitorReaders> endpoints(
        "monitor participant",
        [&](int) { return std::make_unique<MonitorReaders>(options.dds); }, stall,
        [](const std::string& line) { spdlog::warn("{}", line); });
    std::optional<node::RobotIdentity> bridge_id;
    std::optional<node::CollisionIdentity> collision_id;
    std::optional<node::ControllerNeeds> controller_id;
    std::string controller_refused;
    msg::RobotDescription rd;
    msg::CollisionDescription cd;
    msg::ControllerDescription ctd;
    spdlog::debug("joint_state history depth {}", endpoints.get().states.historyDepth());
    std::ofstream csv;
    if (!csv_path.empty()) {
      csv.open(csv_path);
      if (!csv) throw std::runtime_error(csv_path + ": cannot open for writing");
      csv << "t_s,seq,min_distance,n_pairs,a_1,a_2,a_3,r_sec,tau_sec_norm,tau_sec_proj_norm,"
             "contacts,mode,law_faults\n";
    }

    msg::JointState js;
    msg::TorqueCommand tc;
    msg::ContactPairs cp;
    msg::ControllerStatus cs;
    msg::LatencyReport lr;
    msg::ObstacleSet os;
    std::map<std::string, ObstacleSource> sources;
    // The environment class: of the newest contact_pairs, and of the newest controller_status.
    bool have_pairs = false;
    std::uint32_t env_reported = 0, env_overflow = 0, live_sources = 0;
    double env_min_distance = std::numeric_limits<double>::quiet_NaN();
    std::uint64_t expired_sets = 0;
    std::string expired_source;
    int env_used = 0;
    double env_max_activation = 0;
    // Since the monitor started, of every contact_pairs received (not only the newest at each
    // line): the most environment pairs reported, and the reports with at least one. An
    // obstacle that was in reach for less than a second shows here.
    std::uint32_t env_reported_max = 0;
    std::uint64_t reports_with_env = 0;
    TopicRate r_state, r_command, r_pairs, r_status;
    std::map<std::string, msg::LatencyReport> last_report;
    std::map<std::string, std::int64_t>
        last_report_ns;                    // when each process last reported (local clock)
    constexpr double kSilentAfterS = 2.5;  // reports come at 1 Hz
    bool have_status = false;
    // Law faults carried by torque_command this second: commands, those with faults, the bits seen.
    std::uint64_t fault_commands = 0, commands_this_second = 0;
    std::uint8_t faults_seen = 0, faults_now = 0;
    int bridge_mode = -1;
    const std::int64_t start = node::monotonicNs();
    std::int64_t next_print = start + 1'000'000'000;
    while (!node::stopRequested()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      MonitorReaders& ep = endpoints.get();
      auto& states = ep.states;
      auto& commands = ep.commands;
      auto& pairs = ep.pairs;
      auto& obstacle_sets = ep.obstacle_sets;
      auto& status = ep.status;
      auto& reports = ep.reports;
      auto& robot_desc = ep.robot_desc;
      auto& collision_desc = ep.collision_desc;
      auto& controller_desc = ep.controller_desc;
      while (states.take(js)) {
        r_state.sample(js.header().seq());
        bridge_mode = js.bridge_mode();
      }
      while (commands.take(tc)) {
        r_command.sample(tc.header().seq());
        ++commands_this_second;
        faults_now = tc.law_faults();
        faults_seen |= faults_now;
        fault_commands += faults_now != 0;
      }
      while (pairs.take(cp)) {
        r_pairs.sample(cp.header().seq());
        have_pairs = true;
        env_reported = std::min<std::uint32_t>(cp.n_environment(),
                                               static_cast<std::uint32_t>(cp.environment().size()));
        env_reported_max = std::max(env_reported_max, env_reported);
        reports_with_env += env_reported > 0;
        env_overflow = cp.environment_overflow();
        env_min_distance = env_reported > 0  // most critical first
                               ? cp.environment()[0].pair().distance()
                               : std::numeric_limits<double>::quiet_NaN();
        live_sources = cp.obstacle_sources();
        expired_sets = cp.expired_sets();
        expired_source =
            std::string(cp.expired_source().data(),
                        strnlen(cp.expired_source().data(), cp.expired_source().size()));
      }
      while (obstacle_sets.take(os)) {
        const std::string name(os.source().data(), strnlen(os.source().data(), os.source().size()));
        ObstacleSource& src = sources[name];
        src.received_ns = node::monotonicNs();
        src.obstacles = os.n();
        src.seq = os.seq();
        src.lifetime_s = os.lifetime_s();
        ++src.sets;
      }
      while (status.take(cs)) {
        r_status.sample(cs.header().seq());
        have_status = true;
        env_used = 0;
        env_max_activation = 0;
        for (std::size_t k = 0; k < std::min<std::size_t>(cs.n_pairs(), cs.link_b().size()); ++k)
          if (cs.link_b()[k] < 0) {  // an environment pair: the obstacle has no link
            ++env_used;
            env_max_activation = std::max(env_max_activation, cs.activation()[k]);
          }
        if (csv.is_open()) {
          csv << (node::monotonicNs() - start) * 1e-9 << ',' << cs.header().seq() << ','
              << cs.min_distance() << ',' << cs.n_pairs();
          for (std::size_t k = 0; k < 3; ++k)
            csv << ',' << (k < cs.n_pairs() ? cs.activation()[k] : 0.0);
          csv << ',' << cs.r_sec() << ',' << cs.tau_sec_norm() << ',' << cs.tau_sec_proj_norm()
              << ',' << int(cs.contacts()) << ',' << int(cs.mode()) << ',' << int(cs.law_faults())
              << '\n';
        }
      }
      while (reports.take(lr)) {
        last_report[std::string(lr.process().data())] = lr;
        last_report_ns[std::string(lr.process().data())] = node::monotonicNs();
        ep.reported.insert(std::string(lr.process().data()));
      }
      ep.sources_seen = std::max(ep.sources_seen, ep.obstacle_sets.matched());

      while (robot_desc.take(rd))
        bridge_id =
            node::robotIdentity(rd.name(), rd.joint_names(), rd.link_names(), rd.robot_id());
      while (collision_desc.take(cd)) {
        node::CollisionIdentity c;
        c.robot = node::robotIdentity(cd.robot(), cd.joint_names(), cd.link_names(), cd.robot_id());
        c.source = cd.source();
        c.model_id = cd.collision_model_id();
        c.reporting_distance = cd.reporting_distance();
        c.max_pairs = static_cast<int>(cd.pair_capacity());
        collision_id = c;
      }
      while (controller_desc.take(ctd)) {
        controller_id = node::ControllerNeeds{
            node::robotIdentity(ctd.robot(), ctd.joint_names(), ctd.link_names(), ctd.robot_id()),
            ctd.reach(), static_cast<int>(ctd.pair_capacity())};
        controller_refused = ctd.refused();
      }

      // --ready-file: written once (renamed into place whole) when every expected process is seen.
      if (!ready_file.empty() &&
          std::all_of(expect.begin(), expect.end(),
                      [&](const std::string& p) { return seesProcess(ep, p); }) &&
          ep.obstacle_sets.matched() >= expect_sources) {
        std::string text;
        for (const std::string& p : expect) text += p + '\n';
        if (expect_sources > 0) text += "obstacle sources " + std::to_string(expect_sources) + '\n';
        node::writeReadyFile(ready_file, text);
        std::string seen;
        for (const std::string& p : expect) seen += (seen.empty() ? "" : ", ") + p;
        if (expect_sources > 0)
          seen +=
              (seen.empty() ? "" : ", ") + std::to_string(expect_sources) + " obstacle source(s)";
        spdlog::info("ready: {} seen after {:.1f} s ({})", seen,
                     static_cast<double>(node::monotonicNs() - start) * 1e-9, ready_file);
        ready_file.clear();
      }

      const std::int64_t now = node::monotonicNs();
      if (now < next_print) continue;
      if ((!expect.empty() || expect_sources > 0) && !gave_up &&
          now - ep.created_ns >= stall.bound.count() * 1'000'000) {
        std::string missing;
        for (const std::string& p : expect)
          if (!ep.reported.count(p)) missing += (missing.empty() ? "" : ", ") + p;
        if (!missing.empty()) missing = "latency_report of " + missing;
        if (ep.sources_seen < expect_sources)
          missing += (missing.empty() ? "" : "; ") + std::string("obstacles of ") +
                     std::to_string(expect_sources - ep.sources_seen) + " source(s)";
        if (!missing.empty()) {
          const auto waited = std::chrono::milliseconds((now - ep.created_ns) / 1'000'000);
          gave_up = !endpoints.recreate(missing, waited);
          continue;  // ep and its readers are gone: take them anew
        }
      }
      std::vector<std::string> mismatches = node::systemMismatches(
          bridge_id ? &*bridge_id : nullptr, collision_id ? &*collision_id : nullptr,
          controller_id ? &*controller_id : nullptr);
      if (!controller_refused.empty() &&
          std::find(mismatches.begin(), mismatches.end(), controller_refused) == mismatches.end())
        mismatches.push_back("the controller refused to run: " + controller_refused);
      const double dt = 1.0 + static_cast<double>(now - next_print) * 1e-9;
      next_print = now + 1'000'000'000;
      for (auto* r : {&r_state, &r_command, &r_pairs, &r_status}) r->tick(dt);
      const double t = static_cast<double>(now - start) * 1e-9;
      if (json) {
        JsonWriter w(std::cout);
        w.beginObject().key("t").value(t);
        w.key("rates")
            .beginObject()
            .key("joint_state")
            .value(r_state.rate)
            .key("torque_command")
            .value(r_command.rate);
        w.key("contact_pairs")
            .value(r_pairs.rate)
            .key("controller_status")
            .value(r_status.rate)
            .endObject();
        w.key("gaps")
            .beginObject()
            .key("joint_state")
            .value(r_state.gaps)
            .key("torque_command")
            .value(r_command.gaps);
        w.key("contact_pairs").value(r_pairs.gaps).endObject();
        w.key("restarts")
            .beginObject()
            .key("joint_state")
            .value(r_state.restarts)
            .key("torque_command")
            .value(r_command.restarts);
        w.key("contact_pairs").value(r_pairs.restarts).endObject();
        w.key("bridge_mode").value(bridge_mode < 0 ? "unknown" : bridgeModeName(bridge_mode));
        w.key("processes").beginArray();
        for (const auto& [name, rep] : last_report) {
          const double age = static_cast<double>(now - last_report_ns[name]) * 1e-9;
          w.beginObject().key("process").value(name).key("mode").value(
              static_cast<int>(rep.mode()));
          w.key("report_age_s").value(age).key("silent").value(age > kSilentAfterS);
          w.key("deadline_missed_requested")
              .value(static_cast<long>(rep.deadline_missed_requested()));
          w.key("deadline_missed_offered").value(static_cast<long>(rep.deadline_missed_offered()));
          w.key("samples_invalid").value(static_cast<long>(rep.samples_invalid()));
          w.key("samples_lost").value(static_cast<long>(rep.samples_lost()));
          w.key("samples_foreign").value(static_cast<long>(rep.samples_foreign()));
          // Copies of its streams this monitor (an observer) may have missed: a full copy ring.
          w.key("observer_copies_dropped")
              .value(static_cast<long>(rep.observer_copies_dropped()));
          w.key("intruder_samples").value(static_cast<long>(rep.intruder_samples()));
          w.key("intruder_writers").value(static_cast<long>(rep.intruder_writers()));
          w.key("intruder_topic").value(std::string(rep.intruder_topic().data()));
          w.key("intruder_participant").value(std::string(rep.intruder_participant().data()));
          w.key("intruder_guid").value(std::string(rep.intruder_guid().data()));
          w.key("writer_pin").value(static_cast<int>(rep.writer_pin()));
          w.key("stream_without_writer").value(std::string(rep.stream_without_writer().data()));
          w.key("obstacles_overspeed").value(static_cast<long>(rep.obstacles_overspeed()));
          w.key("cycles")
              .value(static_cast<long>(rep.cycles()))
              .key("overruns")
              .value(static_cast<long>(rep.overruns()));
          w.key("stages").beginArray();
          for (std::size_t s = 0; s < rep.n_stages(); ++s) {
            const auto& st = rep.stages()[s];
            w.beginObject()
                .key("name")
                .value(std::string(st.name().data()))
                .key("count")
                .value(static_cast<long>(st.count()));
            w.key("p50_us")
                .value(st.p50_us())
                .key("p99_us")
                .value(st.p99_us())
                .key("max_us")
                .value(st.max_us())
                .endObject();
          }
          w.endArray().endObject();
        }
        w.endArray();
        w.key("mismatches").beginArray();
        for (const auto& m : mismatches) w.value(m);
        w.endArray();
        w.key("alerts").beginArray();
        for (const auto& [name, rep] : last_report)
          if (const std::string a = pinAlert(name, rep); !a.empty()) w.value(a);
        w.endArray();
        w.key("law_faults")
            .beginObject()
            .key("now")
            .value(node::lawFaultsName(faults_now))
            .key("seen")
            .value(node::lawFaultsName(faults_seen));
        w.key("commands")
            .value(static_cast<long>(commands_this_second))
            .key("commands_with_faults")
            .value(static_cast<long>(fault_commands));
        if (have_status) {
          w.key("inertia_fault_cycles").value(static_cast<long>(cs.inertia_fault_cycles()));
          w.key("impedance_fault_cycles").value(static_cast<long>(cs.impedance_fault_cycles()));
          w.key("fault_cycles").value(static_cast<long>(cs.fault_cycles()));
        }
        w.endObject();
        if (have_status) {
          w.key("controller")
              .beginObject()
              .key("n_pairs")  // the law's pairs, listed in the status or not
              .value(static_cast<long>(cs.n_pairs() + cs.pairs_not_listed()))
              .key("min_distance")
              .value(cs.min_distance());
          w.key("r_sec")
              .value(cs.r_sec())
              .key("contacts")
              .value(contactsName(cs.contacts()))
              .key("mode")
              .value(static_cast<int>(cs.mode()))
              .endObject();
        }
        w.key("obstacle_sources").beginArray();
        for (const auto& [name, src] : sources) {
          const double age = static_cast<double>(now - src.received_ns) * 1e-9;
          w.beginObject().key("source").value(name).key("age_s").value(age);
          w.key("obstacles").value(static_cast<long>(src.obstacles));
          w.key("seq")
              .value(static_cast<long>(src.seq))
              .key("sets")
              .value(static_cast<long>(src.sets));
          w.key("lifetime_s").value(src.lifetime_s).key("silent").value(age > src.lifetime_s);
          w.endObject();
        }
        w.endArray();
        w.key("environment").beginObject();
        if (have_pairs) {
          w.key("pairs_reported").value(static_cast<long>(env_reported));
          w.key("pairs_reported_max").value(static_cast<long>(env_reported_max));
          w.key("reports_with_pairs").value(static_cast<long>(reports_with_env));
          w.key("overflow").value(static_cast<long>(env_overflow));
          w.key("min_distance").value(env_min_distance);  // null: no pair in range
          w.key("live_sources").value(static_cast<long>(live_sources));
          w.key("expired_sets").value(static_cast<long>(expired_sets));
          w.key("expired_source").value(expired_source);
        } else {
          for (const char* k :
               {"pairs_reported", "pairs_reported_max", "reports_with_pairs", "overflow",
                "min_distance", "live_sources", "expired_sets", "expired_source"})
            w.key(k).null();
        }
        w.key("pairs_used");
        if (have_status)
          w.value(env_used).key("max_activation").value(env_max_activation);
        else
          w.null().key("max_activation").null();
        w.endObject();
        w.endObject();
        std::cout << std::endl;
      } else {
        std::printf(
            "\n[t=%6.1f s] rates [Hz]: state %.0f  command %.0f  pairs %.0f  status %.0f   gaps: "
            "state %lu command %lu   bridge %s\n",
            t, r_state.rate, r_command.rate, r_pairs.rate, r_status.rate,
            static_cast<unsigned long>(r_state.gaps), static_cast<unsigned long>(r_command.gaps),
            bridge_mode < 0 ? "?" : bridgeModeName(bridge_mode));
        std::printf("  %-18s %-8s %9s %9s %9s %8s %8s %8s %8s\n", "process", "stage", "p50[us]",
                    "p99[us]", "max[us]", "dl-miss", "invalid", "lost", "overrun");
        for (const auto& [name, rep] : last_report) {
          const double age = static_cast<double>(now - last_report_ns[name]) * 1e-9;
          if (age > kSilentAfterS)
            std::printf(
                "  %-18s SILENT: no latency_report for %.1f s (the values below are its last)\n",
                name.c_str(), age);
          for (std::size_t s = 0; s < std::max<std::size_t>(rep.n_stages(), 1); ++s) {
            const bool has = s < rep.n_stages();
            std::printf("  %-18s %-8s %9.1f %9.1f %9.1f %8lu %8lu %8lu %8lu\n",
                        s ? "" : name.c_str(), has ? rep.stages()[s].name().data() : "-",
                        has ? rep.stages()[s].p50_us() : 0.0, has ? rep.stages()[s].p99_us() : 0.0,
                        has ? rep.stages()[s].max_us() : 0.0,
                        static_cast<unsigned long>(rep.deadline_missed_requested() +
                                                   rep.deadline_missed_offered()),
                        static_cast<unsigned long>(rep.samples_invalid()),
                        static_cast<unsigned long>(rep.samples_lost()),
                        static_cast<unsigned long>(rep.overruns()));
          }
        }
        for (const auto& m : mismatches) std::printf("  MISMATCH: %s\n", m.c_str());
        for (const auto& [name, rep] : last_report)
          if (const std::string a = pinAlert(name, rep); !a.empty())
            std::printf("  ALERT: %s\n", a.c_str());
        for (const auto& [name, rep] : last_report)
          if (rep.obstacles_overspeed() > 0)
            std::printf(
                "  WARNING: %s: %lu obstacles faster than environment.max_obstacle_speed so far: "
                "the report reach does not cover their approach (they are still avoided; "
                "docs/obstacles.md)\n",
                name.c_str(), static_cast<unsigned long>(rep.obstacles_overspeed()));
        if (fault_commands > 0)
          std::printf("  FAULT: law: %s in %lu of %lu commands this second (now: %s)%s\n",
                      node::lawFaultsName(faults_seen), static_cast<unsigned long>(fault_commands),
                      static_cast<unsigned long>(commands_this_second),
                      node::lawFaultsName(faults_now),
                      have_status ? "" : "; no controller_status yet");
        if (have_status && cs.fault_cycles() > 0)
          std::printf(
              "  law fault cycles since the controller started: %lu (M(q) not SPD, safe torque "
              "%lu; impedance failed, level b dropped %lu)\n",
              static_cast<unsigned long>(cs.fault_cycles()),
              static_cast<unsigned long>(cs.inertia_fault_cycles()),
              static_cast<unsigned long>(cs.impedance_fault_cycles()));
        if (have_status)
          std::printf(
              "  controller: %u pairs, min distance %.4f m, r_sec %.3f, contacts %s, mode %s\n",
              cs.n_pairs() + cs.pairs_not_listed(), cs.min_distance(), cs.r_sec(),
              contactsName(cs.contacts()), cs.mode() ? "classical" : "shaped");
        for (const auto& [name, src] : sources) {
          const double age = static_cast<double>(now - src.received_ns) * 1e-9;
          std::printf("  obstacle source %-16s last set %.3f s ago, %u obstacles, seq %lu",
                      name.c_str(), age, src.obstacles, static_cast<unsigned long>(src.seq));
          if (age > src.lifetime_s)
            std::printf("  SILENT: its last set is older than its lifetime (%.3f s)",
                        src.lifetime_s);
          std::printf("\n");
        }
        if (have_pairs &&
            (env_reported > 0 || env_reported_max > 0 || live_sources > 0 || expired_sets > 0)) {
          std::printf("  environment pairs: %u reported (overflow %u; at most %u, in %lu reports)",
                      env_reported, env_overflow, env_reported_max,
                      static_cast<unsigned long>(reports_with_env));
          if (env_reported > 0) std::printf(", min distance %.4f m", env_min_distance);
          if (have_status)
            std::printf(", %d used by the controller (max activation %.2f)", env_used,
                        env_max_activation);
          std::printf("; %u live source(s), %lu expired set(s)%s%s\n", live_sources,
                      static_cast<unsigned long>(expired_sets),
                      expired_source.empty() ? "" : ", newest of ", expired_source.c_str());
        }
        std::fflush(stdout);
      }
      fault_commands = commands_this_second = 0;
      faults_seen = 0;
      if (duration > 0 && t >= duration) break;
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "monitor: " << e.what() << "\n";
    return 1;
  }
}
