/// \file
/// libFuzzer target: the URDF loader (services/model/urdf_loader.hpp, model::loadUrdfString).
///
/// Fine: a ModelError. A bug: any other exception, a crash or sanitizer report, or an accepted
/// model that breaks the Model invariants (model.hpp): sizes, parent[k] < k, finite placements
/// with orthonormal rotations, unit axes, finite non-negative masses, finite inertias, limits
/// without NaN (lower <= upper, +-inf allowed), and - when every number in it is of sane
/// magnitude - finite M, g and c at q = 0.

#include <cstdint>
#include <string>

#include "fuzz/fuzz_common.hpp"
#include "services/model/dynamics.hpp"
#include "services/model/kinematics.hpp"
#include "services/model/urdf_loader.hpp"

using namespace tauguard;
using tauguard::fuzz::bug;
using tauguard::fuzz::require;

namespace {

double magnitude(const model::SE3& X) {
  return std::max(X.R.cwiseAbs().maxCoeff(), X.p.cwiseAbs().maxCoeff());
}

void requirePlacement(const model::SE3& X, const std::string& what) {
  fuzz::requireAllFinite(X.R, what + " rotation");
  fuzz::requireAllFinite(X.p, what + " translation");
  const double err = (X.R.transpose() * X.R - model::Matrix3::Identity()).cwiseAbs().maxCoeff();
  require(err < 1e-9, what + " rotation is not orthonormal (error " + std::to_string(err) + ")");
}

void checkModel(const model::Model& m) {
  const auto n = static_cast<std::size_t>(m.nv);
  require(m.nv >= 0, "nv < 0");
  require(m.joints.size() == n && m.parent.size() == n && m.X_parent_joint.size() == n &&
              m.axis.size() == n && m.inertia.size() == n && m.depth.size() == n,
          "per-joint vectors do not have nv entries");
  double biggest = 0.0;  // largest absolute number in the model
  for (std::size_t k = 0; k < n; ++k) {
    const std::string j = "joint " + std::to_string(k) + " '" + m.joints[k].name + "'";
    require(m.parent[k] >= -1 && m.parent[k] < static_cast<int>(k),
            j + ": parent[k] must be in [-1, k)");
    requirePlacement(m.X_parent_joint[k], j + " X_parent_joint");
    biggest = std::max(biggest, magnitude(m.X_parent_joint[k]));
    fuzz::requireAllFinite(m.axis[k], j + " axis");
    require(std::abs(m.axis[k].norm() - 1.0) < 1e-9, j + " axis is not a unit vector");
    const model::Inertia& I = m.inertia[k];
    fuzz::requireFinite(I.mass, j + " body mass");
    require(I.mass >= 0.0, j + " body mass < 0");
    fuzz::requireAllFinite(I.com, j + " body com");
    fuzz::requireAllFinite(I.I_com, j + " body inertia");
    biggest =
        std::max({biggest, I.mass, I.com.cwiseAbs().maxCoeff(), I.I_com.cwiseAbs().maxCoeff()});
    const model::JointInfo& ji = m.joints[k];
    require(!std::isnan(ji.lower) && !std::isnan(ji.upper), j + " limits are NaN");
    require(ji.lower <= ji.upper, j + " lower > upper");
    require(!std::isnan(ji.velocity_limit) && ji.velocity_limit >= 0.0,
            j + " velocity limit NaN or < 0");
    require(!std::isnan(ji.effort_limit) && ji.effort_limit >= 0.0, j + " effort limit NaN or < 0");
    require(!std::isnan(ji.damping) && !std::isnan(ji.friction), j + " damping/friction NaN");
  }
  fuzz::requireFinite(m.baseMass, "base mass");
  for (const model::Link& l : m.links) {
    require(l.body >= -1 && l.body < m.nv, "link '" + l.name + "' body out of range");
    requirePlacement(l.X_body_link, "link '" + l.name + "' X_body_link");
    biggest = std::max(biggest, magnitude(l.X_body_link));
  }
  require(m.linkIndex(m.root_link) >= 0, "root link is not in links");

  if (biggest > 1e50) return;  // products of such numbers may overflow: not the loader's business
  model::Data d(m);
  const model::VectorX q = model::VectorX::Zero(m.nv);
  const model::VectorX qd = model::VectorX::Ones(m.nv);
  model::computeAll(m, d, q, qd);
  model::computeGravity(m, d);
  fuzz::requireAllFinite(d.M, "M(0)");
  fuzz::requireAllFinite(d.g, "g(0)");
  fuzz::requireAllFinite(d.c, "c(0, 1)");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fuzz::entry(data, size, [&] {
    const std::string xml(reinterpret_cast<const char*>(data), size);
    model::Model m;
    const bool ok = fuzz::runExpecting<model::ModelError>(
        [&] { m = model::loadUrdfString(xml, "fuzz.urdf"); }, "model::loadUrdfString");
    if (ok) checkModel(m);
  });
}
