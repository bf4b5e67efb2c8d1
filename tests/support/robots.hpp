#pragma once
// Robot descriptions used as test inputs, and random states within their limits.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <ostream>
#include <random>
#include <string>
#include <vector>

#include "services/model/model.hpp"

namespace tauguard::test {

struct RobotFile {
  std::string name;
  std::string path;
  bool mujoco_loads;    ///< MuJoCo 2.2.2 can load it (geometry stripped where noted)
  bool strip_geometry;  ///< strip <collision>/<visual> before handing it to MuJoCo
};

inline std::string sharedRobot(const std::string& rel) {
  return std::string(TAUGUARD_SHARED_DIR) + "/robots/" + rel;
}
inline std::string configRobot(const std::string& rel) {
  return std::string(TAUGUARD_SOURCE_DIR) + "/config/robots/" + rel;
}

/// Whether \p path is a third-party robot file of ../shared (TAUGUARD_SHARED_DIR) that is missing:
/// a clone of the project alone has no ../shared. Files of the project itself never count.
inline bool missingSharedFile(const std::string& path) {
  const std::string shared = std::string(TAUGUARD_SHARED_DIR) + "/";
  return path.compare(0, shared.size(), shared) == 0 && !std::filesystem::exists(path);
}

/// Skips the current test, with one line saying why, when \p path (a third-party robot of
/// ../shared) is not there; ctest counts it as skipped.
#define TAUGUARD_SKIP_WITHOUT_SHARED(path)                                                       \
  do {                                                                                           \
    const std::string tauguard_shared_path_ = (path);                                            \
    if (::tauguard::test::missingSharedFile(tauguard_shared_path_))                              \
      GTEST_SKIP() << tauguard_shared_path_                                                      \
                   << " not found: a third-party robot of ../shared/robots "                     \
                   << "(TAUGUARD_SHARED_DIR), which a clone of the project alone does not have"; \
  } while (0)

/// The Panda of ../shared/robots (tests/services/collision/data/panda.collision.yaml names it).
inline std::string sharedPanda() {
  return sharedRobot("panda/panda_collision.urdf");
}

inline void PrintTo(const RobotFile& r, std::ostream* os) {
  *os << r.name;
}

/// Every third-party robot in ../shared/robots and the default robots.
/// TALOS: MuJoCo 2.2.2 refuses it (an upstream inertia violates A + B >= C), so it is only
/// checked against our own independent identities, not against MuJoCo.
/// Baxter: MuJoCo cannot read its COLLADA meshes; with geometry stripped it loads, and the
/// dynamics do not depend on geometry (inertiafromgeom="false").
inline std::vector<RobotFile> allRobots() {
  return {
      {"panda_collision", sharedRobot("panda/panda_collision.urdf"), true, false},
      {"panda", sharedRobot("panda/panda.urdf"), true, false},
      {"yumi", sharedRobot("yumi/yumi.urdf"), true, false},
      {"baxter", sharedRobot("baxter/baxter.urdf"), true, true},
      {"talos", sharedRobot("talos/talos_reduced_box.urdf"), false, false},
      {"justin19", configRobot("justin19.urdf"), true, false},
      {"justin_hands", configRobot("justin_hands.urdf"), true, false},
  };
}

/// A configuration drawn uniformly within the joint limits (continuous joints: [-pi, pi]).
inline Eigen::VectorXd randomConfiguration(const model::Model& m, std::mt19937& rng) {
  Eigen::VectorXd q(m.nv);
  for (int k = 0; k < m.nv; ++k) {
    double lo = m.joints[k].lower, hi = m.joints[k].upper;
    if (!std::isfinite(lo)) lo = -3.14159;
    if (!std::isfinite(hi)) hi = 3.14159;
    q[k] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q;
}

inline Eigen::VectorXd randomVector(int n, double amplitude, std::mt19937& rng) {
  Eigen::VectorXd v(n);
  std::uniform_real_distribution<double> u(-amplitude, amplitude);
  for (int k = 0; k < n; ++k) v[k] = u(rng);
  return v;
}

}  // namespace tauguard::test
