// The collision-model figures in the docs are the tool's: `tauguard inspect distances --json`
// for justin19 and justin_hands gives volumes, checked/candidate pairs and the exclusions, and
// every such figure in README.md, config/robots/README.md and docs/*.md must match them.
//
// A figure is "N volumes", "N checked pairs", "N candidate pairs", "N (excluded as) adjacent"
// or "N (excluded as) disabled". It belongs to the robot named last before it in the same
// paragraph (a table row is a paragraph), or else the first one named after it; where a
// paragraph names robots in code spans (`justin19.collision.yaml`), only those count. Write
// pair counts as "N checked pairs" so this test sees them.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "apps/cli/inspect_distances.hpp"

namespace {

namespace fs = std::filesystem;
const fs::path kSource = TAUGUARD_SOURCE_DIR;

using Figures = std::map<std::string, long>;  // "volumes", "checked pairs", ... -> value

/// The figures of one robot, from the tool's JSON.
Figures toolFigures(const std::string& robot) {
  std::vector<std::string> args = {"distances", "--robot", robot, "--json"};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  const int rc =
      tauguard::collision::inspectDistancesMain(static_cast<int>(argv.size()), argv.data());
  const std::string out = testing::internal::GetCapturedStdout(),
                    err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(rc, 0) << err;
  const YAML::Node j = YAML::Load(out);
  return {{"volumes", static_cast<long>(j["volumes"].size())},
          {"checked pairs", j["checked_pairs"].as<long>()},
          {"candidate pairs", j["candidate_pairs"].as<long>()},
          {"adjacent", j["excluded_adjacent"].as<long>()},
          {"disabled", j["excluded_disabled"].as<long>()}};
}

struct Mismatch {
  int line;
  std::string robot, what;
  long documented, tool;
};

/// Checks one document's text; \p checked counts the figures compared, per robot.
std::vector<Mismatch> checkText(const std::string& text, const std::map<std::string, Figures>& tool,
                                std::map<std::string, int>& checked) {
  // Paragraphs: blank-line separated; every table row on its own.
  struct Para {
    int line;
    std::string text;
  };
  std::vector<Para> paras;
  std::istringstream in(text);
  std::string l;
  int n = 0;
  bool open = false;
  while (std::getline(in, l)) {
    ++n;
    const bool row = !l.empty() && l[0] == '|';
    if (l.find_first_not_of(" \t") == std::string::npos) {
      open = false;
      continue;
    }
    if (!open || row) paras.push_back({n, ""});
    paras.back().text += l + "\n";
    open = !row;
  }
  const std::regex robot_re(R"(\b(justin19|justin_hands)\b)");
  const std::regex figure_re(
      R"(\b(\d+) (volumes|checked pairs|candidate pairs|excluded as adjacent|adjacent|excluded as disabled|disabled)\b)");
  std::vector<Mismatch> bad;
  for (const Para& p : paras) {
    // Mentions in code spans (`justin19`, `justin_hands.collision.yaml`) name the subject; if
    // the paragraph has such, plain ones ("justin19's body") are left out.
    std::vector<std::pair<std::ptrdiff_t, std::string>> robots, in_code;
    for (auto it = std::sregex_iterator(p.text.begin(), p.text.end(), robot_re);
         it != std::sregex_iterator(); ++it) {
      robots.emplace_back(it->position(), (*it)[1]);
      const std::string before = p.text.substr(0, static_cast<std::size_t>(it->position()));
      if (std::count(before.begin(), before.end(), '`') % 2 == 1)
        in_code.emplace_back(it->position(), (*it)[1]);
    }
    if (!in_code.empty()) robots = in_code;
    if (robots.empty()) continue;
    for (auto it = std::sregex_iterator(p.text.begin(), p.text.end(), figure_re);
         it != std::sregex_iterator(); ++it) {
      std::string robot = robots.front().second;  // the first after, if none before
      for (const auto& [pos, name] : robots)
        if (pos < it->position()) robot = name;
      std::string what = (*it)[2];
      if (what.rfind("excluded as ", 0) == 0) what = what.substr(12);
      const long documented = std::stol((*it)[1]);
      const long expected = tool.at(robot).at(what);
      ++checked[robot];
      const int line = p.line + static_cast<int>(std::count(p.text.begin(),
                                                            p.text.begin() + it->position(), '\n'));
      if (documented != expected) bad.push_back({line, robot, what, documented, expected});
    }
  }
  return bad;
}

std::string readText(const fs::path& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

}  // namespace

TEST(DocumentedFigures, CheckerFindsAWrongFigure) {
  const std::map<std::string, Figures> tool = {{"justin19",
                                                {{"volumes", 27},
                                                 {"checked pairs", 283},
                                                 {"candidate pairs", 340},
                                                 {"adjacent", 31},
                                                 {"disabled", 26}}},
                                               {"justin_hands",
                                                {{"volumes", 61},
                                                 {"checked pairs", 1630},
                                                 {"candidate pairs", 1817},
                                                 {"adjacent", 83},
                                                 {"disabled", 104}}}};
  std::map<std::string, int> checked;
  const std::vector<Mismatch> bad = checkText(
      "Intro.\n\nCounting gives 311 checked pairs in `justin19`. `justin_hands` has 59 "
      "volumes\nand 1630 checked pairs.\n\n"
      "| justin19 random (293 checked pairs) | x |\n| justin_hands (61 volumes, 104 disabled) | y "
      "|\n\n"
      "`justin_hands.collision.yaml`: justin19's body, 61 volumes and 1630 checked pairs.\n",
      tool, checked);
  ASSERT_EQ(bad.size(), 3u);
  EXPECT_EQ(bad[0].robot, "justin19");
  EXPECT_EQ(bad[0].documented, 311);
  EXPECT_EQ(bad[0].line, 3);
  EXPECT_EQ(bad[1].robot, "justin_hands");
  EXPECT_EQ(bad[1].what, "volumes");
  EXPECT_EQ(bad[1].documented, 59);
  EXPECT_EQ(bad[2].documented, 293);
  EXPECT_EQ(bad[2].line, 6);
  EXPECT_EQ(checked["justin19"], 2);
  EXPECT_EQ(checked["justin_hands"], 6);
}

TEST(DocumentedFigures, DocsAgreeWithInspectDistances) {
  const std::map<std::string, Figures> tool = {{"justin19", toolFigures("justin19")},
                                               {"justin_hands", toolFigures("justin_hands")}};
  for (const auto& [robot, f] : tool)
    std::printf(
        "%s (inspect distances): %ld volumes, %ld checked pairs (%ld candidates, %ld adjacent, %ld "
        "disabled)\n",
        robot.c_str(), f.at("volumes"), f.at("checked pairs"), f.at("candidate pairs"),
        f.at("adjacent"), f.at("disabled"));
  std::vector<fs::path> docs = {kSource / "README.md", kSource / "config/robots/README.md"};
  for (const auto& e : fs::directory_iterator(kSource / "docs"))
    if (e.path().extension() == ".md") docs.push_back(e.path());
  std::map<std::string, int> checked;
  for (const fs::path& d : docs) {
    ASSERT_TRUE(fs::exists(d)) << d;
    for (const Mismatch& m : checkText(readText(d), tool, checked))
      ADD_FAILURE() << fs::relative(d, kSource).string() << ":" << m.line << ": " << m.robot << ": "
                    << m.documented << " " << m.what << ", the tool says " << m.tool;
  }
  // Not vacuous: the README and the two robot descriptions state both robots' figures.
  EXPECT_GE(checked["justin19"], 6);
  EXPECT_GE(checked["justin_hands"], 6);
}
