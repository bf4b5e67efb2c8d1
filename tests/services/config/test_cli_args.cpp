// The command-line helpers shared by the subcommands (services/common/cli_args.hpp): the
// comma-separated lists of names (--topics, --expect) and of numbers (--q0).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "services/common/cli_args.hpp"

namespace {

using Names = std::vector<std::string>;

TEST(CliArgs, SplitListKeepsTheNonEmptyItemsInOrder) {
  EXPECT_EQ(tauguard::splitList("collision_server,controller"),
            (Names{"collision_server", "controller"}));
  EXPECT_EQ(tauguard::splitList("joint_state"), (Names{"joint_state"}));
  EXPECT_EQ(tauguard::splitList(",a,,b,"), (Names{"a", "b"}));
  EXPECT_TRUE(tauguard::splitList("").empty());
  EXPECT_TRUE(tauguard::splitList(",,").empty());
}

TEST(CliArgs, NumberListNamesTheOptionOfABadItem) {
  EXPECT_EQ(tauguard::parseNumberList("0,-0.5,2", "--q0"), (std::vector<double>{0, -0.5, 2}));
  try {
    tauguard::parseNumberList("0,x", "--q0");
    FAIL() << "x is not a number";
  } catch (const tauguard::UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("--q0: 'x' is not a number"), std::string::npos)
        << e.what();
  }
}

}  // namespace
