// The scripted obstacle source (issue 14 §4): velocities are the time derivatives of the
// published poses (central differences), the shipped scene loads and every set it publishes
// passes the receivers' check and survives the IDL round trip, errors name file, line, field
// and reason, and the process answers --help and refuses a bad scene naming it.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "apps/obstacles/obstacle_scene.hpp"
#include "services/config/config_reader.hpp"
#include "services/node/obstacle_messages.hpp"

namespace to = tauguard::obstacles;
namespace tc = tauguard::collision;

namespace {

const std::string kScene =
    std::string(TAUGUARD_SOURCE_DIR) + "/config/scenes/obstacle.obstacles.yaml";

const char* kMoving = R"(source: test
rate_hz: 50
lifetime_s: 0.2
obstacles:
  - {id: 1, shape: sphere, radius: 0.1,
     waypoints: {points: [[0, 0, 1], [0.5, 0, 1], [0.5, 0.4, 1.2]], speed: 0.3, start_s: 0.5}}
  - {id: 2, shape: capsule, radius: 0.05, half_length: 0.1, rpy: [0.3, 0, 0],
     pendulum: {pivot: [0.2, 0.1, 1.8], length: 0.6, axis: [1, 1, 0], amplitude: 0.7, period_s: 1.7}}
  - {id: 3, shape: box, half_extents: [0.1, 0.2, 0.3], position: [1, 1, 1]}
  - {id: 4, shape: swept_rectangle, radius: 0.01, half_extents: [0.3, 0.2, 0],
     waypoints: {points: [[0, 1, 0.5], [0, -1, 0.5]], speed: 0.2, mode: loop}}
)";

/// Angular velocity from two rotations h apart: vee(log(R(t+h) R(t-h)^T)) / 2h.
Eigen::Vector3d angularRate(const Eigen::Matrix3d& Rp, const Eigen::Matrix3d& Rm, double h) {
  const Eigen::AngleAxisd aa(Rp * Rm.transpose());
  return aa.axis() * aa.angle() / (2.0 * h);
}

std::string run(const std::string& args, int& rc) {
  const std::string out = ::testing::TempDir() + "obstacles_out.txt";
  const std::string cmd =
      std::string(TAUGUARD_BINARY_DIR) + "/tauguard_obstacles " + args + " > " + out + " 2>&1";
  rc = WEXITSTATUS(std::system(cmd.c_str()));
  std::ifstream in(out);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

}  // namespace

TEST(ObstacleScene, VelocitiesAreTheDerivativesOfThePoses) {
  const to::ObstacleScene scene = to::loadObstacleSceneString(kMoving, "moving.yaml");
  ASSERT_EQ(scene.obstacles.size(), 4u);
  const double h = 1e-6;
  int compared = 0;
  for (double t = 0.013; t < 12.0; t += 0.0737) {
    for (const to::ScriptedObstacle& s : scene.obstacles) {
      const tc::Obstacle o = to::obstacleAt(s, t), op = to::obstacleAt(s, t + h),
                         om = to::obstacleAt(s, t - h);
      const Eigen::Vector3d v_fd = (op.oMo.p - om.oMo.p) / (2 * h);
      if ((v_fd - o.v).norm() > 1e-3 && (op.v - om.v).norm() > 1e-6) continue;  // a corner
      EXPECT_LT((v_fd - o.v).norm(), 1e-5) << "obstacle " << s.shape.id << " t " << t;
      EXPECT_LT((angularRate(op.oMo.R, om.oMo.R, h) - o.w).norm(), 1e-5)
          << "obstacle " << s.shape.id << " t " << t;
      ++compared;
    }
  }
  EXPECT_GT(compared, 560);
  // The waypoint obstacle waits at its first point, then moves at its speed.
  EXPECT_EQ(to::obstacleAt(scene.obstacles[0], 0.2).v.norm(), 0.0);
  EXPECT_NEAR(to::obstacleAt(scene.obstacles[0], 1.0).v.norm(), 0.3, 1e-12);
  EXPECT_NEAR(to::obstacleAt(scene.obstacles[0], 1.0).oMo.p.x(), 0.15, 1e-12);
  // back_and_forth: at the far end after (0.5 + 0.447) / 0.3 s, back at the start after twice.
  const double len = 0.5 + std::hypot(0.4, 0.2), t_back = 0.5 + 2 * len / 0.3;
  EXPECT_LT((to::obstacleAt(scene.obstacles[0], t_back).oMo.p - Eigen::Vector3d(0, 0, 1)).norm(),
            1e-9);
  // The pendulum swings about its pivot at its length.
  for (double t = 0; t < 2; t += 0.1)
    EXPECT_NEAR(
        (to::obstacleAt(scene.obstacles[1], t).oMo.p - Eigen::Vector3d(0.2, 0.1, 1.8)).norm(), 0.6,
        1e-12);
}

TEST(ObstacleScene, TheShippedSceneGivesSetsTheReceiversAccept) {
  const to::ObstacleScene scene = to::loadObstacleScene(kScene);
  EXPECT_EQ(scene.source, "scripted");
  ASSERT_GE(scene.obstacles.size(), 1u);
  EXPECT_EQ(scene.obstacles[0].shape.radius, 0.1);
  EXPECT_EQ(scene.obstacles[0].speed, 0.3);
  tc::ObstacleSet set, back;
  tauguard::msg::ObstacleSet m;
  for (double t = 0.0; t < 8.0; t += 0.01) {
    to::sceneSetAt(scene, t, set);
    int index = -2;
    ASSERT_EQ(set.check(&index), tc::ObstacleFault::kNone) << "t " << t << " obstacle " << index;
    tauguard::node::obstacleSetToMsg(set, m);
    tauguard::node::obstacleSetFromMsg(m, back);
    ASSERT_EQ(back.check(), tc::ObstacleFault::kNone);
    EXPECT_STREQ(back.source.data(), "scripted");
    EXPECT_EQ(back.source_id, tc::sourceId("scripted"));
    ASSERT_EQ(back.n, set.n);
    for (int i = 0; i < set.n; ++i) {
      EXPECT_EQ(back.obstacles[i].id, set.obstacles[i].id);
      EXPECT_LT((back.obstacles[i].oMo.p - set.obstacles[i].oMo.p).norm(), 1e-15);
      EXPECT_LT((back.obstacles[i].oMo.R - set.obstacles[i].oMo.R).norm(), 1e-12);
      EXPECT_LT((back.obstacles[i].v - set.obstacles[i].v).norm(), 1e-15);
    }
  }
}

TEST(ObstacleScene, ErrorsNameFileLineFieldAndReason) {
  auto expect = [](const std::string& yaml, int line, const std::string& field,
                   const std::string& reason) {
    try {
      to::loadObstacleSceneString(yaml, "bad.yaml");
      ADD_FAILURE() << "accepted:\n" << yaml;
    } catch (const tauguard::ConfigError& e) {
      EXPECT_EQ(e.file(), "bad.yaml");
      EXPECT_EQ(e.line(), line) << e.what();
      EXPECT_EQ(e.field(), field) << e.what();
      EXPECT_NE(e.reason().find(reason), std::string::npos) << e.what();
    }
  };
  expect("obstacles:\n  - {id: 1, shape: sphere, radius: 0.1}\n", 2, "obstacles[0]",
         "exactly one of");
  expect("obstacles:\n  - {id: 1, shape: cube, radius: 0.1, position: [0, 0, 0]}\n", 2,
         "obstacles[0].shape", "");
  expect(
      "obstacles:\n  - {id: 1, radius: 0.1, position: [0, 0, 0]}\n"
      "  - {id: 1, radius: 0.1, position: [0, 0, 1]}\n",
      3, "obstacles[1].id", "duplicate id 1");
  expect("obstacles:\n  - {id: 1, radius: 0.1, position: [0, 0, 0], colour: red}\n", 2,
         "obstacles[0].colour", "");
  expect("obstacles:\n  - id: 1\n    radius: 0.1\n    waypoints: {points: [[0, 0, 0]], speed: 1}\n",
         4, "obstacles[0].waypoints.points", "at least 2");
  expect("rate_hz: 0\nobstacles: []\n", 1, "rate_hz", "> 0");
  expect("obstacles:\n  - {id: 1, shape: box, half_extents: [0.1, 0, 0.1], position: [0, 0, 0]}\n",
         2, "obstacles[0].half_extents", "> 0");
}

TEST(ObstacleProcess, AnswersHelpAndRefusesABadSceneNamingIt) {
  int rc = -1;
  const std::string help = run("--help", rc);
  EXPECT_EQ(rc, 0) << help;
  EXPECT_NE(help.find("--scene FILE"), std::string::npos) << help;
  const std::string none = run("", rc);
  EXPECT_EQ(rc, 2) << none;
  EXPECT_NE(none.find("--scene FILE is required"), std::string::npos) << none;
  // The stall-recovery options (docs/obstacles.md): each bad value named, exit 2.
  for (const auto& [args, why] : std::vector<std::pair<std::string, std::string>>{
           {"--wait-readers x", "--wait-readers"},
           {"--wait-readers 0", "--wait-readers must be in [1, 1000]"},
           {"--wait-readers 1.5", "--wait-readers must be a whole number"},
           {"--stall-bound 0", "--stall-bound must be in (0, 3600] s"},
           {"--ready-file r.txt", "--ready-file needs --wait-readers"}}) {
    const std::string text = run("--scene " + kScene + " " + args, rc);
    EXPECT_EQ(rc, 2) << args << ": " << text;
    EXPECT_NE(text.find(why), std::string::npos) << args << ": " << text;
  }
  EXPECT_NE(help.find("--wait-readers N"), std::string::npos) << help;
  const std::string path = ::testing::TempDir() + "bad_obstacles.yaml";
  {
    std::ofstream f(path);
    f << "obstacles:\n  - {id: 1, shape: sphere, radius: -0.1, position: [0, 0, 0]}\n";
  }
  const std::string bad = run("--scene " + path, rc);
  EXPECT_EQ(rc, 1) << bad;
  EXPECT_NE(bad.find(path), std::string::npos) << bad;
  EXPECT_NE(bad.find("obstacles[0].radius"), std::string::npos) << bad;
  std::remove(path.c_str());
}
