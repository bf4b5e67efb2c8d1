// `tauguard inspect model` as a user runs it: the real binary, its exit codes, its JSON.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <array>
#include <cstdio>

#include "services/model/dynamics.hpp"
#include "services/model/urdf_loader.hpp"
#include "tests/support/robots.hpp"

namespace tauguard {
namespace {

struct CommandResult {
  int code;
  std::string out;  // stdout and stderr
};

CommandResult tauguard(const std::string& args, const std::string& stdin_text = "") {
  std::string cmd = std::string(TAUGUARD_BINARY_DIR) + "/tauguard " + args + " 2>&1";
  if (!stdin_text.empty()) cmd = "printf '" + stdin_text + "' | " + cmd;
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (std::size_t n = fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
  const int status = pclose(p);
  return {WEXITSTATUS(status), out};
}

TEST(InspectModel, JsonMatchesTheLibrary) {
  TAUGUARD_SKIP_WITHOUT_SHARED(::tauguard::test::sharedRobot("yumi/yumi.urdf"));
  const std::string urdf = test::sharedRobot("yumi/yumi.urdf");
  const model::Model m = model::loadUrdfFile(urdf);
  std::mt19937 rng(1);
  const Eigen::VectorXd q = test::randomConfiguration(m, rng),
                        dq = test::randomVector(m.nv, 1.0, rng);
  std::string qs, dqs;
  char buf[64];
  for (int k = 0; k < m.nv; ++k) {
    std::snprintf(buf, sizeof buf, "%s%.17g", k ? "," : "", q[k]);
    qs += buf;
    std::snprintf(buf, sizeof buf, "%s%.17g", k ? "," : "", dq[k]);
    dqs += buf;
  }
  const CommandResult r = tauguard("inspect model " + urdf + " --q " + qs + " --dq " + dqs +
                                   " --frame gripper_r_base --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const YAML::Node j = YAML::Load(r.out);
  ASSERT_EQ(j["joints"].size(), static_cast<std::size_t>(m.nv));
  for (int k = 0; k < m.nv; ++k) EXPECT_EQ(j["joints"][k].as<std::string>(), m.joints[k].name);
  model::Data data(m);
  model::computeAll(m, data, q, dq);
  const YAML::Node c = j["configurations"][0];
  for (int r0 = 0; r0 < m.nv; ++r0) {
    EXPECT_DOUBLE_EQ(c["gravity"][r0].as<double>(), data.g[r0]);
    EXPECT_DOUBLE_EQ(c["coriolis"][r0].as<double>(), data.c[r0]);
    for (int c0 = 0; c0 < m.nv; ++c0)
      EXPECT_DOUBLE_EQ(c["mass_matrix"][r0][c0].as<double>(), data.M(r0, c0));
  }
  EXPECT_EQ(c["frame"]["jacobian"].size(), 6u);
  EXPECT_NEAR(j["total_mass"].as<double>(), m.totalMass(), 1e-12);
}

TEST(InspectModel, ConfigurationsFromStandardInput) {
  TAUGUARD_SKIP_WITHOUT_SHARED(::tauguard::test::sharedRobot("panda/panda_collision.urdf"));
  const std::string urdf = test::sharedRobot("panda/panda_collision.urdf");
  const CommandResult r =
      tauguard("inspect model " + urdf + " --q - --json",
               "0 0 0 -1 0 1 0 0 0\\n0,0.1,0,-1,0,1,0,0,0, 1,1,1,1,1,1,1,0,0\\n");
  ASSERT_EQ(r.code, 0) << r.out;
  const YAML::Node j = YAML::Load(r.out);
  ASSERT_EQ(j["configurations"].size(), 2u);
  EXPECT_EQ(j["configurations"][1]["dq"][0].as<double>(), 1.0);
  EXPECT_NE(j["configurations"][1]["coriolis"][1].as<double>(), 0.0);
}

TEST(InspectModel, HumanOutputListsJointsAndMass) {
  TAUGUARD_SKIP_WITHOUT_SHARED(::tauguard::test::sharedRobot("panda/panda_collision.urdf"));
  const CommandResult r =
      tauguard("inspect model " + test::sharedRobot("panda/panda_collision.urdf"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_THAT(r.out, ::testing::HasSubstr("DOF 9"));
  EXPECT_THAT(r.out, ::testing::HasSubstr("panda_joint7"));
  EXPECT_THAT(r.out, ::testing::HasSubstr("total mass"));
}

TEST(InspectModel, ErrorsNameTheProblemAndExitNonZero) {
  TAUGUARD_SKIP_WITHOUT_SHARED(::tauguard::test::sharedRobot("panda/panda_collision.urdf"));
  CommandResult r = tauguard("inspect model /no/such/robot.urdf");
  EXPECT_EQ(r.code, 1);
  EXPECT_THAT(r.out, ::testing::HasSubstr("/no/such/robot.urdf: cannot open file"));
  r = tauguard("inspect model " + test::sharedRobot("panda/panda_collision.urdf") + " --q 1,2");
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.out, ::testing::HasSubstr("expected 9 values"));
  r = tauguard("inspect model " + test::sharedRobot("panda/panda_collision.urdf") + " --q 1,x,3");
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.out, ::testing::HasSubstr("'x' is not a number"));
  r = tauguard("inspect model " + test::sharedRobot("panda/panda_collision.urdf") +
               " --frame nope");
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.out, ::testing::HasSubstr("no link 'nope'"));
  r = tauguard("inspect model --help");
  EXPECT_EQ(r.code, 0);
  EXPECT_THAT(r.out, ::testing::HasSubstr("usage: tauguard inspect model"));
}

TEST(Cli, EveryCommandHasHelp) {
  for (const char* cmd :
       {"--help", "inspect --help", "bench --help", "demo --help", "inspect model --help"}) {
    const CommandResult r = tauguard(cmd);
    EXPECT_EQ(r.code, 0) << cmd << "\n" << r.out;
    EXPECT_THAT(r.out, ::testing::HasSubstr("usage: tauguard")) << cmd;
  }
}

}  // namespace
}  // namespace tauguard
