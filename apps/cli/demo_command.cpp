#include "demo_command.hpp"

#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <optional>

#include "idl/tauguard_msgsPubSubTypes.h"
#include "apps/launch/cpu_plan.hpp"
#include "apps/launch/launcher.hpp"
#include "apps/launch/run_record.hpp"
#include "apps/launch/system_recorder.hpp"
#include "apps/record/mcap_recorder.hpp"
#include "controller/parameters.hpp"
#include "robot_bridge/bridge_core.hpp"
#include "services/common/cli_args.hpp"
#include "services/common/json_writer.hpp"
#include "services/common/paths.hpp"
#include "services/dds/endpoints.hpp"
#include "services/model/kinematics.hpp"
#include "services/node/node_runtime.hpp"
#include "apps/launch/security_setup.hpp"
#include "apps/obstacles/obstacle_scene.hpp"
#include "apps/pipeline/inproc_pipeline.hpp"
#include "services/node/obstacle_messages.hpp"

namespace tauguard::cli {
namespace {

namespace fs = std::filesystem;

constexpr const char* kUsage =
    "usage: tauguard demo [--inproc] [--out DIR] [--duration S] [--scene YAML|NAME] [--robot R] "
    "[--domain N] [--loop-cpu N] [--security DIR | --insecure] [--json]\n";
constexpr const char* kHelp =
    "The main job: a scene on its robot in MuJoCo, in real time. The default scene is the paper's "
    "Experiment #2\n"
    "(config/scenes/exp2.yaml: justin19's right hand moves along a 0.8 m trajectory past the left "
    "hand and back,\n"
    "about 10 s); docs/own-robot.md says how to write a scene for another robot.\n"
    "`--scene obstacle` (config/scenes/obstacle.yaml): justin19 holds its right TCP while a "
    "scripted sphere\n"
    "(r 0.1 m, 0.3 m/s) passes through the right arm's workspace and back (docs/obstacles.md).\n"
    "`--scene panda`, `--scene yumi`: the Franka Panda's hand goes down beside its base and back, YuMi's\n"
    "right gripper passes in front of the left one, on the models `tauguard fit` made (needs the robots of\n"
    "../shared/robots; docs/own-robot.md).\n"
    "The scene names its robot (URDF, collision model, bridge parameters), its controller "
    "parameters, q0 and\n"
    "its task link's trajectory.\n"
    "It starts sim_bridge, collision_server, controller and monitor as separate OS processes on a "
    "private\n"
    "DDS domain (UDP on loopback), prints one status line per second, stops them cleanly and\n"
    "writes into the output folder: summary.json, run.csv (per cycle), latency.csv (per second),\n"
    "run.mcap (every topic, MCAP: docs/recording.md; not with --inproc), "
    "distance.png, activations.png, torques.png (the 7 joints nearest the task link), latency.png, "
    "and each\n"
    "process's log.\n"
    "A scene that names an obstacle scene (`obstacles: FILE`) also starts its scripted source "
    "(`tauguard obstacles\n"
    "--scene FILE --sim-clock PERIOD`: on the simulation's clock; identity obstacle_source under "
    "DDS Security); the\n"
    "summary then adds min_obstacle_distance_m (computed here from the recorded states and "
    "obstacle sets),\n"
    "max_obstacle_activation, obstacle_pairs_max, and obstacle.png; touching an obstacle (distance "
    "<= 0) fails\n"
    "the demo.\n"
    "The watched distance is that of the link pair the scene's controller projects "
    "(collision.project,\n"
    "Exp. #2: the hands), or of all checked pairs if it projects every pair; the control period is "
    "the\n"
    "bridge's (config/bridge.yaml). Exits 1 if the watched links touched (distance < 0), a process "
    "died,\n"
    "or the run failed; 2 on a usage error. With --json only the JSON summary goes to standard "
    "output\n"
    "(the status lines to standard error). run.csv leaves min_distance empty in cycles without a "
    "pair in\n"
    "range and the torques empty in cycles without a command (README: tauguard demo).\n"
    "  --inproc       run the same system in one process without DDS (no latency figures)\n"
    "  --out DIR      output folder (default out/demo-<date>-<time>)\n"
    "  --duration S   seconds of scene time (default: the scene's, 10)\n"
    "  --scene YAML   scene file, or a NAME without a folder or .yaml: config/scenes/NAME.yaml "
    "(exp2,\n"
    "                 obstacle, panda, soak, yumi; default exp2)\n"
    "  --robot R      the robot, for a scene that names none (`robot:`): a name in config/robots, "
    "a\n"
    "                 *.collision.yaml, a URDF or a folder (as collision_server --robot); with a "
    "scene that\n"
    "                 names its robot, an error\n"
    "  --domain N     DDS domain id (default: 100 + pid % 100)\n"
    "  --loop-cpu N   the bridge and the controller on CPU N, the other processes on the other "
    "CPUs\n"
    "                 (apps/launch/cpu_plan.hpp, docs/latency.md; default: the scheduler places "
    "them)\n"
    "  --json         print the summary as JSON on stdout at the end\n"
    "DDS Security is on (every process and the recorder with their identities; "
    "docs/security.md):\n";

struct Options {
  bool inproc = false, json = false;
  std::string out, scene, robot;
  double duration = -1;
  int domain = -1;
  launch::SecurityChoice security;
  launch::CpuPlan cpus;  ///< --loop-cpu
};

/// The scenes of config/scenes: the *.yaml files that are not a scene's controller parameters
/// or obstacles (NAME.controller.yaml, NAME.obstacles.yaml), by name.
std::vector<std::string> shippedScenes() {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(configDir() + "/scenes", ec)) {
    const std::string f = e.path().filename().string();
    if (e.path().extension() != ".yaml") continue;
    const std::string stem = e.path().stem().string();
    if (stem.find('.') != std::string::npos) continue;  // exp2.controller, obstacle.obstacles
    names.push_back(stem);
  }
  std::sort(names.begin(), names.end());
  return names;
}

/// --scene: a path, or a NAME (no folder, no .yaml) of config/scenes/NAME.yaml.
std::string resolveScene(const std::string& scene) {
  if (scene.empty()) return configDir() + "/scenes/exp2.yaml";
  const fs::path p(scene);
  if (p.has_parent_path() || p.extension() == ".yaml" || p.extension() == ".yml") return scene;
  const std::string path = configDir() + "/scenes/" + scene + ".yaml";
  if (fs::is_regular_file(path)) return path;
  std::string list;
  for (const auto& n : shippedScenes()) list += (list.empty() ? "" : ", ") + n;
  throw UsageError("--scene " + scene + ": no scene of that name (" + path +
                   " does not exist); the scenes of " + configDir() + "/scenes: " + list +
                   " (or give a scene file's path)");
}

/// The robot a run is on: the scene's (`robot:`), else the one --robot names.
struct RobotChoice {
  std::string collision;  ///< collision::loadRobot form: the collision server's --robot
  std::string bridge;     ///< bridge YAML
};

RobotChoice chooseRobot(const Options& o, const std::string& scene_path) {
  const controller::SceneRobot sr = controller::loadSceneRobot(scene_path);
  RobotChoice c;
  c.bridge = sr.bridge.empty() ? configDir() + "/bridge.yaml" : sr.bridge;
  if (sr.named()) {
    if (!o.robot.empty())
      throw UsageError("--robot " + o.robot + ": the scene " + scene_path +
                       " names its robot (line " + std::to_string(sr.line) + ": " + sr.urdf +
                       "); leave --robot out");
    c.collision = sr.collision;
  } else {
    if (o.robot.empty())
      throw UsageError("the scene " + scene_path + " names no robot (field `robot`): give --robot");
    c.collision = o.robot;
  }
  return c;
}

/// The joints that move \p link, root first (the plot of the commanded torques shows the 7
/// nearest the link: the arm that carries the task).
std::vector<int> jointsMoving(const model::Model& m, const std::string& link) {
  std::vector<int> chain;
  const int l = m.linkIndex(link);
  for (int b = l >= 0 ? m.links[static_cast<std::size_t>(l)].body : -1; b >= 0;
       b = m.parent[static_cast<std::size_t>(b)])
    chain.insert(chain.begin(), b);
  if (chain.size() > 7) chain.erase(chain.begin(), chain.end() - 7);
  return chain;
}

/// What the run's law and watch are: the reference lines and titles of the plots.
struct RunParameters {
  double d0 = 0, z1 = 0, z2 = 0;
  bool obstacles = false;                     ///< the scene names an obstacle scene
  double env_d0 = 0, env_z1 = 0, env_z2 = 0;  ///< the environment class's (plot lines)
  std::string watched, task_link;
  std::vector<int> task_joints;  ///< jointsMoving(task_link)
  std::optional<std::pair<std::string, std::string>> links;
};

RunParameters runParameters(const controller::Config& law, const model::Model& m,
                            const controller::Scene* scene) {
  RunParameters p;
  p.task_link = law.cartesian.enabled ? law.cartesian.link : "";
  p.task_joints = jointsMoving(m, p.task_link);
  p.d0 = law.potential.d0;
  p.z1 = law.shaping.z1;
  p.z2 = law.shaping.z2;
  p.obstacles = scene && !scene->obstacles.empty();
  p.env_d0 = law.environment.potential.d0;
  p.env_z1 = law.environment.shaping.z1;
  p.env_z2 = law.environment.shaping.z2;
  p.links = watchedLinks(law.projected_links);
  if (scene && scene->watch.size() == 2) p.links = std::make_pair(scene->watch[0], scene->watch[1]);
  p.watched = p.links ? p.links->first + "-" + p.links->second : "all checked pairs";
  return p;
}

/// How well the task link followed the scene's trajectory: its position error [m] against the
/// target of each state (the trajectory anchored at the first state's pose, as the controller
/// anchors it), the largest and the one of the last state (the task has recovered when that is
/// small after the avoidance held the link back).
struct TaskFigures {
  double max_error = std::numeric_limits<double>::quiet_NaN();
  double final_error = std::numeric_limits<double>::quiet_NaN();
};

class TaskTracker {
 public:
  TaskTracker(const model::Model& m, const controller::Scene* scene, const std::string& link)
      : m_(m), scene_(scene), link_(m.linkIndex(link)), data_(m) {}
  void add(double t, const Eigen::Ref<const Eigen::VectorXd>& q) {
    if (!scene_ || link_ < 0) return;
    model::forwardKinematics(m_, data_, q);
    const model::SE3 X = model::linkPlacement(m_, data_, link_);
    if (!trajectory_) trajectory_.emplace(*scene_, X.p, X.R);
    const double e = (X.p - trajectory_->at(t).p).norm();
    f_.max_error = std::isnan(f_.max_error) ? e : std::max(f_.max_error, e);
    f_.final_error = e;
  }
  const TaskFigures& figures() const { return f_; }

 private:
  const model::Model& m_;
  const controller::Scene* scene_;
  int link_;
  model::Data data_;
  std::optional<controller::TcpTrajectory> trajectory_;
  TaskFigures f_;
};

LinkDistance watchedDistance(const collision::RobotSetup& setup, const RunParameters& p) {
  return p.links ? LinkDistance(setup, p.links->first, p.links->second) : LinkDistance(setup);
}

/// The scene's controller parameters, as the controller process picks them (the task link the
/// scene's, if it names one).
controller::Config sceneLaw(const controller::Scene& scene) {
  controller::Config c = controller::loadConfigFile(
      scene.controller_config.empty() ? configDir() + "/controller.yaml" : scene.controller_config);
  if (!scene.task_link.empty()) c.cartesian.link = scene.task_link;
  return c;
}

std::string defaultOut() {
  char buf[64];
  const std::time_t now = std::time(nullptr);
  std::strftime(buf, sizeof buf, "out/demo-%Y%m%d-%H%M%S", std::localtime(&now));
  return buf;
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

std::string plotScript(const std::string& dir, const RunSummary& s, const RunParameters& p,
                       bool have_latency, const std::vector<std::string>& joints) {
  std::string g =
      "set datafile separator ','\nset terminal pngcairo size 1000,600\nset grid\nset key outside "
      "right\nset xlabel 't [s]'\n";
  // Every distance is drawn as it is, penetrations (< 0) included; empty fields are gaps.
  // Three title lines (a double-quoted gnuplot string reads \n), so that long link names fit
  // the width: the title is centred over the plot, and the key takes the right of the canvas.
  g += "set output '" + dir + "/distance.png'\nset title \"" + p.watched + " distance, min " +
       num(s.min_link_distance) + " m\\n(closest: " + s.closest_pair +
       ")\\nand the smallest pair distance (d0 = " + num(p.d0) + " m, z1 = " + num(p.z1) +
       " m, z2 = " + num(p.z2) +
       " m)\" noenhanced\n"
       "set ylabel '[m]'\nplot '" +
       dir + "/run.csv' using 1:2 with lines lw 2 title '" + p.watched +
       "' noenhanced, '' using 1:3 with lines title 'min pair',"
       " " +
       num(p.d0) + " dt 2 title 'd0', " + num(p.z1) + " dt 3 title 'z1', " + num(p.z2) +
       " dt 3 title 'z2', 0 lc 'black' title 'contact'\n";
  g += "set output '" + dir +
       "/activations.png'\nset title 'The three largest pair activations a_i and r_{sec} = "
       "|tau_{sec,proj}| / |tau_{sec}|'\nset ylabel ''\nset yrange [-0.05:1.1]\n"
       "plot '" +
       dir +
       "/run.csv' using 1:5 with lines title 'a_1', '' using 1:6 with lines title 'a_2', '' using "
       "1:7 with lines title 'a_3',"
       " '' using 1:8 with lines lw 2 title 'r_{sec}'\nset autoscale y\n";
  g += "set output '" + dir + "/torques.png'\nset title 'Commanded torques of the joints moving " +
       p.task_link + " (gaps: cycles without a command)' noenhanced\nset ylabel '[Nm]'\nplot ";
  // run.csv: t, 11 columns, then one torque column per joint in model order (column 13 + k).
  for (std::size_t i = 0; i < p.task_joints.size(); ++i) {
    const int k = p.task_joints[i];
    g += std::string(i ? ", " : "") + "'" + dir + "/run.csv' using 1:" + std::to_string(13 + k) +
         " with lines title '" + joints[static_cast<std::size_t>(k)] + "' noenhanced";
  }
  if (p.task_joints.empty()) g += "0 title 'no task link'";
  g += "\n";
  if (p.obstacles) {
    // run.csv: the obstacle columns follow the torques (13 + joints, 14 + joints, 15 + joints).
    const std::string cd = std::to_string(13 + static_cast<int>(joints.size()));
    const std::string ca = std::to_string(14 + static_cast<int>(joints.size()));
    const std::string cn = std::to_string(15 + static_cast<int>(joints.size()));
    g += "set output '" + dir + "/obstacle.png'\nset multiplot layout 2,1\nset title \"" +
         "Robot-obstacle distance (recorded states and sets): min " + num(s.min_obstacle_distance) +
         " m\\n" + s.closest_obstacle + "; d0 = " + num(p.env_d0) + " m, z1 = " + num(p.env_z1) +
         " m, z2 = " + num(p.env_z2) + " m\" noenhanced\nset ylabel '[m]'\nplot '" + dir +
         "/run.csv' using 1:" + cd + " with lines lw 2 title 'min obstacle distance', " +
         num(p.env_d0) + " dt 2 title 'd0', " + num(p.env_z1) + " dt 3 title 'z1', " +
         num(p.env_z2) +
         " dt 3 title 'z2', 0 lc 'black' title 'contact'\n"
         "set title 'Environment pairs used: largest activation, count (controller status)'\n"
         "set ylabel ''\nset y2label 'pairs'\nset y2tics\nset yrange [-0.05:1.1]\n"
         "plot '" +
         dir + "/run.csv' using 1:" + ca +
         " with lines lw 2 title 'max a (environment)', '' using 1:" + cn +
         " axes x1y2 with steps title 'environment pairs'\nunset multiplot\nunset y2tics\n"
         "unset y2label\nset autoscale y\n";
  }
  if (have_latency)
    g += "set output '" + dir +
         "/latency.png'\nset title 'End-to-end latency (state stamped -> command received, bridge "
         "clock), per second'\n"
         "set ylabel '[us]'\nset logscale y\nplot '" +
         dir +
         "/latency.csv' using 1:2 with linespoints title 'p50', '' using 1:3 with linespoints "
         "title 'p99',"
         " '' using 1:4 with linespoints title 'max'\nunset logscale y\n";
  return g;
}

/// One status line on \p out (standard output, or standard error with --json).
void statusLine(std::FILE* out, double t, const RunRow& r, const LatencySecond* lat,
                bool obstacles) {
  std::fprintf(out,
               "t=%5.1f s  watched %6.3f m  min pair %6.3f m  pairs %2d  a1 %.2f  r_sec %.2f  "
               "contacts %-5s  bridge %-7s",
               t, r.link_distance, r.min_distance, r.n_pairs, r.a[0], r.r_sec,
               r.contacts == 0   ? "fresh"
               : r.contacts == 1 ? "aged"
                                 : "none",
               r.bridge_mode == 0   ? "running"
               : r.bridge_mode == 1 ? "SAFE"
                                    : "ramping");
  if (obstacles && std::isnan(r.obstacle_distance))  // no live obstacle (yet)
    std::fprintf(out, "  obstacle  none    a_env %.2f", r.obstacle_activation);
  else if (obstacles)
    std::fprintf(out, "  obstacle %6.3f m  a_env %.2f", r.obstacle_distance, r.obstacle_activation);
  if (lat) std::fprintf(out, "  e2e p50 %.0f us p99 %.0f us", lat->p50_us, lat->p99_us);
  std::fprintf(out, "\n");
  std::fflush(out);
}

int runInproc(const Options& o, const std::string& scene_path, RunSummary& summary,
              std::vector<RunRow>& rows, std::vector<std::string>& joints, RunParameters& params,
              TaskFigures& task) {
  const RobotChoice robot = chooseRobot(o, scene_path);
  pipeline::InprocConfig c;
  c.robot = robot.collision;
  c.bridge_config = robot.bridge;
  c.scene = scene_path;
  pipeline::InprocPipeline p(c);
  joints = p.model().jointNames();
  const collision::RobotSetup setup = collision::loadRobot(robot.collision);
  params = runParameters(p.controller().config(), setup.model, p.scene());
  LinkDistance watched = watchedDistance(setup, params);
  TaskTracker tracker(setup.model, p.scene(), params.task_link);
  const double duration = o.duration > 0 ? o.duration : p.scene()->duration;
  const double period = p.period();
  const long steps = std::lround(duration / period);
  const long per_second = std::max(1L, std::lround(1.0 / period));
  rows.reserve(static_cast<std::size_t>(steps));
  std::vector<std::string> closest, closest_obstacle;
  closest.reserve(static_cast<std::size_t>(steps));
  // Obstacles: the sets the pipeline fed, at their sim times (the timeline a receiver holds).
  ObstacleTimeline timeline;
  ObstacleDistance obstacle_distance(setup);
  std::vector<LiveObstacle> live;
  std::uint64_t fed = 0;
  for (long k = 0; k < steps; ++k) {
    RunRow r;
    r.t = p.time();
    p.step();
    r.have_state = r.have_command = r.have_status = true;
    r.link_distance = watched(p.q());
    closest.push_back(watched.closest());
    tracker.add(r.t, p.q());
    const auto& law = p.controller().law();
    r.min_distance = std::isfinite(p.controller().minDistance())
                         ? p.controller().minDistance()
                         : std::numeric_limits<double>::quiet_NaN();
    r.n_pairs = law.n_pairs;
    for (int i = 0; i < law.n_pairs; ++i)
      keepLargest(r.a, law.pairs[static_cast<std::size_t>(i)].a_des);
    r.r_sec = law.r_sec;
    r.tau_sec = law.tau_b.norm();
    r.tau_sec_proj = law.tau_b_proj.norm();
    r.contacts = static_cast<int>(p.controller().contacts());
    r.bridge_mode = static_cast<int>(p.bridge().mode());
    r.tau = p.commanded();
    if (params.obstacles) {
      if (p.obstacleSets() > fed) {
        fed = p.obstacleSets();
        timeline.add(p.lastObstacleSetNs(), p.lastObstacleSet());
      }
      timeline.at(static_cast<std::int64_t>(std::llround(r.t * 1e9)), live);
      const double d = obstacle_distance(p.q(), live);
      r.obstacle_distance = std::isfinite(d) ? d : std::numeric_limits<double>::quiet_NaN();
      closest_obstacle.push_back(obstacle_distance.closest());
      for (int i = 0; i < law.n_pairs; ++i) {
        const auto& ps = law.pairs[static_cast<std::size_t>(i)];
        if (p.controller().usedPair(static_cast<std::size_t>(ps.input_index)).link_b >= 0) continue;
        ++r.obstacle_pairs;
        r.obstacle_activation = std::max(r.obstacle_activation, ps.a_des);
      }
    }
    rows.push_back(r);
    if (k % per_second == per_second - 1)
      statusLine(o.json ? stderr : stdout, r.t, r, nullptr, params.obstacles);
  }
  summary = summariseRun(rows, closest, closest_obstacle);
  task = tracker.figures();
  summary.mode = "inproc";
  summary.duration = duration;
  summary.period = period;
  return 0;
}

/// One second of the bridge's end-to-end latency, from its latency_report (nullopt: none).
std::optional<LatencySecond> e2eSecond(const msg::LatencyReport& lr) {
  for (std::size_t s = 0; s < lr.n_stages(); ++s)
    if (std::string(lr.stages()[s].name().data()) == "e2e" && lr.stages()[s].count() > 0) {
      LatencySecond l;
      l.t = static_cast<double>(lr.uptime_ns()) * 1e-9;
      l.p50_us = lr.stages()[s].p50_us();
      l.p99_us = lr.stages()[s].p99_us();
      l.max_us = lr.stages()[s].max_us();
      l.count = static_cast<long>(lr.stages()[s].count());
      l.deadline_missed =
          static_cast<long>(lr.deadline_missed_requested() + lr.deadline_missed_offered());
      l.overruns = static_cast<long>(lr.overruns());
      return l;
    }
  return std::nullopt;
}

/// The run's row of state \p seq from what was recorded (without the watched distance).
RunRow rowOf(const node::RecordedSession& s, std::uint64_t seq, double period, int nv) {
  RunRow r;
  r.t = static_cast<double>(seq) * period;
  if (const auto it = s.states.find(seq); it != s.states.end()) {
    r.bridge_mode = it->second.bridge_mode();
    r.have_state = true;
  }
  if (const auto it = s.commands.find(seq); it != s.commands.end()) {
    r.tau = Eigen::Map<const Eigen::VectorXd>(it->second.tau().data(), nv);
    r.contacts = it->second.contacts();
    r.have_command = true;
  }
  if (const auto it = s.statuses.find(seq); it != s.statuses.end()) {
    const msg::ControllerStatus& cs = it->second;
    // The status's min_distance is meaningless without a pair in range (the controller sends -1).
    // The law's pairs: those listed and those beyond the status's 64 (pairs_not_listed).
    r.n_pairs = static_cast<int>(cs.n_pairs() + cs.pairs_not_listed());
    r.min_distance =
        cs.n_pairs() > 0 ? cs.min_distance() : std::numeric_limits<double>::quiet_NaN();
    const std::size_t np = std::min<std::size_t>(cs.n_pairs(), cs.activation().size());
    for (std::size_t i = 0; i < np; ++i) {
      keepLargest(r.a, cs.activation()[i]);
      if (cs.link_b()[i] < 0) {  // an environment pair (controller_node: the robot side is a)
        ++r.obstacle_pairs;
        r.obstacle_activation = std::max(r.obstacle_activation, cs.activation()[i]);
      }
    }
    r.r_sec = cs.r_sec();
    r.tau_sec = cs.tau_sec_norm();
    r.tau_sec_proj = cs.tau_sec_proj_norm();
    r.have_status = true;
  }
  return r;
}

int runServices(const Options& o, const std::string& scene_path, const std::string& dir,
                RunSummary& summary, std::vector<RunRow>& rows, std::vector<LatencySecond>& latency,
                std::vector<std::string>& joints, RunParameters& params, TaskFigures& task) {
  const RobotChoice robot = chooseRobot(o, scene_path);
  const collision::RobotSetup setup = collision::loadRobot(robot.collision);
  const model::Model& m = setup.model;
  joints = m.jointNames();
  const controller::Scene scene = controller::loadScene(scene_path, m.nv);
  controller::checkSceneLinks(scene, m);
  params = runParameters(sceneLaw(scene), m, &scene);
  // The obstacle scene is read here first: its errors (file, line, field) stop the demo before
  // any process starts.
  if (params.obstacles) (void)obstacles::loadObstacleScene(scene.obstacles);
  const double period = bridge::loadBridgeConfig(robot.bridge).period;
  const double duration = o.duration > 0 ? o.duration : scene.duration;
  const long steps = std::lround(duration / period) + 1;
  const int domain = o.domain >= 0 ? o.domain : 100 + static_cast<int>(::getpid() % 100);
  std::FILE* status = o.json ? stderr : stdout;

  // The recorder (this process) subscribes before the bridge starts, so nothing is missed.
  const std::string security = launch::resolveSecurity(o.security, "tauguard demo", std::cerr);
  const dds::DdsOptions dds_options = launch::recorderOptions(domain, security);
  node::RecordedStreams streams;
  streams.controller_status = true;
  streams.obstacles = params.obstacles;
  // From the observers' copies: the demo's recorder adds no send to the loop. Not with
  // obstacles: their check takes the newest set received before each state, and a copy's state
  // arrives up to 10 ms after the loop's.
  streams.from_observer_copies = !params.obstacles;
  // The recorder and, on the same participant, every topic into run.mcap (docs/recording.md),
  // subscribed before the bridge starts too. Recreated together (run.mcap written anew, before
  // the bridge starts) by the launcher's discovery wait when its handshake with a service stalls.
  struct DemoRecorders {
    DemoRecorders(const dds::DdsOptions& o, std::uint32_t n, const node::RecordedStreams& st,
                  const std::string& mcap_path)
        : participant(o, "demo"),
          recorder(participant, n, st),
          mcap(participant, mcap_path, record::Compression::kZstd) {}
    dds::Participant participant;
    node::SystemRecorder recorder;
    record::McapRecorder mcap;
  };
  dds::Recreatable<DemoRecorders> recorders("the demo's recorder", [&](int) {
    return std::make_unique<DemoRecorders>(dds_options, static_cast<std::uint32_t>(m.nv), streams,
                                           dir + "/run.mcap");
  });

  launch::SystemOptions so;
  so.domain = domain;
  so.log_dir = dir;
  so.security_dir = security;
  so.stop_timeout = std::chrono::seconds(5);
  launch::Launcher launcher(so);
  launch::RunPlan plan;
  const std::string period_s = launch::joinNumbers({period});
  // The bridge starts once the monitor sees the collision server and the controller (their
  // latency_report and the observers' copies it reads), so that its once-a-second lines cover
  // the run from its first state (the obstacle's pass included): the bridge's joint_state wait
  // covers only the monitor's handshake with the bridge. Once, under load, the monitor never
  // heard from the collision server in a whole run (a stalled DDS Security handshake,
  // docs/security.md). The monitor recovers it (--expect: a new participant after 15 s without
  // a report; a healthy handshake took 1-2 s on the loaded 2-core machine).
  // With obstacles the monitor waits for (and, stalled, recovers) its handshake with the source
  // too: once, under load, it never heard the source in a whole run.
  std::vector<std::string> monitor_args = {"--json", "--csv", dir + "/monitor_status.csv"};
  monitor_args.insert(monitor_args.end(),
                      {"--expect", "collision_server,controller", "--stall-bound", "15"});
  monitor_args.insert(monitor_args.end(), {"--ready-file", dir + "/monitor.ready"});
  if (params.obstacles) monitor_args.insert(monitor_args.end(), {"--expect-sources", "1"});
  // The collision server waits for its 3 contact_pairs readers (the controller, the monitor and
  // this process's MCAP recorder) and, with obstacles, the source, recreating its
  // participant after 15 s without them: once, under load, the controller never matched the
  // server's contact_pairs in a whole run (no contact pair, the lower tasks locked throughout).
  std::vector<std::string> server_args = {"--robot", robot.collision};
  server_args.insert(server_args.end(), {"--wait-subscribers", "3", "--stall-bound", "15"});
  server_args.insert(server_args.end(), {"--ready-file", dir + "/collision_server.ready"});
  if (params.obstacles) server_args.insert(server_args.end(), {"--wait-sources", "1"});
  plan.services = {
      launch::service("collision_server", server_args),
      launch::service("controller",
                      {"--robot", setup.urdf_path, "--collision", robot.collision, "--scene",
                       scene_path, "--status-every", "1", "--period", period_s}),
      launch::silent(launch::service("monitor", monitor_args)),
  };
  // The files the run waits for before the bridge starts (removed then: they have done their
  // job): the monitor's, the collision server's, and with obstacles the source's (below).
  auto ready_files = std::make_shared<std::vector<std::string>>(
      std::vector<std::string>{dir + "/monitor.ready", dir + "/collision_server.ready"});
  plan.ready = [ready_files] {
    for (const std::string& f : *ready_files)
      if (!fs::exists(f)) return false;
    std::error_code ec;
    for (const std::string& f : *ready_files) fs::remove(f, ec);
    return true;
  };
  plan.ready_what =
      "the monitor seeing collision_server and controller (monitor.log), and the collision server "
      "its 3 contact_pairs readers (collision_server.log)";
  // The scripted obstacle source, on the simulation's clock (its obstacles move with the robot's
  // scene time, however fast the simulation runs); under DDS Security its identity is
  // obstacle_source. It publishes no latency_report: the discovery waits until this process's
  // recorder matched its obstacles writer (RunPlan::obstacle_sources; once, under load, it had
  // not, and the run recorded no set), the bridge until it matched its joint_state reader.
  //
  // The source itself waits for its 4 `obstacles` readers (collision server, monitor, this
  // process's recorder and its MCAP recorder) and recreates its participant after 15 s without
  // them; the bridge starts once its ready file says they matched: once, under load, the
  // collision server never heard the source in a whole run (no environment pair, the arm never
  // yielded).
  if (params.obstacles) {
    ready_files->push_back(dir + "/obstacles.ready");
    plan.services.push_back(launch::silent(launch::service(
        "obstacles", {"--scene", scene.obstacles, "--sim-clock", period_s, "--wait-readers", "4",
                      "--stall-bound", "15", "--ready-file", dir + "/obstacles.ready"})));
    plan.obstacle_sources = 1;
    plan.ready_what =
        "the monitor seeing collision_server, controller and the obstacle source (monitor.log), "
        "the collision server its 3 contact_pairs readers and the source (collision_server.log), "
        "and the source its 4 readers (obstacles.log)";
  }
  // The bridge waits for its 5 joint_state readers (collision server, controller, monitor, this
  // process's recorder and its MCAP recorder), 6 with the obstacle source.
  std::vector<std::string> bridge_args = {
      "--robot",    setup.urdf_path,      "--config",
      robot.bridge, "--wait-subscribers", params.obstacles ? "6" : "5",
      "--steps",    std::to_string(steps)};
  if (!scene.q0.empty()) {
    bridge_args.push_back("--q0");
    bridge_args.push_back(launch::joinNumbers(scene.q0));
  }
  plan.driver = launch::service("sim_bridge", bridge_args);

  plan.max_wall_s = duration + 60;
  plan.last_state = static_cast<std::uint64_t>(steps - 1);
  std::fprintf(status, "demo: domain %d, output %s\n", domain, dir.c_str());

  LinkDistance watched = watchedDistance(setup, params);
  Eigen::VectorXd q(m.nv);
  const long per_second = std::max(1L, std::lround(1.0 / period));
  std::uint64_t last_printed_second = 0;
  // The status line's obstacle distance: the sets received so far, taken once a second.
  ObstacleTimeline tick_timeline;
  ObstacleDistance tick_distance(setup);
  std::vector<LiveObstacle> tick_live;
  std::size_t tick_sets = 0;
  collision::ObstacleSet tick_set;
  // Once a second: the row of a state 50 ms old (its command and status have arrived).
  auto tick = [&] {
    std::optional<RunRow> row;
    std::int64_t received_ns = 0;
    node::SystemRecorder& rec = recorders.get().recorder;
    rec.inspect([&](const std::vector<node::RecordedSession>& sessions) {
      if (sessions.empty() || sessions.back().states.empty()) return;
      const auto& s = sessions.back();
      const std::uint64_t newest = s.states.rbegin()->first;
      const std::uint64_t lag = static_cast<std::uint64_t>(per_second / 20);
      if (newest < lag || newest / static_cast<std::uint64_t>(per_second) <= last_printed_second)
        return;
      const auto it = s.states.find(newest - lag);
      if (it == s.states.end()) return;
      last_printed_second = newest / static_cast<std::uint64_t>(per_second);
      row = rowOf(s, it->first, period, m.nv);
      for (int k = 0; k < m.nv; ++k) q[k] = it->second.q()[static_cast<std::size_t>(k)];
      if (const auto rt = s.state_received_ns.find(it->first); rt != s.state_received_ns.end())
        received_ns = rt->second;
    });
    if (!row) return;
    row->link_distance = watched(q);
    if (params.obstacles) {
      for (const auto& rs : rec.obstacleSets(tick_sets)) {
        node::obstacleSetFromMsg(rs.set, tick_set);
        if (tick_set.check() == collision::ObstacleFault::kNone)
          tick_timeline.add(rs.received_ns, tick_set);
        ++tick_sets;
      }
      tick_timeline.at(received_ns, tick_live);
      const double d = tick_distance(q, tick_live);
      if (std::isfinite(d)) row->obstacle_distance = d;
    }
    std::optional<LatencySecond> lat;
    if (const auto reports = rec.reports(); reports.count("sim_bridge"))
      lat = e2eSecond(reports.at("sim_bridge"));
    statusLine(status, row->t, *row, lat ? &*lat : nullptr, params.obstacles);
  };
  o.cpus.place(plan);
  const launch::RunOutcome outcome = launch::runSystem(launcher, recorders, plan, tick);
  node::SystemRecorder& rec = recorders.get().recorder;
  record::McapRecorder& mcap = recorders.get().mcap;
  int rc = 0;
  if (!outcome.ok()) {
    summary.process_failure = outcome.describe();
    std::fprintf(stderr, "demo: %s\n", summary.process_failure.c_str());
    rc = 1;
  }

  mcap.close();
  const node::RecordedSession session = rec.newest();
  // Obstacles: the sets as this process received them, matched to each state by receipt time.
  ObstacleTimeline timeline;
  if (params.obstacles) {
    collision::ObstacleSet set;
    for (const auto& rs : rec.obstacleSets()) {
      node::obstacleSetFromMsg(rs.set, set);
      if (set.check() == collision::ObstacleFault::kNone) timeline.add(rs.received_ns, set);
    }
    std::fprintf(status, "demo: %zu obstacle sets recorded\n", timeline.sets());
  }
  ObstacleDistance obstacle_distance(setup);
  std::vector<LiveObstacle> live;
  std::vector<std::string> closest, closest_obstacle;
  TaskTracker tracker(m, &scene, params.task_link);
  if (!session.states.empty())
    for (std::uint64_t seq = session.states.begin()->first; seq <= session.states.rbegin()->first;
         ++seq) {
      RunRow r = rowOf(session, seq, period, m.nv);
      if (r.have_state) {
        const auto& js = session.states.at(seq);
        for (int k = 0; k < m.nv; ++k) q[k] = js.q()[static_cast<std::size_t>(k)];
        r.link_distance = watched(q);
        tracker.add(static_cast<double>(seq - session.states.begin()->first) * period, q);
        if (params.obstacles)
          if (const auto it = session.state_received_ns.find(seq);
              it != session.state_received_ns.end()) {
            timeline.at(it->second, live);
            const double d = obstacle_distance(q, live);
            if (std::isfinite(d)) r.obstacle_distance = d;
          }
      }
      closest.push_back(r.have_state ? watched.closest() : "");
      closest_obstacle.push_back(r.have_state ? obstacle_distance.closest() : "");
      rows.push_back(r);
    }
  for (const auto& lr : rec.reportHistory())
    if (std::string(lr.process().data()) == "sim_bridge")
      if (const auto l = e2eSecond(lr)) latency.push_back(*l);
  summary = summariseRun(rows, closest, closest_obstacle);
  task = tracker.figures();
  summary.process_failure = outcome.ok() ? "" : outcome.describe();
  summary.mode = "services";
  // Intruders: what each process dropped (its last report), what the recorder did not record.
  {
    std::int64_t newest_uptime = -1;
    for (const auto& [name, r] : rec.reports()) {
      summary.intruders.samples += static_cast<long>(r.intruder_samples());
      summary.intruders.writers =
          std::max(summary.intruders.writers, static_cast<long>(r.intruder_writers()));
      if (r.intruder_samples() > 0 && r.uptime_ns() > newest_uptime) {
        newest_uptime = r.uptime_ns();
        summary.intruders.topic = r.intruder_topic().data();
        summary.intruders.participant = r.intruder_participant().data();
        summary.intruders.guid = r.intruder_guid().data();
      }
    }
    for (const char* topic : {"joint_state", "torque_command"})
      summary.intruders.recorder_samples += static_cast<long>(rec.pinStatus(topic).dropped);
  }
  summary.duration = duration;
  summary.period = period;
  for (const auto& l : latency) {
    summary.e2e_overall.max_us = std::max(summary.e2e_overall.max_us, l.max_us);
    summary.e2e_overall.p99_us = std::max(summary.e2e_overall.p99_us, l.p99_us);
    summary.e2e_overall.count += l.count;
    summary.e2e_overall.deadline_missed =
        std::max(summary.e2e_overall.deadline_missed, l.deadline_missed);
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
        std::cout << kUsage << "\n" << kHelp << launch::securityOptionsHelp();
        return 0;
      } else if (launch::parseSecurityOption(
                     a, [&] { return args.value(); }, o.security)) {
      } else if (a == "--inproc")
        o.inproc = true;
      else if (a == "--json")
        o.json = true;
      else if (a == "--out")
        o.out = args.value();
      else if (a == "--scene")
        o.scene = args.value();
      else if (a == "--robot")
        o.robot = args.value();
      else if (a == "--duration") {
        o.duration = args.number();
        if (!(o.duration > 0)) throw UsageError("--duration must be > 0");
      } else if (a == "--domain") {
        o.domain = static_cast<int>(args.number());
        if (o.domain < 0 || o.domain > 232) throw UsageError("--domain must be in 0..232");
      } else if (a == "--loop-cpu")
        o.cpus = launch::loopCpuPlan(args.whole());
      else
        args.unknown();
    }
    if (o.inproc && o.cpus.active())
      throw UsageError("--loop-cpu places processes: not with --inproc");
  } catch (const UsageError& e) {
    std::cerr << "tauguard demo: " << e.what() << "\n" << kUsage;
    return 2;
  }
  try {
    node::installStopHandlers();
    const std::string dir = o.out.empty() ? defaultOut() : o.out;
    fs::create_directories(dir);
    const std::string scene_path = resolveScene(o.scene);
    RunSummary summary;
    std::vector<RunRow> rows;
    std::vector<LatencySecond> latency;
    std::vector<std::string> joints;
    RunParameters params;
    TaskFigures task;
    int rc = o.inproc
                 ? runInproc(o, scene_path, summary, rows, joints, params, task)
                 : runServices(o, scene_path, dir, summary, rows, latency, joints, params, task);
    summary.watched = params.watched;
    writeRunCsv(dir + "/run.csv", rows, joints, params.obstacles);
    summary.files = {"run.csv"};
    if (!latency.empty()) {
      writeLatencyCsv(dir + "/latency.csv", latency);
      summary.files.push_back("latency.csv");
    }
    if (!o.inproc) {
      summary.files.push_back("run.mcap");
    }
    if (runGnuplot(dir + "/plots.gp", plotScript(dir, summary, params, !latency.empty(), joints))) {
      for (const char* f : {"distance.png", "activations.png", "torques.png"})
        summary.files.push_back(f);
      if (!latency.empty()) summary.files.push_back("latency.png");
      if (params.obstacles) summary.files.push_back("obstacle.png");
    }
    if (summary.collisions > 0) rc = 1;  // the watched links touched: the demo failed its purpose
    if (summary.obstacle_touches > 0) rc = 1;  // the robot touched an obstacle: failed too
    // A scene with obstacles whose run never had a live one did not show what it is about.
    if (params.obstacles && std::isnan(summary.min_obstacle_distance)) {
      std::fprintf(stderr, "demo: no obstacle set was recorded while the robot ran\n");
      rc = 1;
    }
    std::ofstream js(dir + "/summary.json");
    auto writeSummary = [&](std::ostream& out) {
      JsonWriter w(out);
      w.beginObject()
          .key("mode")
          .value(summary.mode)
          .key("ok")
          .value(rc == 0)
          .key("duration_s")
          .value(summary.duration);
      w.key("period_s").value(summary.period).key("cycles").value(summary.cycles);
      w.key("watched").value(summary.watched).key("closest_pair").value(summary.closest_pair);
      // null: no pair was ever in the reporting range.
      w.key("min_watched_distance_m")
          .value(summary.min_link_distance)
          .key("min_pair_distance_m")
          .value(summary.min_distance);
      w.key("touched_cycles")
          .value(summary.collisions)
          .key("max_activation")
          .value(summary.max_activation);
      w.key("max_torque_step_nm")
          .value(summary.max_tau_step)
          .key("cycles_without_command")
          .value(summary.cycles_without_command);
      w.key("cycles_without_contacts").value(summary.contacts_none);
      w.key("cycles_with_aged_contacts")
          .value(summary.contacts_aged)
          .key("watchdog_trips")
          .value(summary.watchdog_trips);
      w.key("bridge_safe_cycles").value(summary.safe_cycles);
      w.key("process_failure").value(summary.process_failure);
      // Writers other than the legitimate one of a control stream (docs/dds.md): dropped.
      w.key("intruders")
          .beginObject()
          .key("samples_dropped")
          .value(summary.intruders.samples)
          .key("writers")
          .value(summary.intruders.writers);
      w.key("recorder_samples_dropped").value(summary.intruders.recorder_samples);
      w.key("newest_topic").value(summary.intruders.topic);
      w.key("newest_participant").value(summary.intruders.participant);
      w.key("newest_guid").value(summary.intruders.guid).endObject();
      if (summary.mode == "services") {
        w.key("e2e_latency_us")
            .beginObject()
            .key("p50_median_of_seconds")
            .value(summary.e2e_overall.p50_us);
        w.key("p99_worst_second")
            .value(summary.e2e_overall.p99_us)
            .key("max")
            .value(summary.e2e_overall.max_us);
        w.key("samples").value(summary.e2e_overall.count).endObject();
        w.key("deadline_missed")
            .value(summary.e2e_overall.deadline_missed)
            .key("bridge_overruns")
            .value(summary.e2e_overall.overruns);
      }
      // Obstacles (null when the scene has none): the distance computed here from the recorded
      // states and obstacle sets; activation and pairs from the controller's status.
      auto obstacleField = [&](const char* key, const auto& value) {
        w.key(key);
        if (params.obstacles)
          w.value(value);
        else
          w.null();
      };
      obstacleField("min_obstacle_distance_m", summary.min_obstacle_distance);
      obstacleField("closest_obstacle_pair", summary.closest_obstacle);
      obstacleField("max_obstacle_activation", summary.max_obstacle_activation);
      obstacleField("obstacle_pairs_max", summary.obstacle_pairs_max);
      obstacleField("obstacle_touched_cycles", summary.obstacle_touches);
      // The task link against the scene's trajectory (TaskTracker).
      w.key("task")
          .beginObject()
          .key("link")
          .value(params.task_link)
          .key("max_position_error_m")
          .value(task.max_error)
          .key("final_position_error_m")
          .value(task.final_error)
          .endObject();
      w.key("output").value(dir).key("files").strings(summary.files).endObject();
      out << "\n";
    };
    writeSummary(js);
    if (o.json) {
      writeSummary(std::cout);
    } else {
      std::printf(
          "demo %s: %ld cycles, min %s distance %.4f m (%s%s), min pair distance %s m, max "
          "activation %.2f, max torque step %.3f Nm, "
          "watchdog trips %ld, safe-torque cycles %ld, cycles without command %ld%s%s%s; results "
          "in %s\n",
          rc == 0 ? "done" : "FAILED", summary.cycles, summary.watched.c_str(),
          summary.min_link_distance, summary.collisions ? "TOUCHED" : "never touched",
          summary.closest_pair.empty() ? "" : (", closest " + summary.closest_pair).c_str(),
          std::isnan(summary.min_distance) ? "none in range" : num(summary.min_distance).c_str(),
          summary.max_activation, summary.max_tau_step, summary.watchdog_trips, summary.safe_cycles,
          summary.cycles_without_command,
          params.obstacles
              ? (", min obstacle distance " + num(summary.min_obstacle_distance) + " m (" +
                 (summary.obstacle_touches ? "TOUCHED" : "never touched") +
                 (summary.closest_obstacle.empty() ? "" : ", closest " + summary.closest_obstacle) +
                 "), max obstacle activation " + num(summary.max_obstacle_activation) +
                 ", obstacle pairs max " + std::to_string(summary.obstacle_pairs_max))
                    .c_str()
              : "",
          summary.process_failure.empty() ? "" : ", a process FAILED",
          summary.intruders.samples + summary.intruders.recorder_samples > 0
              ? (", ALERT: " + std::to_string(summary.intruders.samples) +
                 " intruder sample(s) dropped, newest from '" + summary.intruders.participant + "'")
                    .c_str()
              : "",
          dir.c_str());
    }
    return rc;
  } catch (const UsageError& e) {  // the robot: the scene's, or --robot, not both
    std::cerr << "tauguard demo: " << e.what() << "\n" << kUsage;
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "tauguard demo: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace tauguard::cli
