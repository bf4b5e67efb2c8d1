#include "demo_command.hpp"

#include <signal.h>

#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <thread>

#include "idl/tauguard_msgsPubSubTypes.h"
#include "apps/launch/run_record.hpp"
#include "services/common/cli_args.hpp"
#include "services/common/json_writer.hpp"
#include "services/common/paths.hpp"
#include "services/dds/endpoints.hpp"
#include "services/node/node_runtime.hpp"
#include "services/node/process.hpp"
#include "apps/pipeline/inproc_pipeline.hpp"

namespace tauguard::cli {
namespace {

namespace fs = std::filesystem;

constexpr const char* kUsage =
    "usage: tauguard demo [--inproc] [--out DIR] [--duration S] [--scene YAML] [--robot NAME] [--domain N] [--json]\n";
constexpr const char* kHelp =
    "The main job: the paper's Experiment #2 scene (the right hand moves along a 0.8 m trajectory past the\n"
    "left hand and back) on the 19-DOF robot in MuJoCo, for about 10 s in real time.\n"
    "It starts sim_bridge, collision_server, controller and monitor as separate OS processes on a private\n"
    "DDS domain (UDP on loopback), prints one status line per second, stops them cleanly and\n"
    "writes into the output folder: summary.json, run.csv (per cycle), latency.csv (per second),\n"
    "distance.png, activations.png, torques.png, latency.png, and each process's log.\n"
    "  --inproc       run the same system in one process without DDS (no latency figures)\n"
    "  --out DIR      output folder (default out/demo-<date>-<time>)\n"
    "  --duration S   seconds of scene time (default: the scene's, 10)\n"
    "  --scene YAML   scene (default config/scenes/exp2.yaml)\n"
    "  --robot NAME   robot in config/robots (default justin19)\n"
    "  --domain N     DDS domain id (default: 100 + pid % 100)\n"
    "  --json         print the summary as JSON on stdout at the end\n";

struct Options {
  bool inproc = false, json = false;
  std::string out, scene, robot = "justin19";
  double duration = -1;
  int domain = -1;
};

struct Summary {
  std::string mode;
  double duration = 0;
  long cycles = 0;
  double min_link_distance = 1e9, min_distance = 1e9, max_activation = 0, max_tau_step = 0;
  long contacts_none = 0, contacts_aged = 0, safe_cycles = 0, collisions = 0;
  LatencySecond e2e_overall;
  std::vector<std::string> files;
};

/// Keeps the three largest activations, largest first.
void keepLargest(double (&a)[3], double v) {
  if (v <= a[2]) return;
  a[2] = v;
  if (a[2] > a[1]) std::swap(a[1], a[2]);
  if (a[1] > a[0]) std::swap(a[0], a[1]);
}

std::string defaultOut() {
  char buf[64];
  const std::time_t now = std::time(nullptr);
  std::strftime(buf, sizeof buf, "out/demo-%Y%m%d-%H%M%S", std::localtime(&now));
  return buf;
}

Summary summarise(const std::vector<RunRow>& rows, double torque_period) {
  Summary s;
  const RunRow* prev = nullptr;
  for (const auto& r : rows) {
    if (!r.have_state) continue;
    ++s.cycles;
    s.min_link_distance = std::min(s.min_link_distance, r.link_distance);
    if (r.have_status && r.min_distance >= 0) s.min_distance = std::min(s.min_distance, r.min_distance);
    s.max_activation = std::max({s.max_activation, r.a[0], r.a[1], r.a[2]});
    s.contacts_none += r.contacts == 2;
    s.contacts_aged += r.contacts == 1;
    s.safe_cycles += r.bridge_mode == 1;
    s.collisions += r.link_distance < 0;
    if (prev && r.have_command && prev->have_command && r.tau.size() == prev->tau.size())
      s.max_tau_step = std::max(s.max_tau_step, (r.tau - prev->tau).cwiseAbs().maxCoeff());
    prev = &r;
  }
  (void)torque_period;
  return s;
}

std::string plotScript(const std::string& dir, const Summary& s, bool have_latency, int right_arm_first_col) {
  std::string g = "set datafile separator ','\nset terminal pngcairo size 1000,600\nset grid\nset key outside right\nset xlabel 't [s]'\n";
  g += "set output '" + dir + "/distance.png'\nset title 'Hand-hand distance and smallest pair distance (d0 = 0.10 m, z1 = 0.05 m, z2 = 0.13 m)'\n"
       "set ylabel '[m]'\nplot '" + dir + "/run.csv' using 1:2 with lines lw 2 title 'hand-hand', '' using 1:($3 < 0 ? NaN : $3) with lines title 'min pair',"
       " 0.10 dt 2 title 'd0', 0.05 dt 3 title 'z1', 0.13 dt 3 title 'z2'\n";
  g += "set output '" + dir + "/activations.png'\nset title 'The three largest pair activations a_i and r_{sec} = |tau_{sec,proj}| / |tau_{sec}|'\nset ylabel ''\nset yrange [-0.05:1.1]\n"
       "plot '" + dir + "/run.csv' using 1:5 with lines title 'a_1', '' using 1:6 with lines title 'a_2', '' using 1:7 with lines title 'a_3',"
       " '' using 1:8 with lines lw 2 title 'r_{sec}'\nset autoscale y\n";
  g += "set output '" + dir + "/torques.png'\nset title 'Commanded torques, right arm'\nset ylabel '[Nm]'\nplot ";
  for (int k = 0; k < 7; ++k)
    g += std::string(k ? ", " : "") + "'" + dir + "/run.csv' using 1:" + std::to_string(right_arm_first_col + k) + " with lines title 'joint " +
         std::to_string(k + 1) + "'";
  g += "\n";
  if (have_latency)
    g += "set output '" + dir + "/latency.png'\nset title 'End-to-end latency (state stamped -> command received, bridge clock), per second'\n"
         "set ylabel '[us]'\nset logscale y\nplot '" + dir + "/latency.csv' using 1:2 with linespoints title 'p50', '' using 1:3 with linespoints title 'p99',"
         " '' using 1:4 with linespoints title 'max'\nunset logscale y\n";
  (void)s;
  return g;
}

void statusLine(double t, const RunRow& r, const LatencySecond* lat) {
  std::printf("t=%5.1f s  hands %6.3f m  min pair %6.3f m  pairs %2d  a1 %.2f  r_sec %.2f  contacts %-5s  bridge %-7s", t, r.link_distance,
              r.min_distance, r.n_pairs, r.a[0], r.r_sec, r.contacts == 0 ? "fresh" : r.contacts == 1 ? "aged" : "none",
              r.bridge_mode == 0 ? "running" : r.bridge_mode == 1 ? "SAFE" : "ramping");
  if (lat) std::printf("  e2e p50 %.0f us p99 %.0f us", lat->p50_us, lat->p99_us);
  std::printf("\n");
  std::fflush(stdout);
}

int runInproc(const Options& o, const std::string& scene_path, const std::string& dir, Summary& summary, std::vector<RunRow>& rows,
              std::vector<std::string>& joints) {
  pipeline::InprocConfig c;
  c.robot = o.robot;
  c.scene = scene_path;
  pipeline::InprocPipeline p(c);
  joints = p.model().jointNames();
  const collision::RobotSetup setup = collision::loadRobot(o.robot);
  LinkDistance hand_distance(setup, "left_hand", "right_hand");
  const double duration = o.duration > 0 ? o.duration : p.scene()->duration;
  const long steps = static_cast<long>(duration / 0.001);
  rows.reserve(static_cast<std::size_t>(steps));
  for (long k = 0; k < steps; ++k) {
    RunRow r;
    r.t = p.time();
    p.step();
    r.have_state = r.have_command = r.have_status = true;
    r.link_distance = hand_distance(p.q());
    const auto& law = p.controller().law();
    r.min_distance = std::isfinite(p.controller().minDistance()) ? p.controller().minDistance() : -1;
    r.n_pairs = law.n_pairs;
    for (int i = 0; i < law.n_pairs; ++i) keepLargest(r.a, law.pairs[static_cast<std::size_t>(i)].a_des);
    r.r_sec = law.r_sec;
    r.tau_sec = law.tau_b.norm();
    r.tau_sec_proj = law.tau_b_proj.norm();
    r.contacts = static_cast<int>(p.controller().contacts());
    r.bridge_mode = static_cast<int>(p.bridge().mode());
    r.tau = p.commanded();
    rows.push_back(r);
    if (k % 1000 == 999) statusLine(r.t, r, nullptr);
  }
  summary = summarise(rows, 0.001);
  summary.mode = "inproc";
  summary.duration = duration;
  (void)dir;
  return 0;
}

int runServices(const Options& o, const std::string& scene_path, const std::string& dir, Summary& summary, std::vector<RunRow>& rows,
                std::vector<LatencySecond>& latency, std::vector<std::string>& joints) {
  const collision::RobotSetup setup = collision::loadRobot(o.robot);
  const model::Model& m = setup.model;
  joints = m.jointNames();
  const controller::Scene scene = controller::loadScene(scene_path, m.nv);
  const double duration = o.duration > 0 ? o.duration : scene.duration;
  const int domain = o.domain >= 0 ? o.domain : 100 + static_cast<int>(::getpid() % 100);
  const std::string bin = node::executableDir();
  std::string q0;
  for (std::size_t k = 0; k < scene.q0.size(); ++k) q0 += (k ? "," : "") + std::to_string(scene.q0[k]);
  const std::string domain_s = std::to_string(domain);
  std::vector<node::ChildProcess> children;
  auto spawn = [&](const std::string& name, std::vector<std::string> argv) {
    argv.insert(argv.begin(), bin + "/tauguard_" + name);
    argv.insert(argv.end(), {"--domain", domain_s});
    children.push_back(node::spawnProcess(name, argv, dir + "/" + name + ".log"));
  };

  // The recorder (this process) subscribes before the bridge starts, so nothing is missed.
  dds::DdsOptions dds_options;
  dds_options.domain_id = domain;
  dds_options.profiles_file = configDir() + "/dds_profiles.xml";
  dds::Participant participant(dds_options, "demo");
  dds::Reader<msg::JointState, msg::JointStatePubSubType> states(participant, "joint_state", "recorder.joint_state");
  dds::Reader<msg::TorqueCommand, msg::TorqueCommandPubSubType> commands(participant, "torque_command", "recorder.torque_command");
  dds::Reader<msg::ControllerStatus, msg::ControllerStatusPubSubType> statuses(participant, "controller_status", "recorder.controller_status");
  dds::Reader<msg::LatencyReport, msg::LatencyReportPubSubType> reports(participant, "latency_report");

  std::printf("demo: domain %d, output %s\n", domain, dir.c_str());
  spawn("collision_server", {"--robot", o.robot});
  spawn("controller", {"--robot", setup.urdf_path, "--scene", scene_path, "--status-every", "1"});
  spawn("monitor", {"--json", "--csv", dir + "/monitor_status.csv"});
  // The bridge waits for its 4 joint_state readers (collision server, controller, monitor, this recorder).
  spawn("sim_bridge", {"--robot", setup.urdf_path, "--q0", q0, "--wait-subscribers", "4", "--steps", std::to_string(static_cast<long>(duration * 1000) + 1)});

  LinkDistance hand_distance(setup, "left_hand", "right_hand");
  std::map<std::uint64_t, RunRow> by_seq;
  msg::JointState js;
  msg::TorqueCommand tc;
  msg::ControllerStatus cs;
  msg::LatencyReport lr;
  Eigen::VectorXd q(m.nv);
  const auto started = std::chrono::steady_clock::now();
  const auto give_up = started + std::chrono::seconds(static_cast<long>(duration) + 60);
  std::uint64_t last_printed_second = 0;
  auto& bridge = children.back();
  int rc = 0;
  while (!node::stopRequested()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    while (states.take(js)) {
      RunRow& r = by_seq[js.header().seq()];
      r.t = static_cast<double>(js.header().seq()) * 0.001;
      for (int k = 0; k < m.nv; ++k) q[k] = js.q()[static_cast<std::size_t>(k)];
      r.link_distance = hand_distance(q);
      r.bridge_mode = js.bridge_mode();
      r.have_state = true;
    }
    while (commands.take(tc)) {
      RunRow& r = by_seq[tc.header().seq()];
      r.tau = Eigen::Map<const Eigen::VectorXd>(tc.tau().data(), m.nv);
      r.contacts = tc.contacts();
      r.have_command = true;
    }
    while (statuses.take(cs)) {
      RunRow& r = by_seq[cs.header().seq()];
      r.min_distance = cs.min_distance();
      r.n_pairs = static_cast<int>(cs.n_pairs());
      for (std::size_t i = 0; i < cs.n_pairs(); ++i) keepLargest(r.a, cs.activation()[i]);
      r.r_sec = cs.r_sec();
      r.tau_sec = cs.tau_sec_norm();
      r.tau_sec_proj = cs.tau_sec_proj_norm();
      r.have_status = true;
    }
    while (reports.take(lr)) {
      if (std::string(lr.process().data()) != "sim_bridge") continue;
      for (std::size_t s = 0; s < lr.n_stages(); ++s)
        if (std::string(lr.stages()[s].name().data()) == "e2e" && lr.stages()[s].count() > 0) {
          LatencySecond l;
          l.t = static_cast<double>(lr.uptime_ns()) * 1e-9;
          l.p50_us = lr.stages()[s].p50_us();
          l.p99_us = lr.stages()[s].p99_us();
          l.max_us = lr.stages()[s].max_us();
          l.count = static_cast<long>(lr.stages()[s].count());
          l.deadline_missed = static_cast<long>(lr.deadline_missed_requested() + lr.deadline_missed_offered());
          l.overruns = static_cast<long>(lr.overruns());
          latency.push_back(l);
        }
    }
    if (!by_seq.empty()) {
      const std::uint64_t newest = by_seq.rbegin()->first;
      if (newest / 1000 > last_printed_second && by_seq.count(newest - 50)) {
        last_printed_second = newest / 1000;
        const RunRow& r = by_seq[newest - 50];
        statusLine(r.t, r, latency.empty() ? nullptr : &latency.back());
      }
    }
    if (node::waitProcess(bridge, std::chrono::milliseconds(0))) break;  // ran its steps
    for (auto& c : children)
      if (&c != &bridge && node::waitProcess(c, std::chrono::milliseconds(0))) {
        std::fprintf(stderr, "demo: %s exited early (code %d); see %s/%s.log\n", c.name.c_str(), c.exit_code, dir.c_str(), c.name.c_str());
        rc = 1;
      }
    if (rc) break;
    if (std::chrono::steady_clock::now() > give_up) {
      std::fprintf(stderr, "demo: no end after %.0f s; stopping\n", duration + 60);
      rc = 1;
      break;
    }
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the last samples in flight
  while (reports.take(lr)) {
  }
  for (auto it = children.rbegin(); it != children.rend(); ++it) {
    const int code = node::stopProcess(*it, SIGINT, std::chrono::seconds(5));
    if (code != 0) {
      std::fprintf(stderr, "demo: %s ended with code %d (see %s.log)\n", it->name.c_str(), code, it->name.c_str());
      rc = 1;
    }
  }
  for (auto& [seq, r] : by_seq) rows.push_back(r);
  summary = summarise(rows, 0.001);
  summary.mode = "services";
  summary.duration = duration;
  for (const auto& l : latency) {
    summary.e2e_overall.p50_us = std::max(summary.e2e_overall.p50_us, 0.0);
    summary.e2e_overall.max_us = std::max(summary.e2e_overall.max_us, l.max_us);
    summary.e2e_overall.p99_us = std::max(summary.e2e_overall.p99_us, l.p99_us);
    summary.e2e_overall.count += l.count;
    summary.e2e_overall.deadline_missed = std::max(summary.e2e_overall.deadline_missed, l.deadline_missed);
    summary.e2e_overall.overruns = std::max(summary.e2e_overall.overruns, l.overruns);
  }
  if (!latency.empty()) {
    std::vector<double> p50s;
    for (const auto& l : latency) p50s.push_back(l.p50_us);
    std::sort(p50s.begin(), p50s.end());
    summary.e2e_overall.p50_us = p50s[p50s.size() / 2];
  }
  return rc;
}

}  // namespace

int demoMain(int argc, char** argv) {
  Options o;
  try {
    ArgReader args(argc, argv);
    while (args.next()) {
      const std::string& a = args.arg();
      if (args.isHelp()) {
        std::cout << kUsage << "\n" << kHelp;
        return 0;
      } else if (a == "--inproc") o.inproc = true;
      else if (a == "--json") o.json = true;
      else if (a == "--out") o.out = args.value();
      else if (a == "--scene") o.scene = args.value();
      else if (a == "--robot") o.robot = args.value();
      else if (a == "--duration") {
        o.duration = args.number();
        if (!(o.duration > 0)) throw UsageError("--duration must be > 0");
      } else if (a == "--domain") {
        o.domain = static_cast<int>(args.number());
        if (o.domain < 0 || o.domain > 232) throw UsageError("--domain must be in 0..232");
      } else args.unknown();
    }
  } catch (const UsageError& e) {
    std::cerr << "tauguard demo: " << e.what() << "\n" << kUsage;
    return 2;
  }
  try {
    node::installStopHandlers();
    const std::string dir = o.out.empty() ? defaultOut() : o.out;
    fs::create_directories(dir);
    const std::string scene_path = o.scene.empty() ? configDir() + "/scenes/exp2.yaml" : o.scene;
    Summary summary;
    std::vector<RunRow> rows;
    std::vector<LatencySecond> latency;
    std::vector<std::string> joints;
    const int rc = o.inproc ? runInproc(o, scene_path, dir, summary, rows, joints) : runServices(o, scene_path, dir, summary, rows, latency, joints);
    writeRunCsv(dir + "/run.csv", rows, joints);
    summary.files = {"run.csv"};
    if (!latency.empty()) {
      writeLatencyCsv(dir + "/latency.csv", latency);
      summary.files.push_back("latency.csv");
    }
    int right_col = 13;
    for (std::size_t k = 0; k < joints.size(); ++k)
      if (joints[k] == "right_arm_joint_1") right_col = 13 + static_cast<int>(k);
    if (runGnuplot(dir + "/plots.gp", plotScript(dir, summary, !latency.empty(), right_col))) {
      for (const char* f : {"distance.png", "activations.png", "torques.png"}) summary.files.push_back(f);
      if (!latency.empty()) summary.files.push_back("latency.png");
    }
    std::ofstream js(dir + "/summary.json");
    auto writeSummary = [&](std::ostream& out) {
      JsonWriter w(out);
      w.beginObject().key("mode").value(summary.mode).key("duration_s").value(summary.duration).key("cycles").value(summary.cycles);
      w.key("min_hand_distance_m").value(summary.min_link_distance).key("min_pair_distance_m").value(summary.min_distance);
      w.key("hands_touched_cycles").value(summary.collisions).key("max_activation").value(summary.max_activation);
      w.key("max_torque_step_nm").value(summary.max_tau_step).key("cycles_without_contacts").value(summary.contacts_none);
      w.key("cycles_with_aged_contacts").value(summary.contacts_aged).key("bridge_safe_cycles").value(summary.safe_cycles);
      if (summary.mode == "services") {
        w.key("e2e_latency_us").beginObject().key("p50_median_of_seconds").value(summary.e2e_overall.p50_us);
        w.key("p99_worst_second").value(summary.e2e_overall.p99_us).key("max").value(summary.e2e_overall.max_us);
        w.key("samples").value(summary.e2e_overall.count).endObject();
        w.key("deadline_missed").value(summary.e2e_overall.deadline_missed).key("bridge_overruns").value(summary.e2e_overall.overruns);
      }
      w.key("output").value(dir).key("files").strings(summary.files).endObject();
      out << "\n";
    };
    writeSummary(js);
    if (o.json) writeSummary(std::cout);
    else
      std::printf("demo %s: %ld cycles, min hand-hand distance %.4f m (%s), max activation %.2f, max torque step %.3f Nm; results in %s\n",
                  rc == 0 ? "done" : "FAILED", summary.cycles, summary.min_link_distance, summary.collisions ? "TOUCHED" : "never touched",
                  summary.max_activation, summary.max_tau_step, dir.c_str());
    return rc;
  } catch (const std::exception& e) {
    std::cerr << "tauguard demo: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace tauguard::cli
