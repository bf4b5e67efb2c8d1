#include "apps/cli/validate_command.hpp"

#include <tinyxml2.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <optional>
#include <set>
#include <sstream>

#include "services/collision/collision_model.hpp"
#include "controller/parameters.hpp"
#include "controller/scene.hpp"
#include "apps/obstacles/obstacle_scene.hpp"
#include "robot_bridge/bridge_core.hpp"
#include "services/common/cli_args.hpp"
#include "services/config/config_reader.hpp"
#include "services/model/urdf_loader.hpp"

namespace tauguard::cli {
namespace fs = std::filesystem;
namespace {

constexpr const char* kUsage =
    "usage: tauguard validate FILE... [--json]\n"
    "\n"
    "Checks tauguard's files offline, each with the loader its process uses, and across files:\n"
    "  *.urdf              the robot model\n"
    "  *.srdf              <disable_collisions>: links exist in the robot\n"
    "  collision YAML      (top-level `volumes:`) strict format, its robot:/srdf:/meshes resolve;\n"
    "                      its robot is the given URDF's (name, joints, links)\n"
    "  controller YAML     (`collision:`, `transition:`, ...) strict format; its task link "
    "exists;\n"
    "                      its reach max(d0, z2) is within the collision model's reporting "
    "distance\n"
    "  bridge YAML         (`bridge:`) strict format; every joint has an effort limit\n"
    "  scene YAML          (`task:` or `waypoints:`) strict format; q0 has one value per joint, "
    "inside the\n"
    "                      limits; its task link exists; its controller file is checked too, and "
    "the\n"
    "                      files of the robot it names (`robot:` URDF, collision YAML, bridge "
    "YAML)\n"
    "                      and the obstacle scene it names (`obstacles:`)\n"
    "  obstacle scene YAML (top-level `obstacles:`, docs/obstacles.md) strict format\n"
    "Every problem is listed as FILE:LINE: reason. Exit 0 when there is none, 1 otherwise.\n"
    "  --help   this text\n";

struct Context {
  Validation v;
  std::vector<std::string> seen;
  // The robot every file is checked against: the URDF given, else the collision YAML's.
  std::optional<model::Model> model;
  std::string model_file;
  std::optional<collision::CollisionModel> collision;
  std::string collision_file;
  struct Controller {
    std::string file;
    controller::Config config;
  };
  std::vector<Controller> controllers;
  struct SceneFile {
    std::string file;
  };
  std::vector<std::string> scenes, bridges, srdfs;

  void problem(const std::string& file, int line, const std::string& reason) {
    v.problems.push_back({file, line, reason});
  }
  void problem(const ConfigError& e) {
    problem(e.file(), e.line(), (e.field().empty() ? "" : e.field() + ": ") + e.reason());
  }
};

/// Line of a nested key in a YAML file (0 if absent or unreadable).
int yamlLine(const std::string& path, const std::vector<std::string>& keys, int index = -1) {
  try {
    const ConfigFile f = ConfigFile::load(path);
    ConfigValue v = f.root();
    for (const std::string& k : keys) {
      if (!v.isMap()) return 0;
      ConfigMap m = v.map();
      const std::optional<ConfigValue> next = m.find(k);
      if (!next) return 0;
      v = *next;
    }
    if (index >= 0 && v.isList() && static_cast<std::size_t>(index) < v.list().size())
      return v.list()[static_cast<std::size_t>(index)].line();
    return v.line();
  } catch (const std::exception&) {
    return 0;
  }
}

/// What a YAML file is, by its top-level keys.
std::string yamlKind(const std::string& path) {
  const ConfigFile f = ConfigFile::load(path);
  const ConfigValue root = f.root();
  if (!root.isMap()) return "";
  const YAML::Node& n = root.node();
  if (n["volumes"]) return "collision";
  if (n["bridge"]) return "bridge";
  if (n["waypoints"] || n["task"]) return "scene";
  if (n["collision"] || n["transition"] || n["cartesian"] || n["joint_limits"]) return "controller";
  if (n["obstacles"]) return "obstacle scene";
  return "";
}

std::string kindOf(const std::string& path, std::string& why) {
  const std::string ext = fs::path(path).extension().string();
  if (ext == ".urdf") return "urdf";
  if (ext == ".srdf") return "srdf";
  if (ext == ".yaml" || ext == ".yml") {
    const std::string k = yamlKind(path);
    if (k.empty())
      why =
          "a YAML file tauguard does not know (no top-level volumes, bridge, waypoints, "
          "collision/transition/cartesian, obstacles)";
    return k;
  }
  why = "unknown file type (expected .urdf, .srdf or .yaml)";
  return "";
}

void loadUrdf(Context& c, const std::string& path) {
  try {
    model::Model m = model::loadUrdfFile(path);
    if (c.model && c.model_file != path) {
      c.problem(path, 0, "a second URDF: check one robot at a time (first: " + c.model_file + ")");
      return;
    }
    c.model = std::move(m);
    c.model_file = path;
  } catch (const ConfigError& e) {
    c.problem(e);
  } catch (const std::exception& e) {
    c.problem(path, 0, e.what());
  }
}

/// The robot of a collision YAML against the URDF given: same name, joints and links in order.
void compareRobots(Context& c, const model::Model& given, const model::Model& named,
                   const std::string& yaml) {
  const int line = yamlLine(yaml, {"robot"});
  if (given.name != named.name)
    c.problem(yaml, line,
              "robot: names robot '" + named.name + "' (" + named.source +
                  "), the URDF given is '" + given.name + "' (" + given.source + ")");
  if (given.jointNames() != named.jointNames())
    c.problem(yaml, line,
              "robot: its " + std::to_string(named.nv) + " joints differ from the " +
                  std::to_string(given.nv) + " joints of " + given.source);
  std::vector<std::string> a, b;
  for (const auto& l : given.links) a.push_back(l.name);
  for (const auto& l : named.links) b.push_back(l.name);
  if (a != b) c.problem(yaml, line, "robot: its links differ from the links of " + given.source);
}

void checkCollision(Context& c, const std::string& path) {
  try {
    collision::RobotSetup setup = collision::loadRobot(path);
    if (c.model)
      compareRobots(c, *c.model, setup.model, path);
    else
      c.model = setup.model, c.model_file = setup.urdf_path;
    c.collision = std::move(setup.collision);
    c.collision_file = path;
  } catch (const ConfigError& e) {
    c.problem(e);
  } catch (const std::exception& e) {
    c.problem(path, 0, e.what());
  }
}

void checkSrdf(Context& c, const std::string& path) {
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(path.c_str()) != tinyxml2::XML_SUCCESS) {
    c.problem(path, doc.ErrorLineNum(),
              std::string("not XML: ") + (doc.ErrorStr() ? doc.ErrorStr() : ""));
    return;
  }
  const tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
  if (robot == nullptr) {
    c.problem(path, 0, "no <robot> element");
    return;
  }
  if (!c.model) {
    c.problem(path, 0, "cannot check its links: give the URDF or the collision YAML too");
    return;
  }
  const char* name = robot->Attribute("name");
  if (name != nullptr && c.model->name != name)
    c.problem(path, robot->GetLineNum(),
              std::string("robot name '") + name + "' is not the URDF's '" + c.model->name + "'");
  for (const tinyxml2::XMLElement* e = robot->FirstChildElement("disable_collisions"); e;
       e = e->NextSiblingElement("disable_collisions")) {
    for (const char* attr : {"link1", "link2"}) {
      const char* l = e->Attribute(attr);
      if (l == nullptr)
        c.problem(path, e->GetLineNum(), std::string("disable_collisions: no ") + attr);
      else if (c.model->linkIndex(l) < 0)
        c.problem(path, e->GetLineNum(),
                  std::string("disable_collisions ") + attr + ": no link '" + l + "' in " +
                      c.model->source);
    }
  }
}

void checkController(Context& c, const std::string& path) {
  try {
    c.controllers.push_back({path, controller::loadConfigFile(path)});
  } catch (const ConfigError& e) {
    c.problem(e);
  }
}

void checkBridge(Context& c, const std::string& path) {
  try {
    bridge::loadBridgeConfig(path);
    c.bridges.push_back(path);
  } catch (const ConfigError& e) {
    c.problem(e);
  }
}

/// Cross-checks once every file is read.
void crossCheck(Context& c) {
  for (const Context::Controller& k : c.controllers) {
    const controller::Config& cfg = k.config;
    if (c.model && cfg.cartesian.enabled && c.model->linkIndex(cfg.cartesian.link) < 0)
      c.problem(k.file, yamlLine(k.file, {"cartesian", "link"}),
                "cartesian.link: no link '" + cfg.cartesian.link + "' in " + c.model->source);
    if (c.model)
      for (const auto& [a, b] : cfg.projected_links)
        for (const std::string& l : {a, b})
          if (c.model->linkIndex(l) < 0)
            c.problem(k.file, yamlLine(k.file, {"collision", "project"}),
                      "collision.project: no link '" + l + "' in " + c.model->source);
    if (c.collision) {
      const double reach = std::max(cfg.potential.d0, cfg.shaping.z2);
      const double reporting = c.collision->options.reportingDistance();
      if (reach > reporting + 1e-12) {
        std::ostringstream s;
        s << "reach max(d0, z2) = " << reach << " m exceeds the reporting distance " << reporting
          << " m of " << c.collision_file << " (the controller would refuse to run)";
        c.problem(k.file,
                  yamlLine(k.file, {cfg.potential.d0 >= cfg.shaping.z2 ? "collision" : "transition",
                                    cfg.potential.d0 >= cfg.shaping.z2 ? "d0" : "z2"}),
                  s.str());
      }
    }
  }
  if (c.model) {
    for (const std::string& b : c.bridges)
      for (const model::JointInfo& j : c.model->joints)
        if (!(j.effort_limit > 0))
          c.problem(b, 0,
                    "joint '" + j.name + "' of " + c.model->source +
                        " has no effort limit: the bridge saturates every torque to it");
  }
}

void checkScene(Context& c, const std::string& path) {
  if (!c.model) {
    c.problem(path, 0, "cannot check q0: give the URDF or the collision YAML too");
    return;
  }
  try {
    const controller::Scene s = controller::loadScene(path, c.model->nv);
    controller::checkSceneLinks(s, *c.model);
    for (std::size_t k = 0; k < s.q0.size(); ++k) {
      const model::JointInfo& j = c.model->joints[k];
      if (s.q0[k] < j.lower || s.q0[k] > j.upper) {
        std::ostringstream m;
        m << "q0[" << k << "] = " << s.q0[k] << " is outside the limits [" << j.lower << ", "
          << j.upper << "] of joint '" << j.name << "'";
        c.problem(path, yamlLine(path, {"q0"}, static_cast<int>(k)), m.str());
      }
    }
    // The obstacle scene it names (`obstacles:`): its own format, errors naming its file.
    if (!s.obstacles.empty() &&
        std::find(c.seen.begin(), c.seen.end(), s.obstacles) == c.seen.end()) {
      c.seen.push_back(s.obstacles);
      c.v.files.push_back({s.obstacles, "obstacle scene"});
      try {
        (void)obstacles::loadObstacleScene(s.obstacles);
      } catch (const ConfigError& e) {
        c.problem(e);
      }
    }
    if (!s.controller_config.empty() &&
        std::find(c.seen.begin(), c.seen.end(), s.controller_config) == c.seen.end()) {
      c.seen.push_back(s.controller_config);
      c.v.files.push_back({s.controller_config, "controller"});
      checkController(c, s.controller_config);
    }
  } catch (const ConfigError& e) {
    c.problem(e);
  }
}

}  // namespace

Validation validateFiles(const std::vector<std::string>& paths) {
  Context c;
  std::vector<std::pair<std::string, std::string>> typed;
  for (const std::string& p : paths) {
    std::error_code ec;
    if (!fs::is_regular_file(p, ec)) {
      c.problem(p, 0, "no such file");
      continue;
    }
    std::string why, kind;
    try {
      kind = kindOf(p, why);
    } catch (const ConfigError& e) {
      c.problem(e);
      continue;
    }
    if (kind.empty()) {
      c.problem(p, 0, why);
      continue;
    }
    typed.emplace_back(p, kind);
    c.seen.push_back(fs::absolute(p).lexically_normal().string());
    c.v.files.push_back({p, kind});
  }
  // The files of the robot a scene names are checked with it, unless files of that kind are
  // given (then the scene is checked against those).
  std::set<std::string> given_kinds;
  for (const auto& [p, k] : typed) given_kinds.insert(k);
  for (std::size_t i = 0; i < typed.size(); ++i) {
    if (typed[i].second != "scene") continue;
    try {
      const controller::SceneRobot r = controller::loadSceneRobot(typed[i].first);
      const std::pair<std::string, const char*> files[] = {
          {r.urdf, "urdf"},
          {fs::path(r.collision).extension() == ".urdf" ? "" : r.collision, "collision"},
          {r.bridge, "bridge"}};
      for (const auto& [f, kind] : files) {
        if (f.empty() || given_kinds.count(kind)) continue;
        const std::string abs = fs::absolute(f).lexically_normal().string();
        if (std::find(c.seen.begin(), c.seen.end(), abs) != c.seen.end()) continue;
        c.seen.push_back(abs);
        typed.emplace_back(f, kind);
        c.v.files.push_back({f, kind});
      }
    } catch (const ConfigError&) {
      // checkScene reports it (loadScene reads `robot:` the same way)
    }
  }
  // The robot first (URDF, then collision YAML), then what is checked against it.
  for (const auto& [p, k] : typed)
    if (k == "urdf") loadUrdf(c, p);
  for (const auto& [p, k] : typed)
    if (k == "collision") checkCollision(c, p);
  for (const auto& [p, k] : typed) {
    if (k == "srdf")
      checkSrdf(c, p);
    else if (k == "controller")
      checkController(c, p);
    else if (k == "bridge")
      checkBridge(c, p);
    else if (k == "scene")
      checkScene(c, p);
    else if (k == "obstacle scene") {
      try {
        (void)obstacles::loadObstacleScene(p);
      } catch (const ConfigError& e) {
        c.problem(e);
      }
    }
  }
  crossCheck(c);
  return c.v;
}

int validateMain(int argc, char** argv) {
  std::vector<std::string> paths;
  try {
    ArgReader args(argc, argv);
    while (args.next()) {
      if (args.isHelp()) {
        std::cout << kUsage;
        return 0;
      }
      if (!args.arg().empty() && args.arg()[0] == '-') args.unknown();
      paths.push_back(args.arg());
    }
    if (paths.empty()) throw UsageError("no file given");
  } catch (const UsageError& e) {
    std::cerr << "tauguard validate: " << e.what() << "\n" << kUsage;
    return 2;
  }
  const Validation v = validateFiles(paths);
  for (const CheckedFile& f : v.files) std::cout << "checked " << f.path << " (" << f.kind << ")\n";
  for (const Problem& p : v.problems)
    std::cout << p.file << (p.line > 0 ? ":" + std::to_string(p.line) : std::string()) << ": "
              << p.reason << "\n";
  std::cout << (v.problems.empty() ? "no problem"
                                   : std::to_string(v.problems.size()) + " problem(s)")
            << " in " << v.files.size() << " file(s)\n";
  return v.problems.empty() ? 0 : 1;
}

}  // namespace tauguard::cli
