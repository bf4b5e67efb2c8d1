#pragma once
// Shared helpers for the controller tests: the default two-armed robot (justin19, required)
// and contact pairs between link-fixed points (sphere centres).
#include <Eigen/Core>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "services/contact/contact_pair.hpp"
#include "services/model/kinematics.hpp"
#include "services/model/urdf_loader.hpp"

namespace tauguard::test {

struct TestRobot {
  model::Model model;
  std::string tcp;  ///< link for the Cartesian impedance
  std::vector<std::pair<std::string, std::string>> link_pairs;  ///< candidate contact links
};

/// The default robot, config/robots/justin19.urdf (19 DOF). A missing file is an error (the
/// test fails with the path), never a silent fallback to another robot.
inline TestRobot loadTwoArmRobot() {
  const std::string justin = std::string(TAUGUARD_SOURCE_DIR) + "/config/robots/justin19.urdf";
  if (!std::filesystem::exists(justin))
    throw std::runtime_error("controller test robot not found: " + justin);
  TestRobot r;
  r.model = model::loadUrdfFile(justin);
  if (r.model.nv != 19)
    throw std::runtime_error(justin + ": expected 19 DOF, got " + std::to_string(r.model.nv));
  r.tcp = "right_tcp";
  r.link_pairs = {{"left_hand", "right_hand"},
                  {"left_tcp", "right_hand"},
                  {"head", "right_hand"},
                  {"left_hand", "right_tcp"}};
  for (const auto& [a, b] : r.link_pairs)
    if (r.model.linkIndex(a) < 0 || r.model.linkIndex(b) < 0)
      throw std::runtime_error(justin + ": test link '" + a + "' or '" + b + "' missing");
  return r;
}

/// Two spheres of radius r_a, r_b centred at link-fixed points.
struct SpherePair {
  int link_a = -1, link_b = -1;
  Eigen::Vector3d c_a = Eigen::Vector3d::Zero(),
                  c_b = Eigen::Vector3d::Zero();  ///< in the link frames
  double radius = 0.0;                            ///< r_a + r_b
};

inline ContactPair makeContact(const model::Model& m, const model::Data& d, const SpherePair& s) {
  ContactPair p;
  p.link_a = s.link_a;
  p.link_b = s.link_b;
  p.body_a = m.links[static_cast<std::size_t>(s.link_a)].body;
  p.body_b = m.links[static_cast<std::size_t>(s.link_b)].body;
  p.point_a = model::pointPosition(m, d, s.link_a, s.c_a);
  p.point_b = model::pointPosition(m, d, s.link_b, s.c_b);
  p.point_a_link = s.c_a;
  p.point_b_link = s.c_b;
  const Eigen::Vector3d v = p.point_b - p.point_a;
  p.normal = v.normalized();
  p.distance = v.norm() - s.radius;
  return p;
}

}  // namespace tauguard::test
