// YAML parameters: defaults = Table III #2; every bad value names file, field and reason.
#include <gtest/gtest.h>

#include <string>

#include "tests/support/config_error.hpp"
#include "controller/parameters.hpp"

using namespace tauguard::controller;

namespace {
const std::string kFile = std::string(TAUGUARD_SOURCE_DIR) + "/config/controller.yaml";

const char* kMinimal = R"(
collision: {F_max: 30.0, d0: 0.10, zeta: 0.5, max_pairs: 64}
transition: {z1: 0.05, z2: 0.13}
cartesian: {enabled: true, link: right_tcp, K_t: 500, K_r: 100}
)";

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto i = s.find(from);
  EXPECT_NE(i, std::string::npos) << from;
  if (i != std::string::npos) s.replace(i, from.size(), to);
  return s;
}

/// Loads and expects a ConfigError naming the source, the field and (part of) the reason.
void expectError(const std::string& yaml, const std::string& field, const std::string& reason) {
  try {
    loadConfigString(yaml, "test.yaml");
    ADD_FAILURE() << "no error for " << field;
  } catch (const tauguard::ConfigError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.file(), "test.yaml");
    EXPECT_EQ(e.field(), field) << what;
    EXPECT_NE(e.reason().find(reason), std::string::npos) << what;
    EXPECT_NE(what.find("test.yaml"), std::string::npos);
    EXPECT_NE(what.find(field), std::string::npos);
  }
}
}  // namespace

TEST(Parameters, DefaultFileIsTableIIIExperiment2) {
  const Config c = loadConfigFile(kFile);
  EXPECT_DOUBLE_EQ(c.potential.F_max, 30.0);
  EXPECT_DOUBLE_EQ(c.potential.d0, 0.10);
  EXPECT_DOUBLE_EQ(c.zeta, 0.5);
  EXPECT_DOUBLE_EQ(c.shaping.z1, 0.05);
  EXPECT_DOUBLE_EQ(c.shaping.z2, 0.13);
  EXPECT_NEAR(maxSlope(c.shaping), 18.75, 1e-12);
  EXPECT_DOUBLE_EQ(c.cartesian.K_t, 500.0);
  EXPECT_DOUBLE_EQ(c.cartesian.K_r, 100.0);
  EXPECT_EQ(c.cartesian.link, "right_tcp");
  EXPECT_EQ(c.mode, ProjectionMode::Shaped);
  EXPECT_EQ(c.form, PairForm::TwoRow);
  EXPECT_EQ(c.priority, PriorityOrder::Identity);
  EXPECT_GE(c.max_pairs, 35);
  EXPECT_DOUBLE_EQ(c.safe_joint_damping, 2.0);  // D_safe, as the bridge's safe torque
}

TEST(Parameters, SafeJointDampingIsRead) {
  EXPECT_DOUBLE_EQ(
      loadConfigString(std::string(kMinimal) + "safe_joint_damping: 3.5\n", "x").safe_joint_damping,
      3.5);
  EXPECT_DOUBLE_EQ(loadConfigString(kMinimal, "x").safe_joint_damping, Config{}.safe_joint_damping);
}

TEST(Parameters, AlternativeTransitionSpecifications) {
  Config c = loadConfigString(replace(kMinimal, "z2: 0.13", "N_prime_max: 9.375"), "x");
  EXPECT_NEAR(c.shaping.z2, 0.05 + 0.16, 1e-12);
  c = loadConfigString(replace(kMinimal, "z2: 0.13",
                               "torque_rate: {tau_dot_max: 60, z_dot_max: 0.25, tau_sec_max: 20}"),
                       "x");
  EXPECT_NEAR(c.shaping.z2, 0.05 + 1.5 / 12.0, 1e-12);  // Eq. (39): N' = 12 1/m
  c = loadConfigString(replace(kMinimal, "z2: 0.13", "z2: 0.13, N_prime_max: 18.8"),
                       "x");  // Table III, consistent
  EXPECT_DOUBLE_EQ(c.shaping.z2, 0.13);
  c = loadConfigString(replace(kMinimal, "z1: 0.05", "shape: affine, z1: 0.05"), "x");
  EXPECT_EQ(c.shaping.shape, TransitionShape::Affine);
}

TEST(Parameters, BadValuesNameFileFieldAndReason) {
  expectError(replace(kMinimal, "K_t: 500", "K_t: -500"), "cartesian.K_t", "must be >= 0");
  expectError(replace(kMinimal, "F_max: 30.0", "F_max: -1"), "collision.F_max", "must be > 0");
  expectError(replace(kMinimal, "zeta: 0.5", "zeta: -0.5"), "collision.zeta", "must be >= 0");
  expectError(replace(kMinimal, "z2: 0.13", "z2: 0.05"), "transition.z2",
              "must be > transition.z1");
  expectError(replace(kMinimal, "z2: 0.13", "z2: 0.01"), "transition.z2",
              "must be > transition.z1");
  expectError(replace(kMinimal, "F_max: 30.0, ", ""), "collision.F_max", "missing (required)");
  expectError(replace(kMinimal, "z2: 0.13", ""), "transition.z2", "missing");
  expectError(
      replace(kMinimal, "cartesian: {enabled: true, link: right_tcp, K_t: 500, K_r: 100}", ""),
      "cartesian", "missing (required)");
  expectError(replace(kMinimal, "d0: 0.10", "d0: ten"), "collision.d0", "must be a number");
  expectError(replace(kMinimal, "d0: 0.10", "d0: .nan"), "collision.d0", "finite");
  expectError(replace(kMinimal, "max_pairs: 64", "max_pairs: 0"), "collision.max_pairs", "1..1024");
  expectError(replace(kMinimal, "max_pairs: 64", "max_pairs: 64, F_mx: 3"), "collision.F_mx",
              "unknown key");
  expectError(replace(kMinimal, "z2: 0.13", "z2: 0.13, N_prime_max: 30"), "transition.N_prime_max",
              "contradicts");
  expectError(replace(kMinimal, "z2: 0.13", "torque_rate: {tau_dot_max: 60, z_dot_max: 0.2}"),
              "transition.torque_rate.tau_sec_max", "missing");
  expectError(
      replace(kMinimal, "z2: 0.13", "torque_rate: {tau_dot_max: 60, z_dot_max: 0, tau_sec_max: 2}"),
      "transition.torque_rate.z_dot_max", "must be > 0");
  expectError(std::string(kMinimal) + "mode: hard\n", "mode", "must be one of shaped, classical");
  expectError(std::string(kMinimal) + "safe_joint_damping: -1\n", "safe_joint_damping",
              "must be >= 0");
  expectError(std::string(kMinimal) + "safe_joint_damping: .inf\n", "safe_joint_damping", "finite");
  expectError(std::string(kMinimal) + "joint_limits: {z1: 0.3, z2: 0.2}\n", "joint_limits.z2",
              "must be >");
  expectError("collision: [1, 2", "(syntax)", "malformed YAML");
}

TEST(Parameters, MissingFileIsReported) {
  try {
    loadConfigFile("/nonexistent/controller.yaml");
    FAIL();
  } catch (const tauguard::ConfigError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/controller.yaml");
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
  }
}

namespace {
/// The multi-line form of kMinimal, so that errors have distinct lines.
const char* kBlock = R"(collision:
  F_max: 30.0
  d0: 0.10
  zeta: 0.5
  max_pairs: 64
transition:
  z1: 0.05
  z2: 0.13
cartesian:
  enabled: true
  link: right_tcp
  K_t: 500
  K_r: 100
)";

/// Loads and expects a ConfigError at \p line naming \p field, with \p reason in it.
void expectErrorAt(const std::string& yaml, int line, const std::string& field,
                   const std::string& reason) {
  tauguard::test::expectConfigError([&] { loadConfigString(yaml, "test.yaml"); }, "test.yaml", line,
                                    field, reason);
}
}  // namespace

// Silent acceptance, issue 11 §2: each of these used to load (or to pick one value silently).
TEST(Parameters, MisspelledKeysAreErrorsWithTheirLine) {
  EXPECT_NO_THROW(loadConfigString(kBlock, "test.yaml"));
  // z2 is one of three ways to give the transition: its misspelling is named as the missing one.
  expectErrorAt(replace(kBlock, "  z2: 0.13", "  z_2: 0.13"), 6, "transition.z2",
                "'z_2' at line 8 looks like a misspelling of it");
  expectErrorAt(replace(kBlock, "  z2: 0.13", "  z2: 0.13\n  sigma_low: 0.01"), 9,
                "transition.sigma_low", "did you mean 'sigma_lo'?");
  expectErrorAt(replace(kBlock, "  zeta: 0.5", "  zeta: 0.5\n  zetta: 0.7"), 5, "collision.zetta",
                "did you mean 'zeta'?");
  expectErrorAt(std::string(kBlock) + "joint_limit:\n  enabled: true\n", 14, "joint_limit",
                "did you mean 'joint_limits'?");
  expectErrorAt(std::string(kBlock) + "posture:\n  stifness: 3\n", 15, "posture.stifness",
                "did you mean 'stiffness'?");
  expectErrorAt(
      replace(kBlock, "  z2: 0.13",
              "  torque_rate: {tau_dot_max: 60, z_dot_max: 0.25, tau_sec_max: 20, tau_dot: 1}"),
      8, "transition.torque_rate.tau_dot", "unknown key");
}

TEST(Parameters, DuplicateKeysAreErrors) {
  // yaml-cpp keeps the first d0 (0.10): the file would have run with a field range its author
  // replaced.
  expectErrorAt(replace(kBlock, "  d0: 0.10", "  d0: 0.10\n  d0: 0.20"), 4, "collision.d0",
                "duplicate key (first given at line 3");
  expectErrorAt(std::string(kBlock) + "transition:\n  z1: 0.02\n", 14, "transition",
                "duplicate key (first given at line 6");
  expectErrorAt(replace(kBlock, "  enabled: true", "  enabled: true\n  enabled: false"), 11,
                "cartesian.enabled", "duplicate key");
}

TEST(Parameters, RangeErrorsNameTheBoundAndTheLine) {
  expectErrorAt(replace(kBlock, "  d0: 0.10", "  d0: 0"), 3, "collision.d0", "must be > 0, got 0");
  expectErrorAt(replace(kBlock, "  F_max: 30.0", "  F_max: 0"), 2, "collision.F_max",
                "must be > 0, got 0");
  expectErrorAt(replace(kBlock, "  max_pairs: 64", "  max_pairs: 2000"), 5, "collision.max_pairs",
                "must be an integer in 1..1024, got 2000");
  expectErrorAt(replace(kBlock, "  z2: 0.13", "  z2: 0.04"), 8, "transition.z2",
                "must be > transition.z1 (0.05), got 0.04");
  expectErrorAt(replace(kBlock, "  K_r: 100", "  K_r: -1"), 13, "cartesian.K_r",
                "must be >= 0, got -1");
  // A missing required key is reported at its mapping.
  expectErrorAt(replace(kBlock, "  zeta: 0.5\n", ""), 1, "collision.zeta", "missing (required)");
}
