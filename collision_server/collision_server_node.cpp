// collision_server: forward kinematics of the collision model and the n_p most critical
// contact-point pairs for every joint_state, published as contact_pairs (DESIGN.md §1).
// The distance query is the pure library (distance_query.hpp); this file only wires it to DDS.
// Each state is answered in the thread that receives it (one wake-up on the hop).
#include <cmath>
#include <cstring>
#include <iostream>
#include <limits>
#include <memory>
#include <mutex>
#include <thread>

#include "services/collision/collision_identity.hpp"
#include "services/collision/collision_model.hpp"
#include "collision_server/distance_query.hpp"
#include "collision_server/environment_query.hpp"
#include "services/node/obstacle_messages.hpp"
#include "idl/tauguard_msgsPubSubTypes.h"
#include "services/common/cli_args.hpp"
#include "services/dds/observer_copy.hpp"
#include "services/dds/stall_recovery.hpp"
#include "services/node/node_runtime.hpp"
#include "services/node/validation.hpp"

using namespace tauguard;

namespace {

/// The server's participant and the endpoints that exist before its first state, recreated
/// together when the readers and sources awaited by --wait-subscribers / --wait-sources have not
/// matched within the stall bound (services/dds/stall_recovery.hpp). The joint_state reader
/// joins after that wait (it answers in its receive thread, with these endpoints).
struct ServerEndpoints {
  explicit ServerEndpoints(const tauguard::dds::DdsOptions& o)
      : participant(o, "collision_server"),
        description_writer(participant, "collision_description", "robot_description"),
        robot_reader(participant, "robot_description"),
        pairs_writer(participant, "contact_pairs"),
        reporter(participant, "collision_server"),
        obstacle_reader(participant, "obstacles") {}
  tauguard::dds::Participant participant;
  // Start-up exchange (services/node/identity.hpp): what this server reports on; the bridge's
  // robot.
  tauguard::dds::Writer<msg::CollisionDescription, msg::CollisionDescriptionPubSubType>
      description_writer;
  tauguard::dds::Reader<msg::RobotDescription, msg::RobotDescriptionPubSubType> robot_reader;
  // With the observers' copy (services/dds/observer_copy.hpp).
  tauguard::dds::ObservedWriter<msg::ContactPairs, msg::ContactPairsPubSubType> pairs_writer;
  node::LatencyReporter reporter;
  // Every source's writer is accepted (sources are many and named in their samples; under
  // DDS Security only identities permitted to publish `obstacles` can, docs/security.md).
  tauguard::dds::Reader<msg::ObstacleSet, msg::ObstacleSetPubSubType> obstacle_reader;
};

}  // namespace

int main(int argc, char** argv) {
  constexpr const char* kUsage =
      "usage: tauguard_collision_server --robot <collision yaml | urdf | dir | name> "
      "[--wait-subscribers N]\n"
      "                                 [--wait-sources K] [--stall-bound S] [--ready-file FILE] "
      "[--log-level L]\n"
      "                                 [DDS options]\n";
  std::string robot = "justin19", log_level, ready_file;
  int wait_subscribers = 0, wait_sources = 0;
  double stall_bound_s = 30.0;
  node::ProcessOptions options;
  try {
    options = node::processOptions(argc, argv);
    ArgReader args(argc, argv);
    while (args.next()) {
      const std::string& a = args.arg();
      if (args.isHelp()) {
        std::cout
            << kUsage
            << "For every joint_state: forward kinematics of the collision volumes, the bounding "
               "test, exact\n"
               "distances, and the n_p most critical contact-point pairs, published on "
               "contact_pairs with the\n"
               "state's seq and stamp (see docs/collision.md for the model and --robot forms).\n"
               "  --robot R      collision model: a *.collision.yaml, a URDF (its <collision> "
               "elements), a folder,\n"
               "                 or a name in config/robots (default justin19)\n"
               "  --wait-subscribers N  before answering any state, wait until N contact_pairs "
               "readers matched (the\n"
               "                 controller's and the observers' of its copy: monitor, "
               "recorders); the participant\n"
               "                 is made anew after each --stall-bound without them (a stalled "
               "DDS Security\n"
               "                 handshake, docs/security.md), never giving up\n"
               "  --wait-sources K  and until K obstacle sources' writers matched its obstacles "
               "reader\n"
               "  --stall-bound S  that bound [s] (default 30)\n"
               "  --ready-file FILE  once they matched, write FILE (`contact_pairs readers N`, "
               "`obstacle sources K`):\n"
               "                 a launcher waits for it before the loop starts (tauguard demo); "
               "needs a wait\n"
               "  --log-level L  trace, debug, info, warn, error\n\n"
            << node::processOptionsHelp();
        return 0;
      } else if (a == "--robot")
        robot = args.value();
      else if (a == "--wait-subscribers" || a == "--wait-sources") {
        const long n = args.whole();
        if (n < 0 || n > 1000) throw std::invalid_argument(a + " must be in [0, 1000]");
        (a == "--wait-subscribers" ? wait_subscribers : wait_sources) = static_cast<int>(n);
      } else if (a == "--stall-bound")
        stall_bound_s = args.seconds(3600.0);
      else if (a == "--ready-file")
        ready_file = args.value();
      else if (a == "--log-level")
        log_level = args.value();
      else
        args.unknown();
    }
    if (!ready_file.empty() && wait_subscribers == 0 && wait_sources == 0)
      throw std::invalid_argument(
          "--ready-file needs --wait-subscribers or --wait-sources (what to wait for)");
  } catch (const std::exception& e) {
    std::cerr << "collision_server: " << e.what() << "\n" << kUsage;
    return 2;
  }
  try {
    node::setupLogging("collision_server", log_level);
    node::installStopHandlers();
    const collision::RobotSetup setup = collision::loadRobot(robot);
    const model::Model& model = setup.model;
    const collision::CollisionModel& cm = setup.collision;
    collision::CollisionData data(model, cm);
    // Obstacles of the environment (issue 14, docs/obstacles.md): the newest set per source.
    collision::EnvironmentData env_data(cm);
    collision::ObstacleWorld world;
    collision::ObstacleSet incoming;
    std::uint64_t refused_logged = 0, expired_logged = 0;
    spdlog::info("{}: {} DOF, {} volumes, {} checked pairs, reporting distance {:.3f} m, n_p {}",
                 setup.collision_path.empty() ? setup.urdf_path : setup.collision_path, model.nv,
                 cm.volumes.size(), cm.pairs.size(), cm.options.reportingDistance(),
                 cm.options.max_pairs);

    const node::CollisionIdentity identity = collision::collisionIdentity(setup);
    spdlog::info("robot '{}' ({} joints, {} links, id {:016x}), collision model id {:016x}",
                 identity.robot.name, identity.robot.joints.size(), identity.robot.links.size(),
                 identity.robot.id, identity.model_id);

    node::applyRealtime(options.realtime);
    msg::CollisionDescription description;
    {
      msg::CollisionDescription& d = description;
      d.robot(identity.robot.name);
      d.robot_id(identity.robot.id);
      d.joint_names(node::joinNames(identity.robot.joints));
      d.link_names(node::joinNames(identity.robot.links));
      d.source(identity.source);
      d.collision_model_id(identity.model_id);
      d.reporting_distance(identity.reporting_distance);
      d.pair_capacity(static_cast<std::uint32_t>(identity.max_pairs));
      d.volumes(static_cast<std::uint32_t>(cm.volumes.size()));
      d.checked_pairs(static_cast<std::uint32_t>(cm.pairs.size()));
    }
    // Recreated while the readers and sources awaited have not matched within the stall bound:
    // once, under load, the demo's controller never matched this server's contact_pairs in a
    // whole run (a stalled handshake; it locked its lower tasks throughout).
    tauguard::dds::Recreatable<ServerEndpoints> endpoints(
        "collision_server participant",
        [&](int) {
          auto e = std::make_unique<ServerEndpoints>(options.dds);
          e->description_writer.write(description);
          return e;
        },
        tauguard::dds::StallPolicy{std::chrono::milliseconds(std::lround(stall_bound_s * 1e3)),
                                   std::numeric_limits<int>::max()});
    if (wait_subscribers > 0 || wait_sources > 0) {
      std::string awaited;
      if (wait_subscribers > 0)
        awaited = std::to_string(wait_subscribers) + " contact_pairs reader(s)";
      if (wait_sources > 0)
        awaited +=
            (awaited.empty() ? "" : " and ") + std::to_string(wait_sources) + " obstacle source(s)";
      spdlog::info("waiting for {}", awaited);
      endpoints.waitMatched(
          awaited,
          [&](ServerEndpoints& e, std::chrono::milliseconds wait) {
            const auto until = std::chrono::steady_clock::now() + wait;
            while (!node::stopRequested()) {
              if (e.pairs_writer.readers() >= wait_subscribers &&
                  e.obstacle_reader.matched() >= wait_sources)
                return true;
              if (std::chrono::steady_clock::now() >= until) {
                spdlog::warn(
                    "matched so far: {} of {} contact_pairs reader(s), {} of {} obstacle "
                    "source(s)",
                    e.pairs_writer.readers(), wait_subscribers, e.obstacle_reader.matched(),
                    wait_sources);
                return false;
              }
              std::this_thread::sleep_for(std::chrono::milliseconds(10));
            }
            return true;  // a stop request: the loop below ends at once
          },
          std::chrono::hours(24 * 365));
      if (endpoints.recreations() > 0)
        spdlog::warn("{} matched after {} participant recreation(s)", awaited,
                     endpoints.recreations());
      if (!ready_file.empty() && !node::stopRequested()) {
        std::string text;
        if (wait_subscribers > 0)
          text += "contact_pairs readers " + std::to_string(wait_subscribers) + '\n';
        if (wait_sources > 0) text += "obstacle sources " + std::to_string(wait_sources) + '\n';
        node::writeReadyFile(ready_file, text);
        spdlog::info("ready: {} matched ({})", awaited, ready_file);
      }
    }
    ServerEndpoints& e = endpoints.get();
    tauguard::dds::Participant& participant = e.participant;
    auto& robot_reader = e.robot_reader;
    auto& pairs_writer = e.pairs_writer;
    node::LatencyReporter& reporter = e.reporter;
    auto& obstacle_reader = e.obstacle_reader;
    msg::RobotDescription bridge_description;
    latency::StageLatencies stages;
    const int st_query = stages.addStage("query");
    // Time from the bridge's stamp to this take (CLOCK_MONOTONIC: meaningful on one host only).
    const int st_state_age = stages.addStage("state_age");
    node::ReportCounters counters;

    msg::ObstacleSet obstacle_msg;
    msg::ContactPairs out;
    Eigen::VectorXd q(model.nv);
    std::uint64_t last_seq = 0, last_session = 0, repeated = 0;
    bool have_last = false;
    // One state: validated (NaN/Inf/wrong size/implausible: dropped and counted, never forwarded),
    // its distances computed and published. Runs in Fast DDS's receive thread (one wake-up on the
    // hop): the reader hands over each sample of the bridge's writer as it arrives, and only
    // those (the others are dropped there and counted, services/dds/writer_pin.hpp).
    // Finite, the right size, and plausible (joint limits, velocity limits): services/node.
    model::StatePlausibility plausibility(model);
    auto answer = [&](const msg::JointState& state) {
      ++counters.samples_received;
      if (!node::plausibleJointState(state, model.nv, plausibility)) {
        ++counters.samples_invalid;
        return;
      }
      stages.record(st_state_age, node::monotonicNs() - state.header().stamp_ns());
      if (have_last && state.header().bridge_id() == last_session &&
          state.header().seq() == last_seq) {
        // The bridge offered this state again (lockstep, every 50 ms while its answer is late
        // or lost): the same report again. Computed anew it could hold other obstacle sets (the
        // sources move on in wall time), and a state's report is one: the controller's
        // pipelined form uses it for the next state, the lockstep tests compare against it.
        ++repeated;
        pairs_writer.write(out);
        return;
      }
      for (int k = 0; k < model.nv; ++k) q[k] = state.q()[static_cast<std::size_t>(k)];
      if (have_last && state.header().seq() > last_seq + 1)
        counters.samples_lost += state.header().seq() - last_seq - 1;
      last_seq = state.header().seq();
      last_session = state.header().bridge_id();
      have_last = true;

      const std::int64_t t0 = node::monotonicNs();
      const collision::DistanceReport& report = collision::computeDistances(model, cm, data, q);
      out.header(state.header());
      out.n(static_cast<std::uint32_t>(report.num_pairs));
      for (int p = 0; p < report.num_pairs; ++p) {
        const ContactPair& c = report.pairs[static_cast<std::size_t>(p)];
        msg::ContactPair& m = out.pairs()[static_cast<std::size_t>(p)];
        m.link_a(static_cast<std::int16_t>(c.link_a));
        m.link_b(static_cast<std::int16_t>(c.link_b));
        m.volume_a(static_cast<std::int16_t>(c.volume_a));
        m.volume_b(static_cast<std::int16_t>(c.volume_b));
        for (int i = 0; i < 3; ++i) {
          m.point_a()[static_cast<std::size_t>(i)] = c.point_a[i];
          m.point_b()[static_cast<std::size_t>(i)] = c.point_b[i];
          m.point_a_link()[static_cast<std::size_t>(i)] = c.point_a_link[i];
          m.point_b_link()[static_cast<std::size_t>(i)] = c.point_b_link[i];
          m.normal()[static_cast<std::size_t>(i)] = c.normal[i];
        }
        m.distance(c.distance);
      }
      out.overflow(static_cast<std::uint32_t>(report.overflow));
      out.checked_pairs(static_cast<std::uint32_t>(cm.pairs.size()));
      out.reporting_distance(report.reporting_distance);
      out.cutoff_distance(report.cutoff_distance);
      out.robot_id(identity.robot.id);
      // The environment class: sets taken and expired on this clock, then the pairs.
      const std::int64_t now = node::monotonicNs();
      while (obstacle_reader.take(obstacle_msg)) {
        node::obstacleSetFromMsg(obstacle_msg, incoming);
        world.update(incoming, now);
      }
      world.expire(now);
      const collision::EnvironmentReport& env =
          collision::computeEnvironmentDistances(cm, data, world, env_data);
      std::array<int, collision::kMaxEnvironmentPairsInReport> table{};
      int n_table = 0;
      for (int p = 0; p < env.num_pairs; ++p) {
        const int o = env.obstacle[static_cast<std::size_t>(p)];
        int k = 0;
        while (k < n_table && table[static_cast<std::size_t>(k)] != o) ++k;
        if (k == n_table) {
          table[static_cast<std::size_t>(n_table++)] = o;
          const collision::PlacedObstacle& po = world.placed(o);
          msg::ReportedObstacle& r = out.obstacles()[static_cast<std::size_t>(k)];
          const collision::ObstacleSet* set = world.sourceSet(po.source);
          r.source_id(set->source_id);
          std::memcpy(r.source().data(), set->source.data(), r.source().size());
          node::obstacleToMsg(po.obstacle, r.primitive());
        }
        node::environmentPairToMsg(env.pairs[static_cast<std::size_t>(p)], k,
                                   out.environment()[static_cast<std::size_t>(p)]);
      }
      out.n_environment(static_cast<std::uint32_t>(env.num_pairs));
      out.environment_overflow(static_cast<std::uint32_t>(env.overflow));
      out.environment_cutoff_distance(env.cutoff_distance);
      out.n_obstacles(static_cast<std::uint32_t>(n_table));
      out.obstacle_sources(static_cast<std::uint32_t>(world.sources()));
      out.expired_sets(world.expired());
      std::memcpy(out.expired_source().data(), world.lastExpired(), out.expired_source().size());
      const std::int64_t dt = node::monotonicNs() - t0;
      out.compute_ns(dt);
      pairs_writer.write(out);
      stages.record(st_query, dt);
      ++counters.cycles;
    };
    std::mutex report_mutex;  // the stages and counters: the receive thread and the 1 Hz report
    // Declared last: destroyed first, so no callback runs once the writer and stages are gone.
    // The bridge's states in the deferred partition: written once the loop's round trip is done,
    // so that this reader costs the controller's state no send (docs/dds.md "The collision
    // server's states"); the report of state k is then used for state k + 1.
    tauguard::dds::Reader<msg::JointState, msg::JointStatePubSubType> state_reader(
        participant, "joint_state", "", tauguard::dds::controlStreamPin(options.dds, "joint_state"),
        tauguard::dds::Delivery::Callback,
        [&](const msg::JointState& state) {
          std::lock_guard<std::mutex> lock(report_mutex);
          answer(state);
        },
        tauguard::dds::Partition::Deferred);
    reporter.watch([&] { return state_reader.pinStatus(); });
    while (!node::stopRequested()) {
      while (robot_reader.take(bridge_description)) {
        const std::string mismatch = node::robotMismatch(
            "the bridge's robot",
            node::robotIdentity(bridge_description.name(), bridge_description.joint_names(),
                                bridge_description.link_names(), bridge_description.robot_id()),
            "the collision model's robot (" + identity.source + ")", identity.robot);
        if (!mismatch.empty()) {
          spdlog::error("refusing to run: {}", mismatch);
          std::this_thread::sleep_for(
              std::chrono::seconds(1));  // the description reaches the monitor before the exit
          return 1;
        }
        spdlog::info("the bridge's robot '{}' matches the collision model's",
                     bridge_description.name());
      }
      robot_reader.waitForData(std::chrono::milliseconds(100));
      std::lock_guard<std::mutex> lock(report_mutex);
      counters.deadline_missed_requested = state_reader.deadlineMissed();
      counters.deadline_missed_offered = pairs_writer.deadlineMissed();
      counters.observer_copies_dropped = pairs_writer.copy().dropped();
      reporter.maybePublish(node::monotonicNs(), stages, counters);
      if (world.expired() != expired_logged) {
        spdlog::warn("obstacle set of '{}' expired (no newer set within its lifetime); {} so far",
                     world.lastExpired(), world.expired());
        expired_logged = world.expired();
      }
      if (world.refused() != refused_logged) {
        spdlog::warn("obstacle sets refused: {} ({})", world.refused(),
                     collision::obstacleFaultName(world.lastFault()));
        refused_logged = world.refused();
      }
    }
    std::lock_guard<std::mutex> lock(report_mutex);  // the receive thread may still answer
    spdlog::info(
        "stopped after {} queries{}; invalid states {} (of them {} outside the joint limits, {} "
        "faster than the velocity limits); states offered again, answered with their report {}",
        counters.cycles, have_last ? fmt::format(" (the last of state {})", last_seq) : "",
        counters.samples_invalid, plausibility.outsideLimits(), plausibility.tooFast(), repeated);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "collision_server: " << e.what() << "\n";
    return 1;
  }
}
