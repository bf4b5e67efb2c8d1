#include "identity.hpp"

#include <cstdio>

namespace tauguard::node {

std::uint64_t fnv1a(std::string_view bytes, std::uint64_t h) {
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

std::uint64_t robotId(const std::string& name, const std::vector<std::string>& joints,
                      const std::vector<std::string>& links) {
  const std::string_view nul("\0", 1);
  std::uint64_t h = fnv1a(name);
  h = fnv1a(nul, h);
  for (const auto& j : joints) h = fnv1a(nul, fnv1a(j, h));
  h = fnv1a(nul, h);
  for (const auto& l : links) h = fnv1a(nul, fnv1a(l, h));
  return h;
}

RobotIdentity robotIdentity(const model::Model& model) {
  RobotIdentity r;
  r.name = model.name;
  for (const auto& j : model.joints) r.joints.push_back(j.name);
  for (const auto& l : model.links) r.links.push_back(l.name);
  r.id = robotId(r.name, r.joints, r.links);
  return r;
}

RobotIdentity robotIdentity(const std::string& name, const std::string& joints,
                            const std::string& links, std::uint64_t id) {
  RobotIdentity r;
  r.name = name;
  r.joints = splitNames(joints);
  r.links = splitNames(links);
  r.id = id;
  return r;
}

std::string joinNames(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i) s += (i ? "," : "") + names[i];
  return s;
}

std::vector<std::string> splitNames(const std::string& joined) {
  std::vector<std::string> out;
  if (joined.empty()) return out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = joined.find(',', start);
    out.push_back(
        joined.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) return out;
    start = comma + 1;
  }
}

namespace {

std::string hex(std::uint64_t v) {
  char b[24];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(v));
  return b;
}

std::string describe(const RobotIdentity& r) {
  return "'" + r.name + "' (" + std::to_string(r.joints.size()) + " joints, " +
         std::to_string(r.links.size()) + " links, id " + hex(r.id) + ")";
}

/// The first position where two name lists differ, as "joint 3: 'a' vs 'b'"; "" if equal.
std::string firstDifference(const char* kind, const std::vector<std::string>& a,
                            const std::vector<std::string>& b) {
  const std::size_t n = std::max(a.size(), b.size());
  for (std::size_t i = 0; i < n; ++i) {
    const std::string x = i < a.size() ? "'" + a[i] + "'" : "none",
                      y = i < b.size() ? "'" + b[i] + "'" : "none";
    if (x != y) return std::string(kind) + " " + std::to_string(i) + ": " + x + " vs " + y;
  }
  return "";
}

}  // namespace

std::string robotMismatch(const std::string& what_a, const RobotIdentity& a,
                          const std::string& what_b, const RobotIdentity& b) {
  if (a.id == b.id && a.name == b.name && a.joints == b.joints && a.links == b.links) return "";
  std::string s = what_a + " is " + describe(a) + " but " + what_b + " is " + describe(b);
  std::string d = firstDifference("joint", a.joints, b.joints);
  if (d.empty()) d = firstDifference("link", a.links, b.links);
  if (!d.empty())
    s += "; first difference at " + d;
  else if (a.name != b.name)
    s += "; the robot names differ";
  else
    s += "; the ids differ (the same names hashed differently: a different tauguard version?)";
  return s;
}

std::string reachMismatch(const ControllerNeeds& controller, const CollisionIdentity& collision) {
  if (collision.reporting_distance >= controller.reach - 1e-12) return "";
  char b[400];
  std::snprintf(b, sizeof b,
                "the controller's law acts up to %.4f m (max(d0, z2)) but the collision server "
                "(%s) reports pairs only up to "
                "%.4f m (its reporting distance): pairs in between would act with a force and are "
                "never reported",
                controller.reach, collision.source.c_str(), collision.reporting_distance);
  return b;
}

std::vector<std::string> systemMismatches(const RobotIdentity* bridge,
                                          const CollisionIdentity* collision,
                                          const ControllerNeeds* controller) {
  std::vector<std::string> out;
  auto add = [&](std::string s) {
    if (!s.empty()) out.push_back(std::move(s));
  };
  if (bridge && collision)
    add(robotMismatch("the bridge's robot", *bridge, "the collision model's robot",
                      collision->robot));
  if (bridge && controller)
    add(robotMismatch("the bridge's robot", *bridge, "the controller's robot", controller->robot));
  if (controller && collision) {
    add(robotMismatch("the controller's robot", controller->robot, "the collision model's robot",
                      collision->robot));
    add(reachMismatch(*controller, *collision));
  }
  return out;
}

}  // namespace tauguard::node
