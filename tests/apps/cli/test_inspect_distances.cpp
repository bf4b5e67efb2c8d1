// `tauguard inspect distances`: JSON keys, human output, errors and exit codes.
#include <gtest/gtest.h>

#include "tests/support/robots.hpp"

#include <string>
#include <vector>

#include "apps/cli/inspect_distances.hpp"

namespace {

const std::string kPanda =
    std::string(TAUGUARD_SOURCE_DIR) + "/tests/services/collision/data/panda.collision.yaml";

struct CliRun {
  int rc;
  std::string out, err;
};

CliRun run(std::vector<std::string> args) {
  args.insert(args.begin(), "distances");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  const int rc =
      tauguard::collision::inspectDistancesMain(static_cast<int>(argv.size()), argv.data());
  return {rc, testing::internal::GetCapturedStdout(), testing::internal::GetCapturedStderr()};
}

}  // namespace

TEST(InspectDistances, JsonHasTheDocumentedKeys) {
  TAUGUARD_SKIP_WITHOUT_SHARED(::tauguard::test::sharedPanda());
  const CliRun r = run({"--robot", kPanda, "--q", "0,-0.5,0,-2.8,0,2.2,0.8,0.01,0.01", "--json"});
  ASSERT_EQ(r.rc, 0) << r.err;
  for (const char* key :
       {"\"volumes\"", "\"checked_pairs\"", "\"pairs\"", "\"overflow\"", "\"link_a\"", "\"link_b\"",
        "\"distance\"", "\"point_a\"", "\"point_b\"", "\"normal\""})
    EXPECT_NE(r.out.find(key), std::string::npos) << key << "\n" << r.out;
  EXPECT_EQ(r.out.front(), '{');
}

TEST(InspectDistances, HumanOutputAndHelp) {
  TAUGUARD_SKIP_WITHOUT_SHARED(::tauguard::test::sharedPanda());
  CliRun r = run({"--robot", kPanda});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("11 volumes"), std::string::npos) << r.out;
  r = run({"--help"});
  EXPECT_EQ(r.rc, 0);
  EXPECT_NE(r.out.find("usage"), std::string::npos);
}

TEST(InspectDistances, ErrorsAreClearAndNonZero) {
  TAUGUARD_SKIP_WITHOUT_SHARED(::tauguard::test::sharedPanda());
  // A wrong --q is a usage error (exit 2), as in `inspect model`.
  CliRun r = run({"--robot", kPanda, "--q", "1,2"});
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("expected 9 values"), std::string::npos) << r.err;
  r = run({"--robot", kPanda, "--q", "0,0,0,0,x,0,0,0,0"});
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("'x'"), std::string::npos) << r.err;
  r = run({"--robot", "/no/such/file.yaml"});
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.err.find("/no/such/file.yaml"), std::string::npos) << r.err;
  r = run({"--q", "0"});
  EXPECT_EQ(r.rc, 2);
  r = run({"--robot", kPanda, "--bogus"});
  EXPECT_EQ(r.rc, 2);
  r = run({"--robot", kPanda, "--max-pairs", "1000"});
  EXPECT_EQ(r.rc, 2);
}
