// tauguard_obstacles (`tauguard obstacles --scene FILE`): a scripted obstacle source (issue 14
// §4, docs/obstacles.md). Publishes the scene's complete set on `obstacles` at its rate, with
// the poses and velocities of its static, waypoint and pendulum obstacles at the time since
// start (absolute deadlines on the monotonic clock). The rules are the pure scene library
// (apps/obstacles/obstacle_scene.hpp); this file wires it to DDS.
#include <chrono>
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
      "usage: tauguard obstacles --scene FILE [--duration S] [--log-level L] [DDS options]\n";
  std::string scene_file, log_level;
  double duration = 0.0;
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
                     "  --log-level L  trace, debug, info, warn, error\n"
                     "Under DDS Security the identity is obstacle_source (publishes `obstacles` "
                     "only).\n\n"
                  << node::processOptionsHelp();
        return 0;
      } else if (a == "--scene")
        scene_file = args.value();
      else if (a == "--duration")
        duration = std::stod(args.value());
      else if (a == "--log-level")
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
    const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / scene.rate_hz));
    const auto start = std::chrono::steady_clock::now();
    auto next = start;
    std::uint64_t seq = 0;
    while (!node::stopRequested()) {
      const double t = std::chrono::duration<double>(next - start).count();
      if (duration > 0.0 && t > duration) break;
      obstacles::sceneSetAt(scene, t, set);
      set.seq = seq++;
      set.stamp_ns = node::monotonicNs();
      node::obstacleSetToMsg(set, out);
      writer.write(out);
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
