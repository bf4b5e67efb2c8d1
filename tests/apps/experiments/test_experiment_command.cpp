// The `tauguard experiment` front end: usage, modes, files.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "apps/experiments/experiment_command.hpp"

using tauguard::experiments::experimentMain;

namespace {
int run(std::vector<std::string> args) {
  args.insert(args.begin(), "experiment");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  return experimentMain(static_cast<int>(argv.size()), argv.data());
}
}  // namespace

TEST(ExperimentCommand, Usage) {
  EXPECT_EQ(run({}), 2);
  EXPECT_EQ(run({"nosuch"}), 2);
  EXPECT_EQ(run({"fig8", "--bogus"}), 2);
  EXPECT_EQ(run({"--help"}), 0);
}

TEST(ExperimentCommand, HumanoidExperimentsCheckTheDomain) {
  EXPECT_EQ(run({"exp1", "--domain", "999"}), 2);  // Fast DDS domain ids end at 232
  EXPECT_EQ(run({"exp2", "--domain", "999"}), 2);
}

TEST(ExperimentCommand, Exp3InProcessWritesCsvAndPlot) {
  const std::string dir = std::string(TAUGUARD_BINARY_DIR) + "/tests/experiment_exp3_out";
  std::filesystem::remove_all(dir);
  EXPECT_EQ(run({"exp3", "--inproc", "--out", dir}), 0);
  EXPECT_TRUE(std::filesystem::exists(dir + "/exp3.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/exp3_fig17.png"));
}

TEST(ExperimentCommand, Fig8WritesCsvAndPlot) {
  const std::string dir = std::string(TAUGUARD_BINARY_DIR) + "/tests/experiment_fig8_out";
  std::filesystem::remove_all(dir);
  EXPECT_EQ(run({"fig8", "--out", dir, "--json"}), 0);
  EXPECT_TRUE(std::filesystem::exists(dir + "/fig8.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/fig8.gp"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/fig8.png"));  // gnuplot is a bootstrap dependency
}
