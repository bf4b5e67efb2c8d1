// The collision model's identity (services/collision/collision_identity.hpp): equal models are
// equal, any change to what is computed or reported is another model.
#include <gtest/gtest.h>

#include "services/collision/collision_identity.hpp"

namespace tauguard::collision {
namespace {

RobotSetup justin() {
  return loadRobot("justin19");
}

TEST(CollisionIdentity, TheSameModelGivesTheSameIdAndItsReportingFigures) {
  const RobotSetup a = justin(), b = justin();
  EXPECT_EQ(collisionModelId(a.collision), collisionModelId(b.collision));
  const node::CollisionIdentity c = collisionIdentity(a);
  EXPECT_EQ(c.robot.name, "justin19");
  EXPECT_EQ(c.robot.id, node::robotIdentity(a.model).id);
  EXPECT_DOUBLE_EQ(c.reporting_distance, a.collision.options.reportingDistance());
  EXPECT_EQ(c.max_pairs, a.collision.options.max_pairs);
  EXPECT_NE(c.source.find("justin19.collision.yaml"), std::string::npos);
}

TEST(CollisionIdentity, EveryChangeToVolumesPairsOrReportingIsAnotherModel) {
  const RobotSetup base = justin();
  const std::uint64_t id = collisionModelId(base.collision);
  auto changed = [&](auto mutate) {
    CollisionModel cm = base.collision;
    mutate(cm);
    return collisionModelId(cm);
  };
  ASSERT_GE(base.collision.pairs.size(), 2u);
  EXPECT_NE(changed([](CollisionModel& cm) { cm.volumes[0].radius += 1e-9; }), id);
  EXPECT_NE(changed([](CollisionModel& cm) { cm.volumes[1].X_link_volume.p.x() += 1e-9; }), id);
  EXPECT_NE(changed([](CollisionModel& cm) { cm.volumes[0].core.v[0].y() += 1e-9; }), id);
  EXPECT_NE(changed([](CollisionModel& cm) { cm.volumes[0].link += 1; }), id);
  EXPECT_NE(changed([](CollisionModel& cm) { cm.volumes[0].name += "x"; }), id);
  EXPECT_NE(changed([](CollisionModel& cm) { cm.pairs.pop_back(); }), id);
  EXPECT_NE(changed([](CollisionModel& cm) { std::swap(cm.pairs[0], cm.pairs[1]); }), id);
  EXPECT_NE(changed([](CollisionModel& cm) { cm.options.margin += 0.01; }), id);
  EXPECT_NE(changed([](CollisionModel& cm) { cm.options.max_pairs -= 1; }), id);
  EXPECT_NE(changed([](CollisionModel& cm) { cm.options.d0 += 0.01; }), id);
  EXPECT_EQ(changed([](CollisionModel&) {}), id);
}

TEST(CollisionIdentity, AnotherRobotsModelIsAnotherModelOfAnotherRobot) {
  const RobotSetup a = justin(), h = loadRobot("justin_hands");
  EXPECT_NE(collisionModelId(a.collision), collisionModelId(h.collision));
  EXPECT_NE(collisionIdentity(a).robot.id, collisionIdentity(h).robot.id);
}

}  // namespace
}  // namespace tauguard::collision
