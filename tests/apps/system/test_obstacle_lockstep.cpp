// Issue 14, Tests: multi-process lockstep with an obstacle source. The real sim_bridge
// (--lockstep), collision_server, controller and a real `tauguard obstacles --scene FILE`
// process (a sphere on a pendulum swinging through the space above the right hand, a static
// capsule beside the left forearm) on DDS domains 194 and 195. Both lockstep forms, as
// test_pipeline (same-state) and test_lockstep_forms (pipelined) do for the self pairs. On
// domain 196, a sphere at a constant 1.0 m/s against a bound of 0.5 m/s: counted and logged.
//
// The reference, per recorded state k, in this process:
//  - the obstacles as the collision server reported them (the report's obstacle table, by
//    source) are queried with the in-process libraries (computeDistances, then
//    computeEnvironmentDistances at the same q): the environment pairs, their overflow and
//    cutoff must equal the report's (1e-12, as the self pairs in library_check.hpp);
//  - that table is what the source published: each reported primitive equals one of a set the
//    test recorded from the `obstacles` topic; where that identifies one set (the moving sphere
//    is in it), the query on the whole set gives the same pairs (no obstacle was left out);
//  - the self pairs and the environment pairs go through the controller process's intake rule
//    (ContactIntake, same-state or pipelined) into a ControllerCore of the same parameters
//    (re-evaluation at q_k, the obstacle moved on by the report's age, the fade): its torque
//    must equal the recorded torque_command (1e-12 Nm, as test_pipeline).
// The run must have had environment pairs with non-zero activation and force.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <fstream>
#include <regex>
#include <map>
#include <sstream>
#include <mutex>
#include <thread>

#include "collision_server/environment_query.hpp"
#include "library_check.hpp"
#include "services/node/obstacle_messages.hpp"
#include "system_harness.hpp"

namespace tauguard::test {
namespace {

constexpr int kSteps = 600;
const std::string kScene =
    std::string(TAUGUARD_SOURCE_DIR) + "/tests/apps/system/data/obstacle_reach.yaml";
const std::string kObstacles =
    std::string(TAUGUARD_SOURCE_DIR) + "/tests/apps/system/data/obstacle_reach.obstacles.yaml";
const std::string kFastObstacles =
    std::string(TAUGUARD_SOURCE_DIR) + "/tests/apps/system/data/obstacle_fast.obstacles.yaml";

/// Every set published on `obstacles`, by seq (a participant of its own: the recorder's may be
/// recreated by its stall recovery).
class ObstacleLog {
 public:
  explicit ObstacleLog(int domain)
      : participant_(Recorder::options(domain), "test_obstacle_log"),
        reader_(participant_, "obstacles"),
        thread_([this] {
          msg::ObstacleSet s;
          while (!stop_) {
            reader_.waitForData(std::chrono::milliseconds(50));
            while (reader_.take(s)) {
              std::lock_guard<std::mutex> lock(mutex_);
              sets_[s.seq()] = s;
            }
          }
        }) {}
  ~ObstacleLog() {
    stop_ = true;
    reader_.wake();
    thread_.join();
  }
  bool waitForSets(std::size_t n, std::chrono::seconds timeout) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < until) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (sets_.size() >= n) return true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }
  std::map<std::uint64_t, msg::ObstacleSet> sets() {
    std::lock_guard<std::mutex> lock(mutex_);
    return sets_;
  }

 private:
  dds::Participant participant_;
  dds::Reader<msg::ObstacleSet, msg::ObstacleSetPubSubType> reader_;
  std::mutex mutex_;
  std::map<std::uint64_t, msg::ObstacleSet> sets_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

bool samePrimitive(const msg::Obstacle& a, const msg::Obstacle& b) {
  if (a.id() != b.id() || a.shape() != b.shape() || a.radius() != b.radius() ||
      a.half_length() != b.half_length() || a.has_velocity() != b.has_velocity())
    return false;
  for (int i = 0; i < 3; ++i)
    if (a.position()[i] != b.position()[i] || a.half_extents()[i] != b.half_extents()[i] ||
        a.linear_velocity()[i] != b.linear_velocity()[i] ||
        a.angular_velocity()[i] != b.angular_velocity()[i])
      return false;
  // The server reports the rotation it placed (a matrix, from the source's quaternion) as a
  // quaternion again: equal up to rounding, and up to the sign of the quaternion.
  double same = 0, flipped = 0;
  for (int i = 0; i < 4; ++i) {
    same = std::max(same, std::abs(a.orientation()[i] - b.orientation()[i]));
    flipped = std::max(flipped, std::abs(a.orientation()[i] + b.orientation()[i]));
  }
  return std::min(same, flipped) <= 1e-12;
}

/// The world of one source's set (the obstacles in \p m).
void worldOf(const msg::ObstacleSet& m, collision::ObstacleWorld& world) {
  collision::ObstacleSet s;
  node::obstacleSetFromMsg(m, s);
  s.lifetime_s = 1.0;  // never expired here
  ASSERT_EQ(world.update(s, 0), collision::ObstacleWorld::Update::Taken);
}

/// Worst difference of the report's environment pairs to \p env's; -1 if they differ in kind
/// (count, overflow, robot volume, obstacle).
double environmentDifference(const msg::ContactPairs& p, const collision::EnvironmentReport& env) {
  if (static_cast<int>(p.n_environment()) != env.num_pairs ||
      static_cast<int>(p.environment_overflow()) != env.overflow)
    return -1;
  double worst = std::abs(p.environment_cutoff_distance() - env.cutoff_distance);
  for (int i = 0; i < env.num_pairs; ++i) {
    const msg::EnvironmentPair& m = p.environment()[static_cast<std::size_t>(i)];
    const ContactPair& c = env.pairs[static_cast<std::size_t>(i)];
    if (m.pair().volume_a() != c.volume_a || m.pair().link_a() != c.link_a ||
        m.obstacle_id() != c.obstacle_id || m.source_id() != c.source_id)
      return -1;
    worst = std::max(worst, std::abs(m.pair().distance() - c.distance));
    for (int a = 0; a < 3; ++a)
      worst = std::max({worst, std::abs(m.pair().point_a()[a] - c.point_a[a]),
                        std::abs(m.pair().point_b()[a] - c.point_b[a]),
                        std::abs(m.pair().normal()[a] - c.normal[a]),
                        std::abs(m.velocity_b()[a] - c.velocity_b[a])});
  }
  return worst;
}

struct Figures {
  int compared = 0, env_states = 0, env_active = 0, env_force = 0, moving_force = 0,
      set_checked = 0, set_unmatched = 0, first_bad = -1, bad = 0, set_candidates = 0,
      skipped_after_gap = 0;
  double worst_tau = 0, worst_d = 0, worst_env = 0, worst_set = 0, min_env_distance = 1e9,
         max_env_activation = 0, max_env_force = 0;
};

/// The check of the file comment over the recorded run.
void expectObstacleRunMatchesLibraries(node::SystemRecorder& rec,
                                       const std::map<std::uint64_t, msg::ObstacleSet>& sets,
                                       bool pipelined, const std::string& label) {
  const auto states = rec.states();
  const auto pairs = rec.pairs();
  const auto commands = rec.commands();
  const collision::RobotSetup setup = collision::loadRobot("justin19");
  const model::Model& m = setup.model;
  const collision::CollisionModel& cm = setup.collision;
  collision::CollisionData cd(m, cm);
  collision::EnvironmentData env_data(cm);
  const controller::Scene scene = controller::loadScene(kScene, m.nv);
  const controller::Config law = controller::loadConfigFile(scene.controller_config);
  controller::ControllerCore reference(m, law, &scene, 0.001, 2.0, &cm);
  controller::ContactIntake intake(m, 5, controller::ContactIntake::kLockstepBudgetNs,
                                   pipelined ? 1 : 0);
  // A state the recorder lost leaves the reference without that state's report: the fade of
  // the obstacles (ObstacleFade, its phase) may then differ for up to fade_time. The states of
  // that window are computed but not compared.
  const int fade_states = static_cast<int>(std::ceil(law.environment.fade_time / 0.001)) + 1;
  int compare_from = 0;
  Figures f;
  std::string missing;
  std::vector<collision::Obstacle> obstacles(collision::kMaxEnvironmentPairsInReport);
  for (int k = 0; k < kSteps; ++k) {
    const auto s = states.find(static_cast<std::uint64_t>(k));
    const auto p = pairs.find(static_cast<std::uint64_t>(k));
    if (s == states.end() || p == pairs.end()) {
      compare_from = k + fade_states;
      if (missing.size() < 400) missing.append(" ").append(std::to_string(k));
      continue;
    }
    const Eigen::VectorXd q = vec(s->second.q(), m.nv), qd = vec(s->second.dq(), m.nv);
    const msg::ContactPairs& report = p->second;
    const collision::DistanceReport& r = collision::computeDistances(m, cm, cd, q);
    // The self pairs, as library_check.hpp compares them.
    ASSERT_EQ(static_cast<int>(report.n()), r.num_pairs) << "state " << k;
    for (int i = 0; i < r.num_pairs; ++i) {
      const auto& mp = report.pairs()[static_cast<std::size_t>(i)];
      const ContactPair& lp = r.pairs[static_cast<std::size_t>(i)];
      ASSERT_EQ(mp.link_a(), lp.link_a);
      ASSERT_EQ(mp.link_b(), lp.link_b);
      f.worst_d = std::max(f.worst_d, std::abs(mp.distance() - lp.distance));
      for (int a = 0; a < 3; ++a)
        f.worst_d = std::max({f.worst_d, std::abs(mp.point_a()[a] - lp.point_a[a]),
                              std::abs(mp.normal()[a] - lp.normal[a])});
    }
    // The obstacles as reported, one set per source, in id order (the source's order).
    collision::ObstacleWorld world;
    std::map<std::uint64_t, msg::ObstacleSet> by_source;
    for (std::uint32_t i = 0; i < report.n_obstacles(); ++i) {
      const msg::ReportedObstacle& o = report.obstacles()[i];
      msg::ObstacleSet& set = by_source[o.source_id()];
      set.source(o.source());
      set.lifetime_s(1.0);
      std::size_t at = set.n();
      while (at > 0 && set.obstacles()[at - 1].id() > o.primitive().id()) {
        set.obstacles()[at] = set.obstacles()[at - 1];
        --at;
      }
      set.obstacles()[at] = o.primitive();
      set.n(set.n() + 1);
    }
    for (const auto& [id, set] : by_source) {
      worldOf(set, world);
      ASSERT_FALSE(::testing::Test::HasFatalFailure());
    }
    const collision::EnvironmentReport& env =
        collision::computeEnvironmentDistances(cm, cd, world, env_data);
    const double d_env = environmentDifference(report, env);
    ASSERT_GE(d_env, 0.0) << "state " << k << ": the reported environment pairs ("
                          << report.n_environment() << ", overflow "
                          << report.environment_overflow() << ") are not the libraries' ("
                          << env.num_pairs << ", overflow " << env.overflow << ")";
    f.worst_env = std::max(f.worst_env, d_env);
    // The table is what the source published; a set it identifies gives the same pairs whole.
    if (report.n_obstacles() > 0) {
      const msg::ObstacleSet* match = nullptr;
      int matches = 0;
      for (const auto& [seq, set] : sets) {
        bool all = true;
        for (std::uint32_t i = 0; i < report.n_obstacles() && all; ++i) {
          bool found = false;
          for (std::uint32_t j = 0; j < set.n() && !found; ++j)
            found = samePrimitive(set.obstacles()[j], report.obstacles()[i].primitive());
          all = found;
        }
        if (all) {
          ++matches;
          match = &set;
        }
      }
      ++f.set_candidates;
      if (matches == 0) {
        ++f.set_unmatched;
        if (f.set_unmatched <= 3)
          std::printf("state %d: a reported obstacle is none of the sets the test recorded\n", k);
      }
      if (matches == 1) {
        collision::ObstacleWorld whole;
        worldOf(*match, whole);
        ASSERT_FALSE(::testing::Test::HasFatalFailure());
        const collision::EnvironmentReport& full =
            collision::computeEnvironmentDistances(cm, cd, whole, env_data);
        const double d_set = environmentDifference(report, full);
        EXPECT_GE(d_set, 0.0) << "state " << k << ": the whole set " << match->seq()
                              << " gives other pairs than reported";
        f.worst_set = std::max(f.worst_set, d_set);
        ++f.set_checked;
        // env_data now holds the whole set's report: query the reported one again.
        collision::computeEnvironmentDistances(cm, cd, world, env_data);
      }
    }
    // Through the controller's intake rule and core.
    intake.beginState({1, static_cast<std::uint64_t>(k)});
    ASSERT_EQ(
        intake.offer(
            {1, static_cast<std::uint64_t>(k)}, static_cast<std::uint32_t>(r.num_pairs),
            std::span<const ContactPair>(r.pairs.data(), static_cast<std::size_t>(r.num_pairs)),
            r.reporting_distance, r.cutoff_distance, static_cast<std::uint32_t>(r.overflow)),
        controller::PairsOffer::Taken);
    const collision::EnvironmentReport& e = env_data.report;
    for (int i = 0; i < e.num_pairs; ++i)
      obstacles[static_cast<std::size_t>(i)] =
          world.placed(e.obstacle[static_cast<std::size_t>(i)]).obstacle;
    ASSERT_TRUE(intake.offerEnvironment(
        std::span<const ContactPair>(e.pairs.data(), static_cast<std::size_t>(e.num_pairs)),
        std::span<const collision::Obstacle>(obstacles.data(),
                                             static_cast<std::size_t>(e.num_pairs)),
        e.cutoff_distance, static_cast<std::uint32_t>(e.overflow)));
    controller::ContactReport used_report;
    const controller::Contacts used = intake.select(used_report);
    const Eigen::VectorXd& tau =
        reference.compute(static_cast<std::uint64_t>(k), q, qd, used, used_report);
    if (!reference.environmentPairs().empty()) ++f.env_states;
    const controller::LawData& ld = reference.law();
    for (int i = 0; i < ld.n_pairs; ++i) {
      const controller::PairStatus& ps = ld.pairs[static_cast<std::size_t>(i)];
      if (reference.usedPair(static_cast<std::size_t>(ps.input_index)).cls !=
          PairClass::Environment)
        continue;
      f.min_env_distance = std::min(f.min_env_distance, ps.distance);
      f.max_env_activation = std::max(f.max_env_activation, ps.a_des);
      f.max_env_force = std::max(f.max_env_force, ps.field.F);
      f.env_active += ps.a_des > 0;
      f.env_force += ps.field.F > 0;
      f.moving_force +=
          ps.field.F > 0 &&
          reference.usedPair(static_cast<std::size_t>(ps.input_index)).velocity_b.norm() > 0;
    }
    const auto c = commands.find(static_cast<std::uint64_t>(k));
    if (c == commands.end()) {
      if (missing.size() < 400) missing.append(" ").append(std::to_string(k)).append("c");
      continue;
    }
    if (k < compare_from) {
      ++f.skipped_after_gap;
      continue;
    }
    ASSERT_EQ(c->second.contacts(), static_cast<int>(used))
        << "lockstep command " << k << " did not use the report its form prescribes";
    const double d_tau = (tau - vec(c->second.tau(), m.nv)).cwiseAbs().maxCoeff();
    if (d_tau > 1e-12 && f.first_bad < 0) {
      f.first_bad = k;
      std::printf("state %d: torque differs by %.3e Nm; %zu environment pairs used (", k, d_tau,
                  reference.environmentPairs().size());
      for (const ContactPair& ep : reference.environmentPairs())
        std::printf(" obstacle %u volume %d d %.4f w %.4f;", ep.obstacle_id, ep.volume_a,
                    ep.distance, ep.weight);
      std::printf("), report %d environment pairs\n", static_cast<int>(report.n_environment()));
    }
    f.bad += d_tau > 1e-12;
    f.worst_tau = std::max(f.worst_tau, d_tau);
    ++f.compared;
  }
  EXPECT_GE(f.compared, kSteps * 3 / 4) << "too few states compared; lost:" << missing;
  EXPECT_LE(f.worst_d, 1e-12);
  EXPECT_LE(f.worst_env, 1e-12);
  EXPECT_LE(f.worst_set, 1e-12);
  EXPECT_LE(f.worst_tau, 1e-12) << f.bad << " states differ, the first " << f.first_bad;
  EXPECT_GT(f.env_active, 0) << "no environment pair was ever active: the obstacle never acted";
  EXPECT_GT(f.env_force, 0) << "no environment pair ever exerted a force";
  EXPECT_GT(f.moving_force, 0) << "the moving obstacle never exerted a force";
  EXPECT_GT(f.set_checked, 0) << "no report was checked against a whole published set";
  // The source's writer is reliable, keep last 1: a set can be replaced by the next before a
  // slow reader (this test's) has it, so a few reports may name a set the test never saw;
  // a reported obstacle the source did not publish would fail most of them.
  EXPECT_LE(f.set_unmatched, std::max(2, f.set_candidates / 50))
      << f.set_unmatched << " of " << f.set_candidates
      << " reports name obstacles that are none of the published sets the test recorded";
  std::printf(
      "%s with an obstacle source vs libraries: %d of %d states compared (%d after a lost "
      "state skipped), worst self pair difference %.2e, environment pair %.2e, against the "
      "whole set %.2e (%d of %d reports with obstacles; %d unmatched), torque %.2e Nm; environment "
      "pairs in "
      "%d states, %d active (%d with force, %d of the moving sphere), min distance %.4f m, max "
      "activation %.3f, max "
      "force %.2f N; %zu sets recorded\n",
      label.c_str(), f.compared, kSteps, f.skipped_after_gap, f.worst_d, f.worst_env, f.worst_set,
      f.set_checked, f.set_candidates, f.set_unmatched, f.worst_tau, f.env_states, f.env_active,
      f.env_force, f.moving_force, f.min_env_distance, f.max_env_activation, f.max_env_force,
      sets.size());
}

/// The lockstep bridge of these runs (kSteps states; it waits for its three joint_state
/// subscribers: collision server, controller, recorder), to its exit with code 0.
void runLockstepBridge(System& sys) {
  const auto bridge = sys.start(
      "sim_bridge", {"--robot", source("config/robots/justin19.urdf"), "--q0", homePosture(),
                     "--lockstep", "--steps", std::to_string(kSteps), "--wait-subscribers", "3"});
  ASSERT_TRUE(sys.waitExit(bridge, std::chrono::seconds(300))) << "the lockstep run did not finish";
  EXPECT_EQ(sys.child(bridge).exit_code, 0);
}

void runObstacleLockstep(int domain, bool pipelined) {
  System sys(domain);
  ObstacleLog log(domain);
  Recorder rec(sys.domain());
  sys.start("obstacles", {"--scene", kObstacles});
  ASSERT_TRUE(log.waitForSets(5, std::chrono::seconds(120))) << "the obstacle source is silent";
  sys.start("collision_server", {"--robot", "justin19"});
  std::vector<std::string> ctrl = {"--robot",    source("config/robots/justin19.urdf"),
                                   "--scene",    kScene,
                                   "--lockstep", "--status-every",
                                   "50"};
  if (pipelined) ctrl.push_back("--pipelined");
  sys.start("controller", ctrl);
  ASSERT_TRUE(rec.waitForPairsAndCommandWriters(std::chrono::seconds(120)))
      << "the recorder did not discover the collision server and controller";
  runLockstepBridge(sys);
  if (::testing::Test::HasFatalFailure()) return;
  rec.settleAfterLockstep(kSteps);
  expectEveryStateAnswered(rec.recorder(), kSteps);
  expectObstacleRunMatchesLibraries(rec.recorder(), log.sets(), pipelined,
                                    pipelined ? "pipelined lockstep" : "same-state lockstep");
  // The pendulum (1.0 m/s at most) is within environment.max_obstacle_speed (2 m/s).
  const auto reports = rec.reports();
  ASSERT_TRUE(reports.count("controller")) << "no latency report of the controller";
  EXPECT_EQ(reports.at("controller").obstacles_overspeed(), 0u);
}

TEST(ObstacleLockstep, SameStateTorquesEqualTheLibraries) {
  runObstacleLockstep(194, false);
}

TEST(ObstacleLockstep, PipelinedTorquesEqualTheLibraries) {
  runObstacleLockstep(195, true);
}

TEST(ObstacleLockstep, AnObstacleFasterThanTheBoundIsCountedAndLogged) {
  // The same run with environment.max_obstacle_speed 0.5 m/s and a sphere moving at a constant
  // 1.0 m/s above the hand (not the pendulum: a run of 600 states as fast as possible can lie
  // wholly near the end of its swing, where it is slower than the bound): the controller still
  // avoids it, counts it in latency_report and says so in its log.
  System sys(196);
  ObstacleLog log(196);
  Recorder rec(sys.domain());
  sys.start("obstacles", {"--scene", kFastObstacles});
  ASSERT_TRUE(log.waitForSets(5, std::chrono::seconds(120))) << "the obstacle source is silent";
  sys.start("collision_server", {"--robot", "justin19"});
  const auto controller = sys.start(
      "controller",
      {"--robot", source("config/robots/justin19.urdf"), "--scene", kScene, "--config",
       source("tests/apps/system/data/obstacle_slow_bound.controller.yaml"), "--lockstep"});
  ASSERT_TRUE(rec.waitForPairsAndCommandWriters(std::chrono::seconds(120)))
      << "the recorder did not discover the collision server and controller";
  runLockstepBridge(sys);
  if (::testing::Test::HasFatalFailure()) return;
  // The sphere's speed in the sets the source published, at the states it was reported in.
  double fastest_reported = 0;
  for (const auto& [seq, p] : rec.pairs())
    for (std::uint32_t i = 0; i < p.n_obstacles(); ++i) {
      collision::Obstacle o;
      node::obstacleFromMsg(p.obstacles()[i].primitive(), o);
      fastest_reported = std::max(fastest_reported, collision::obstacleSpeed(o));
    }
  ASSERT_GT(fastest_reported, 0.5) << "the sphere was never reported faster than the bound";
  EXPECT_TRUE(rec.waitForReport(
      "controller", [](const msg::LatencyReport& r) { return r.obstacles_overspeed() > 0; },
      std::chrono::seconds(20)))
      << "the controller's latency_report never counted an obstacle over the bound";
  // The real monitor shows the count (--json) and the warning (its table), from the
  // controller's latency_report.
  const auto monitor_json = sys.start("monitor", {"--json"});
  const auto monitor_table = sys.start("monitor", {}, "monitor_table");
  auto waitForLog = [&](const std::string& name, const std::regex& pattern) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    for (;;) {
      if (std::regex_search(sys.log(name), pattern)) return true;
      if (std::chrono::steady_clock::now() >= until) return false;
      // A second per step: the monitor writes a line a second (and should not exit).
      EXPECT_FALSE(
          sys.waitExit(name == "monitor" ? monitor_json : monitor_table, std::chrono::seconds(1)))
          << name << " exited";
    }
  };
  EXPECT_TRUE(waitForLog("monitor",
                         std::regex(R"("process":"controller"[^}]*"obstacles_overspeed":[1-9])")))
      << "the monitor's JSON never showed the controller's count: " << sys.log("monitor");
  EXPECT_TRUE(waitForLog("monitor_table",
                         std::regex("WARNING: controller: [1-9][0-9]* obstacles faster than "
                                    "environment.max_obstacle_speed")))
      << "the monitor's table never warned: " << sys.log("monitor_table");
  sys.stop(monitor_json, SIGINT);
  sys.stop(monitor_table, SIGINT);
  sys.stop(controller, SIGINT);  // its log is complete
  const std::string text = sys.log("controller");
  EXPECT_NE(text.find("faster than environment.max_obstacle_speed 0.500 m/s"), std::string::npos)
      << text;
  std::printf(
      "fastest obstacle reported %.3f m/s; controller overspeed count %llu\n", fastest_reported,
      static_cast<unsigned long long>(rec.reports().at("controller").obstacles_overspeed()));
}

}  // namespace
}  // namespace tauguard::test
