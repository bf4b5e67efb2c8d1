#include "collision_server/collision_model.hpp"

#include "services/model/urdf_loader.hpp"

#include <tinyxml2.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace tauguard::collision {
namespace fs = std::filesystem;

namespace {

[[noreturn]] void fail(const std::string& file, const std::string& field, const std::string& reason) {
  throw CollisionModelError(file + ": " + field + ": " + reason);
}

model::Matrix3 rpyToMatrix(const Vec3& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Vec3::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Vec3::UnitX()))
      .toRotationMatrix();
}

// ---------------------------------------------------------------------------- STL meshes

/// Vertices and triangles of a binary or ASCII STL file, scaled.
void readStl(const std::string& path, const Vec3& scale, std::vector<Vec3>& vertices, std::vector<int>& faces,
             const std::string& context) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(context, "mesh", "cannot open '" + path + "'");
  std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto add = [&](const Vec3& v) {
    vertices.push_back(v.cwiseProduct(scale));
  };
  const bool ascii = content.compare(0, 5, "solid") == 0 && content.find("facet") != std::string::npos;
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
    if (content.size() < 84) fail(context, "mesh", "'" + path + "' is not an STL file");
    std::uint32_t n = 0;
    std::memcpy(&n, content.data() + 80, 4);
    if (content.size() < 84 + 50ull * n) fail(context, "mesh", "'" + path + "' is truncated");
    for (std::uint32_t t = 0; t < n; ++t) {
      const char* f = content.data() + 84 + 50ull * t + 12;
      for (int k = 0; k < 3; ++k) {
        float xyz[3];
        std::memcpy(xyz, f + 12 * k, 12);
        add(Vec3(xyz[0], xyz[1], xyz[2]));
      }
    }
  }
  if (vertices.size() < 4 || vertices.size() % 3 != 0) fail(context, "mesh", "'" + path + "' has too few triangles");
  for (int t = 0; t < static_cast<int>(vertices.size()) / 3; ++t) {
    faces.insert(faces.end(), {3, 3 * t, 3 * t + 1, 3 * t + 2});
  }
}

// ---------------------------------------------------------------------------- YAML

struct YamlCtx {
  std::string file;
  std::string where(const YAML::Node& n, const std::string& field) const {
    return field + " (line " + std::to_string(n.Mark().line + 1) + ")";
  }
};

double getDouble(const YamlCtx& c, const YAML::Node& n, const std::string& field) {
  double v = 0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    fail(c.file, c.where(n, field), "expected a number");
  }
  // Finite and of robot size: coordinates beyond a kilometre are typos and overflow the bounds.
  if (!std::isfinite(v) || std::abs(v) > 1e3) fail(c.file, c.where(n, field), "must be a finite number of at most 1000 in magnitude");
  return v;
}

Vec3 getVec3(const YamlCtx& c, const YAML::Node& n, const std::string& field) {
  if (!n.IsSequence() || n.size() != 3) fail(c.file, c.where(n, field), "expected a list of 3 numbers");
  return {getDouble(c, n[0], field), getDouble(c, n[1], field), getDouble(c, n[2], field)};
}

/// A point of a volume: [x, y, z] in the volume frame, or {origin_of: LINK}: the origin of LINK
/// expressed in the volume's link frame. LINK must be fixed to the volume's link or be the child
/// link of a joint on it (its origin is then on the joint axis and fixed in the parent), so the
/// collision model follows the URDF's kinematics instead of repeating its numbers.
Vec3 getPoint(const YamlCtx& c, const model::Model& model, int link, const YAML::Node& n, const std::string& field) {
  if (!n.IsMap()) return getVec3(c, n, field);
  const YAML::Node o = n["origin_of"];
  if (!o) fail(c.file, c.where(n, field), "expected [x, y, z] or {origin_of: LINK}");
  const std::string other = o.as<std::string>();
  const int l2 = model.linkIndex(other);
  if (l2 < 0) fail(c.file, c.where(n, field), "unknown link '" + other + "' in " + model.source);
  const model::Link& la = model.links[static_cast<std::size_t>(link)];
  const model::Link& lb = model.links[static_cast<std::size_t>(l2)];
  SE3 X_body_b;  // origin of link b in la's body frame
  if (lb.body == la.body) {
    X_body_b = lb.X_body_link;
  } else if (lb.body >= 0 && model.parent[static_cast<std::size_t>(lb.body)] == la.body &&
             lb.X_body_link.p.squaredNorm() < 1e-24) {
    X_body_b = model.X_parent_joint[static_cast<std::size_t>(lb.body)];
  } else {
    fail(c.file, c.where(n, field),
         "origin_of: '" + other + "' must be fixed to the volume's link or be the child link of one of its joints");
  }
  return la.X_body_link.inverse().act(X_body_b.p);
}

const YAML::Node require(const YamlCtx& c, const YAML::Node& parent, const char* key, const std::string& field) {
  const YAML::Node n = parent[key];
  if (!n) fail(c.file, c.where(parent, field), std::string("missing '") + key + "'");
  return n;
}

SE3 getOrigin(const YamlCtx& c, const YAML::Node& v, const std::string& field) {
  SE3 X;
  const YAML::Node o = v["origin"];
  if (!o) return X;
  if (o["xyz"]) X.p = getVec3(c, o["xyz"], field + ".origin.xyz");
  if (o["rpy"]) X.R = rpyToMatrix(getVec3(c, o["rpy"], field + ".origin.rpy"));
  return X;
}

Volume readYamlVolume(const YamlCtx& c, const model::Model& model, const YAML::Node& v, int index) {
  const std::string field = "volumes[" + std::to_string(index) + "]";
  if (!v.IsMap()) fail(c.file, c.where(v, field), "expected a map");
  Volume vol;
  vol.name = v["name"] ? v["name"].as<std::string>() : "volume_" + std::to_string(index);
  std::string link = require(c, v, "link", field).as<std::string>();
  if (link == "@root") link = model.root_link;  // the URDF's root link, whatever its name
  vol.link = model.linkIndex(link);
  if (vol.link < 0) fail(c.file, c.where(v["link"], field + ".link"), "unknown link '" + link + "' in " + model.source);
  const std::string type = require(c, v, "type", field).as<std::string>();
  vol.X_link_volume = getOrigin(c, v, field);
  auto radius = [&] { return getDouble(c, require(c, v, "radius", field), field + ".radius"); };
  if (type == "sphere") {
    vol.type = VolumeType::Sphere;
    if (v["center"]) vol.core.v[0] = getPoint(c, model, vol.link, v["center"], field + ".center");
    vol.radius = radius();
  } else if (type == "capsule") {
    vol.type = VolumeType::Capsule;
    if (v["a"] || v["b"]) {
      vol.core.v[0] = getPoint(c, model, vol.link, require(c, v, "a", field), field + ".a");
      vol.core.v[1] = getPoint(c, model, vol.link, require(c, v, "b", field), field + ".b");
    } else {
      const double L = getDouble(c, require(c, v, "length", field), field + ".length");
      vol.core.v[0] = Vec3(0, 0, -0.5 * L);
      vol.core.v[1] = Vec3(0, 0, 0.5 * L);
    }
    vol.radius = radius();
  } else if (type == "swept_triangle") {
    vol.type = VolumeType::SweptTriangle;
    const YAML::Node vs = require(c, v, "vertices", field);
    if (!vs.IsSequence() || vs.size() != 3) fail(c.file, c.where(vs, field + ".vertices"), "expected 3 vertices");
    for (int i = 0; i < 3; ++i) vol.core.v[i] = getPoint(c, model, vol.link, vs[i], field + ".vertices");
    vol.radius = radius();
  } else if (type == "box") {
    vol.type = VolumeType::Box;
    vol.half_extents = 0.5 * getVec3(c, require(c, v, "size", field), field + ".size");
  } else if (type == "cylinder") {
    vol.type = VolumeType::Cylinder;
    vol.radius = radius();
    vol.length = getDouble(c, require(c, v, "length", field), field + ".length");
  } else if (type == "convex") {
    vol.type = VolumeType::Convex;
    if (v["mesh"]) {
      const Vec3 scale = v["scale"] ? getVec3(c, v["scale"], field + ".scale") : Vec3(1, 1, 1);
      const fs::path mesh = fs::path(c.file).parent_path() / v["mesh"].as<std::string>();
      readStl(mesh.string(), scale, vol.vertices, vol.faces, c.file + ": " + field);
    } else {
      const YAML::Node vs = require(c, v, "vertices", field);
      if (!vs.IsSequence()) fail(c.file, c.where(vs, field + ".vertices"), "expected a list of points");
      for (std::size_t i = 0; i < vs.size(); ++i) vol.vertices.push_back(getVec3(c, vs[i], field + ".vertices"));
      // Faces are not needed for distances (support mapping over the vertices = convex hull).
      vol.faces = {static_cast<int>(vol.vertices.size())};
      for (int i = 0; i < static_cast<int>(vol.vertices.size()); ++i) vol.faces.push_back(i);
    }
  } else if (type == "halfspace") {
    vol.type = VolumeType::Halfspace;
  } else {
    fail(c.file, c.where(v["type"], field + ".type"),
         "unknown type '" + type + "' (sphere, capsule, swept_triangle, box, cylinder, convex, halfspace)");
  }
  try {
    vol.finalize();
  } catch (const std::invalid_argument& e) {
    fail(c.file, c.where(v, field), e.what());
  }
  return vol;
}

void addDisabled(const model::Model& model, CollisionModel& cm, const std::string& a, const std::string& b,
                 const std::string& file, const std::string& field) {
  const int la = model.linkIndex(a == "@root" ? model.root_link : a);
  const int lb = model.linkIndex(b == "@root" ? model.root_link : b);
  if (la < 0) fail(file, field, "unknown link '" + a + "'");
  if (lb < 0) fail(file, field, "unknown link '" + b + "'");
  cm.disabled_links.emplace_back(std::min(la, lb), std::max(la, lb));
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
    fail(srdf_path, "<robot>", std::string("cannot parse: ") + doc.ErrorStr());
  const tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
  if (!robot) fail(srdf_path, "<robot>", "missing root element");
  for (const auto* e = robot->FirstChildElement("disable_collisions"); e; e = e->NextSiblingElement("disable_collisions")) {
    const char* a = e->Attribute("link1");
    const char* b = e->Attribute("link2");
    const std::string field = "<disable_collisions> (line " + std::to_string(e->GetLineNum()) + ")";
    if (!a || !b) fail(srdf_path, field, "needs link1 and link2");
    addDisabled(model, cm, a, b, srdf_path, field);
  }
  cm.source += (cm.source.empty() ? "" : " + ") + srdf_path;
}

void finalizeCollisionModel(const model::Model& model, CollisionModel& cm) {
  if (cm.options.max_pairs < 1 || cm.options.max_pairs > kMaxReportedPairs)
    fail(cm.source, "max_pairs", "must be in [1, " + std::to_string(kMaxReportedPairs) + "]");
  if (!(cm.options.d0 > 0.0) || !(cm.options.z2 >= 0.0) || !(cm.options.margin >= 0.0))
    fail(cm.source, "reporting", "d0 must be > 0, z2 and margin >= 0");
  const std::size_t nv = cm.volumes.size();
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
  YamlCtx c{yaml_path};
  YAML::Node root;
  try {
    root = YAML::LoadFile(yaml_path);
  } catch (const YAML::BadFile&) {
    fail(yaml_path, "(file)", "cannot open");
  } catch (const YAML::Exception& e) {
    fail(yaml_path, "line " + std::to_string(e.mark.line + 1), e.msg);
  }
  if (!root.IsMap()) fail(yaml_path, "(root)", "expected a map");
  CollisionModel cm;
  cm.source = yaml_path;
  try {
    if (const YAML::Node r = root["reporting"]) {
      if (r["d0"]) cm.options.d0 = getDouble(c, r["d0"], "reporting.d0");
      if (r["z2"]) cm.options.z2 = getDouble(c, r["z2"], "reporting.z2");
      if (r["margin"]) cm.options.margin = getDouble(c, r["margin"], "reporting.margin");
      if (r["max_pairs"]) cm.options.max_pairs = r["max_pairs"].as<int>();
    }
    const YAML::Node vols = require(c, root, "volumes", "(root)");
    if (!vols.IsSequence()) fail(yaml_path, c.where(vols, "volumes"), "expected a list");
    std::set<std::string> names;
    for (std::size_t i = 0; i < vols.size(); ++i) {
      cm.volumes.push_back(readYamlVolume(c, model, vols[i], static_cast<int>(i)));
      if (!names.insert(cm.volumes.back().name).second)
        fail(yaml_path, c.where(vols[i], "volumes[" + std::to_string(i) + "].name"),
             "duplicate volume name '" + cm.volumes.back().name + "'");
    }
    if (const YAML::Node d = root["disable_collisions"]) {
      for (std::size_t i = 0; i < d.size(); ++i) {
        const std::string field = c.where(d[i], "disable_collisions[" + std::to_string(i) + "]");
        if (d[i].IsSequence() && d[i].size() == 2) {
          addDisabled(model, cm, d[i][0].as<std::string>(), d[i][1].as<std::string>(), yaml_path, field);
        } else if (d[i].IsMap() && d[i]["link1"] && d[i]["link2"]) {
          addDisabled(model, cm, d[i]["link1"].as<std::string>(), d[i]["link2"].as<std::string>(), yaml_path, field);
        } else {
          fail(yaml_path, field, "expected [link1, link2] or {link1: ..., link2: ...}");
        }
      }
    }
    if (const YAML::Node s = root["srdf"]) {
      readSrdfDisabled(model, (fs::path(yaml_path).parent_path() / s.as<std::string>()).string(), cm);
    }
  } catch (const YAML::Exception& e) {
    fail(yaml_path, "line " + std::to_string(e.mark.line + 1), e.msg);
  }
  finalizeCollisionModel(model, cm);
  return cm;
}

CollisionModel collisionModelFromUrdf(const model::Model& model, const std::string& urdf_path) {
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(urdf_path.c_str()) != tinyxml2::XML_SUCCESS)
    fail(urdf_path, "<robot>", std::string("cannot parse: ") + doc.ErrorStr());
  const tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
  if (!robot) fail(urdf_path, "<robot>", "missing root element");
  CollisionModel cm;
  cm.source = urdf_path;
  auto vec = [&](const char* text, const std::string& field) {
    Vec3 v = Vec3::Zero();
    if (!text) return v;
    std::istringstream s(text);
    if (!(s >> v.x() >> v.y() >> v.z())) fail(urdf_path, field, "expected 3 numbers");
    return v;
  };
  auto num = [&](const tinyxml2::XMLElement* e, const char* attr, const std::string& field) {
    double x = 0.0;
    if (e->QueryDoubleAttribute(attr, &x) != tinyxml2::XML_SUCCESS) fail(urdf_path, field, std::string("missing or bad '") + attr + "'");
    return x;
  };
  for (const auto* l = robot->FirstChildElement("link"); l; l = l->NextSiblingElement("link")) {
    const std::string lname = l->Attribute("name") ? l->Attribute("name") : "";
    const int link = model.linkIndex(lname);
    if (link < 0) fail(urdf_path, "<link name='" + lname + "'>", "not in the model");
    int k = 0;
    for (const auto* col = l->FirstChildElement("collision"); col; col = col->NextSiblingElement("collision"), ++k) {
      const std::string field = "<link name='" + lname + "'>/<collision> #" + std::to_string(k) + " (line " +
                                std::to_string(col->GetLineNum()) + ")";
      Volume v;
      v.name = lname + "/" + std::to_string(k);
      v.link = link;
      if (const auto* o = col->FirstChildElement("origin")) {
        v.X_link_volume.p = vec(o->Attribute("xyz"), field + "/origin xyz");
        v.X_link_volume.R = rpyToMatrix(vec(o->Attribute("rpy"), field + "/origin rpy"));
      }
      const auto* g = col->FirstChildElement("geometry");
      if (!g || !g->FirstChildElement()) fail(urdf_path, field, "missing <geometry>");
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
        v.half_extents = 0.5 * vec(s->Attribute("size"), field + "/box size");
      } else if (t == "cylinder") {
        v.type = VolumeType::Cylinder;
        v.radius = num(s, "radius", field);
        v.length = num(s, "length", field);
      } else if (t == "mesh") {
        v.type = VolumeType::Convex;
        const char* fn = s->Attribute("filename");
        if (!fn) fail(urdf_path, field, "mesh without filename");
        std::string f = fn;
        if (f.rfind("package://", 0) == 0) fail(urdf_path, field, "package:// URIs are not supported: '" + f + "'");
        if (f.rfind("file://", 0) == 0) f = f.substr(7);
        std::string lower = f;
        std::transform(lower.begin(), lower.end(), lower.begin(), ::tolower);
        if (lower.size() < 4 || lower.substr(lower.size() - 4) != ".stl")
          fail(urdf_path, field, "only STL meshes are supported: '" + f + "'");
        const Vec3 scale = s->Attribute("scale") ? vec(s->Attribute("scale"), field + "/mesh scale") : Vec3(1, 1, 1);
        readStl((fs::path(urdf_path).parent_path() / f).string(), scale, v.vertices, v.faces, urdf_path + ": " + field);
      } else {
        fail(urdf_path, field, "unsupported geometry <" + t + ">");
      }
      try {
        v.finalize();
      } catch (const std::invalid_argument& e) {
        fail(urdf_path, field, e.what());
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
  if (!fs::exists(path)) fail(path_in, "--robot", "no such file, directory or robot name");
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
      fail(path.string(), "--robot", "directory must hold exactly one *.collision.yaml (found " +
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
  if (ext != ".yaml" && ext != ".yml") fail(path.string(), "--robot", "expected a .yaml, a .urdf or a directory");
  r.collision_path = path.string();
  std::string urdf;
  try {
    const YAML::Node root = YAML::LoadFile(r.collision_path);
    if (!root["robot"]) fail(r.collision_path, "robot", "missing (the URDF file, relative to this YAML)");
    urdf = root["robot"].as<std::string>();
  } catch (const YAML::Exception& e) {
    fail(r.collision_path, "line " + std::to_string(e.mark.line + 1), e.msg);
  }
  r.urdf_path = (path.parent_path() / urdf).string();
  r.model = model::loadUrdfFile(r.urdf_path);
  r.collision = loadCollisionYaml(r.model, r.collision_path);
  return r;
}

}  // namespace tauguard::collision
