#include "services/fit/robot_fit.hpp"

#include <tinyxml2.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "services/config/config_reader.hpp"

namespace tauguard::fit {
namespace fs = std::filesystem;
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Pose {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Vec3 p = Vec3::Zero();
  Vec3 act(const Vec3& x) const { return R * x + p; }
};

std::vector<double> numbersOf(const char* text) {
  std::vector<double> out;
  if (text == nullptr) return out;
  std::istringstream s(text);
  double v;
  while (s >> v) out.push_back(v);
  return out;
}

Vec3 vec3Attr(const tinyxml2::XMLElement* e, const char* name, const Vec3& fallback,
              const std::string& file) {
  const char* t = e->Attribute(name);
  if (t == nullptr) return fallback;
  const std::vector<double> v = numbersOf(t);
  if (v.size() != 3 || !std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2]))
    throw ConfigError(file, e->GetLineNum(), e->Name() + std::string(".") + name,
                      "must be three finite numbers, got '" + std::string(t) + "'");
  return {v[0], v[1], v[2]};
}

Pose originOf(const tinyxml2::XMLElement* parent, const std::string& file) {
  Pose X;
  const tinyxml2::XMLElement* o = parent->FirstChildElement("origin");
  if (o == nullptr) return X;
  X.p = vec3Attr(o, "xyz", Vec3::Zero(), file);
  const Vec3 rpy = vec3Attr(o, "rpy", Vec3::Zero(), file);
  X.R = (Eigen::AngleAxisd(rpy.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Vec3::UnitY()) *
         Eigen::AngleAxisd(rpy.x(), Vec3::UnitX()))
            .toRotationMatrix();
  return X;
}

double positiveAttr(const tinyxml2::XMLElement* e, const char* name, const std::string& file) {
  double v = 0;
  if (e->QueryDoubleAttribute(name, &v) != tinyxml2::XML_SUCCESS || !(v > 0) || !std::isfinite(v))
    throw ConfigError(file, e->GetLineNum(), e->Name() + std::string(".") + name,
                      "must be a number > 0");
  return v;
}

/// Vertices of a unit-inradius polytope around the unit sphere (subdivided icosahedron scaled so
/// that its closest face is tangent to the sphere): enclosing them encloses the sphere.
std::vector<Vec3> sphereCage() {
  const double t = (1 + std::sqrt(5.0)) / 2;
  std::vector<Vec3> v{{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                      {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  std::vector<Eigen::Vector3i> f{{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                 {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                 {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                 {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (Vec3& x : v) x.normalize();
  for (int level = 0; level < 2; ++level) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      const std::pair<int, int> key{std::min(a, b), std::max(a, b)};
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back((v[a] + v[b]).normalized());
      return mid[key] = static_cast<int>(v.size()) - 1;
    };
    std::vector<Eigen::Vector3i> g;
    for (const Eigen::Vector3i& t3 : f) {
      const int a = midpoint(t3[0], t3[1]), b = midpoint(t3[1], t3[2]), c = midpoint(t3[2], t3[0]);
      g.insert(g.end(), {{t3[0], a, c}, {t3[1], b, a}, {t3[2], c, b}, {a, b, c}});
    }
    f = g;
  }
  double inradius = 1.0;
  for (const Eigen::Vector3i& t3 : f) {
    const Vec3 n = (v[t3[1]] - v[t3[0]]).cross(v[t3[2]] - v[t3[0]]).normalized();
    inradius = std::min(inradius, std::abs(n.dot(v[t3[0]])));
  }
  for (Vec3& x : v) x /= inradius;
  return v;
}

/// Points of one <geometry>, in the geometry's own frame.
std::vector<Vec3> geometryPoints(const tinyxml2::XMLElement* g, const std::string& file,
                                 const std::string& urdf_dir, const RobotFitOptions& o,
                                 std::string& what, std::vector<Eigen::Vector3i>& tris) {
  std::vector<Vec3> pts;
  tris.clear();
  if (const tinyxml2::XMLElement* m = g->FirstChildElement("mesh")) {
    const char* uri = m->Attribute("filename");
    if (uri == nullptr) throw ConfigError(file, m->GetLineNum(), "mesh.filename", "missing");
    const Vec3 scale = vec3Attr(m, "scale", Vec3::Ones(), file);
    std::string path;
    TriangleMesh mesh;
    try {
      path = resolveMeshUri(uri, urdf_dir, o.package_path);
      mesh = loadMesh(path);
    } catch (const std::runtime_error& e) {
      throw ConfigError(file, m->GetLineNum(), "mesh.filename", e.what());
    }
    what = path;
    for (const Vec3& p : mesh.vertices) pts.push_back(p.cwiseProduct(scale));
    tris = mesh.triangles;
  } else if (const tinyxml2::XMLElement* b = g->FirstChildElement("box")) {
    const Vec3 size = vec3Attr(b, "size", Vec3::Zero(), file);
    if (!(size.minCoeff() > 0)) throw ConfigError(file, b->GetLineNum(), "box.size", "must be > 0");
    for (int k = 0; k < 8; ++k)
      pts.push_back(0.5 * Vec3(k & 1 ? size.x() : -size.x(), k & 2 ? size.y() : -size.y(),
                               k & 4 ? size.z() : -size.z()));
    what = "box";
  } else if (const tinyxml2::XMLElement* c = g->FirstChildElement("cylinder")) {
    const double r = positiveAttr(c, "radius", file), L = positiveAttr(c, "length", file);
    constexpr int kSides = 48;  // circumscribed prism: apothem r
    const double R = r / std::cos(kPi / kSides);
    for (int k = 0; k < kSides; ++k) {
      const double a = 2 * kPi * k / kSides;
      for (double z : {-0.5 * L, 0.5 * L}) pts.emplace_back(R * std::cos(a), R * std::sin(a), z);
    }
    what = "cylinder";
  } else if (const tinyxml2::XMLElement* s = g->FirstChildElement("sphere")) {
    const double r = positiveAttr(s, "radius", file);
    for (const Vec3& x : sphereCage()) pts.push_back(r * x);
    what = "sphere";
  } else {
    const tinyxml2::XMLElement* first = g->FirstChildElement();
    throw ConfigError(file, g->GetLineNum(), first ? first->Name() : "geometry",
                      "no mesh, box, cylinder or sphere to enclose");
  }
  if (tris.empty()) {  // a primitive: its (convex) surface is the points' hull
    ConvexHull h = convexHull(pts);
    pts = h.vertices;
    tris = h.triangles;
  }
  return pts;
}

/// v with \p decimals decimals, trailing zeros dropped.
std::string num(double v, int decimals = 6) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  std::string s = buf;
  while (s.size() > 1 && s.back() == '0') s.pop_back();
  if (s.back() == '.') s.pop_back();
  if (s == "-0") s = "0";
  return s;
}
std::string point(const Vec3& p) {
  return "[" + num(p.x()) + ", " + num(p.y()) + ", " + num(p.z()) + "]";
}
/// A point to the nanometre (a lozenge's corners: rounded to the micrometre they would be a
/// rectangle only to about 1e-6 m, and the reader makes them an exact one).
std::string point9(const Vec3& p) {
  return "[" + num(p.x(), 9) + ", " + num(p.y(), 9) + ", " + num(p.z(), 9) + "]";
}
/// Radius rounded up to the micrometre, plus the worst shift of a core rounded to the micrometre.
std::string radiusUp(double r) {
  return num(std::ceil((r + 2e-6) * 1e6) / 1e6);
}

}  // namespace

double RobotFit::meanExcess() const {
  double sum = 0;
  int n = 0;
  for (const FittedLink& l : links)
    if (l.fit.hull_volume > 0) sum += l.fit.excess, ++n;
  return n > 0 ? sum / n : 0.0;
}

RobotFit fitRobot(const std::string& urdf_path, const RobotFitOptions& o) {
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(urdf_path.c_str()) != tinyxml2::XML_SUCCESS)
    throw ConfigError(urdf_path, doc.ErrorLineNum(), "urdf",
                      doc.ErrorStr() ? doc.ErrorStr() : "cannot read");
  const tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
  if (robot == nullptr) throw ConfigError(urdf_path, 0, "robot", "no <robot> element");
  RobotFit out;
  out.urdf_path = urdf_path;
  out.robot_name =
      robot->Attribute("name") ? robot->Attribute("name") : fs::path(urdf_path).stem().string();
  const std::string urdf_dir = fs::path(urdf_path).parent_path().string();
  // The links the options name must exist: checked before any mesh is read or fitted.
  std::set<std::string> links_seen;
  for (const tinyxml2::XMLElement* l = robot->FirstChildElement("link"); l;
       l = l->NextSiblingElement("link")) {
    const char* name = l->Attribute("name");
    if (name == nullptr) throw ConfigError(urdf_path, l->GetLineNum(), "link.name", "missing");
    links_seen.insert(name);
  }
  for (const auto& [option, links] :
       {std::pair{"--skip", &o.skip_links}, std::pair{"--single", &o.single_links}})
    for (const std::string& s : *links)
      if (!links_seen.count(s))
        throw ConfigError(urdf_path, robot->GetLineNum(), option,
                          "no link '" + s + "' in the URDF");
  for (const tinyxml2::XMLElement* l = robot->FirstChildElement("link"); l;
       l = l->NextSiblingElement("link")) {
    const char* name = l->Attribute("name");
    if (std::find(o.skip_links.begin(), o.skip_links.end(), name) != o.skip_links.end()) {
      out.skipped.push_back(name);
      continue;
    }
    FittedLink fl;
    fl.link = name;
    fl.source = l->FirstChildElement("collision") ? "collision" : "visual";
    for (const tinyxml2::XMLElement* e = l->FirstChildElement(fl.source.c_str()); e;
         e = e->NextSiblingElement(fl.source.c_str())) {
      const tinyxml2::XMLElement* g = e->FirstChildElement("geometry");
      if (g == nullptr) throw ConfigError(urdf_path, e->GetLineNum(), fl.source, "no <geometry>");
      const Pose X = originOf(e, urdf_path);
      std::string what;
      std::vector<Eigen::Vector3i> tris;
      const int base = static_cast<int>(fl.points.size());
      for (const Vec3& p : geometryPoints(g, urdf_path, urdf_dir, o, what, tris))
        fl.points.push_back(X.act(p));
      for (const Eigen::Vector3i& t : tris)
        fl.triangles.push_back(t + Eigen::Vector3i::Constant(base));
      fl.meshes.push_back(what);
    }
    if (fl.points.empty()) {
      out.no_geometry.push_back(name);
      continue;
    }
    FitOptions link_options = o.fit;
    if (std::find(o.single_links.begin(), o.single_links.end(), name) != o.single_links.end())
      link_options.max_volumes = 1;
    fl.fit = fitVolumes(fl.points, fl.triangles, link_options);
    out.links.push_back(std::move(fl));
  }
  return out;
}

std::string collisionYaml(const RobotFit& fit, const std::string& urdf_relative,
                          const std::string& srdf_relative, const ReportingOptions& r) {
  std::ostringstream y;
  y << "# Collision model of " << fit.robot_name << ", written by `tauguard fit` from "
    << fs::path(fit.urdf_path).filename().string() << " (format: docs/collision.md).\n"
    << "# Every volume encloses every vertex of its link's meshes (see the fit report).\n"
    << "# Lozenge corners are written to the nanometre (the reader takes them as an exact "
       "rectangle).\n";
  y << "robot: " << urdf_relative << "\n";
  if (!srdf_relative.empty()) y << "srdf: " << srdf_relative << "\n";
  y << "reporting: {d0: " << num(r.d0) << ", z2: " << num(r.z2) << ", margin: " << num(r.margin)
    << ", max_pairs: " << r.max_pairs << "}\n";
  y << "volumes:\n";
  for (const FittedLink& l : fit.links) {
    for (std::size_t k = 0; k < l.fit.volumes.size(); ++k) {
      const FittedVolume& v = l.fit.volumes[k];
      const std::string name =
          l.link + (l.fit.volumes.size() > 1 ? "_" + std::to_string(k + 1) : "");
      const std::string head = "  - {name: " + name;
      const std::string link = ", link: " + l.link;
      switch (v.shape) {
        case Shape::Sphere:
          y << head << link << ", type: sphere, center: " << point(v.center)
            << ", radius: " << radiusUp(v.radius) << "}\n";
          break;
        case Shape::Capsule:
          y << head << link << ", type: capsule, a: " << point(v.endA())
            << ", b: " << point(v.endB()) << ", radius: " << radiusUp(v.radius) << "}\n";
          break;
        case Shape::Lozenge: {
          const std::vector<Vec3> c = v.corners();
          y << head << link << ", type: lozenge, corners: [" << point9(c[0]) << ", " << point9(c[1])
            << ", " << point9(c[2]) << ", " << point9(c[3]) << "], radius: " << radiusUp(v.radius)
            << "}\n";
          break;
        }
      }
    }
  }
  return y.str();
}

std::string fitReport(const RobotFit& fit) {
  std::ostringstream s;
  char buf[512];
  s << "fit report: " << fit.robot_name << " (" << fit.urdf_path << ")\n";
  s << "fit = volume of the union of the link's volumes (overlaps once; midpoint rule on "
    << kUnionCells
    << " cells along\nits longest side), sum = their volumes added; excess = fit / volume of "
       "the vertices' convex hull - 1;\nmargin = the worst vertex's distance inside its volume "
       "(>= 0: every vertex enclosed)\n\n";
  std::snprintf(buf, sizeof buf, "%-28s %-9s %6s  %-44s %10s %10s %10s %8s %9s\n", "link", "source",
                "points", "volumes (core lengths, radius) [mm]", "hull[cm3]", "fit[cm3]",
                "sum[cm3]", "excess", "margin");
  s << buf;
  for (const FittedLink& l : fit.links) {
    std::string shapes;
    for (const FittedVolume& v : l.fit.volumes) {
      char d[96];
      if (v.shape == Shape::Sphere)
        std::snprintf(d, sizeof d, "sphere r%.1f", 1e3 * v.radius);
      else if (v.shape == Shape::Capsule)
        std::snprintf(d, sizeof d, "capsule %.1f r%.1f", 2e3 * v.hu, 1e3 * v.radius);
      else
        std::snprintf(d, sizeof d, "lozenge %.1fx%.1f r%.1f", 2e3 * v.hu, 2e3 * v.hv,
                      1e3 * v.radius);
      shapes += (shapes.empty() ? "" : " + ") + std::string(d);
    }
    char excess[32];
    if (l.fit.hull_volume > 0)
      std::snprintf(excess, sizeof excess, "%.1f%%", 100 * l.fit.excess);
    else
      std::snprintf(excess, sizeof excess, "flat");
    std::snprintf(buf, sizeof buf, "%-28s %-9s %6d  %-44s %10.1f %10.1f %10.1f %8s %7.3fmm\n",
                  l.link.c_str(), l.source.c_str(), l.fit.points, shapes.c_str(),
                  1e6 * l.fit.hull_volume, 1e6 * l.fit.volume, 1e6 * l.fit.volume_sum, excess,
                  1e3 * l.fit.worst_margin);
    s << buf;
  }
  std::snprintf(buf, sizeof buf, "\nlinks fitted: %zu, mean excess %.1f%%\n", fit.links.size(),
                100 * fit.meanExcess());
  s << buf;
  for (const std::string& l : fit.no_geometry) s << "no geometry (no volume): " << l << "\n";
  for (const std::string& l : fit.skipped) s << "skipped by option: " << l << "\n";
  return s.str();
}

}  // namespace tauguard::fit
