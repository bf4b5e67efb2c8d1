// Collision model loading (YAML, URDF <collision>, SRDF), pair list, errors, default robot counts.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "collision_server/collision_model.hpp"
#include "services/model/urdf_loader.hpp"

namespace tc = tauguard::collision;
namespace fs = std::filesystem;

namespace {
const std::string kData = std::string(TAUGUARD_SOURCE_DIR) + "/tests/collision_server/data/";
const std::string kPandaUrdf = std::string(TAUGUARD_SHARED_DIR) + "/robots/panda/panda_collision.urdf";
const std::string kRobots = std::string(TAUGUARD_SOURCE_DIR) + "/config/robots/";

std::string writeTemp(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("tauguard_collision_" + name);
  std::ofstream(p) << text;
  return p.string();
}
}  // namespace

TEST(CollisionModel, LoadsYamlAndBuildsThePairList) {
  const tc::RobotSetup r = tc::loadRobot(kData + "panda.collision.yaml");
  const tc::CollisionModel& cm = r.collision;
  ASSERT_EQ(cm.volumes.size(), 11u);
  EXPECT_EQ(cm.volumes[cm.volumeIndex("hand")].type, tc::VolumeType::SweptTriangle);
  EXPECT_EQ(cm.volumes[cm.volumeIndex("floor")].type, tc::VolumeType::Halfspace);
  // Every kept pair is on different, non-adjacent bodies and not disabled.
  for (const tc::VolumePair& p : cm.pairs) {
    const int ba = cm.volume_body[p.a], bb = cm.volume_body[p.b];
    EXPECT_NE(ba, bb);
    if (ba >= 0) {
      EXPECT_NE(r.model.parent[ba], bb);
    }
    if (bb >= 0) {
      EXPECT_NE(r.model.parent[bb], ba);
    }
    EXPECT_LT(p.a, p.b);
  }
  EXPECT_EQ(cm.candidate_pairs, static_cast<int>(cm.pairs.size()) + cm.excluded_adjacent + cm.excluded_disabled);
  EXPECT_EQ(cm.excluded_disabled, 2);  // base-link2 and floor-link2
  EXPECT_DOUBLE_EQ(cm.options.reportingDistance(), 0.15);
}

TEST(CollisionModel, SrdfDisablesPairs) {
  const tc::RobotSetup r = tc::loadRobot(kData + "panda.collision.yaml");
  tc::CollisionModel cm = r.collision;
  const std::size_t before = cm.pairs.size();
  tc::readSrdfDisabled(r.model, kData + "panda.srdf", cm);
  tc::finalizeCollisionModel(r.model, cm);
  // link5 has two volumes, link7 one: 2 pairs fewer.
  EXPECT_EQ(cm.pairs.size(), before - 2);
}

TEST(CollisionModel, UnknownLinkNamesFileAndLink) {
  try {
    tc::loadRobot(kData + "bad_link.collision.yaml");
    FAIL() << "expected CollisionModelError";
  } catch (const tc::CollisionModelError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("bad_link.collision.yaml"), std::string::npos) << m;
    EXPECT_NE(m.find("panda_link99"), std::string::npos) << m;
    EXPECT_NE(m.find("volumes[1]"), std::string::npos) << m;
  }
  const tauguard::model::Model model = tauguard::model::loadUrdfFile(kPandaUrdf);
  const std::string srdf = writeTemp("bad.srdf", "<robot name='x'><disable_collisions link1='panda_link1' link2='nope'/></robot>");
  tc::CollisionModel cm;
  EXPECT_THROW(tc::readSrdfDisabled(model, srdf, cm), tc::CollisionModelError);
}

TEST(CollisionModel, BadFieldsAreReported) {
  const tauguard::model::Model model = tauguard::model::loadUrdfFile(kPandaUrdf);
  struct Case {
    const char* yaml;
    const char* expect;
  } cases[] = {
      {"volumes:\n  - {link: panda_link1, type: blob, radius: 1}\n", "unknown type 'blob'"},
      {"volumes:\n  - {link: panda_link1, type: sphere}\n", "missing 'radius'"},
      {"volumes:\n  - {link: panda_link1, type: sphere, radius: -1}\n", "radius must be"},
      {"volumes:\n  - {link: panda_link1, type: capsule, a: [0, 0], b: [0, 0, 1], radius: 0.1}\n", "3 numbers"},
      {"volumes:\n  - {link: panda_link1, type: sphere, radius: abc}\n", "expected a number"},
      {"volumes: [\n", "line"},
      {"reporting: {max_pairs: 100}\nvolumes: []\n", "max_pairs"},
  };
  int k = 0;
  for (const Case& c : cases) {
    const std::string path = writeTemp("bad" + std::to_string(k++) + ".yaml", c.yaml);
    try {
      tc::loadCollisionYaml(model, path);
      ADD_FAILURE() << "no error for: " << c.yaml;
    } catch (const tc::CollisionModelError& e) {
      EXPECT_NE(std::string(e.what()).find(c.expect), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  }
}

TEST(CollisionModel, FromUrdfCollisionElements) {
  const tc::RobotSetup r = tc::loadRobot(kPandaUrdf);
  EXPECT_EQ(r.collision.volumes.size(), 39u);  // 13 cylinders + 26 spheres
  int cyl = 0, sph = 0;
  for (const tc::Volume& v : r.collision.volumes) {
    cyl += v.type == tc::VolumeType::Cylinder;
    sph += v.type == tc::VolumeType::Sphere;
  }
  EXPECT_EQ(cyl, 13);
  EXPECT_EQ(sph, 26);
  EXPECT_GT(r.collision.pairs.size(), 100u);
}

TEST(CollisionModel, RobotPathForms) {
  EXPECT_THROW(tc::loadRobot("/nonexistent/robot.yaml"), tc::CollisionModelError);
  EXPECT_THROW(tc::loadRobot(kData), tc::CollisionModelError);  // two yaml files there: ambiguous
}

// The default robot (config/robots/justin19.collision.yaml): the paper's Fig. 4 scale.
TEST(CollisionModel, DefaultRobotCounts) {
  if (!fs::exists(kRobots + "justin19.urdf")) GTEST_SKIP() << "default robot URDF not present yet";
  const tc::RobotSetup r = tc::loadRobot("justin19");
  EXPECT_EQ(r.model.nv, 19);
  EXPECT_EQ(r.collision.volumes.size(), 28u);
  EXPECT_GE(r.collision.pairs.size(), 250u);
  EXPECT_LE(r.collision.pairs.size(), 330u);
  std::printf("justin19: %zu volumes, %zu checked pairs (%d candidates, %d adjacent, %d disabled)\n",
              r.collision.volumes.size(), r.collision.pairs.size(), r.collision.candidate_pairs,
              r.collision.excluded_adjacent, r.collision.excluded_disabled);
  // Directory form resolves to the same model.
  if (fs::exists(kRobots + "justin_hands.collision.yaml") && fs::exists(kRobots + "justin_hands.urdf")) {
    const tc::RobotSetup h = tc::loadRobot("justin_hands");
    EXPECT_GE(h.collision.pairs.size(), 1000u);
    std::printf("justin_hands: %zu volumes, %zu checked pairs\n", h.collision.volumes.size(), h.collision.pairs.size());
  }
}
