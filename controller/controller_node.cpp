// controller: the torque law (45) behind DDS (DESIGN.md §1). On joint_state k it answers at
// once with the newest contact-pair report not older than the maximum age, every pair
// re-evaluated at q_k with the collision model it loads (the server's, identity checked), else
// the safe behaviour (no lower-priority task); each torque_command says which, and which faults of
// the law acted (law_faults: the safe torque, level b dropped; logged when they start and end,
// counted in controller_status). Targets come from a scene (config/scenes/*.yaml) or the
// task_target topic.
#include <array>
#include <cstring>
#include <iostream>
#include <mutex>
#include <thread>

#include <spdlog/fmt/ranges.h>

#include "controller/controller_core.hpp"
#include "controller/parameters.hpp"
#include "services/collision/collision_identity.hpp"
#include "services/collision/volume_reach.hpp"
#include "idl/tauguard_msgsPubSubTypes.h"
#include "services/common/cli_args.hpp"
#include "services/common/paths.hpp"
#include "services/dds/observer_copy.hpp"
#include "services/model/urdf_loader.hpp"
#include "services/node/identity.hpp"
#include "services/node/law_faults.hpp"
#include "services/node/node_runtime.hpp"
#include "services/node/obstacle_messages.hpp"
#include "services/node/transition_log.hpp"
#include "services/node/validation.hpp"

using namespace tauguard;
namespace tc = tauguard::controller;

namespace {

static_assert(tc::kInertiaNotPositiveDefinite == node::kLawFaultSafeTorque &&
                  tc::kImpedanceFailed == node::kLawFaultLevelBDropped,
              "torque_command.law_faults carries the law's LawFault bits");

constexpr const char* kUsage =
    "usage: tauguard_controller [--robot URDF] [--collision C] [--config YAML] [--scene YAML]\n"
    "                           [--lockstep [--pipelined]] [--period S] [--contact-budget-us U]\n"
    "                           [--max-contact-age N] [--max-approach-speed V] [--lock-damping D]\n"
    "                           [--status-every N] [--log-level L] [DDS options]\n";
constexpr const char* kHelp =
    "The whole-body torque law (45): gravity compensation, joint-limit level, self-collision "
    "avoidance\n"
    "with transition-shaped null-space projection, Cartesian impedance (and posture) below it.\n"
    "  --robot URDF             the robot (the same file as the bridge's); required unless the "
    "scene\n"
    "                           names its robot (`robot:`, whose collision model is then the "
    "default\n"
    "                           of --collision)\n"
    "  --collision C            the collision model, the collision server's (a *.collision.yaml, a "
    "URDF,\n"
    "                           a folder or a name in config/robots; default: <URDF "
    "stem>.collision.yaml\n"
    "                           beside the URDF if present, else the URDF's <collision>); every "
    "reported\n"
    "                           pair is re-evaluated at the current state with it "
    "(docs/collision.md)\n"
    "  --config YAML            law parameters (default: the scene's `controller:`, else "
    "config/controller.yaml)\n"
    "  --scene YAML             TCP trajectory and posture (config/scenes/*.yaml); without it the\n"
    "                           Cartesian target comes from the task_target topic (initially: "
    "hold)\n"
    "  --lockstep               wait for the contact pairs of each state (up to 2 s): reproducible "
    "runs\n"
    "  --pipelined              with --lockstep: answer state k with state k-1's report "
    "re-evaluated at q_k\n"
    "                           (the real-time path, deterministic; the first state has none)\n"
    "  --period S               control period for scene time (default 0.001)\n"
    "  --contact-budget-us U    real time: wait this long for the pairs of the current state "
    "(default 0:\n"
    "                           answer at once with the newest report)\n"
    "  --max-contact-age N      real time: use reports at most N states old (default 2); older: "
    "no lower\n"
    "                           tasks (lockstep: 0, pipelined 1).\n"
    "                           The collision model's reporting distance must cover max(d0, z2) "
    "plus the\n"
    "                           closest approach within N periods, else the controller refuses "
    "to start\n"
    "                           (robot-obstacle pairs: at the robot's speed plus the YAML's\n"
    "                           environment.max_obstacle_speed; faster obstacles are counted and "
    "logged)\n"
    "  --max-approach-speed V   bound on |d'| of any pair [m/s] for that check (default: from "
    "the URDF's\n"
    "                           joint velocity limits; a smaller bound is the user's promise: "
    "warned);\n"
    "                           for robot-obstacle pairs it bounds the robot side\n"
    "  --lock-damping D         joint damping while lower tasks are locked [Nms/rad] (default 2); "
    "not added\n"
    "                           to the law's safe torque g - D_safe q' (D_safe: safe_joint_damping "
    "in the YAML)\n"
    "  --status-every N         publish controller_status every N states (default 10)\n";

}  // namespace

int main(int argc, char** argv) {
  std::string robot, collision_path, config_path, scene_path, log_level;
  bool lockstep = false, pipelined = false;
  double period = 0.001, budget_us = 0, lock_damping = 2.0, approach_bound = -1;
  int max_age = tc::kDefaultMaxContactAge, status_every = 10;
  node::ProcessOptions options;
  try {
    options = node::processOptions(argc, argv);
    ArgReader args(argc, argv);
    while (args.next()) {
      const std::string& a = args.arg();
      if (args.isHelp()) {
        std::cout << kUsage << "\n" << kHelp << "\n" << node::processOptionsHelp();
        return 0;
      } else if (a == "--robot")
        robot = args.value();
      else if (a == "--config")
        config_path = args.value();
      else if (a == "--scene")
        scene_path = args.value();
      else if (a == "--collision")
        collision_path = args.value();
      else if (a == "--lockstep")
        lockstep = true;
      else if (a == "--pipelined")
        pipelined = true;
      else if (a == "--max-approach-speed")
        approach_bound = args.number(0);
      else if (a == "--period")
        period = args.number(1e-6);
      else if (a == "--contact-budget-us")
        budget_us = args.number(0);
      else if (a == "--max-contact-age")
        max_age = static_cast<int>(args.whole());
      else if (a == "--lock-damping")
        lock_damping = args.number(0);
      else if (a == "--status-every") {
        status_every = static_cast<int>(args.whole());
        if (status_every < 1) throw UsageError("--status-every must be >= 1");
      } else if (a == "--log-level")
        log_level = args.value();
      else
        args.unknown();
    }
    if (robot.empty() && scene_path.empty())
      throw UsageError("--robot is required (or a --scene that names its robot)");
    if (pipelined && !lockstep) throw UsageError("--pipelined needs --lockstep");
  } catch (const std::exception& e) {
    std::cerr << "controller: " << e.what() << "\n" << kUsage;
    return 2;
  }
  try {
    node::setupLogging("controller", log_level);
    node::installStopHandlers();
    // The scene's robot, unless one is given (then the scene must be of it, as every scene is
    // read against the robot's model).
    if (robot.empty()) {
      const tc::SceneRobot sr = tc::loadSceneRobot(scene_path);
      if (!sr.named())
        throw UsageError("the scene " + scene_path +
                         " names no robot (field `robot`): give --robot");
      robot = sr.urdf;
      if (collision_path.empty()) collision_path = sr.collision;
    }
    const model::Model model = model::loadUrdfFile(robot);
    std::optional<tc::Scene> scene;
    if (!scene_path.empty()) scene = tc::loadScene(scene_path, model.nv);
    if (config_path.empty())
      config_path = scene && !scene->controller_config.empty() ? scene->controller_config
                                                               : configDir() + "/controller.yaml";
    const tc::Config config = tc::loadConfigFile(config_path);
    spdlog::info("parameters {}", config_path);
    // The collision model the reports are of (the server's): pairs are re-evaluated with it.
    if (collision_path.empty()) collision_path = tc::defaultCollisionModel(robot);
    const collision::RobotSetup collision_setup = collision::loadRobot(collision_path);
    if (node::robotIdentity(collision_setup.model).id != node::robotIdentity(model).id)
      throw std::runtime_error("the collision model " + collision_path + " is of robot '" +
                               collision_setup.model.name + "' (" + collision_setup.urdf_path +
                               "), not of " + robot);
    const std::uint64_t collision_id = collision::collisionModelId(collision_setup.collision);
    // Lockstep uses exactly the report its form names (same-state: state k's, pipelined: state
    // k-1's), never an older one: the maximum age is the form's lag. Real time: --max-contact-age.
    const int lag = pipelined ? 1 : 0;
    if (lockstep) max_age = lag;
    // The report reach (docs/collision.md "Report reach"): checked before anything runs.
    const tc::ReportReach reach = tc::reportReachOf(model, collision_setup.collision, config,
                                                    max_age, period, approach_bound);
    const double urdf_speed = reach.urdf_approach_speed;
    if (approach_bound >= 0 && approach_bound < urdf_speed)
      spdlog::warn(
          "--max-approach-speed {:.3f} m/s is below the bound of the URDF's velocity limits "
          "({:.3f} m/s): a pair approaching faster could reach a force before it is reported",
          approach_bound, urdf_speed);
    tc::checkReportReach(reach, collision_setup.collision.source);
    spdlog::info(
        "collision model {} (id {:016x}): report reach {:.3f} m covers max(d0, z2) {:.3f} m + "
        "{} states x {:.4f} s x {:.3f} m/s = {:.3f} m; environment {:.3f} m + {} x {:.4f} s x "
        "({:.3f} m/s robot + {:.3f} m/s environment.max_obstacle_speed) = {:.3f} m",
        collision_setup.collision.source, collision_id, reach.reporting, reach.law_reach, max_age,
        period, reach.approach_speed, reach.neededSelf(), reach.environment_reach, max_age,
        period, reach.environment_robot_speed, reach.obstacle_speed, reach.neededEnvironment());
    tc::ControllerCore core(model, config, scene ? &*scene : nullptr, period, lock_damping,
                            &collision_setup.collision);
    const int n = model.nv;
    node::applyRealtime(options.realtime);

    tauguard::dds::Participant participant(options.dds, "controller");
    // The joint_state and contact_pairs readers are created last (below): their callbacks answer.
    tauguard::dds::Reader<msg::TaskTarget, msg::TaskTargetPubSubType> target_reader(participant,
                                                                                    "task_target");
    // Both with the observers' copy (services/dds/observer_copy.hpp): the monitor, the viewer
    // and the recorder read the copies, never these writers.
    tauguard::dds::ObservedWriter<msg::TorqueCommand, msg::TorqueCommandPubSubType> command_writer(
        participant, "torque_command");
    tauguard::dds::ObservedWriter<msg::ControllerStatus, msg::ControllerStatusPubSubType>
        status_writer(participant, "controller_status");
    node::LatencyReporter reporter(participant, "controller");

    // Start-up exchange (services/node/identity.hpp): what this controller needs; the bridge's
    // robot and the collision server's report. A mismatch is an error: the process refuses to run.
    node::ControllerNeeds needs{node::robotIdentity(model), tc::reachDistance(config),
                                config.max_pairs};
    tauguard::dds::Writer<msg::ControllerDescription, msg::ControllerDescriptionPubSubType>
        description_writer(participant, "controller_description", "robot_description");
    tauguard::dds::Reader<msg::RobotDescription, msg::RobotDescriptionPubSubType> robot_reader(
        participant, "robot_description");
    tauguard::dds::Reader<msg::CollisionDescription, msg::CollisionDescriptionPubSubType>
        collision_reader(participant, "collision_description", "robot_description");
    msg::ControllerDescription own_description;
    own_description.robot(needs.robot.name);
    own_description.robot_id(needs.robot.id);
    own_description.joint_names(node::joinNames(needs.robot.joints));
    own_description.link_names(node::joinNames(needs.robot.links));
    own_description.reach(needs.reach);
    own_description.pair_capacity(static_cast<std::uint32_t>(needs.max_pairs));
    description_writer.write(own_description);
    std::optional<node::CollisionIdentity> server;  // the collision server's, once received
    std::string refusal;                            // non-empty: a mismatch; the process exits 1
    msg::RobotDescription bridge_msg;
    msg::CollisionDescription server_msg;
    auto checkDescriptions = [&]() {
      while (robot_reader.take(bridge_msg) && refusal.empty())
        refusal =
            node::robotMismatch("the bridge's robot",
                                node::robotIdentity(bridge_msg.name(), bridge_msg.joint_names(),
                                                    bridge_msg.link_names(), bridge_msg.robot_id()),
                                "the controller's robot (" + robot + ")", needs.robot);
      while (collision_reader.take(server_msg) && refusal.empty()) {
        node::CollisionIdentity c;
        c.robot = node::robotIdentity(server_msg.robot(), server_msg.joint_names(),
                                      server_msg.link_names(), server_msg.robot_id());
        c.source = server_msg.source();
        c.model_id = server_msg.collision_model_id();
        c.reporting_distance = server_msg.reporting_distance();
        c.max_pairs = static_cast<int>(server_msg.pair_capacity());
        for (const std::string& m : node::systemMismatches(nullptr, &c, &needs))
          if (refusal.empty()) refusal = m;
        if (refusal.empty() && c.model_id != collision_id)
          refusal = fmt::format(
              "the collision server's model {} (id {:016x}) is not the controller's {} (id "
              "{:016x}): reported pairs could not be re-evaluated",
              c.source, c.model_id, collision_path, collision_id);
        if (refusal.empty()) {
          spdlog::info(
              "collision server {}: model {:016x}, reporting distance {:.3f} m >= reach {:.3f} m, "
              "n_p {}{}",
              c.source, c.model_id, c.reporting_distance, needs.reach, c.max_pairs,
              c.max_pairs > needs.max_pairs ? " > max_pairs " + std::to_string(needs.max_pairs) +
                                                  ": the controller truncates continuously"
                                            : "");
        }
        server = c;
      }
    };
    auto refuse = [&]() {
      spdlog::error("refusing to run: {}", refusal);
      own_description.refused(refusal);
      description_writer.write(own_description);
      std::this_thread::sleep_for(
          std::chrono::seconds(1));  // the refusal reaches the monitor before the exit
      return 1;
    };
    latency::StageLatencies stages;
    const int st_step = stages.addStage("step");
    const int st_wait = stages.addStage("pairs_wait");
    // Times from the bridge's stamp of state k to taking it and to having its contact pairs
    // (CLOCK_MONOTONIC: meaningful when bridge and controller share a host).
    const int st_state_age = stages.addStage("state_age");
    const int st_pairs_age = stages.addStage("pairs_age");
    node::ReportCounters counters;
    spdlog::info("{} DOF, {}, scene {}, contact budget {} us, max age {}", n,
                 lockstep ? (pipelined ? "lockstep, pipelined (report k-1 at state k)"
                                       : "lockstep, same-state")
                          : "real time",
                 scene ? scene->name : "none (task_target)", lockstep ? 2e6 : budget_us, max_age);

    model::StatePlausibility plausibility(model);  // joint and velocity limits (services/model)
    auto validState = [&](const msg::JointState& st) {
      return node::plausibleJointState(st, n, plausibility);
    };
    msg::TaskTarget target_msg;
    msg::TorqueCommand command;
    msg::ControllerStatus status;
    // Which report is used for which state (sessions, freshness, the wait): the core's rules.
    tc::ContactIntake intake(model, max_age,
                             lockstep ? tc::ContactIntake::kLockstepBudgetNs
                                      : static_cast<std::int64_t>(budget_us * 1e3),
                             lag);
    // Reported pairs are held to the volumes of the same model (ids, depth, reach).
    intake.setVolumes(collision::volumeReach(collision_setup.collision));
    // Obstacles faster than the reach's bound: counted (latency_report.obstacles_overspeed) and
    // logged (the main thread, at most a line a second), still used.
    intake.setMaxObstacleSpeed(config.environment.max_obstacle_speed);
    std::uint64_t overspeed_logged = 0;
    std::int64_t overspeed_logged_ns = 0;
    std::array<char, collision::kSourceNameSize> overspeed_source{};  // of lastOverspeed()
    std::vector<ContactPair> received(
        msg::MAX_PAIRS);  // the report being offered, before the intake takes it
    std::vector<ContactPair> env_received(msg::MAX_ENVIRONMENT_PAIRS);
    std::vector<collision::Obstacle> env_obstacles(msg::MAX_ENVIRONMENT_PAIRS);
    Eigen::VectorXd q(n), qd(n);
    command.n(static_cast<std::uint32_t>(n));
    std::uint64_t cycles = 0;
    tc::Contacts last_contacts = tc::Contacts::Fresh;
    // Ages (states) of the reports the answers used (the last entry: that age or more), and the
    // answers without one: logged at exit (the real-time test reads them).
    std::array<std::uint64_t, 8> used_ages{};
    std::uint64_t max_used_age = 0, answered_without_report = 0;
    // Law faults (the safe torque, level b dropped): a line when one starts and when it ends,
    // at most one a second; a fault flickering at the control rate is counted, not logged per
    // cycle.
    node::ThrottledTransitions fault_log(1'000'000'000);

    // The answer path runs in Fast DDS's receive thread, one wake-up per hop (docs/dds.md): a
    // joint_state is answered in the callback that receives it when the wait for its contact
    // pairs is over (real time by default: at once, with the newest report). Otherwise
    // (lockstep, a contact budget) it is the pending state, answered by the callback that
    // delivers its pairs, or by the main thread when the wait expires. answer_mutex guards
    // everything the answer path touches; the main thread takes it for targets, descriptions
    // and the 1 Hz report.
    std::mutex answer_mutex;
    msg::JointState pending;  // the state waiting for its pairs
    bool have_pending = false;
    std::int64_t pending_since = 0;

    // A received contact-pair report: checked against the start-up exchange, offered to the
    // intake.
    auto offerPairs = [&](const msg::ContactPairs& incoming) {
      const std::size_t np = std::min<std::size_t>(incoming.n(), msg::MAX_PAIRS);
      for (std::size_t p = 0; p < np; ++p) {
        const auto& m = incoming.pairs()[p];
        ContactPair& c = received[p];
        c.link_a = m.link_a();
        c.link_b = m.link_b();
        c.volume_a = m.volume_a();
        c.volume_b = m.volume_b();
        c.point_a = Eigen::Map<const Eigen::Vector3d>(m.point_a().data());
        c.point_b = Eigen::Map<const Eigen::Vector3d>(m.point_b().data());
        c.point_a_link = Eigen::Map<const Eigen::Vector3d>(m.point_a_link().data());
        c.point_b_link = Eigen::Map<const Eigen::Vector3d>(m.point_b_link().data());
        c.normal = Eigen::Map<const Eigen::Vector3d>(m.normal().data());
        c.distance = m.distance();
      }
      // Every report says whose robot its link indices are and how far it reports.
      if (refusal.empty() && incoming.robot_id() != needs.robot.id) {
        if (server)
          refusal = node::robotMismatch("the collision model's robot", server->robot,
                                        "the controller's robot (" + robot + ")", needs.robot);
        if (refusal.empty())
          refusal = fmt::format(
              "contact_pairs come from a collision server of robot id {:016x} but the "
              "controller's robot ({}) is '{}' (id {:016x})",
              incoming.robot_id(), robot, needs.robot.name, needs.robot.id);
      }
      if (refusal.empty() && std::isfinite(incoming.reporting_distance()) &&
          incoming.reporting_distance() < needs.reach - 1e-12) {
        node::CollisionIdentity c = server.value_or(
            node::CollisionIdentity{});  // only on the way out: no allocation per report
        if (!server) c.source = "?";
        c.reporting_distance = incoming.reporting_distance();
        refusal = node::reachMismatch(needs, c);
      }
      if (!refusal.empty()) return;
      const tc::StateId from{incoming.header().bridge_id(), incoming.header().seq()};
      const tc::PairsOffer offered = intake.offer(
          from, incoming.n(), std::span<const ContactPair>(received.data(), np),
          incoming.reporting_distance(), incoming.cutoff_distance(), incoming.overflow());
      if (offered == tc::PairsOffer::Invalid) ++counters.samples_invalid;
      if (offered == tc::PairsOffer::Taken) {
        // The environment class of the same report (docs/obstacles.md): its pairs and the
        // obstacles they name, as the server used them.
        const std::size_t ne =
            std::min<std::size_t>(incoming.n_environment(), msg::MAX_ENVIRONMENT_PAIRS);
        bool env_ok = incoming.n_environment() <= msg::MAX_ENVIRONMENT_PAIRS;
        for (std::size_t p = 0; p < ne && env_ok; ++p) {
          const int k = node::environmentPairFromMsg(incoming.environment()[p], env_received[p]);
          env_ok = k >= 0 && k < static_cast<int>(std::min<std::uint32_t>(
                                     incoming.n_obstacles(), msg::MAX_ENVIRONMENT_PAIRS));
          if (env_ok)
            node::obstacleFromMsg(incoming.obstacles()[static_cast<std::size_t>(k)].primitive(),
                                  env_obstacles[p]);
        }
        const std::uint64_t overspeed_before = intake.overspeedReports();
        if (!env_ok || !intake.offerEnvironment(
                           std::span<const ContactPair>(env_received.data(), ne),
                           std::span<const collision::Obstacle>(env_obstacles.data(), ne),
                           incoming.environment_cutoff_distance(), incoming.environment_overflow()))
          ++counters.samples_invalid;
        if (intake.overspeedReports() != overspeed_before) {  // its source's name, for the log
          const std::uint32_t no = std::min<std::uint32_t>(incoming.n_obstacles(),
                                                           msg::MAX_ENVIRONMENT_PAIRS);
          for (std::uint32_t i = 0; i < no; ++i)
            if (incoming.obstacles()[i].source_id() == intake.lastOverspeed().source_id) {
              std::memcpy(overspeed_source.data(), incoming.obstacles()[i].source().data(),
                          overspeed_source.size());
              overspeed_source.back() = '\0';
            }
          counters.obstacles_overspeed = intake.overspeedObstacles();
        }
      }
    };

    // Answers \p state (the intake's current state) with the report the intake selects; the
    // wait for its pairs started at \p wait_start. Caller holds answer_mutex.
    auto answer = [&](const msg::JointState& state, std::int64_t wait_start) {
      stages.record(st_wait, node::monotonicNs() - wait_start);
      if (intake.haveExact())
        stages.record(st_pairs_age, node::monotonicNs() - state.header().stamp_ns());
      const std::uint64_t seq = state.header().seq();
      for (int k = 0; k < n; ++k) {
        q[k] = state.q()[static_cast<std::size_t>(k)];
        qd[k] = state.dq()[static_cast<std::size_t>(k)];
      }
      tc::ContactReport report;
      tc::Contacts contacts = intake.select(report);
      if (contacts != tc::Contacts::None) {  // the age of the report used, in states
        const std::uint64_t age = seq - intake.selectedSeq();
        max_used_age = std::max(max_used_age, age);
        ++used_ages[std::min<std::size_t>(age, used_ages.size() - 1)];
      } else {
        ++answered_without_report;
      }
      if (contacts != last_contacts) {
        if (contacts == tc::Contacts::None)
          spdlog::warn("state {}: no usable contact pairs: lower-priority tasks locked", seq);
        else if (last_contacts == tc::Contacts::None)
          spdlog::info("state {}: contact pairs back: tasks resume", seq);
        last_contacts = contacts;
      }

      const std::int64_t t0 = node::monotonicNs();
      const Eigen::VectorXd& tau = core.compute(seq, q, qd, contacts, report);
      const std::int64_t dt = node::monotonicNs() - t0;
      command.header(state.header());
      for (int k = 0; k < n; ++k) command.tau()[static_cast<std::size_t>(k)] = tau[k];
      command.compute_ns(dt);
      command.contacts(static_cast<std::uint8_t>(contacts));
      command.mode(config.mode == tc::ProjectionMode::Classical ? 1 : 0);
      const tc::LawFaultReport& faults = core.faults();
      command.law_faults(faults.faults);
      command_writer.write(command);
      if (fault_log.update(faults.faults, node::monotonicNs())) {
        const std::uint8_t now_bits = fault_log.current(), was = fault_log.previous();
        if (now_bits == was)
          spdlog::warn(
              "state {}: law faults came and went ({} changes since the last line), now: {}; "
              "cycles so far: M(q) not SPD {}, impedance failed {}",
              seq, fault_log.changes(), tc::lawFaultName(now_bits), faults.inertia_cycles,
              faults.impedance_cycles);
        else if (now_bits != tc::kLawFaultNone)
          spdlog::warn(
              "state {}: law fault: {} (before: {}, {} change(s)); cycles so far: M(q) not SPD {}, "
              "impedance failed {}",
              seq, tc::lawFaultName(now_bits), tc::lawFaultName(was), fault_log.changes(),
              faults.inertia_cycles, faults.impedance_cycles);
        else
          spdlog::info(
              "state {}: law fault ended: {} ({} change(s)); the full law again; cycles so far: "
              "M(q) not SPD {}, impedance failed {}",
              seq, tc::lawFaultName(was), fault_log.changes(), faults.inertia_cycles,
              faults.impedance_cycles);
      }
      stages.record(st_step, dt);
      ++cycles;

      if (cycles % static_cast<std::uint64_t>(status_every) == 0) {
        const tc::LawData& law = core.law();
        status.header(state.header());
        // The law may use more pairs (self and environment) than the status lists.
        const int listed = std::min(law.n_pairs, static_cast<int>(msg::MAX_PAIRS));
        status.n_pairs(static_cast<std::uint32_t>(listed));
        status.pairs_not_listed(static_cast<std::uint32_t>(law.n_pairs - listed));
        for (int p = 0; p < listed; ++p) {
          const auto& ps = law.pairs[static_cast<std::size_t>(p)];
          status.activation()[static_cast<std::size_t>(p)] = ps.a_des;
          status.distance()[static_cast<std::size_t>(p)] = ps.distance;
          const ContactPair& c = core.usedPair(static_cast<std::size_t>(ps.input_index));
          status.link_a()[static_cast<std::size_t>(p)] = static_cast<std::int16_t>(c.link_a);
          status.link_b()[static_cast<std::size_t>(p)] = static_cast<std::int16_t>(c.link_b);
        }
        status.tau_sec_norm(law.tau_b.norm());
        status.tau_sec_proj_norm(law.tau_b_proj.norm());
        status.r_sec(law.r_sec);
        status.min_distance(std::isfinite(core.minDistance()) ? core.minDistance() : -1.0);
        status.contacts(static_cast<std::uint8_t>(contacts));
        status.mode(command.mode());
        status.law_faults(faults.faults);
        status.inertia_fault_cycles(faults.inertia_cycles);
        status.impedance_fault_cycles(faults.impedance_cycles);
        status.fault_cycles(faults.fault_cycles);
        status_writer.write(status);
      }
      counters.cycles = cycles;
      counters.deadline_missed_offered = command_writer.deadlineMissed();
      counters.observer_copies_dropped =
          command_writer.copy().dropped() + status_writer.copy().dropped();
      counters.mode = static_cast<std::uint8_t>(contacts);
    };

    // joint_state k (receive thread): validated (NaN/Inf/wrong size, joint and velocity limits:
    // dropped and counted, never answered), then answered, or pending until its pairs arrive.
    tauguard::dds::Reader<msg::TaskTarget, msg::TaskTargetPubSubType>* wake_main = &target_reader;
    auto onState = [&](const msg::JointState& st) {
      std::lock_guard<std::mutex> lock(answer_mutex);
      ++counters.samples_received;
      if (!refusal.empty()) return;
      if (!validState(st)) {
        ++counters.samples_invalid;
        return;
      }
      // The bridge offers a state again while it waits (lockstep): the pending one waits on.
      if (have_pending && pending.header().bridge_id() == st.header().bridge_id() &&
          pending.header().seq() == st.header().seq())
        return;
      const std::uint64_t seq = st.header().seq();
      if (intake.beginState({st.header().bridge_id(), seq}))
        spdlog::warn(
            "state {}: a new bridge session (the bridge restarted); contact pairs of the old one "
            "are dropped",
            seq);
      const std::int64_t now = node::monotonicNs();
      stages.record(st_state_age, now - st.header().stamp_ns());
      if (intake.waitLeft(now, now) == 0) {
        have_pending = false;  // a newer state: an older pending one is never answered
        answer(st, now);
        return;
      }
      pending = st;
      have_pending = true;
      pending_since = now;
      wake_main->wake();  // the main thread answers it when the wait expires
    };
    // A contact-pair report (receive thread): offered; answers the pending state it completes.
    auto onPairs = [&](const msg::ContactPairs& p) {
      std::lock_guard<std::mutex> lock(answer_mutex);
      offerPairs(p);
      if (have_pending && refusal.empty() &&
          intake.waitLeft(pending_since, node::monotonicNs()) == 0) {
        have_pending = false;
        answer(pending, pending_since);
      }
    };
    // States from the bridge's writer only, pairs from the collision server's
    // (services/dds/writer_pin.hpp): the others are dropped in the receive thread and counted;
    // the legitimate ones go to the callbacks above in that thread.
    tauguard::dds::Reader<msg::JointState, msg::JointStatePubSubType> state_reader(
        participant, "joint_state", "", tauguard::dds::controlStreamPin(options.dds, "joint_state"),
        tauguard::dds::Delivery::Callback, onState);
    tauguard::dds::Reader<msg::ContactPairs, msg::ContactPairsPubSubType> pairs_reader(
        participant, "contact_pairs", "",
        tauguard::dds::controlStreamPin(options.dds, "contact_pairs"),
        tauguard::dds::Delivery::Callback, onPairs);
    {
      std::lock_guard<std::mutex> lock(answer_mutex);
      reporter.watch([&] { return state_reader.pinStatus(); });
      reporter.watch([&] { return pairs_reader.pinStatus(); });
    }

    // The main thread: descriptions, targets, the pending state's expiry, the 1 Hz report.
    while (!node::stopRequested()) {
      std::int64_t wait_ns = 100'000'000;
      {
        std::lock_guard<std::mutex> lock(answer_mutex);
        checkDescriptions();
        if (!refusal.empty()) break;
        while (target_reader.take(target_msg)) {
          tc::CartesianTarget t;
          t.p = Eigen::Map<const Eigen::Vector3d>(target_msg.position().data());
          const auto& o = target_msg.orientation();
          const Eigen::Quaterniond quat(o[0], o[1], o[2], o[3]);
          if (t.p.allFinite() && std::abs(quat.norm() - 1.0) < 1e-3) {
            t.R = quat.normalized().toRotationMatrix();
            t.twist = Eigen::Map<const Eigen::Matrix<double, 6, 1>>(target_msg.twist().data());
            core.setTarget(t);
          } else {
            ++counters.samples_invalid;
          }
        }
        if (have_pending) {
          const std::int64_t left = intake.waitLeft(pending_since, node::monotonicNs());
          if (left == 0) {  // the budget is spent: answered with what the intake holds
            have_pending = false;
            answer(pending, pending_since);
          } else {
            wait_ns = std::min(wait_ns, left);
          }
        }
        if (intake.overspeedReports() != overspeed_logged &&
            node::monotonicNs() - overspeed_logged_ns >= 1'000'000'000) {
          const tc::ContactIntake::Overspeed& o = intake.lastOverspeed();
          spdlog::warn(
              "obstacle {} of source '{}' moves at {:.3f} m/s, faster than "
              "environment.max_obstacle_speed {:.3f} m/s: the report reach does not cover its "
              "approach (it is still avoided); {} such obstacles in {} reports so far",
              o.obstacle_id, overspeed_source.data(), o.speed,
              config.environment.max_obstacle_speed, intake.overspeedObstacles(),
              intake.overspeedReports());
          overspeed_logged = intake.overspeedReports();
          overspeed_logged_ns = node::monotonicNs();
        }
        counters.samples_lost = state_reader.lost();
        counters.deadline_missed_requested =
            state_reader.deadlineMissed() + pairs_reader.deadlineMissed();
        // Also when no state comes: the monitor sees an idle controller alive, and what its
        // readers dropped meanwhile.
        reporter.maybePublish(node::monotonicNs(), stages, counters);
      }
      // Woken by a target, a new pending state, or the time-out.
      target_reader.waitForData(std::chrono::nanoseconds(wait_ns));
    }
    // A refusal is never changed once set, and the callbacks answer nothing from then on.
    if (!refusal.empty()) return refuse();
    spdlog::info(
        "contact_report_ages max {} of max_age {}; answers by age 0..7+: {}; without a report {}",
        max_used_age, max_age, fmt::join(used_ages, ","), answered_without_report);
    spdlog::info(
        "stopped after {} commands; invalid states {} ({} outside the joint limits, {} faster "
        "than the velocity limits), invalid pair reports {} ({} ahead of the states, {} ruled "
        "out by the volumes), reports naming pairs the model does not check {}; torque "
        "saturated to the effort limits in {} cycles; law faults: {} cycles (M(q) not SPD, safe "
        "torque {}, impedance failed {})",
        cycles, counters.samples_invalid, plausibility.outsideLimits(), plausibility.tooFast(),
        intake.invalid(), intake.futureSeq(), intake.implausible(), core.rejectedReports(),
        core.saturatedCycles(), core.faults().fault_cycles, core.faults().inertia_cycles,
        core.faults().impedance_cycles);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "controller: " << e.what() << "\n";
    return 1;
  }
}
