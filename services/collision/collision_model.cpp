#include "services/collision/collision_model.hpp"

#include "services/config/config_reader.hpp"
#include "services/model/urdf_loader.hpp"

#include <tinyxml2.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

namespace tauguard::collision {
namespace fs = std::filesystem;

namespace {

[[noreturn]] void fail(const std::string& file, int line, const std::string& field,
                       const std::string& reason) {
  throw ConfigError(file, line, field, reason);
}

/// Where a value came from (YAML entry or XML element), for errors.
struct Where {
  std::string file;
  int line = 0;
  std::string field;
  explicit Where(const ConfigValue& v) : file(v.file()), line(v.line()), field(v.field()) {}
  Where(std::string f, int l, std::string fd) : file(std::move(f)), line(l), field(std::move(fd)) {}
  [[noreturn]] void fail(const std::string& reason) const {
    throw ConfigError(file, line, field, reason);
  }
};

model::Matrix3 rpyToMatrix(const Vec3& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Vec3::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Vec3::UnitX()))
      .toRotationMatrix();
}

// ---------------------------------------------------------------------------- STL meshes

/// Vertices and triangles of a binary or ASCII STL file, scaled.
void readStl(const std::string& path, const Vec3& scale, std::vector<Vec3>& vertices,
             std::vector<int>& faces, const Where& where) {
  std::ifstream in(path, std::ios::binary);
  if (!in) where.fail("cannot open mesh '" + path + "'");
  std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto add = [&](const Vec3& v) { vertices.push_back(v.cwiseProduct(scale)); };
  const bool ascii =
      content.compare(0, 5, "solid") == 0 && content.find("facet") != std::string::npos;
  if (ascii) {
    std::istringstream s(content);
    std::string tok;
    while (s >> tok) {
      if (tok == "vertex") {
        Vec3 v;
        s >> v.x() >> v.y() >> v.z();
        add(v);
      }
    }
  } else {
    if (content.size() < 84) where.fail("'" + path + "' is not an STL file");
    std::uint32_t n = 0;
    std::memcpy(&n, content.data() + 80, 4);
    if (content.size() < 84 + 50ull * n) where.fail("'" + path + "' is truncated");
    for (std::uint32_t t = 0; t < n; ++t) {
      const char* f = content.data() + 84 + 50ull * t + 12;
      for (int k = 0; k < 3; ++k) {
        float xyz[3];
        std::memcpy(xyz, f + 12 * k, 12);
        add(Vec3(xyz[0], xyz[1], xyz[2]));
      }
    }
  }
  if (vertices.size() < 4 || vertices.size() % 3 != 0)
    where.fail("'" + path + "' has too few triangles");
  for (int t = 0; t < static_cast<int>(vertices.size()) / 3; ++t) {
    faces.insert(faces.end(), {3, 3 * t, 3 * t + 1, 3 * t + 2});
  }
}

// ---------------------------------------------------------------------------- YAML

/// Finite and of robot size: coordinates beyond a kilometre are typos and overflow the bounds.
std::string robotSized(double v) {
  return std::abs(v) <= 1e3 ? "" : "must be at most 1000 in magnitude";
}
std::string robotSizedPositive(double v) {
  return v > 0 ? robotSized(v) : "must be > 0";
}
std::string robotSizedNonNegative(double v) {
  return v >= 0 ? robotSized(v) : "must be >= 0";
}

/// A file named in the YAML, relative to the YAML's folder; an error names the field, its line
/// and the folder it was resolved from.
std::string resolveBeside(const ConfigValue& v) {
  const fs::path named = v.text();
  if (named.empty()) v.fail("must name a file (relative to the folder of " + v.file() + ")");
  const fs::path folder = fs::path(v.file()).parent_path();
  const fs::path resolved = named.is_absolute() ? named : folder / named;
  std::error_code ec;
  if (!fs::is_regular_file(resolved, ec)) {
    const std::string abs_folder =
        fs::absolute(folder.empty() ? fs::path(".") : folder, ec).lexically_normal().string();
    v.fail("no such file '" + named.string() + "' (" +
           (named.is_absolute() ? std::string("an absolute path")
                                : "resolved against the YAML's folder " + abs_folder + ": " +
                                      fs::absolute(resolved, ec).lexically_normal().string()) +
           ")");
  }
  return resolved.string();
}

/// A point of a volume: [x, y, z] in the volume frame, or {origin_of: LINK}: the origin of LINK
/// expressed in the volume's link frame. LINK must be fixed to the volume's link or be the child
/// link of a joint on it (its origin is then on the joint axis and fixed in the parent), so the
/// collision model follows the URDF's kinematics instead of repeating its numbers.
Vec3 getPoint(const model::Model& model, int link, const ConfigValue& n, bool has_origin) {
  if (!n.isMap()) {
    if (!n.isList()) n.fail("must be [x, y, z] or {origin_of: LINK}");
    return n.vector3(robotSized);
  }
  ConfigMap m = n.map();
  m.allow("origin_of");
  m.finish();  // {orgin_of: ...} names the key it meant
  const ConfigValue o = m.require("origin_of");
  if (has_origin)
    o.fail("cannot be combined with the volume's 'origin' (origin_of is in the link frame)");
  const std::string other = o.text();
  const int l2 = model.linkIndex(other);
  if (l2 < 0) o.fail("unknown link '" + other + "' in " + model.source);
  const model::Link& la = model.links[static_cast<std::size_t>(link)];
  const model::Link& lb = model.links[static_cast<std::size_t>(l2)];
  SE3 X_body_linkb;  // pose of link b in the frame of la's body
  if (lb.body == la.body) {
    X_body_linkb = lb.X_body_link;
  } else if (lb.body >= 0 && model.parent[static_cast<std::size_t>(lb.body)] == la.body &&
             lb.X_body_link.p.squaredNorm() < 1e-24) {
    X_body_linkb = model.X_parent_joint[static_cast<std::size_t>(lb.body)];
  } else {
    o.fail("'" + other +
           "' must be fixed to the volume's link or be the child link of one of its joints");
  }
  return la.X_body_link.inverse().act(X_body_linkb.p);
}

SE3 getOrigin(ConfigMap& v) {
  SE3 X;
  ConfigMap o = v.section("origin");
  if (const std::optional<ConfigValue> xyz = o.find("xyz")) X.p = xyz->vector3(robotSized);
  if (const std::optional<ConfigValue> rpy = o.find("rpy"))
    X.R = rpyToMatrix(rpy->vector3(robotSized));
  o.finish();
  return X;
}

Volume readYamlVolume(const model::Model& model, const ConfigValue& item, int index) {
  if (!item.isMap()) item.fail("must be a mapping {name, link, type, ...}");
  ConfigMap v = item.map();
  Volume vol;
  vol.name = v.text("name", "volume_" + std::to_string(index));
  const ConfigValue link_value = v.require("link");
  std::string link = link_value.text();
  if (link == "@root") link = model.root_link;  // the URDF's root link, whatever its name
  vol.link = model.linkIndex(link);
  if (vol.link < 0) link_value.fail("unknown link '" + link + "' in " + model.source);
  const std::string type = v.require("type").choice(
      {"sphere", "capsule", "swept_triangle", "lozenge", "box", "cylinder", "convex", "halfspace"});
  const bool has_origin = v.has("origin");
  vol.X_link_volume = getOrigin(v);
  auto radius = [&] { return v.requireNumber("radius", robotSizedNonNegative); };
  auto point = [&](const char* key) {
    return getPoint(model, vol.link, v.require(key), has_origin);
  };
  if (type == "sphere") {
    vol.type = VolumeType::Sphere;
    if (const std::optional<ConfigValue> c = v.find("center"))
      vol.core.v[0] = getPoint(model, vol.link, *c, has_origin);
    vol.radius = radius();
  } else if (type == "capsule") {
    vol.type = VolumeType::Capsule;
    if (v.has("a") || v.has("b")) {
      vol.core.v[0] = point("a");
      vol.core.v[1] = point("b");
    } else {
      const double L = v.requireNumber("length", robotSizedNonNegative);
      vol.core.v[0] = Vec3(0, 0, -0.5 * L);
      vol.core.v[1] = Vec3(0, 0, 0.5 * L);
    }
    vol.radius = radius();
  } else if (type == "swept_triangle") {
    vol.type = VolumeType::SweptTriangle;
    const ConfigValue vs = v.require("vertices");
    if (!vs.isList() || vs.list().size() != 3) vs.fail("must be a list of 3 vertices");
    for (int i = 0; i < 3; ++i)
      vol.core.v[i] = getPoint(model, vol.link, vs.list()[static_cast<std::size_t>(i)], has_origin);
    vol.radius = radius();
  } else if (type == "lozenge") {
    vol.type = VolumeType::Lozenge;
    const ConfigValue cs = v.require("corners");
    if (!cs.isList() || cs.list().size() != 4)
      cs.fail("must be a list of the rectangle's 4 corners, in order around it");
    for (int i = 0; i < 4; ++i)
      vol.core.v[i] = getPoint(model, vol.link, cs.list()[static_cast<std::size_t>(i)], has_origin);
    vol.radius = radius();
  } else if (type == "box") {
    vol.type = VolumeType::Box;
    vol.half_extents = 0.5 * v.require("size").vector3(robotSizedNonNegative);
  } else if (type == "cylinder") {
    vol.type = VolumeType::Cylinder;
    vol.radius = radius();
    vol.length = v.requireNumber("length", robotSizedNonNegative);
  } else if (type == "convex") {
    vol.type = VolumeType::Convex;
    if (const std::optional<ConfigValue> mesh = v.find("mesh")) {
      if (v.has("vertices")) v.require("vertices").fail("give either mesh or vertices, not both");
      const Vec3 scale = v.has("scale") ? v.require("scale").vector3(robotSized) : Vec3(1, 1, 1);
      readStl(resolveBeside(*mesh), scale, vol.vertices, vol.faces, Where(*mesh));
    } else {
      const ConfigList vs = v.require("vertices").list();
      for (std::size_t i = 0; i < vs.size(); ++i) vol.vertices.push_back(vs[i].vector3(robotSized));
      // Faces are not needed for distances (support mapping over the vertices = convex hull).
      vol.faces = {static_cast<int>(vol.vertices.size())};
      for (int i = 0; i < static_cast<int>(vol.vertices.size()); ++i) vol.faces.push_back(i);
    }
  } else {
    vol.type = VolumeType::Halfspace;
  }
  v.finish();  // a key this type does not take (e.g. `center` on a box) is an error too
  try {
    vol.finalize();
  } catch (const std::invalid_argument& e) {
    item.fail(e.what());
  }
  return vol;
}

void addDisabled(const model::Model& model, CollisionModel& cm, const std::string& a,
                 const std::string& b, const Where& where) {
  const int la = model.linkIndex(a == "@root" ? model.root_link : a);
  const int lb = model.linkIndex(b == "@root" ? model.root_link : b);
  if (la < 0) where.fail("unknown link '" + a + "' in " + model.source);
  if (lb < 0) where.fail("unknown link '" + b + "' in " + model.source);
  cm.disabled_links.emplace_back(std::min(la, lb), std::max(la, lb));
}

/// `disable_collisions:` entries: [link1, link2] or {link1: ..., link2: ...} (the SRDF's names).
void readYamlDisabled(const model::Model& model, const ConfigValue& list_value,
                      CollisionModel& cm) {
  const ConfigList list = list_value.list();
  for (std::size_t i = 0; i < list.size(); ++i) {
    const ConfigValue item = list[i];
    const char* shape = "must be [link1, link2] or {link1: ..., link2: ...}";
    if (item.isList()) {
      const ConfigList pair = item.list();
      if (pair.size() != 2) item.fail(shape);
      addDisabled(model, cm, pair[0].text(), pair[1].text(), Where(item));
    } else if (item.isMap()) {
      ConfigMap m = item.map();
      const std::string a = m.requireText("link1"), b = m.requireText("link2");
      m.finish();
      addDisabled(model, cm, a, b, Where(item));
    } else {
      item.fail(shape);
    }
  }
}

}  // namespace

int CollisionModel::volumeIndex(const std::string& name) const {
  for (std::size_t i = 0; i < volumes.size(); ++i)
    if (volumes[i].name == name) return static_cast<int>(i);
  return -1;
}

void readSrdfDisabled(const model::Model& model, const std::string& srdf_path, CollisionModel& cm) {
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(srdf_path.c_str()) != tinyxml2::XML_SUCCESS)
    fail(srdf_path, doc.ErrorLineNum(), "<robot>", std::string("cannot parse: ") + doc.ErrorStr());
  const tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
  if (!robot) fail(srdf_path, 0, "<robot>", "missing root element");
  for (const auto* e = robot->FirstChildElement("disable_collisions"); e;
       e = e->NextSiblingElement("disable_collisions")) {
    const char* a = e->Attribute("link1");
    const char* b = e->Attribute("link2");
    const Where where(srdf_path, e->GetLineNum(), "<disable_collisions>");
    if (!a || !b) where.fail("needs link1 and link2");
    addDisabled(model, cm, a, b, where);
  }
  cm.source += (cm.source.empty() ? "" : " + ") + srdf_path;
}

void finalizeCollisionModel(const model::Model& model, CollisionModel& cm) {
  // Checked again here for models built or edited in code (the YAML reader checks with lines).
  if (cm.options.max_pairs < 1 || cm.options.max_pairs > kMaxReportedPairs)
    fail(cm.source, 0, "reporting.max_pairs", "must be in 1.." + std::to_string(kMaxReportedPairs));
  if (!(cm.options.d0 > 0.0) || !(cm.options.z2 >= 0.0) || !(cm.options.margin >= 0.0))
    fail(cm.source, 0, "reporting", "d0 must be > 0, z2 and margin >= 0");
  if (cm.options.max_environment_pairs < 1 ||
      cm.options.max_environment_pairs > kMaxEnvironmentPairsInReport)
    fail(cm.source, 0, "reporting.max_environment_pairs",
         "must be in 1.." + std::to_string(kMaxEnvironmentPairsInReport));
  const std::size_t nv = cm.volumes.size();
  std::sort(cm.environment_excluded_links.begin(), cm.environment_excluded_links.end());
  cm.environment_excluded_links.erase(
      std::unique(cm.environment_excluded_links.begin(), cm.environment_excluded_links.end()),
      cm.environment_excluded_links.end());
  cm.environment_volumes.clear();
  for (std::size_t i = 0; i < nv; ++i)
    if (cm.volumes[i].type != VolumeType::Halfspace &&
        !std::binary_search(cm.environment_excluded_links.begin(),
                            cm.environment_excluded_links.end(), cm.volumes[i].link))
      cm.environment_volumes.push_back(static_cast<int>(i));
  cm.volume_body.resize(nv);
  cm.X_body_volume.resize(nv);
  cm.fcl.clear();
  for (std::size_t i = 0; i < nv; ++i) {
    const Volume& v = cm.volumes[i];
    const model::Link& link = model.links.at(static_cast<std::size_t>(v.link));
    cm.volume_body[i] = link.body;
    cm.X_body_volume[i] = link.X_body_link * v.X_link_volume;
    cm.fcl.push_back(makeFclVolume(v));
  }
  std::set<std::pair<int, int>> disabled(cm.disabled_links.begin(), cm.disabled_links.end());
  auto adjacent = [&](int ba, int bb) {
    if (ba == bb) return true;
    const int pa = ba < 0 ? -2 : model.parent[static_cast<std::size_t>(ba)];
    const int pb = bb < 0 ? -2 : model.parent[static_cast<std::size_t>(bb)];
    return pa == bb || pb == ba;
  };
  cm.pairs.clear();
  cm.candidate_pairs = cm.excluded_adjacent = cm.excluded_disabled = 0;
  for (std::size_t i = 0; i < nv; ++i) {
    for (std::size_t j = i + 1; j < nv; ++j) {
      const Volume& a = cm.volumes[i];
      const Volume& b = cm.volumes[j];
      if (a.link == b.link) continue;
      ++cm.candidate_pairs;
      if (a.type == VolumeType::Halfspace && b.type == VolumeType::Halfspace) {
        ++cm.excluded_adjacent;
        continue;
      }
      if (adjacent(cm.volume_body[i], cm.volume_body[j])) {
        ++cm.excluded_adjacent;
        continue;
      }
      if (disabled.count({std::min(a.link, b.link), std::max(a.link, b.link)})) {
        ++cm.excluded_disabled;
        continue;
      }
      cm.pairs.push_back({static_cast<int>(i), static_cast<int>(j)});
    }
  }
}

CollisionModel loadCollisionYaml(const model::Model& model, const std::string& yaml_path) {
  const ConfigFile file = ConfigFile::load(yaml_path);
  ConfigMap root = file.root().map();
  CollisionModel cm;
  cm.source = yaml_path;
  // The URDF is the caller's \p model (loadRobot resolves `robot:`); here it only has to be a name.
  if (const std::optional<ConfigValue> robot = root.find("robot")) robot->text();
  {
    ConfigMap r = root.section("reporting");
    cm.options.d0 = r.number("d0", cm.options.d0, robotSizedPositive);
    cm.options.z2 = r.number("z2", cm.options.z2, robotSizedNonNegative);
    cm.options.margin = r.number("margin", cm.options.margin, robotSizedNonNegative);
    cm.options.max_pairs = r.integer("max_pairs", cm.options.max_pairs, 1, kMaxReportedPairs);
    cm.options.max_environment_pairs = r.integer(
        "max_environment_pairs", cm.options.max_environment_pairs, 1, kMaxEnvironmentPairsInReport);
    r.finish();
  }
  if (root.has("environment")) {
    ConfigMap env = root.section("environment");
    if (const std::optional<ConfigValue> ex = env.find("exclude_links")) {
      const ConfigList links = ex->list();
      for (std::size_t i = 0; i < links.size(); ++i) {
        const std::string name = links[i].text();
        const int link = model.linkIndex(name);
        if (link < 0) links[i].fail("unknown link '" + name + "' in " + model.source);
        cm.environment_excluded_links.push_back(link);
      }
    }
    env.finish();
  }
  const ConfigList vols = root.require("volumes").list();
  std::set<std::string> names;
  for (std::size_t i = 0; i < vols.size(); ++i) {
    cm.volumes.push_back(readYamlVolume(model, vols[i], static_cast<int>(i)));
    if (!names.insert(cm.volumes.back().name).second)
      fail(yaml_path, vols[i].line(), vols[i].field() + ".name",
           "duplicate volume name '" + cm.volumes.back().name + "'");
  }
  if (const std::optional<ConfigValue> d = root.find("disable_collisions"))
    readYamlDisabled(model, *d, cm);
  if (const std::optional<ConfigValue> s = root.find("srdf"))
    readSrdfDisabled(model, resolveBeside(*s), cm);
  root.finish();
  finalizeCollisionModel(model, cm);
  return cm;
}

CollisionModel collisionModelFromUrdf(const model::Model& model, const std::string& urdf_path) {
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(urdf_path.c_str()) != tinyxml2::XML_SUCCESS)
    fail(urdf_path, doc.ErrorLineNum(), "<robot>", std::string("cannot parse: ") + doc.ErrorStr());
  const tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
  if (!robot) fail(urdf_path, 0, "<robot>", "missing root element");
  CollisionModel cm;
  cm.source = urdf_path;
  auto vec = [&](const char* text, const Where& where) {
    Vec3 v = Vec3::Zero();
    if (!text) return v;
    std::istringstream s(text);
    if (!(s >> v.x() >> v.y() >> v.z())) where.fail("expected 3 numbers");
    return v;
  };
  auto num = [&](const tinyxml2::XMLElement* e, const char* attr, const Where& where) {
    double x = 0.0;
    if (e->QueryDoubleAttribute(attr, &x) != tinyxml2::XML_SUCCESS)
      where.fail(std::string("missing or bad '") + attr + "'");
    return x;
  };
  for (const auto* l = robot->FirstChildElement("link"); l; l = l->NextSiblingElement("link")) {
    const std::string lname = l->Attribute("name") ? l->Attribute("name") : "";
    const int link = model.linkIndex(lname);
    if (link < 0)
      fail(urdf_path, l->GetLineNum(), "<link name='" + lname + "'>", "not in the model");
    int k = 0;
    for (const auto* col = l->FirstChildElement("collision"); col;
         col = col->NextSiblingElement("collision"), ++k) {
      const Where field(urdf_path, col->GetLineNum(),
                        "<link name='" + lname + "'>/<collision> #" + std::to_string(k));
      auto at = [&](const std::string& what) {
        return Where(urdf_path, col->GetLineNum(), field.field + what);
      };
      Volume v;
      v.name = lname + "/" + std::to_string(k);
      v.link = link;
      if (const auto* o = col->FirstChildElement("origin")) {
        v.X_link_volume.p = vec(o->Attribute("xyz"), at("/origin xyz"));
        v.X_link_volume.R = rpyToMatrix(vec(o->Attribute("rpy"), at("/origin rpy")));
      }
      const auto* g = col->FirstChildElement("geometry");
      if (!g || !g->FirstChildElement()) field.fail("missing <geometry>");
      const auto* s = g->FirstChildElement();
      const std::string t = s->Name();
      if (t == "sphere") {
        v.type = VolumeType::Sphere;
        v.radius = num(s, "radius", field);
      } else if (t == "capsule") {
        v.type = VolumeType::Capsule;
        v.radius = num(s, "radius", field);
        const double L = num(s, "length", field);
        v.core.v[0] = Vec3(0, 0, -0.5 * L);
        v.core.v[1] = Vec3(0, 0, 0.5 * L);
      } else if (t == "box") {
        v.type = VolumeType::Box;
        v.half_extents = 0.5 * vec(s->Attribute("size"), at("/box size"));
      } else if (t == "cylinder") {
        v.type = VolumeType::Cylinder;
        v.radius = num(s, "radius", field);
        v.length = num(s, "length", field);
      } else if (t == "mesh") {
        v.type = VolumeType::Convex;
        const char* fn = s->Attribute("filename");
        if (!fn) field.fail("mesh without filename");
        std::string f = fn;
        if (f.rfind("package://", 0) == 0)
          field.fail("package:// URIs are not supported: '" + f + "'");
        if (f.rfind("file://", 0) == 0) f = f.substr(7);
        std::string lower = f;
        std::transform(lower.begin(), lower.end(), lower.begin(), ::tolower);
        if (lower.size() < 4 || lower.substr(lower.size() - 4) != ".stl")
          field.fail("only STL meshes are supported: '" + f + "'");
        const Vec3 scale =
            s->Attribute("scale") ? vec(s->Attribute("scale"), at("/mesh scale")) : Vec3(1, 1, 1);
        readStl((fs::path(urdf_path).parent_path() / f).string(), scale, v.vertices, v.faces,
                field);
      } else {
        field.fail("unsupported geometry <" + t + ">");
      }
      try {
        v.finalize();
      } catch (const std::invalid_argument& e) {
        field.fail(e.what());
      }
      cm.volumes.push_back(std::move(v));
    }
  }
  const fs::path srdf = fs::path(urdf_path).replace_extension(".srdf");
  if (fs::exists(srdf)) readSrdfDisabled(model, srdf.string(), cm);
  finalizeCollisionModel(model, cm);
  return cm;
}

RobotSetup loadRobot(const std::string& path_in) {
  fs::path path(path_in);
  if (!fs::exists(path) && path_in.find('/') == std::string::npos && path.extension().empty()) {
#ifdef TAUGUARD_SOURCE_DIR
    path = fs::path(TAUGUARD_SOURCE_DIR) / "config" / "robots" / (path_in + ".collision.yaml");
#endif
  }
  if (!fs::exists(path)) fail(path_in, 0, "--robot", "no such file, directory or robot name");
  if (fs::is_directory(path)) {
    std::vector<fs::path> yamls, urdfs;
    for (const auto& e : fs::directory_iterator(path)) {
      const std::string n = e.path().filename().string();
      if (n.size() > 15 && n.substr(n.size() - 15) == ".collision.yaml") yamls.push_back(e.path());
      if (e.path().extension() == ".urdf") urdfs.push_back(e.path());
    }
    if (yamls.size() == 1) {
      path = yamls[0];
    } else if (yamls.empty() && urdfs.size() == 1) {
      path = urdfs[0];
    } else {
      fail(path.string(), 0, "--robot",
           "directory must hold exactly one *.collision.yaml (found " +
               std::to_string(yamls.size()) + ") or, without one, exactly one *.urdf (found " +
               std::to_string(urdfs.size()) + ")");
    }
  }
  RobotSetup r;
  const std::string ext = path.extension().string();
  if (ext == ".urdf") {
    r.urdf_path = path.string();
    r.model = model::loadUrdfFile(r.urdf_path);
    r.collision = collisionModelFromUrdf(r.model, r.urdf_path);
    return r;
  }
  if (ext != ".yaml" && ext != ".yml")
    fail(path.string(), 0, "--robot", "expected a .yaml, a .urdf or a directory");
  r.collision_path = path.string();
  {
    const ConfigFile file = ConfigFile::load(r.collision_path);
    ConfigMap top = file.root().map();
    if (!top.has("robot"))
      top.failMissing("robot",
                      "missing (required: the robot's URDF file, relative to this YAML's folder)");
    r.urdf_path = resolveBeside(top.require("robot"));
  }
  r.model = model::loadUrdfFile(r.urdf_path);
  r.collision = loadCollisionYaml(r.model, r.collision_path);
  return r;
}

}  // namespace tauguard::collision
