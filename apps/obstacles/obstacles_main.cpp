// tauguard_obstacles (`tauguard obstacles --scene FILE`): a scripted obstacle source (issue 14
// §4, docs/obstacles.md). Publishes the scene's complete set on `obstacles` at its rate, with
// the poses and velocities of its static, waypoint and pendulum obstacles at the time since
// start (absolute deadlines on the monotonic clock), or, with --sim-clock, at the simulated
// robot's time (seq x period of the newest joint_state). The rules are the pure scene library
// (apps/obstacles/obstacle_scene.hpp); this file wires it to DDS.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <memory>
#include <thread>

#include "apps/obstacles/obstacle_scene.hpp"
#include "idl/tauguard_msgsPubSubTypes.h"
#include "services/common/cli_args.hpp"
#include "services/config/config_reader.hpp"
#include "services/dds/stall_recovery.hpp"
#include "services/node/node_runtime.hpp"
#include "services/node/obstacle_messages.hpp"

using namespace tauguard;

namespace {

/// The source's participant and its endpoints (recreated together when its readers do not match:
/// --wait-readers).
struct SourceEndpoints {
  SourceEndpoints(const tauguard::dds::DdsOptions& o, bool sim_clock)
      : participant(o, "obstacle_source"), writer(participant, "obstacles") {
    if (sim_clock)  // the simulation's clock: the bridge's joint_state (its legitimate writer),
                    // in the deferred partition (off the loop's critical path: docs/dds.md)
      states = std::make_unique<tauguard::dds::Reader<msg::JointState, msg::JointStatePubSubType>>(
          participant, "joint_state", "", tauguard::dds::controlStreamPin(o, "joint_state"),
          tauguard::dds::Delivery::Mailbox, nullptr, tauguard::dds::Partition::Deferred);
  }
  tauguard::dds::Participant participant;
  tauguard::dds::Writer<msg::ObstacleSet, msg::ObstacleSetPubSubType> writer;
  std::unique_ptr<tauguard::dds::Reader<msg::JointState, msg::JointStatePubSubType>> states;
};

}  // namespace

int main(int argc, char** argv) {
  constexpr const char* kUsage =
      "usage: tauguard obstacles --scene FILE [--duration S] [--sim-clock PERIOD] [--wait-readers "
      "N]\n"
      "                          [--stall-bound S] [--ready-file FILE] [--log-level L] [DDS "
      "options]\n";
  std::string scene_file, log_level, ready_file;
  double duration = 0.0, sim_period = 0.0, stall_bound_s = 30.0;
  int wait_readers = 0;
  node::ProcessOptions options;
  try {
    options = node::processOptions(argc, argv);
    ArgReader args(argc, argv);
    while (args.next()) {
      const std::string& a = args.arg();
      if (args.isHelp()) {
        std::cout << kUsage
                  << "Publishes the scripted obstacles of a scene file on the `obstacles` topic "
                     "(one source; its\n"
                     "complete set at the scene's rate, with lifetime, poses and velocities). "
                     "Format: docs/obstacles.md.\n"
                     "  --scene FILE   obstacle scene (e.g. "
                     "config/scenes/obstacle.obstacles.yaml)\n"
                     "  --duration S   stop after S seconds (default: until SIGINT/SIGTERM)\n"
                     "  --sim-clock PERIOD  the scene's time is the simulated robot's: seq x "
                     "PERIOD [s] of the newest\n"
                     "                 joint_state (of its bridge, the one legitimate writer), a "
                     "set each 1 / rate_hz\n"
                     "                 of it; nothing before the first state. The obstacles then "
                     "move with the simulation\n"
                     "                 however fast it runs (tauguard demo uses it: a loaded "
                     "machine slows the\n"
                     "                 simulation, not the obstacles' motion relative to the "
                     "robot). --duration is then\n"
                     "                 scene time.\n"
                     "  --wait-readers N  before the first set, wait until N `obstacles` "
                     "readers matched; the\n"
                     "                 participant is made anew after each --stall-bound without "
                     "them (a stalled DDS\n"
                     "                 Security handshake, docs/security.md), never giving up\n"
                     "  --stall-bound S  that bound [s] (default 30)\n"
                     "  --ready-file FILE  once the N readers matched, write FILE (`obstacles "
                     "readers N`): a launcher\n"
                     "                 waits for it before the loop starts (tauguard demo); needs "
                     "--wait-readers\n"
                     "  --log-level L  trace, debug, info, warn, error\n"
                     "Under DDS Security the identity is obstacle_source (publishes `obstacles`; "
                     "reads joint_state for\n"
                     "--sim-clock).\n\n"
                  << node::processOptionsHelp();
        return 0;
      } else if (a == "--scene")
        scene_file = args.value();
      else if (a == "--duration")
        duration = args.number(0.0);
      else if (a == "--sim-clock") {
        sim_period = args.number();
        if (!(sim_period > 0.0 && std::isfinite(sim_period)))
          throw std::invalid_argument("--sim-clock must be a period > 0 [s]");
      } else if (a == "--wait-readers") {
        const long n = args.whole();
        if (n < 1 || n > 1000) throw std::invalid_argument("--wait-readers must be in [1, 1000]");
        wait_readers = static_cast<int>(n);
      } else if (a == "--stall-bound")
        stall_bound_s = args.seconds(3600.0);
      else if (a == "--ready-file")
        ready_file = args.value();
      else if (a == "--log-level")
        log_level = args.value();
      else
        args.unknown();
    }
    if (scene_file.empty()) throw std::invalid_argument("--scene FILE is required");
    if (!ready_file.empty() && wait_readers == 0)
      throw std::invalid_argument("--ready-file needs --wait-readers (the readers to wait for)");
    if (!(duration >= 0.0)) throw std::invalid_argument("--duration must be >= 0");
  } catch (const std::exception& e) {
    std::cerr << "obstacles: " << e.what() << "\n" << kUsage;
    return 2;
  }
  try {
    node::setupLogging("obstacles", log_level);
    node::installStopHandlers();
    const obstacles::ObstacleScene scene = obstacles::loadObstacleScene(scene_file);
    spdlog::info("{}: source '{}', {} obstacles, {:.0f} Hz, lifetime {:.3f} s", scene.file,
                 scene.source, scene.obstacles.size(), scene.rate_hz, scene.lifetime_s);
    if (options.dds.security_identity.empty()) options.dds.security_identity = "obstacle_source";
    // Recreated when the readers awaited by --wait-readers have not matched within the stall
    // bound (services/dds/stall_recovery.hpp): once, under load, the demo's collision server
    // never heard the source in a whole run.
    tauguard::dds::Recreatable<SourceEndpoints> endpoints(
        "obstacle_source participant",
        [&](int) { return std::make_unique<SourceEndpoints>(options.dds, sim_period > 0.0); },
        tauguard::dds::StallPolicy{std::chrono::milliseconds(std::lround(stall_bound_s * 1e3)),
                                   std::numeric_limits<int>::max()});
    if (wait_readers > 0) {
      spdlog::info("waiting for {} obstacles reader(s)", wait_readers);
      endpoints.waitMatched(
          std::to_string(wait_readers) + " obstacles reader(s)",
          [&](SourceEndpoints& e, std::chrono::milliseconds wait) {
            const auto until = std::chrono::steady_clock::now() + wait;
            while (!node::stopRequested()) {
              if (e.writer.waitForMatched(wait_readers, std::chrono::milliseconds(200)))
                return true;
              if (std::chrono::steady_clock::now() >= until) return false;
            }
            return true;  // a stop request: the loops below end at once
          },
          std::chrono::hours(24 * 365));
      if (endpoints.recreations() > 0)
        spdlog::warn("obstacles readers matched after {} participant recreation(s)",
                     endpoints.recreations());
      if (!ready_file.empty() && !node::stopRequested()) {
        node::writeReadyFile(ready_file,
                             "obstacles readers " + std::to_string(wait_readers) + '\n');
        spdlog::info("ready: {} obstacles reader(s) matched ({})", wait_readers, ready_file);
      }
    }
    SourceEndpoints& endpoints_now = endpoints.get();
    auto& writer = endpoints_now.writer;
    collision::ObstacleSet set;
    msg::ObstacleSet out;
    std::uint64_t seq = 0;
    auto publish = [&](double t) {
      obstacles::sceneSetAt(scene, t, set);
      set.seq = seq++;
      set.stamp_ns = node::monotonicNs();
      node::obstacleSetToMsg(set, out);
      writer.write(out);
    };
    if (sim_period > 0.0) {
      auto& states = *endpoints_now.states;
      msg::JointState js;
      const double set_period = 1.0 / scene.rate_hz;
      double next_t = 0.0;
      std::uint64_t session = 0;
      bool started = false;
      while (!node::stopRequested()) {
        states.waitForData(std::chrono::milliseconds(100));
        bool have = false;
        std::uint64_t newest = 0;
        while (states.take(js)) {
          if (!started || js.header().bridge_id() != session) {  // a (new) bridge session
            session = js.header().bridge_id();
            started = true;
            next_t = 0.0;
            newest = js.header().seq();
          }
          newest = std::max<std::uint64_t>(newest, js.header().seq());
          have = true;
        }
        if (!have) continue;
        const double t = static_cast<double>(newest) * sim_period;
        if (duration > 0.0 && t > duration) break;
        if (t + 1e-9 < next_t) continue;
        publish(t);
        next_t = (std::floor(t / set_period + 1e-9) + 1.0) * set_period;
      }
      spdlog::info("stopped after {} sets (simulation clock)", seq);
      return 0;
    }
    const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / scene.rate_hz));
    const auto start = std::chrono::steady_clock::now();
    auto next = start;
    while (!node::stopRequested()) {
      const double t = std::chrono::duration<double>(next - start).count();
      if (duration > 0.0 && t > duration) break;
      publish(t);
      next += period;
      std::this_thread::sleep_until(next);
    }
    spdlog::info("stopped after {} sets", seq);
    return 0;
  } catch (const ConfigError& e) {
    std::cerr << "obstacles: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "obstacles: " << e.what() << "\n";
    return 1;
  }
}
