// tauguard fit on the third-party robots of ../shared/robots (enclosure checked with the
// collision engine on the YAML as the collision server reads it, and against the URDF loader's
// own STL reader), the pair matrix of a fitted model against brute force, and tauguard validate
// on good files and on each broken variant.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <regex>
#include <sstream>

#include "apps/cli/fit_command.hpp"
#include "apps/cli/validate_command.hpp"
#include "collision_server/distance_query.hpp"
#include "controller/controller_core.hpp"
#include "controller/parameters.hpp"
#include "services/model/kinematics.hpp"
#include "services/model/urdf_loader.hpp"
#include "tests/support/robots.hpp"

namespace tauguard {
namespace {
namespace fs = std::filesystem;

fs::path tempDir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("tauguard_fitv_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

struct Fitted {
  model::Model model;
  fit::RobotFit fit;
  collision::CollisionModel cm;
  std::string yaml;
};

Fitted fitAndLoad(const std::string& urdf, const fit::RobotFitOptions& o, const std::string& tag) {
  Fitted f{model::loadUrdfFile(urdf), fit::fitRobot(urdf, o), {}, {}};
  const fs::path d = tempDir(tag);
  f.yaml = (d / "robot.collision.yaml").string();
  std::ofstream(f.yaml) << fit::collisionYaml(f.fit, fs::absolute(urdf).string(), "",
                                              fit::ReportingOptions{});
  f.cm = collision::loadCollisionYaml(f.model, f.yaml);
  return f;
}

/// Worst margin of reference points (link frame) in the loaded volumes of their link.
double worstMarginOf(const Fitted& f, int link, const std::vector<Eigen::Vector3d>& pts) {
  fit::RobotFit one;
  fit::FittedLink l;
  l.link = f.model.links[static_cast<std::size_t>(link)].name;
  l.points = pts;
  one.links.push_back(l);
  return cli::loadedWorstMargin(f.model, f.cm, one);
}

class FitEnclosure : public ::testing::TestWithParam<const char*> {};

TEST_P(FitEnclosure, EveryMeshVertexIsInsideTheLoadedVolumes) {
  const std::string urdf = test::sharedRobot(GetParam());
  TAUGUARD_SKIP_WITHOUT_SHARED(urdf);
  fit::RobotFitOptions o;
  // Splits (tested on the Panda and on generated meshes) cost most of the time: one volume per
  // link for the others keeps the test short on a loaded machine.
  o.fit.max_volumes = std::string(GetParam()).find("panda") != std::string::npos ? 2 : 1;
  const Fitted f = fitAndLoad(urdf, o, "enc");
  ASSERT_FALSE(f.fit.links.empty());
  // 1. assimp's vertices, by the collision engine's distances on the YAML as written.
  EXPECT_GE(cli::loadedWorstMargin(f.model, f.cm, f.fit), 0.0);
  // 2. the URDF loader's own STL reader (independent of assimp): the collision model built
  //    from the URDF's <collision> meshes holds their vertices as convex volumes.
  if (std::string(GetParam()).find("baxter") != std::string::npos) return;  // DAE: no reader
  const collision::CollisionModel urdf_cm = collision::collisionModelFromUrdf(f.model, urdf);
  int checked = 0;
  for (const collision::Volume& v : urdf_cm.volumes) {
    if (v.type != collision::VolumeType::Convex) continue;
    std::vector<Eigen::Vector3d> pts;
    for (const Eigen::Vector3d& p : v.vertices) pts.push_back(v.X_link_volume.act(p));
    EXPECT_GE(worstMarginOf(f, v.link, pts), -1e-9)
        << v.name << " on " << f.model.links[static_cast<std::size_t>(v.link)].name;
    ++checked;
  }
  EXPECT_GT(checked, 0);
  std::cout << GetParam() << ": " << f.fit.links.size() << " links, mean excess "
            << 100 * f.fit.meanExcess() << " %\n";
}

INSTANTIATE_TEST_SUITE_P(SharedRobots, FitEnclosure,
                         ::testing::Values("panda/panda.urdf", "yumi/yumi.urdf",
                                           "baxter/baxter.urdf", "talos/talos_reduced_box.urdf"),
                         [](const auto& robot) {
                           std::string n = robot.param;
                           return n.substr(0, n.find('/'));
                         });

TEST(FitPairMatrix, MatchesBruteForceOverEveryVolumePair) {
  const std::string urdf = test::sharedRobot("panda/panda.urdf");
  TAUGUARD_SKIP_WITHOUT_SHARED(urdf);
  const Fitted f = fitAndLoad(urdf, fit::RobotFitOptions{}, "pm");
  fit::PairMatrixOptions o;
  o.samples = 1500;
  const Eigen::VectorXd home =
      (Eigen::VectorXd(9) << 0, -0.785, 0, -2.356, 0, 1.571, 0.785, 0.035, 0.035).finished();
  const fit::PairMatrix pm = cli::pairMatrixOf(f.model, f.cm, home, o);
  // Brute force: the same configurations, every volume pair of every link pair, the closed form
  // on the volumes placed from the link poses (no culling, no pair list, no CollisionData).
  struct Ref {
    double min = std::numeric_limits<double>::infinity(), max = -min;
    int colliding = 0, in_contact = 0;  // samples with d < 0, with d < o.contact_margin
  };
  std::map<std::pair<int, int>, Ref> ref;
  model::Data data(f.model);
  std::vector<collision::PlacedVolume> placed(f.cm.volumes.size());
  std::uint64_t state = o.seed;
  for (int n = 0; n < o.samples; ++n) {
    model::forwardKinematics(f.model, data, fit::sampleConfiguration(f.model, state));
    for (std::size_t v = 0; v < f.cm.volumes.size(); ++v)
      collision::placeVolume(f.cm.volumes[v],
                             model::linkPlacement(f.model, data, f.cm.volumes[v].link), placed[v]);
    std::map<std::pair<int, int>, double> d;
    for (std::size_t a = 0; a < placed.size(); ++a)
      for (std::size_t b = a + 1; b < placed.size(); ++b) {
        int la = f.cm.volumes[a].link, lb = f.cm.volumes[b].link;
        if (fit::adjacentLinks(f.model, la, lb)) continue;
        const std::pair<int, int> key{std::min(la, lb), std::max(la, lb)};
        const double dist =
            collision::volumeDistance(f.cm.volumes[a], placed[a], f.cm.volumes[b], placed[b])
                .distance;
        auto it = d.find(key);
        d[key] = it == d.end() ? dist : std::min(it->second, dist);
      }
    for (const auto& [key, dist] : d) {
      Ref& r = ref[key];
      r.min = std::min(r.min, dist);
      r.max = std::max(r.max, dist);
      if (dist < 0) ++r.colliding;
      if (dist < o.contact_margin) ++r.in_contact;
    }
  }
  int compared = 0;
  for (const fit::PairStats& s : pm.pairs) {
    const std::pair<int, int> key{s.pair.link_a, s.pair.link_b};
    if (s.reason == fit::PairReason::Adjacent) {
      EXPECT_EQ(ref.count(key), 0u);
      continue;
    }
    ASSERT_EQ(ref.count(key), 1u);
    const Ref& r = ref.at(key);
    EXPECT_NEAR(s.min_distance, r.min, 1e-9);
    EXPECT_NEAR(s.max_distance, r.max, 1e-9);
    EXPECT_EQ(s.colliding, r.colliding);
    EXPECT_EQ(s.in_contact, r.in_contact);
    const fit::PairReason expected = r.in_contact >= o.always_fraction * o.samples
                                         ? fit::PairReason::Always
                                     : r.min > o.margin ? fit::PairReason::Never
                                                        : fit::PairReason::Kept;
    EXPECT_EQ(s.reason, expected);
    ++compared;
  }
  EXPECT_EQ(compared, static_cast<int>(ref.size()));
  // The Panda's home posture: no kept pair penetrates.
  for (const fit::LinkPair& p : pm.colliding_at_default)
    ADD_FAILURE() << f.model.links[static_cast<std::size_t>(p.link_a)].name << " - "
                  << f.model.links[static_cast<std::size_t>(p.link_b)].name << " penetrate at home";
}

// ---- tauguard validate

std::string cfg(const std::string& rel) {
  return std::string(TAUGUARD_SOURCE_DIR) + "/" + rel;
}

std::string readText(const std::string& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

/// A copy of \p src with the first match of \p from replaced by \p to, in \p dir.
std::string brokenCopy(const fs::path& dir, const std::string& src, const std::string& name,
                       const std::string& from, const std::string& to) {
  std::string text = readText(src);
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from << " not in " << src;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  const std::string out = (dir / name).string();
  std::ofstream(out) << text;
  return out;
}

int lineOf(const std::string& file, const std::string& needle) {
  std::istringstream s(readText(file));
  std::string l;
  for (int n = 1; std::getline(s, l); ++n)
    if (l.find(needle) != std::string::npos) return n;
  return 0;
}

struct Good {
  std::string urdf = cfg("config/robots/justin19.urdf");
  std::string collision = cfg("config/robots/justin19.collision.yaml");
  std::string controller = cfg("config/controller.yaml");
  std::string bridge = cfg("config/bridge.yaml");
  std::string scene = cfg("config/scenes/exp2.yaml");
  std::vector<std::string> all() const { return {urdf, collision, controller, bridge, scene}; }
};

std::string describe(const cli::Validation& v) {
  std::string s;
  for (const cli::Problem& p : v.problems)
    s += p.file + ":" + std::to_string(p.line) + ": " + p.reason + "\n";
  return s;
}

TEST(Validate, GoodFilesHaveNoProblem) {
  const cli::Validation v = cli::validateFiles(Good{}.all());
  EXPECT_TRUE(v.problems.empty()) << describe(v);
  EXPECT_EQ(v.files.size(), 6u);  // the scene's controller file is checked too
}

/// Each broken variant: exactly one problem, in the broken file, at the broken line.
struct Broken {
  const char* what;
  int file;  // 0 urdf, 1 collision, 2 controller, 3 bridge, 4 scene
  const char* from;
  const char* to;
  const char* reason;   // regex on the reason
  const char* line_at = nullptr;  // the line the problem names (nullptr: the line of `to`)
};

TEST(Validate, EachBrokenVariantIsOneProblemWithFileAndLine) {
  const Good good;
  const fs::path dir = tempDir("validate");
  // The collision YAML's robot: and the scene's controller: are relative: copy their targets.
  fs::copy_file(good.urdf, dir / "justin19.urdf");
  // The scene's robot: (../robots/justin19.collision.yaml) too: its copies go into scenes/.
  fs::create_directories(dir / "scenes");
  fs::copy_file(cfg("config/scenes/exp2.controller.yaml"), dir / "scenes" / "exp2.controller.yaml");
  fs::create_directories(dir / "robots");
  fs::copy_file(good.collision, dir / "robots" / "justin19.collision.yaml");
  fs::copy_file(good.urdf, dir / "robots" / "justin19.urdf");
  const Broken cases[] = {
      {"collision typo", 1, "reporting:", "reportng:", "unknown key"},
      {"collision robot path", 1, "robot: justin19.urdf", "robot: nobody.urdf", "no such file"},
      {"controller task link", 2, "link: right_tcp", "link: right_tpc",
       "cartesian.link: no link 'right_tpc'"},
      {"controller reach", 2, "d0: 0.10             # [m]   extent", "d0: 0.30 # extent",
       "exceeds the reporting distance"},
      {"bridge typo", 3, "ramp_time:", "ramp_tim:", "unknown key"},
      {"scene q0 count", 4, "0, 0]", "0]", "must be a list of 19 numbers", "q0:"},
      {"scene q0 limit", 4, "-0.60, 1.40", "-0.60, 9.40", "outside the limits"},
  };
  const std::string names[] = {"justin19.urdf", "c.collision.yaml", "controller.yaml",
                               "bridge.yaml", "scene.yaml"};
  for (const Broken& b : cases) {
    std::vector<std::string> files = good.all();
    files[static_cast<std::size_t>(b.file)] =
        brokenCopy(b.file == 4 ? dir / "scenes" : dir, files[static_cast<std::size_t>(b.file)],
                   std::string("b_") + names[b.file], b.from, b.to);
    const cli::Validation v = cli::validateFiles(files);
    ASSERT_EQ(v.problems.size(), 1u) << b.what << "\n" << describe(v);
    const cli::Problem& p = v.problems[0];
    EXPECT_EQ(p.file, files[static_cast<std::size_t>(b.file)]) << b.what;
    EXPECT_EQ(p.line, lineOf(p.file, b.line_at ? b.line_at : b.to)) << b.what << ": " << p.reason;
    EXPECT_TRUE(std::regex_search(p.reason, std::regex(b.reason))) << b.what << ": " << p.reason;
  }
  // A URDF that is not XML; an SRDF naming a link the robot lacks; another robot's URDF.
  {
    std::vector<std::string> files = good.all();
    files[0] = (dir / "bad.urdf").string();
    std::ofstream(files[0]) << "<robot name=\"x\"><link name=\"a\">\n</robot>";
    const cli::Validation v = cli::validateFiles(files);
    ASSERT_FALSE(v.problems.empty());
    EXPECT_EQ(v.problems[0].file, files[0]);
  }
  {
    const std::string srdf = (dir / "bad.srdf").string();
    std::ofstream(srdf) << "<robot name=\"justin19\">\n  <disable_collisions link1=\"head\" "
                           "link2=\"no_such_link\" reason=\"Never\"/>\n</robot>\n";
    std::vector<std::string> files = good.all();
    files.push_back(srdf);
    const cli::Validation v = cli::validateFiles(files);
    ASSERT_EQ(v.problems.size(), 1u) << describe(v);
    EXPECT_EQ(v.problems[0].file, srdf);
    EXPECT_EQ(v.problems[0].line, 2);
    EXPECT_NE(v.problems[0].reason.find("no_such_link"), std::string::npos);
  }
  {
    const std::vector<std::string> files = {cfg("config/robots/justin_hands.urdf"), good.collision};
    const cli::Validation v = cli::validateFiles(files);
    ASSERT_FALSE(v.problems.empty());
    EXPECT_EQ(v.problems[0].file, good.collision);
    EXPECT_EQ(v.problems[0].line, lineOf(good.collision, "robot: justin19.urdf"));
  }
}

TEST(Validate, FittedPandaFilesValidate) {
  const std::string urdf = test::sharedRobot("panda/panda.urdf");
  TAUGUARD_SKIP_WITHOUT_SHARED(urdf);
  const fs::path dir = tempDir("fitpanda");
  std::vector<std::string> args = {"fit", urdf, "-o", dir.string(), "--samples", "300"};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  ASSERT_EQ(cli::fitMain(static_cast<int>(argv.size()), argv.data()), 0);
  const cli::Validation v = cli::validateFiles(
      {urdf, (dir / "panda.collision.yaml").string(), (dir / "panda.srdf").string()});
  EXPECT_TRUE(v.problems.empty()) << describe(v);
  EXPECT_EQ(v.files.size(), 3u);
}

// --controller: the model reports for that controller's field, with the smallest margin (to the
// mm) the controller's own start-up check accepts on the pairs the model keeps. YuMi's wrists
// approach at up to 31 m/s: Table III's fixed 0.06 m is not the right margin for it.
TEST(Fit, ControllerSizesTheReportingDistanceToTheSmallestTheControllerAccepts) {
  const std::string urdf = test::sharedRobot("yumi/yumi.urdf");
  TAUGUARD_SKIP_WITHOUT_SHARED(urdf);
  const std::string controller_file =
      std::string(TAUGUARD_SOURCE_DIR) + "/config/scenes/yumi.controller.yaml";
  const fs::path dir = tempDir("fitcontroller");
  std::vector<std::string> args = {"fit",      urdf, "-o", dir.string(), "--samples", "300",
                                   "--controller", controller_file};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  ASSERT_EQ(cli::fitMain(static_cast<int>(argv.size()), argv.data()), 0);
  const std::string yaml = (dir / "yumi.collision.yaml").string();
  const model::Model model = model::loadUrdfFile(urdf);
  const collision::CollisionModel cm = collision::loadCollisionYaml(model, yaml);
  const controller::Config law = controller::loadConfigFile(controller_file);
  EXPECT_EQ(cm.options.d0, law.potential.d0);
  EXPECT_EQ(cm.options.z2, law.shaping.z2);
  EXPECT_NE(cm.options.margin, 0.06);
  controller::ReportReach reach = controller::reportReachOf(
      model, cm, law, controller::kDefaultMaxContactAge, 0.001);
  EXPECT_NO_THROW(controller::checkReportReach(reach, yaml));
  reach.reporting -= 0.001;  // a millimetre less: the controller refuses to run
  EXPECT_THROW(controller::checkReportReach(reach, yaml), ConfigError);
  // The validator agrees: the controller's reach is within the model's reporting distance.
  const cli::Validation v = cli::validateFiles({urdf, yaml, controller_file});
  EXPECT_TRUE(v.problems.empty()) << describe(v);
}

}  // namespace
}  // namespace tauguard
