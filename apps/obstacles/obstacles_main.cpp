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
#include <thread>

#include "apps/obstacles/obstacle_scene.hpp"
#include "idl/tauguard_msgsPubSubTypes.h"
#include "services/common/cli_args.hpp"
#include "services/config/config_reader.hpp"
#include "services/node/node_runtime.hpp"
#include "services/node/obstacle_messages.hpp"

using namespace tauguard;

int main(int argc, char** argv) {
  constexpr const char* kUsage =
      "usage: tauguard obstacles --scene FILE [--duration S] [--sim-clock PERIOD] [--log-level L] "
      "[DDS options]\n";
  std::string scene_file, log_level;
  double duration = 0.0, sim_period = 0.0;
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
                     "  --log-level L  trace, debug, info, warn, error\n"
                     "Under DDS Security the identity is obstacle_source (publishes `obstacles`; "
                     "reads joint_state for\n"
                     "--sim-clock).\n\n"
                  << node::processOptionsHelp();
        return 0;
      } else if (a == "--scene")
        scene_file = args.value();
      else if (a == "--duration")
        duration = std::stod(args.value());
      else if (a == "--sim-clock") {
        sim_period = std::stod(args.value());
        if (!(sim_period > 0.0 && std::isfinite(sim_period)))
          throw std::invalid_argument("--sim-clock must be a period > 0 [s]");
      } else if (a == "--log-level")
        log_level = args.value();
      else
        args.unknown();
    }
    if (scene_file.empty()) throw std::invalid_argument("--scene FILE is required");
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
    tauguard::dds::Participant participant(options.dds, "obstacle_source");
    tauguard::dds::Writer<msg::ObstacleSet, msg::ObstacleSetPubSubType> writer(participant,
                                                                               "obstacles");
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
      // The simulation's clock: the bridge's joint_state (its legitimate writer only).
      tauguard::dds::Reader<msg::JointState, msg::JointStatePubSubType> states(
          participant, "joint_state", "",
          tauguard::dds::controlStreamPin(options.dds, "joint_state"));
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
