#include "urdf_numbers.hpp"

#include <tinyxml2.h>
#include <urdf_model/pose.h>

#include <charconv>
#include <cmath>
#include <initializer_list>
#include <string_view>
#include <vector>

#include "urdf_loader.hpp"

namespace tauguard::model {
namespace {

bool isSpace(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r';
}

/// Reads one number from the whole of \p token; on failure \p why says what is wrong.
bool parseNumber(std::string_view token, double& x, std::string& why) {
  std::string quoted(1, '\'');
  quoted.append(token);
  quoted += '\'';
  if (token.empty()) {
    why = "expected a number, got nothing";
    return false;
  }
  std::string_view digits = token;
  if (digits.front() == '+') digits.remove_prefix(1);
  const char* end = digits.data() + digits.size();
  const auto [ptr, ec] = std::from_chars(digits.data(), end, x);
  if (ec == std::errc::result_out_of_range) {
    why = quoted + " is out of the range of a double";
    return false;
  }
  if (ec != std::errc() || ptr != end) {
    why = quoted + " is not a number";
    if (token.find(',') != std::string_view::npos)
      why += " (the decimal separator is '.'; numbers are separated by spaces)";
    else if (ec == std::errc())
      why += " (a number followed by '" + std::string(ptr, end) + "')";
    return false;
  }
  if (!std::isfinite(x)) {
    why = "must be a finite number, got " + quoted;
    return false;
  }
  return true;
}

std::string values(std::size_t n) {
  return std::to_string(n) + (n == 1 ? " value" : " values");
}

std::vector<std::string_view> tokens(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && isSpace(s[i])) ++i;
    const std::size_t start = i;
    while (i < s.size() && !isSpace(s[i])) ++i;
    if (i > start) out.push_back(s.substr(start, i - start));
  }
  return out;
}

/// Reads the numeric attributes of one element, naming it in every message as
/// "<source>:<line>: <owner><path>: attribute 'a': reason".
class ElementReader {
 public:
  ElementReader(const tinyxml2::XMLElement& e, std::string where, const std::string& source)
      : e_(e), where_(std::move(where)), source_(source) {}

  [[noreturn]] void fail(const std::string& reason) const {
    throw ModelError(source_ + ":" + std::to_string(e_.GetLineNum()) + ": " + where_ + ": " +
                     reason);
  }
  [[noreturn]] void failAttribute(const char* name, const std::string& reason) const {
    const char* value = e_.Attribute(name);
    fail(std::string("attribute '") + name + "'" +
         (value ? std::string("=\"") + value + "\"" : std::string()) + ": " + reason);
  }

  /// Every attribute of the element is one of \p known.
  void onlyAttributes(std::initializer_list<const char*> known) const {
    for (const tinyxml2::XMLAttribute* a = e_.FirstAttribute(); a; a = a->Next()) {
      bool ok = false;
      for (const char* k : known) ok = ok || std::string_view(a->Name()) == k;
      if (ok) continue;
      std::string list;
      for (const char* k : known) list += std::string(list.empty() ? "" : ", ") + k;
      fail(std::string("unknown attribute '") + a->Name() + "' (" + e_.Name() + " takes " + list +
           ")");
    }
  }

  bool has(const char* name) const { return e_.Attribute(name) != nullptr; }

  double number(const char* name) const {
    const char* text = e_.Attribute(name);
    if (!text) failAttribute(name, "missing (a number is required)");
    const auto t = tokens(text);
    if (t.size() != 1) failAttribute(name, "expected one number, got " + values(t.size()));
    double x = 0.0;
    std::string why;
    if (!parseNumber(t[0], x, why)) failAttribute(name, why);
    return x;
  }
  double number(const char* name, double fallback) const {
    return has(name) ? number(name) : fallback;
  }

  Vector3 vector3(const char* name) const {
    const char* text = e_.Attribute(name);
    if (!text) failAttribute(name, "missing (three numbers are required)");
    const auto t = tokens(text);
    if (t.size() != 3)
      failAttribute(name,
                    "expected 3 numbers separated by spaces, got " + values(t.size()) +
                        (std::string_view(text).find(',') != std::string_view::npos
                             ? " (numbers are separated by spaces; the decimal separator is '.')"
                             : ""));
    Vector3 v;
    for (int i = 0; i < 3; ++i) {
      std::string why;
      if (!parseNumber(t[static_cast<std::size_t>(i)], v[i], why)) failAttribute(name, why);
    }
    return v;
  }
  Vector3 vector3(const char* name, const Vector3& fallback) const {
    return has(name) ? vector3(name) : fallback;
  }

  double positive(const char* name) const {
    const double x = number(name);
    if (!(x > 0.0)) failAttribute(name, "must be > 0");
    return x;
  }
  double nonNegative(const char* name, double fallback) const {
    const double x = number(name, fallback);
    if (!(x >= 0.0)) failAttribute(name, "must be >= 0");
    return x;
  }

  const std::string& where() const { return where_; }

 private:
  const tinyxml2::XMLElement& e_;
  std::string where_;
  const std::string& source_;
};

std::string nameOf(const tinyxml2::XMLElement& e) {
  const char* n = e.Attribute("name");
  return n ? n : "";
}

/// At most one child element called \p name; returns it or nullptr.
const tinyxml2::XMLElement* single(const tinyxml2::XMLElement& parent, const char* name,
                                   const std::string& where, const std::string& source) {
  const tinyxml2::XMLElement* first = parent.FirstChildElement(name);
  if (first) {
    if (const tinyxml2::XMLElement* second = first->NextSiblingElement(name))
      throw ModelError(source + ":" + std::to_string(second->GetLineNum()) + ": " + where +
                       ": a second <" + name + "> (the first is on line " +
                       std::to_string(first->GetLineNum()) +
                       "); URDF readers keep only one, so the other's numbers would be lost");
  }
  return first;
}

void readOrigin(const tinyxml2::XMLElement* origin, const std::string& where,
                const std::string& source, Vector3& xyz, Vector3& rpy) {
  if (!origin) return;
  const ElementReader r(*origin, where + "<origin>", source);
  r.onlyAttributes({"xyz", "rpy"});
  xyz = r.vector3("xyz", Vector3::Zero());
  rpy = r.vector3("rpy", Vector3::Zero());
}

InertialNumbers readInertial(const tinyxml2::XMLElement& inertial, const std::string& link_where,
                             const std::string& source) {
  const std::string where = link_where + "<inertial>";
  InertialNumbers n;
  n.line = inertial.GetLineNum();
  for (const tinyxml2::XMLElement* c = inertial.FirstChildElement(); c;
       c = c->NextSiblingElement()) {
    const std::string_view name = c->Name();
    if (name != "origin" && name != "mass" && name != "inertia")
      throw ModelError(source + ":" + std::to_string(c->GetLineNum()) + ": " + where +
                       ": unknown element <" + std::string(name) +
                       "> (<inertial> holds <origin>, <mass> and <inertia>)");
  }
  readOrigin(single(inertial, "origin", where, source), where, source, n.xyz, n.rpy);
  const tinyxml2::XMLElement* mass = single(inertial, "mass", where, source);
  if (!mass)
    throw ModelError(source + ":" + std::to_string(n.line) + ": " + where +
                     ": missing <mass value=\"...\"/>");
  {
    const ElementReader r(*mass, where + "<mass>", source);
    r.onlyAttributes({"value"});
    n.mass = r.number("value");
    if (!(n.mass >= 0.0)) r.failAttribute("value", "mass must be >= 0");
  }
  const tinyxml2::XMLElement* inertia = single(inertial, "inertia", where, source);
  if (!inertia)
    throw ModelError(source + ":" + std::to_string(n.line) + ": " + where +
                     ": missing <inertia ixx=... ixy=... ixz=... iyy=... iyz=... izz=.../>");
  const ElementReader r(*inertia, where + "<inertia>", source);
  r.onlyAttributes({"ixx", "ixy", "ixz", "iyy", "iyz", "izz"});
  n.ixx = r.number("ixx");
  n.ixy = r.number("ixy");
  n.ixz = r.number("ixz");
  n.iyy = r.number("iyy");
  n.iyz = r.number("iyz");
  n.izz = r.number("izz");
  return n;
}

void readGeometry(const tinyxml2::XMLElement& geometry, const std::string& where,
                  const std::string& source) {
  for (const tinyxml2::XMLElement* shape = geometry.FirstChildElement(); shape;
       shape = shape->NextSiblingElement()) {
    const std::string_view type = shape->Name();
    const ElementReader r(*shape, where + "<" + std::string(type) + ">", source);
    if (type == "box") {
      r.onlyAttributes({"size"});
      const Vector3 size = r.vector3("size");
      if (!(size.minCoeff() > 0.0)) r.failAttribute("size", "every side must be > 0");
    } else if (type == "sphere") {
      r.onlyAttributes({"radius"});
      r.positive("radius");
    } else if (type == "cylinder" || type == "capsule") {
      r.onlyAttributes({"radius", "length"});
      r.positive("radius");
      if (!r.has("length")) r.failAttribute("length", "missing (a number is required)");
      if (type == "cylinder")
        r.positive("length");
      else
        r.nonNegative("length", 0.0);  // a capsule of length 0 is a sphere
    } else if (type == "mesh") {
      r.onlyAttributes({"filename", "scale"});
      if (!r.has("filename")) r.failAttribute("filename", "missing");
      const Vector3 scale = r.vector3("scale", Vector3::Ones());
      if (!(scale.cwiseAbs().minCoeff() > 0.0))
        r.failAttribute("scale", "a scale factor of 0 flattens the mesh");
    }
    // Other shapes are refused by urdfdom (and by the collision model) with their own message.
  }
}

JointNumbers readJoint(const tinyxml2::XMLElement& joint, const std::string& source) {
  const std::string where = "<joint name=\"" + nameOf(joint) + "\">";
  JointNumbers n;
  n.line = joint.GetLineNum();
  readOrigin(single(joint, "origin", where, source), where, source, n.xyz, n.rpy);
  if (const tinyxml2::XMLElement* axis = single(joint, "axis", where, source)) {
    const ElementReader r(*axis, where + "<axis>", source);
    r.onlyAttributes({"xyz"});
    n.axis = r.vector3("xyz", Vector3::UnitX());
    // A fixed joint's axis is unused (TALOS writes 0 0 0 there); a moving one needs a direction.
    const char* type = joint.Attribute("type");
    const bool moves =
        type && (std::string_view(type) == "revolute" || std::string_view(type) == "continuous" ||
                 std::string_view(type) == "prismatic");
    if (moves && !(n.axis.norm() > 1e-12)) r.failAttribute("xyz", "axis must be a non-zero vector");
  }
  if (const tinyxml2::XMLElement* limit = single(joint, "limit", where, source)) {
    const ElementReader r(*limit, where + "<limit>", source);
    r.onlyAttributes({"lower", "upper", "effort", "velocity"});
    n.has_limit = true;
    n.lower = r.number("lower", 0.0);
    n.upper = r.number("upper", 0.0);
    n.effort = r.number("effort");
    n.velocity = r.number("velocity");
    if (!(n.effort >= 0.0)) r.failAttribute("effort", "effort and velocity limits must be >= 0");
    if (!(n.velocity >= 0.0))
      r.failAttribute("velocity", "effort and velocity limits must be >= 0");
  }
  if (const tinyxml2::XMLElement* dynamics = single(joint, "dynamics", where, source)) {
    const ElementReader r(*dynamics, where + "<dynamics>", source);
    // Other attributes are allowed here: Franka's URDFs add D, K, mu_coulomb, mu_viscous.
    n.damping = r.nonNegative("damping", 0.0);
    n.friction = r.nonNegative("friction", 0.0);
  }
  if (const tinyxml2::XMLElement* mimic = single(joint, "mimic", where, source)) {
    const ElementReader r(*mimic, where + "<mimic>", source);
    r.onlyAttributes({"joint", "multiplier", "offset"});
    if (!r.has("joint")) r.failAttribute("joint", "missing (the name of the joint mimicked)");
    n.has_mimic = true;
    n.mimic_joint = mimic->Attribute("joint");
    n.mimic_multiplier = r.number("multiplier", 1.0);
    n.mimic_offset = r.number("offset", 0.0);
  }
  return n;
}

}  // namespace

UrdfNumbers readUrdfNumbers(const tinyxml2::XMLElement& robot, const std::string& source) {
  UrdfNumbers numbers;
  for (const tinyxml2::XMLElement* link = robot.FirstChildElement("link"); link;
       link = link->NextSiblingElement("link")) {
    const std::string where = "<link name=\"" + nameOf(*link) + "\">";
    if (const tinyxml2::XMLElement* inertial = single(*link, "inertial", where, source))
      numbers.inertial[nameOf(*link)] = readInertial(*inertial, where, source);
    int k = 0;
    for (const tinyxml2::XMLElement* col = link->FirstChildElement("collision"); col;
         col = col->NextSiblingElement("collision"), ++k) {
      const std::string cwhere = where + "<collision> #" + std::to_string(k);
      Vector3 xyz, rpy;
      readOrigin(single(*col, "origin", cwhere, source), cwhere, source, xyz, rpy);
      if (const tinyxml2::XMLElement* geometry = single(*col, "geometry", cwhere, source))
        readGeometry(*geometry, cwhere + "<geometry>", source);
    }
  }
  for (const tinyxml2::XMLElement* joint = robot.FirstChildElement("joint"); joint;
       joint = joint->NextSiblingElement("joint"))
    numbers.joints[nameOf(*joint)] = readJoint(*joint, source);
  return numbers;
}

Matrix3 rotationFromRpy(const Vector3& rpy) {
  urdf::Rotation r;
  r.setFromRPY(rpy.x(), rpy.y(), rpy.z());
  return Eigen::Quaterniond(r.w, r.x, r.y, r.z).normalized().toRotationMatrix();
}

}  // namespace tauguard::model
