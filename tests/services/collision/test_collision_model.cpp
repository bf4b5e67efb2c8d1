// Collision model loading (YAML, URDF <collision>, SRDF), pair list, errors, default robot counts.
#include <gtest/gtest.h>

#include "tests/support/config_error.hpp"
#include "tests/support/robots.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "services/collision/collision_model.hpp"
#include "collision_server/distance_query.hpp"
#include <random>
#include "services/model/urdf_loader.hpp"

namespace tc = tauguard::collision;
namespace fs = std::filesystem;

namespace {
const std::string kData = std::string(TAUGUARD_SOURCE_DIR) + "/tests/services/collision/data/";
const std::string kPandaUrdf =
    std::string(TAUGUARD_SHARED_DIR) + "/robots/panda/panda_collision.urdf";
const std::string kRobots = std::string(TAUGUARD_SOURCE_DIR) + "/config/robots/";

std::string writeTemp(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("tauguard_collision_" + name);
  std::ofstream(p) << text;
  return p.string();
}
}  // namespace

TEST(CollisionModel, LoadsYamlAndBuildsThePairList) {
  TAUGUARD_SKIP_WITHOUT_SHARED(::tauguard::test::sharedPanda());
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
  EXPECT_EQ(cm.candidate_pairs,
            static_cast<int>(cm.pairs.size()) + cm.excluded_adjacent + cm.excluded_disabled);
  EXPECT_EQ(cm.excluded_disabled, 2);  // base-link2 and floor-link2
  EXPECT_DOUBLE_EQ(cm.options.reportingDistance(), 0.15);
}

TEST(CollisionModel, SrdfDisablesPairs) {
  TAUGUARD_SKIP_WITHOUT_SHARED(::tauguard::test::sharedPanda());
  const tc::RobotSetup r = tc::loadRobot(kData + "panda.collision.yaml");
  tc::CollisionModel cm = r.collision;
  const std::size_t before = cm.pairs.size();
  tc::readSrdfDisabled(r.model, kData + "panda.srdf", cm);
  tc::finalizeCollisionModel(r.model, cm);
  // link5 has two volumes, link7 one: 2 pairs fewer.
  EXPECT_EQ(cm.pairs.size(), before - 2);
}

TEST(CollisionModel, UnknownLinkNamesFileAndLink) {
  TAUGUARD_SKIP_WITHOUT_SHARED(::tauguard::test::sharedPanda());
  try {
    tc::loadRobot(kData + "bad_link.collision.yaml");
    FAIL() << "expected ConfigError";
  } catch (const tauguard::ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("bad_link.collision.yaml"), std::string::npos) << m;
    EXPECT_NE(m.find("panda_link99"), std::string::npos) << m;
    EXPECT_NE(m.find("volumes[1]"), std::string::npos) << m;
  }
  const tauguard::model::Model model = tauguard::model::loadUrdfFile(kPandaUrdf);
  const std::string srdf = writeTemp(
      "bad.srdf", "<robot name='x'><disable_collisions link1='panda_link1' link2='nope'/></robot>");
  tc::CollisionModel cm;
  EXPECT_THROW(tc::readSrdfDisabled(model, srdf, cm), tauguard::ConfigError);
}

TEST(CollisionModel, BadFieldsAreReported) {
  TAUGUARD_SKIP_WITHOUT_SHARED(::tauguard::test::sharedPanda());
  const tauguard::model::Model model = tauguard::model::loadUrdfFile(kPandaUrdf);
  struct Case {
    const char* yaml;
    const char* expect;
  } cases[] = {
      {"volumes:\n  - {link: panda_link1, type: blob, radius: 1}\n",
       "volumes[0].type: must be one of sphere, capsule"},
      {"volumes:\n  - {link: panda_link1, type: sphere}\n",
       "volumes[0].radius: missing (required)"},
      {"volumes:\n  - {link: panda_link1, type: sphere, radius: -1}\n",
       ":2: volumes[0].radius: must be >= 0, got -1"},
      {"volumes:\n  - {link: panda_link1, type: capsule, a: [0, 0], b: [0, 0, 1], radius: 0.1}\n",
       "volumes[0].a: must be a list of 3 numbers"},
      {"volumes:\n  - {link: panda_link1, type: sphere, radius: abc}\n",
       "volumes[0].radius: must be a number"},
      {"volumes: [\n", "(syntax): malformed YAML"},
      {"reporting: {max_pairs: 100}\nvolumes: []\n",
       ":1: reporting.max_pairs: must be an integer in 1..64"},
      {"volumes:\n  - {link: panda_link1, type: lozenge, corners: [[0, 0, 0], [0.1, 0, 0], [0.1, "
       "0.05, 0]], radius: 0.01}\n",
       ":2: volumes[0].corners: must be a list of the rectangle's 4 corners, in order around it"},
      {"volumes:\n  - {link: panda_link1, type: lozenge, corners: [[0, 0, 0], [0.1, 0, 0], [0.1, "
       "0.05, 0], [0.001, 0.05, 0]], radius: 0.01}\n",
       "a lozenge's corners must be a rectangle's, in order around it: the third is 0.001 m"},
      {"volumes:\n  - {link: panda_link1, type: lozenge, corners: [[0, 0, 0], [0.1, 0, 0], [0.11, "
       "0.05, 0], [0.01, 0.05, 0]], radius: 0.01}\n",
       "its sides are 0.01 m from a right angle at the far corner (the limit is 1e-05 m)"},
      {"volumes:\n  - {link: panda_link1, type: lozenge, corners: [[0, 0, 0], [0.1, 0, 0], [0.1, "
       "0, 0], [0, 0, 0]], radius: 0.01}\n",
       "a lozenge's corners must span a rectangle with two sides longer than 0"},
  };
  int k = 0;
  for (const Case& c : cases) {
    const std::string path = writeTemp("bad" + std::to_string(k++) + ".yaml", c.yaml);
    try {
      tc::loadCollisionYaml(model, path);
      ADD_FAILURE() << "no error for: " << c.yaml;
    } catch (const tauguard::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(c.expect), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  }
}

// A lozenge's corners, nearly a rectangle (within 1e-5 m), are read as the exact rectangle of
// the same centre and sides; its distance to a sphere is the clamp in the rectangle's plane.
TEST(CollisionModelYaml, LozengeReadsItsCornersAsARectangle) {
  TAUGUARD_SKIP_WITHOUT_SHARED(::tauguard::test::sharedPanda());
  const tauguard::model::Model model = tauguard::model::loadUrdfFile(kPandaUrdf);
  const std::string path = writeTemp(
      "lozenge.yaml",
      "volumes:\n"
      "  - {name: plate, link: panda_link1, type: lozenge, corners: [[0, 0, 0], [0.2, 0, 0], "
      "[0.2, 0.1, 0.000004], [0, 0.1, -0.000004]], radius: 0.01}\n"
      "  - {name: ball, link: panda_link7, type: sphere, radius: 0.02}\n");
  const tc::CollisionModel cm = tc::loadCollisionYaml(model, path);
  ASSERT_EQ(cm.volumes.size(), 2u);
  const tc::Volume& v = cm.volumes[0];
  EXPECT_EQ(v.type, tc::VolumeType::Lozenge);
  EXPECT_STREQ(tc::volumeTypeName(v.type), "lozenge");
  ASSERT_EQ(v.core.n, 4);
  // An exact rectangle: opposite sides equal, a right angle, the given centre.
  const tc::Vec3 e1 = v.core.v[1] - v.core.v[0], e2 = v.core.v[3] - v.core.v[0];
  EXPECT_LT((v.core.v[2] - v.core.v[1] - e2).norm(), 1e-15);
  EXPECT_LT(std::abs(e1.dot(e2)), 1e-15);
  EXPECT_LT(
      (0.25 * (v.core.v[0] + v.core.v[1] + v.core.v[2] + v.core.v[3]) - tc::Vec3(0.1, 0.05, 0.0))
          .norm(),
      1e-15);
  EXPECT_NEAR(e1.norm(), 0.2, 1e-9);
  EXPECT_NEAR(e2.norm(), 0.1, 1e-9);
  // Each corner moved less than the tolerance.
  const tc::Vec3 given[4] = {{0, 0, 0}, {0.2, 0, 0}, {0.2, 0.1, 4e-6}, {0, 0.1, -4e-6}};
  for (int k = 0; k < 4; ++k)
    EXPECT_LT((v.core.v[k] - given[k]).norm(), tc::Volume::kRectangleTolerance);
  // Bounding sphere: the centre and half the diagonal plus the radius.
  EXPECT_NEAR(v.bs_radius, 0.5 * std::hypot(0.2, 0.1) + 0.01, 1e-9);
  // A sphere beyond the plate's corner 2 (over neither side): the corner is the closest point.
  tc::PlacedVolume pa, pb;
  tc::placeVolumeFrame(v, tc::SE3::Identity(), pa);
  tc::SE3 Xb;
  Xb.p = tc::Vec3(0.25, 0.12, 0.1);
  tc::placeVolumeFrame(cm.volumes[1], Xb, pb);
  const tc::SsvResult r = tc::volumeDistance(v, pa, cm.volumes[1], pb);
  EXPECT_NEAR(r.distance, (Xb.p - v.core.v[2]).norm() - 0.03, 1e-15);
  EXPECT_LT((r.x_a - (v.core.v[2] + 0.01 * (Xb.p - v.core.v[2]).normalized())).norm(), 1e-15);
}

TEST(CollisionModel, FromUrdfCollisionElements) {
  TAUGUARD_SKIP_WITHOUT_SHARED(::tauguard::test::sharedPanda());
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
  EXPECT_THROW(tc::loadRobot("/nonexistent/robot.yaml"), tauguard::ConfigError);
  EXPECT_THROW(tc::loadRobot(kData), tauguard::ConfigError);  // two yaml files there: ambiguous
}

// The default robots (config/robots/). Counts are the ones stated in docs/collision.md; a missing
// file is a failure (loadRobot throws), not a skip.
TEST(CollisionModel, DefaultRobotCounts) {
  const tc::RobotSetup r = tc::loadRobot("justin19");
  const tc::CollisionModel& c = r.collision;
  EXPECT_EQ(r.model.nv, 19);
  EXPECT_EQ(c.volumes.size(), 27u);  // arms 2 x 8, base 4, torso 4, head 2, floor 1
  EXPECT_EQ(c.candidate_pairs, 340);
  EXPECT_EQ(c.excluded_adjacent, 31);
  EXPECT_EQ(c.excluded_disabled, 26);
  EXPECT_EQ(c.pairs.size(), 283u);
  EXPECT_EQ(c.candidate_pairs - c.excluded_adjacent - c.excluded_disabled,
            static_cast<int>(c.pairs.size()));
  std::printf(
      "justin19: %zu volumes, %zu checked pairs (%d candidates, %d adjacent, %d disabled)\n",
      c.volumes.size(), c.pairs.size(), c.candidate_pairs, c.excluded_adjacent,
      c.excluded_disabled);
  // The directory form resolves to the same model.
  EXPECT_EQ(tc::loadRobot(kRobots + "justin19.collision.yaml").collision.pairs.size(),
            c.pairs.size());

  const tc::RobotSetup h = tc::loadRobot("justin_hands");
  const tc::CollisionModel& ch = h.collision;
  EXPECT_EQ(h.model.nv, 51);
  EXPECT_EQ(ch.volumes.size(), 61u);  // justin19's body, each hand = palm 2 + fingers 16
  EXPECT_EQ(ch.candidate_pairs, 1817);
  EXPECT_EQ(ch.excluded_adjacent, 83);
  EXPECT_EQ(ch.excluded_disabled, 104);
  EXPECT_EQ(ch.pairs.size(), 1630u);
  std::printf(
      "justin_hands: %zu volumes, %zu checked pairs (%d candidates, %d adjacent, %d disabled)\n",
      ch.volumes.size(), ch.pairs.size(), ch.candidate_pairs, ch.excluded_adjacent,
      ch.excluded_disabled);
}

namespace {

const std::vector<std::string> kDefaultRobots{"justin19", "justin_hands"};

/// Home posture of config/robots/README.md (torso, left arm, right arm, neck; fingers 0).
Eigen::VectorXd homePosture(const tc::RobotSetup& r) {
  const double arm[7] = {-0.60, 1.40, -0.65, 1.55, 0.85, -0.95, 0.25};
  const double sign[7] = {-1, 1, -1, 1, -1, 1, -1};
  Eigen::VectorXd q = Eigen::VectorXd::Zero(r.model.nv);
  for (int k = 0; k < r.model.nv; ++k) {
    const std::string& n = r.model.joints[static_cast<std::size_t>(k)].name;
    for (int j = 0; j < 7; ++j) {
      if (n == "left_arm_joint_" + std::to_string(j + 1)) q[k] = arm[j];
      if (n == "right_arm_joint_" + std::to_string(j + 1)) q[k] = sign[j] * arm[j];
    }
  }
  return q;
}

Eigen::VectorXd randomConfiguration(const tc::RobotSetup& r, std::mt19937_64& gen) {
  Eigen::VectorXd q(r.model.nv);
  for (int k = 0; k < r.model.nv; ++k) {
    const auto& j = r.model.joints[static_cast<std::size_t>(k)];
    q[k] = std::uniform_real_distribution<double>(j.lower, j.upper)(gen);
  }
  return q;
}

/// Surface samples (world) of a URDF <collision> primitive placed by the query.
std::vector<tc::Vec3> surfaceSamples(const tc::Volume& v, const tc::PlacedVolume& pv) {
  std::vector<tc::Vec3> pts;
  const auto world = [&](const tc::Vec3& x) { return pv.oMv.act(x); };
  const int n = 24;
  if (v.type == tc::VolumeType::Box) {
    const tc::Vec3 h = v.half_extents;
    for (int i = 0; i <= 8; ++i)
      for (int j = 0; j <= 8; ++j)
        for (int axis = 0; axis < 3; ++axis)
          for (double side : {-1.0, 1.0}) {
            tc::Vec3 u;
            u[axis] = side;
            u[(axis + 1) % 3] = -1.0 + 2.0 * i / 8;
            u[(axis + 2) % 3] = -1.0 + 2.0 * j / 8;
            pts.push_back(world(h.cwiseProduct(u)));
          }
  } else if (v.type == tc::VolumeType::Cylinder) {
    for (int i = 0; i < n; ++i)
      for (int k = 0; k <= 4; ++k) {
        const double t = 2 * M_PI * i / n;
        pts.push_back(world(
            tc::Vec3(v.radius * std::cos(t), v.radius * std::sin(t), v.length * (k / 4.0 - 0.5))));
      }
  } else if (v.type == tc::VolumeType::Sphere) {
    for (int i = 0; i < 200; ++i) {  // Fibonacci sphere
      const double z = 1.0 - 2.0 * (i + 0.5) / 200, rho = std::sqrt(1 - z * z),
                   t = i * M_PI * (3 - std::sqrt(5.0));
      pts.push_back(pv.core.v[0] + v.radius * tc::Vec3(rho * std::cos(t), rho * std::sin(t), z));
    }
  }
  return pts;
}

}  // namespace

// Every <collision> primitive of the URDF (the "real" link: box, cylinder, sphere) lies inside
// the YAML volumes of the same body, at random configurations.
TEST(CollisionModel, DefaultRobotEnclosesUrdfGeometry) {
  for (const std::string& name : kDefaultRobots) {
    const tc::RobotSetup y = tc::loadRobot(name);
    const tc::CollisionModel u = tc::collisionModelFromUrdf(y.model, y.urdf_path);
    ASSERT_GT(u.volumes.size(), 20u) << name;
    tc::CollisionData dy(y.model, y.collision);
    std::vector<tc::PlacedVolume> placed(u.volumes.size());
    std::mt19937_64 gen(4);
    for (int trial = 0; trial < 5; ++trial) {
      const Eigen::VectorXd q = trial == 0 ? homePosture(y) : randomConfiguration(y, gen);
      tc::computeDistances(y.model, y.collision, dy, q);
      // Place the URDF primitives with the same kinematics (no FCL query on them: FCL's EPA
      // asserts on some penetrating box pairs).
      for (std::size_t i = 0; i < u.volumes.size(); ++i) {
        const int body = u.volume_body[i];
        tc::placeVolumeFrame(u.volumes[i],
                             body < 0
                                 ? u.X_body_volume[i]
                                 : dy.kin.oMi[static_cast<std::size_t>(body)] * u.X_body_volume[i],
                             placed[i]);
      }
      for (std::size_t i = 0; i < u.volumes.size(); ++i) {
        const tc::Volume& uv = u.volumes[i];
        std::vector<tc::Vec3> pts = surfaceSamples(uv, placed[i]);
        ASSERT_FALSE(pts.empty()) << name << " " << uv.name << ": unexpected URDF primitive";
        double worst = -1e9;
        for (const tc::Vec3& p : pts) {
          tc::SsvCore point;
          point.v[0] = p;
          double best = 1e9;  // signed distance of p to the nearest volume of the same body
          for (std::size_t k = 0; k < y.collision.volumes.size(); ++k) {
            const tc::Volume& yv = y.collision.volumes[k];
            if (!tc::isSsv(yv.type) || y.collision.volume_body[k] != u.volume_body[i]) continue;
            best =
                std::min(best, tc::ssvDistance(point, 0.0, dy.placed[k].core, yv.radius).distance);
          }
          worst = std::max(worst, best);
        }
        EXPECT_LE(worst, 1e-9) << name << ": URDF collision '" << uv.name
                               << "' sticks out of the YAML volumes by " << worst << " m";
      }
    }
  }
}

// The checked pairs are worth checking: none overlaps at every configuration (that would be a
// pair to disable), none sits in the reporting range at a distance the kinematics fixes (zero
// gradient), and the home posture and the T pose (q = 0) are free of penetration.
TEST(CollisionModel, DefaultRobotPairsAreInformative) {
  for (const std::string& name : kDefaultRobots) {
    const tc::RobotSetup r = tc::loadRobot(name);
    const tc::CollisionModel& c = r.collision;
    tc::CollisionData d(r.model, c);
    const std::size_t np = c.pairs.size();
    std::vector<double> lo(np, 1e9), hi(np, -1e9);
    std::mt19937_64 gen(9);
    for (int trial = 0; trial < 400; ++trial) {
      tc::computeDistances(r.model, c, d, randomConfiguration(r, gen));
      for (std::size_t k = 0; k < np; ++k) {
        const double dist = tc::pairDistance(c, d, c.pairs[k]).distance;
        lo[k] = std::min(lo[k], dist);
        hi[k] = std::max(hi[k], dist);
      }
    }
    for (std::size_t k = 0; k < np; ++k) {
      const std::string pn = c.volumes[static_cast<std::size_t>(c.pairs[k].a)].name + " - " +
                             c.volumes[static_cast<std::size_t>(c.pairs[k].b)].name;
      EXPECT_GT(hi[k], 0.0) << name << ": " << pn << " overlaps at every configuration";
      EXPECT_FALSE(hi[k] - lo[k] < 1e-9 && lo[k] <= c.options.reportingDistance())
          << name << ": " << pn << " has a fixed distance " << lo[k] << " in the reporting range";
    }
    for (const Eigen::VectorXd& q :
         {homePosture(r), Eigen::VectorXd(Eigen::VectorXd::Zero(r.model.nv))}) {
      tc::computeDistances(r.model, c, d, q);
      for (std::size_t k = 0; k < np; ++k) {
        EXPECT_GT(tc::pairDistance(c, d, c.pairs[k]).distance, 0.0)
            << name << ": " << c.volumes[static_cast<std::size_t>(c.pairs[k].a)].name << " - "
            << c.volumes[static_cast<std::size_t>(c.pairs[k].b)].name
            << " penetrates at q = " << q.transpose();
      }
    }
  }
}

// ---------------------------------------------------------------------------- strict YAML
// Issue 11 §2: keys the reader does not know, keys given twice and out-of-range values used to
// be ignored or to pick one value silently. Each is now an error naming file, line and field.
namespace {

std::string readText(const std::string& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::string replaceOnce(std::string s, const std::string& from, const std::string& to) {
  const auto i = s.find(from);
  EXPECT_NE(i, std::string::npos) << from;
  if (i != std::string::npos) s.replace(i, from.size(), to);
  return s;
}

/// 1-based line of the first occurrence of \p text in \p s.
int lineOf(const std::string& s, const std::string& text) {
  const auto i = s.find(text);
  EXPECT_NE(i, std::string::npos) << text;
  return 1 +
         static_cast<int>(std::count(s.begin(), s.begin() + static_cast<std::ptrdiff_t>(i), '\n'));
}

/// Loads \p yaml (written beside a copy of justin19.urdf, so `robot:` resolves) and expects a
/// ConfigError at \p line naming \p field with \p reason in it.
void expectYamlError(const tauguard::model::Model& model, const std::string& name,
                     const std::string& yaml, int line, const std::string& field,
                     const std::string& reason) {
  const std::string path = writeTemp(name, yaml);
  tauguard::test::expectConfigError([&] { tc::loadCollisionYaml(model, path); }, path, line, field,
                                    reason);
}

const char* kSphere = "volumes:\n  - {name: h, link: head, type: sphere, radius: 0.1}\n";

}  // namespace

TEST(CollisionModelYaml, MisspelledDisableCollisionsIsAnError) {
  // The real justin19 model with the section name misspelled: the 26 disabled pairs would be
  // checked again, and at the home posture five of them penetrate.
  const tc::RobotSetup r = tc::loadRobot("justin19");
  const std::string text = readText(kRobots + "justin19.collision.yaml");
  const std::string bad = replaceOnce(text, "disable_collisions:", "disable_colisions:");
  expectYamlError(r.model, "disable_colisions.yaml", bad, lineOf(text, "disable_collisions:"),
                  "disable_colisions", "unknown key (did you mean 'disable_collisions'?)");
  // The correct spelling still loads to the documented count.
  EXPECT_EQ(tc::loadCollisionYaml(r.model, writeTemp("justin19_copy.yaml", text)).pairs.size(),
            283u);
}

TEST(CollisionModelYaml, MisspelledVolumeAndReportingKeysAreErrors) {
  const tauguard::model::Model model = tc::loadRobot("justin19").model;
  expectYamlError(model, "orgin.yaml",
                  "volumes:\n  - name: h\n    link: head\n    type: sphere\n    radius: 0.1\n    "
                  "orgin: {xyz: [0, 0, 0.1]}\n",
                  6, "volumes[0].orgin", "did you mean 'origin'?");
  expectYamlError(
      model, "origin_xyz.yaml",
      "volumes:\n  - {name: h, link: head, type: sphere, radius: 0.1, origin: {xzy: [0, 0, 1]}}\n",
      2, "volumes[0].origin.xzy", "did you mean 'xyz'?");
  expectYamlError(model, "margn.yaml",
                  std::string("reporting:\n  d0: 0.1\n  margn: 0.05\n") + kSphere, 3,
                  "reporting.margn", "did you mean 'margin'?");
  // A key that the volume's type does not take (a box has no radius).
  expectYamlError(
      model, "box_radius.yaml",
      "volumes:\n  - {name: b, link: head, type: box, size: [0.1, 0.1, 0.1], radius: 0.1}\n", 2,
      "volumes[0].radius", "unknown key");
  // The SRDF-like list: only link1 and link2.
  expectYamlError(
      model, "disable_lnk.yaml",
      std::string(kSphere) + "disable_collisions:\n  - {link1: head, lnk2: torso_link_3}\n", 4,
      "disable_collisions[0].link2",
      "missing (required); 'lnk2' at line 4 looks like a misspelling of it");
  expectYamlError(
      model, "disable_three.yaml",
      std::string(kSphere) + "disable_collisions:\n  - [head, torso_link_3, torso_link_2]\n", 4,
      "disable_collisions[0]", "must be [link1, link2]");
  expectYamlError(model, "origin_of_typo.yaml",
                  "volumes:\n  - {name: n, link: neck_link_1, type: capsule, a: [0, 0, 0], b: "
                  "{orgin_of: head}, radius: 0.05}\n",
                  2, "volumes[0].b.orgin_of", "did you mean 'origin_of'?");
  expectYamlError(model, "origin_and_origin_of.yaml",
                  "volumes:\n  - {name: n, link: neck_link_1, type: capsule, origin: {xyz: [0, 0, "
                  "1]}, a: [0, 0, 0], b: {origin_of: head}, radius: 0.05}\n",
                  2, "volumes[0].b.origin_of", "cannot be combined with the volume's 'origin'");
}

TEST(CollisionModelYaml, DuplicateKeysAreErrors) {
  const tauguard::model::Model model = tc::loadRobot("justin19").model;
  // yaml-cpp would keep the first radius silently.
  expectYamlError(
      model, "dup_radius.yaml",
      "volumes:\n  - name: h\n    link: head\n    type: sphere\n    radius: 0.1\n    radius: 0.2\n",
      6, "volumes[0].radius", "duplicate key (first given at line 5");
  expectYamlError(
      model, "dup_section.yaml",
      std::string(kSphere) + "disable_collisions: []\ndisable_collisions: [[head, torso_link_3]]\n",
      4, "disable_collisions", "duplicate key (first given at line 3");
  expectYamlError(model, "dup_reporting.yaml",
                  std::string("reporting: {d0: 0.1, d0: 0.2}\n") + kSphere, 1, "reporting.d0",
                  "duplicate key");
}

TEST(CollisionModelYaml, RangeErrorsNameTheBound) {
  const tauguard::model::Model model = tc::loadRobot("justin19").model;
  expectYamlError(model, "d0_zero.yaml", std::string("reporting:\n  d0: 0\n") + kSphere, 2,
                  "reporting.d0", "must be > 0, got 0");
  expectYamlError(model, "margin_neg.yaml", std::string("reporting: {margin: -0.01}\n") + kSphere,
                  1, "reporting.margin", "must be >= 0, got -0.01");
  expectYamlError(model, "max_pairs_zero.yaml",
                  std::string("reporting: {max_pairs: 0}\n") + kSphere, 1, "reporting.max_pairs",
                  "must be an integer in 1..64, got 0");
  expectYamlError(model, "radius_far.yaml",
                  "volumes:\n  - {name: h, link: head, type: sphere, radius: 5000}\n", 2,
                  "volumes[0].radius", "must be at most 1000 in magnitude");
  expectYamlError(
      model, "xyz_short.yaml",
      "volumes:\n  - {name: h, link: head, type: sphere, radius: 0.1, origin: {xyz: [0, 1]}}\n", 2,
      "volumes[0].origin.xyz", "must be a list of 3 numbers, has 2 entries");
}

TEST(CollisionModelYaml, BrokenRobotPathNamesFieldLineAndFolder) {
  const fs::path dir = fs::temp_directory_path() / "tauguard_collision_robot_path";
  fs::create_directories(dir);
  const std::string path = (dir / "x.collision.yaml").string();
  std::ofstream(path) << "# a robot\nrobot: no_such_robot.urdf\n" << kSphere;
  try {
    tc::loadRobot(path);
    FAIL() << "no error";
  } catch (const tauguard::ConfigError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.line(), 2);
    EXPECT_EQ(e.field(), "robot");
    EXPECT_NE(e.reason().find("no such file 'no_such_robot.urdf'"), std::string::npos) << what;
    EXPECT_NE(e.reason().find("resolved against the YAML's folder " + dir.string()),
              std::string::npos)
        << what;
    EXPECT_NE(e.reason().find((dir / "no_such_robot.urdf").string()), std::string::npos) << what;
  }
  std::ofstream(path) << "# no robot\n" << kSphere;
  try {
    tc::loadRobot(path);
    FAIL() << "no error";
  } catch (const tauguard::ConfigError& e) {
    EXPECT_EQ(e.field(), "robot");
    EXPECT_NE(e.reason().find("missing (required"), std::string::npos) << e.what();
  }
  std::ofstream(path) << "robot: [a, b]\n" << kSphere;
  EXPECT_THROW(tc::loadRobot(path), tauguard::ConfigError);
  // The same folder rule for srdf: and mesh:.
  const tauguard::model::Model model = tc::loadRobot("justin19").model;
  std::ofstream(path) << kSphere << "srdf: missing.srdf\n";
  try {
    tc::loadCollisionYaml(model, path);
    FAIL() << "no error";
  } catch (const tauguard::ConfigError& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(e.field(), "srdf");
    EXPECT_NE(e.reason().find("resolved against the YAML's folder " + dir.string()),
              std::string::npos)
        << e.what();
  }
  fs::remove_all(dir);
}
