// The start-up comparisons (services/node/identity.hpp), without processes: every mismatch the
// processes refuse to run for, and what is not one.
#include <gtest/gtest.h>

#include "services/model/urdf_loader.hpp"
#include "services/node/identity.hpp"

namespace tauguard::node {
namespace {

const std::string kJustin = std::string(TAUGUARD_SOURCE_DIR) + "/config/robots/justin19.urdf";
const std::string kHands = std::string(TAUGUARD_SOURCE_DIR) + "/config/robots/justin_hands.urdf";

RobotIdentity justin() {
  return robotIdentity(model::loadUrdfFile(kJustin));
}

CollisionIdentity server(const RobotIdentity& robot, double reporting) {
  CollisionIdentity c;
  c.robot = robot;
  c.source = "justin19.collision.yaml";
  c.model_id = 7;
  c.reporting_distance = reporting;
  c.max_pairs = 35;
  return c;
}

TEST(Identity, TheSameRobotFileGivesTheSameIdentityAndItSurvivesTheMessageFields) {
  const RobotIdentity a = justin(), b = justin();
  EXPECT_EQ(a.id, b.id);
  EXPECT_EQ(a.name, "justin19");
  EXPECT_EQ(a.joints.size(), 19u);
  EXPECT_EQ(robotMismatch("a", a, "b", b), "");
  // Through the description messages: comma-joined names and the id.
  const RobotIdentity c = robotIdentity(a.name, joinNames(a.joints), joinNames(a.links), a.id);
  EXPECT_EQ(c.joints, a.joints);
  EXPECT_EQ(c.links, a.links);
  EXPECT_EQ(robotMismatch("a", a, "c", c), "");
  EXPECT_EQ(robotId(c.name, c.joints, c.links), a.id);
}

TEST(Identity, AnotherRobotIsAMismatchNamingBoth) {
  const RobotIdentity a = justin(), h = robotIdentity(model::loadUrdfFile(kHands));
  const std::string m = robotMismatch("the bridge's robot", h, "the collision model's robot", a);
  EXPECT_NE(m.find("the bridge's robot is 'justin_hands' (" + std::to_string(h.joints.size()) +
                   " joints"),
            std::string::npos)
      << m;
  EXPECT_NE(m.find("the collision model's robot is 'justin19' (19 joints"), std::string::npos) << m;
  EXPECT_NE(m.find("first difference at joint"), std::string::npos) << m;
}

TEST(Identity, EveryNameCountsJointOrderLinkOrderAndTheRobotName) {
  const RobotIdentity a = justin();
  RobotIdentity swapped = a;
  std::swap(swapped.joints[3], swapped.joints[4]);
  swapped.id = robotId(swapped.name, swapped.joints, swapped.links);
  EXPECT_NE(swapped.id, a.id);
  EXPECT_NE(
      robotMismatch("a", a, "b", swapped)
          .find("first difference at joint 3: '" + a.joints[3] + "' vs '" + a.joints[4] + "'"),
      std::string::npos)
      << robotMismatch("a", a, "b", swapped);
  RobotIdentity links = a;
  links.links.back() += "_renamed";
  links.id = robotId(links.name, links.joints, links.links);
  EXPECT_NE(robotMismatch("a", a, "b", links)
                .find("first difference at link " + std::to_string(a.links.size() - 1)),
            std::string::npos);
  RobotIdentity fewer = a;
  fewer.joints.pop_back();
  fewer.id = robotId(fewer.name, fewer.joints, fewer.links);
  EXPECT_NE(robotMismatch("a", a, "b", fewer).find("joint 18: '" + a.joints[18] + "' vs none"),
            std::string::npos);
  RobotIdentity renamed = a;
  renamed.name = "justin20";
  renamed.id = robotId(renamed.name, renamed.joints, renamed.links);
  EXPECT_NE(robotMismatch("a", a, "b", renamed).find("the robot names differ"), std::string::npos);
  RobotIdentity other_hash = a;
  other_hash.id ^= 1;  // the same names, another id: still a mismatch (never silently equal)
  EXPECT_NE(robotMismatch("a", a, "b", other_hash), "");
  // The separators count: "ab" + "c" is not "a" + "bc".
  EXPECT_NE(robotId("r", {"ab", "c"}, {}), robotId("r", {"a", "bc"}, {}));
  EXPECT_NE(robotId("r", {"a"}, {"b"}), robotId("r", {"a", "b"}, {}));
}

TEST(Identity, AReachBeyondTheReportingDistanceIsAMismatchNamingBothValues) {
  const RobotIdentity a = justin();
  const ControllerNeeds far{a, 0.20, 64};
  const std::string m = reachMismatch(far, server(a, 0.15));
  EXPECT_NE(m.find("acts up to 0.2000 m (max(d0, z2))"), std::string::npos) << m;
  EXPECT_NE(m.find("(justin19.collision.yaml) reports pairs only up to 0.1500 m"),
            std::string::npos)
      << m;
  EXPECT_EQ(reachMismatch({a, 0.15, 64}, server(a, 0.15)), "");  // exactly covered
  EXPECT_EQ(reachMismatch({a, 0.13, 64}, server(a, 0.15)), "");  // the margin beyond the reach
  EXPECT_NE(reachMismatch({a, 0.15 + 1e-9, 64}, server(a, 0.15)), "");
}

TEST(Identity, FewerControllerPairsThanTheServersIsNoMismatch) {
  // Handled continuously by the controller's truncation (controller_core.hpp), not refused.
  const RobotIdentity a = justin();
  const ControllerNeeds few{a, 0.13, 5};
  EXPECT_TRUE(systemMismatches(&a, nullptr, nullptr).empty());
  const CollisionIdentity s = server(a, 0.15);
  EXPECT_TRUE(systemMismatches(&a, &s, &few).empty());
}

TEST(Identity, SystemMismatchesComparesWhatIsKnown) {
  const RobotIdentity a = justin(), h = robotIdentity(model::loadUrdfFile(kHands));
  const CollisionIdentity s = server(a, 0.15);
  const ControllerNeeds ok{a, 0.13, 64}, far{a, 0.2, 64}, hands{h, 0.13, 64};
  EXPECT_TRUE(systemMismatches(nullptr, nullptr, nullptr).empty());
  EXPECT_TRUE(systemMismatches(&a, &s, &ok).empty());
  EXPECT_EQ(systemMismatches(&h, &s, nullptr).size(), 1u);      // bridge vs collision server
  EXPECT_EQ(systemMismatches(&h, nullptr, &ok).size(), 1u);     // bridge vs controller
  EXPECT_EQ(systemMismatches(nullptr, &s, &hands).size(), 1u);  // controller vs collision server
  EXPECT_EQ(systemMismatches(&a, &s, &far).size(), 1u);         // reach
  const auto all = systemMismatches(&a, &s, &hands);
  EXPECT_EQ(all.size(), 2u);  // the controller differs from both
}

}  // namespace
}  // namespace tauguard::node
