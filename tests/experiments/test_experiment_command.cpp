// The `tauguard experiment` front end: usage, modes, files.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "experiments/experiment_command.hpp"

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

TEST(ExperimentCommand, HumanoidExperimentsSayWhatIsNotAvailable) {
  EXPECT_EQ(run({"exp1"}), 3);               // multi-process variant: not available
  EXPECT_EQ(run({"exp2", "--inproc"}), 3);   // not implemented yet
  EXPECT_EQ(run({"exp3", "--inproc"}), 3);
}

TEST(ExperimentCommand, Fig8WritesCsvAndPlot) {
  const std::string dir = std::string(TAUGUARD_BINARY_DIR) + "/tests/experiment_fig8_out";
  std::filesystem::remove_all(dir);
  EXPECT_EQ(run({"fig8", "--out", dir, "--json"}), 0);
  EXPECT_TRUE(std::filesystem::exists(dir + "/fig8.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/fig8.gp"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/fig8.png"));  // gnuplot is a bootstrap dependency
}
