/// \file
/// libFuzzer target: the controller parameter loader (controller/parameters.hpp,
/// controller::loadConfigString).
///
/// Fine: a tauguard::ConfigError. A bug: any other exception (e.g. a yaml-cpp exception escaping
/// the loader), a crash or sanitizer report, or an accepted Config that breaks what the schema
/// promises: finite numbers, F_max, d0 > 0, z2 > z1 >= 0 with a finite N'_max, sigma_hi > sigma_lo
/// >= 0, max_pairs in 1..1024; and the functions the law evaluates with it - the transition
/// shaping N_des(z) in [0, 1] with a finite slope, the repulsive field V, F, k - finite over
/// the whole range they are used on.

#include <cstdint>
#include <string>

#include "controller/parameters.hpp"
#include "controller/repulsive_potential.hpp"
#include "controller/transition_shaping.hpp"
#include "fuzz/fuzz_common.hpp"

using namespace tauguard;
using tauguard::fuzz::require;

namespace {

void checkShaping(const controller::TransitionShaping& s, const std::string& w) {
  fuzz::requireFinite(s.z1, w + ".z1");
  fuzz::requireFinite(s.z2, w + ".z2");
  require(s.z1 >= 0.0 && s.z2 > s.z1, w + ": must have z2 > z1 >= 0");
  fuzz::requireFinite(controller::maxSlope(s), w + ": N'_max");
  const double zs[] = {
      0.0, s.z1, 0.5 * (s.z1 + s.z2), s.z1 + 0.25 * (s.z2 - s.z1), s.z2, 2.0 * s.z2 + 1.0};
  for (double z : zs) {
    const double N = controller::nullSpaceGain(s, z);
    fuzz::requireFinite(N, w + ": N_des(" + std::to_string(z) + ")");
    require(N >= 0.0 && N <= 1.0, w + ": N_des outside [0, 1]");
    fuzz::requireFinite(controller::nullSpaceGainSlope(s, z),
                        w + ": dN_des/dz(" + std::to_string(z) + ")");
  }
}

void checkField(const controller::RepulsiveParams& p, const std::string& w) {
  fuzz::requireFinite(p.F_max, w + ".F_max");
  fuzz::requireFinite(p.d0, w + ".d0");
  require(p.F_max > 0.0 && p.d0 > 0.0, w + ": F_max and d0 must be > 0");
  const double ds[] = {-0.01, 0.0, 0.5 * p.d0, p.d0};
  for (double d : ds) {
    const controller::RepulsiveEval e = controller::evaluateRepulsive(p, d);
    const std::string at = w + " at d = " + std::to_string(d);
    fuzz::requireFinite(e.V, at + ": V");
    fuzz::requireFinite(e.F, at + ": F");
    fuzz::requireFinite(e.k, at + ": k");
  }
}

void checkConfig(const controller::Config& c) {
  require(c.max_pairs >= 1 && c.max_pairs <= 1024, "collision.max_pairs out of range");
  checkField(c.potential, "collision");
  fuzz::requireFinite(c.zeta, "collision.zeta");
  require(c.zeta >= 0.0, "collision.zeta < 0");
  checkShaping(c.shaping, "transition");
  fuzz::requireFinite(c.rank.sigma_lo, "transition.sigma_lo");
  fuzz::requireFinite(c.rank.sigma_hi, "transition.sigma_hi");
  require(c.rank.sigma_lo >= 0.0 && c.rank.sigma_hi > c.rank.sigma_lo,
          "transition: must have sigma_hi > sigma_lo >= 0");
  fuzz::requireFinite(c.classical_epsilon, "classical_epsilon");
  require(c.classical_epsilon > 0.0, "classical_epsilon <= 0");
  checkField(c.joint_limits.field, "joint_limits");
  fuzz::requireFinite(c.joint_limits.zeta, "joint_limits.zeta");
  checkShaping(c.joint_limits.shaping, "joint_limits");
  for (double v : {c.cartesian.K_t, c.cartesian.K_r, c.cartesian.zeta, c.cartesian.lambda_reg,
                   c.posture.stiffness, c.posture.zeta}) {
    fuzz::requireFinite(v, "cartesian/posture gain");
    require(v >= 0.0, "cartesian/posture gain < 0");
  }
  require(!c.cartesian.enabled || !c.cartesian.link.empty(), "cartesian enabled without a link");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fuzz::entry(data, size, [&] {
    const std::string yaml(reinterpret_cast<const char*>(data), size);
    controller::Config c;
    const bool ok = fuzz::runExpecting<ConfigError>(
        [&] { c = controller::loadConfigString(yaml, "fuzz_controller.yaml"); },
        "controller::loadConfigString");
    if (ok) checkConfig(c);
  });
}
