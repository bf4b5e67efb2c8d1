#pragma once
/// \file
/// The same URDF the controller uses, loaded into MuJoCo with conventions matched to
/// tauguard's model, for the simulator and for cross-checking the dynamics.
///
/// Matched conventions (MuJoCo 2.2.2 compiler attributes set in a <mujoco> element that
/// replaces any the file has):
///  - inertiafromgeom="false": inertias only from <inertial>, never from geometry;
///  - fusestatic="false": links behind fixed joints stay MuJoCo bodies welded to their parent
///    (the same dynamics as tauguard's merged bodies). Fusing them would make MuJoCo
///    re-diagonalise the combined inertia with its iterative 3x3 eigensolver, which limits
///    M(q) to about 1e-8 relative; for the same reason every <inertial> is handed over in its
///    principal axes, computed in double precision (see toPrincipalAxes);
///  - balanceinertia="false": inertias are used as given (MuJoCo then refuses inertias that
///    violate A + B >= C, which tauguard accepts with a warning);
///  - no armature (MuJoCo's URDF import adds none) and joint damping/friction only act as
///    passive forces, so neither changes qM nor qfrc_bias;
///  - gravity (0, 0, -9.81) as in tauguard::model::Model.
/// Joints are matched by name, never by index.

#include <mujoco/mujoco.h>

#include <memory>
#include <stdexcept>
#include <string>

namespace tauguard::sim {

struct MujocoModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct MujocoDataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using MujocoModelPtr = std::unique_ptr<mjModel, MujocoModelDeleter>;
using MujocoDataPtr = std::unique_ptr<mjData, MujocoDataDeleter>;

class MujocoLoadError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct MujocoUrdfOptions {
  /// Drop <collision> and <visual> elements: dynamics only (needed for files whose meshes
  /// MuJoCo cannot read, e.g. COLLADA).
  bool strip_geometry = false;
  double timestep = 0.001;  ///< [s]
  /// MuJoCo's own URDF default: merge fixed-joint links into their parent body. Faster, but
  /// the merged inertia passes MuJoCo's iterative eigensolver (~1e-8 relative in M); off
  /// for cross-checks and simulation, on for fair speed comparisons.
  bool fuse_static = false;
};

/// Loads a URDF file into MuJoCo with the conventions above. Relative mesh paths resolve
/// against the URDF's folder. \throws MujocoLoadError with MuJoCo's message and the file.
MujocoModelPtr loadMujocoFromUrdf(const std::string& urdf_path,
                                  const MujocoUrdfOptions& options = {});

}  // namespace tauguard::sim
