// Every YAML configuration file under config/ and tests/ loads with the loader of its kind
// (the strict reader of services/config), and the files that exist to be rejected are rejected.
// A new YAML file whose kind this test cannot tell is a failure: add its loader here.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "services/collision/collision_model.hpp"
#include "controller/parameters.hpp"
#include "controller/scene.hpp"
#include "apps/obstacles/obstacle_scene.hpp"
#include "robot_bridge/bridge_core.hpp"
#include "services/config/config_reader.hpp"

namespace {

namespace fs = std::filesystem;
const fs::path kSource = TAUGUARD_SOURCE_DIR;

/// Files that are meant to fail, with the field their error must name.
const std::map<std::string, std::string> kRejected = {
    {"tests/services/collision/data/bad_link.collision.yaml", "volumes[1].link"},
    // The obstacle demo's refusals (tests/apps/cli/test_obstacle_demo.cpp): a bad obstacle
    // file, a scene naming it (its error is the obstacle file's), a scene naming a missing one.
    {"tests/apps/cli/data/bad.obstacles.yaml", "obstacles[0].waypoints.speed"},
    {"tests/apps/cli/data/obstacle_bad.yaml", "obstacles[0].waypoints.speed"},
    {"tests/apps/cli/data/obstacle_missing.yaml", "obstacles"},
};

std::vector<fs::path> yamlFiles() {
  std::vector<fs::path> files;
  for (const char* top : {"config", "tests"}) {
    for (const auto& e : fs::recursive_directory_iterator(kSource / top)) {
      const std::string ext = e.path().extension().string();
      if (e.is_regular_file() && (ext == ".yaml" || ext == ".yml")) files.push_back(e.path());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

/// The kind of a configuration file, from its top-level keys.
std::string kindOf(const fs::path& path) {
  tauguard::ConfigMap top = tauguard::ConfigFile::load(path.string()).root().map();
  if (top.has("bridge")) return "bridge";
  if (top.has("volumes")) return "collision model";
  if (top.has("waypoints") || top.has("task")) return "scene";
  if (top.has("collision") && top.has("transition")) return "controller";
  if (top.has("obstacles")) return "obstacle scene";
  return "";
}

/// Whether a collision model names a URDF of ../shared/robots (third-party robots beside the
/// checkout) that is not there.
bool thirdPartyRobotMissing(const fs::path& path) {
  tauguard::ConfigMap top = tauguard::ConfigFile::load(path.string()).root().map();
  if (!top.has("robot")) return false;
  const tauguard::ConfigValue v = top.require("robot");
  if (v.isMap()) {  // a scene's robot: its collision model's or URDF's robot
    tauguard::ConfigMap m = v.map();
    for (const char* key : {"collision", "urdf"})
      if (m.has(key)) {
        const fs::path file = path.parent_path() / m.require(key).text();
        if (key == std::string("urdf") || !fs::exists(file))
          return file.string().find("shared/robots/") != std::string::npos && !fs::exists(file);
        return thirdPartyRobotMissing(file);
      }
    return false;
  }
  const std::string robot = v.text();
  return robot.find("shared/robots/") != std::string::npos &&
         !fs::exists(path.parent_path() / robot);
}

/// Loads \p path with the loader of \p kind. A scene is read against the robot it names
/// (`robot:`), a scene without one against justin19 (19 joints).
void load(const std::string& kind, const fs::path& path) {
  const std::string p = path.string();
  if (kind == "bridge") {
    tauguard::bridge::loadBridgeConfig(p);
  } else if (kind == "collision model") {
    tauguard::collision::loadRobot(p);
  } else if (kind == "obstacle scene") {
    tauguard::obstacles::loadObstacleScene(p);
  } else if (kind == "scene") {
    const tauguard::controller::SceneRobot r = tauguard::controller::loadSceneRobot(p);
    const tauguard::collision::RobotSetup robot =
        tauguard::collision::loadRobot(r.named() ? r.collision : std::string("justin19"));
    const tauguard::controller::Scene s = tauguard::controller::loadScene(p, robot.model.nv);
    tauguard::controller::checkSceneLinks(s, robot.model);
    if (!s.controller_config.empty()) tauguard::controller::loadConfigFile(s.controller_config);
    if (!s.obstacles.empty()) tauguard::obstacles::loadObstacleScene(s.obstacles);
  } else {
    tauguard::controller::loadConfigFile(p);
  }
}

}  // namespace

TEST(ConfigFiles, EveryYamlFileLoadsWithItsLoader) {
  std::map<std::string, int> loaded;
  int rejected = 0, rejected_skipped = 0;  // meant to be rejected; skipped (robot not present)
  for (const fs::path& path : yamlFiles()) {
    const std::string rel = fs::relative(path, kSource).string();
    SCOPED_TRACE(rel);
    std::string kind;
    try {
      kind = kindOf(path);
    } catch (const tauguard::ConfigError& e) {
      ADD_FAILURE() << e.what();
      continue;
    }
    if (kind.empty()) {
      ADD_FAILURE() << rel
                    << ": not a bridge config, collision model, scene, obstacle scene or "
                       "controller file (add its "
                       "loader here)";
      continue;
    }
    if ((kind == "collision model" || kind == "scene") && thirdPartyRobotMissing(path)) {
      rejected_skipped += kRejected.count(rel) ? 1 : 0;
      std::printf("%s: skipped, its robot is a third-party one of ../shared/robots, not present\n",
                  rel.c_str());
      continue;
    }
    const auto reject = kRejected.find(rel);
    try {
      load(kind, path);
      if (reject != kRejected.end()) {
        ADD_FAILURE() << rel << " is meant to be rejected (" << reject->second << ")";
      } else {
        ++loaded[kind];
      }
    } catch (const tauguard::ConfigError& e) {
      if (reject == kRejected.end()) {
        ADD_FAILURE() << kind << ": " << e.what();
      } else {
        EXPECT_EQ(e.field(), reject->second) << e.what();
        EXPECT_GT(e.line(), 0) << e.what();
        ++rejected;
      }
    } catch (const std::exception& e) {
      ADD_FAILURE() << kind << ": not a ConfigError: " << e.what();
    }
  }
  for (const auto& [kind, n] : loaded) std::printf("%-16s %d files loaded\n", kind.c_str(), n);
  // Not vacuous: the repository has files of every kind.
  EXPECT_GE(loaded["bridge"], 3);
  EXPECT_GE(loaded["collision model"], 3);
  EXPECT_GE(loaded["scene"], 5);
  EXPECT_GE(loaded["controller"], 5);
  EXPECT_GE(loaded["obstacle scene"], 1);
  EXPECT_EQ(rejected + rejected_skipped, static_cast<int>(kRejected.size()));
}
