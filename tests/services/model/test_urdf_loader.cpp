// URDF -> Model: structure, limits, and errors that name the file, the element and the reason.
#include <gtest/gtest.h>
#include <gmock/gmock.h>

#include "services/model/urdf_loader.hpp"
#include "tests/support/robots.hpp"

namespace tauguard {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

std::string loadError(const std::string& xml) {
  try {
    model::loadUrdfString(xml, "test.urdf");
  } catch (const model::ModelError& e) {
    return e.what();
  }
  return "no error";
}

const char* kTwoLinks = R"(<robot name="r">
  <link name="base"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <link name="arm">INERTIAL</link>
  <joint name="j1" type="TYPE"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="2"/></joint>
</robot>)";

std::string twoLinks(const std::string& type, const std::string& inertial) {
  std::string s = kTwoLinks;
  s.replace(s.find("TYPE"), 4, type);
  s.replace(s.find("INERTIAL"), 8, inertial);
  return s;
}
const std::string kInertial = R"(<inertial><mass value="2"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>)";

TEST(UrdfLoader, Panda) {
  const model::Model m = model::loadUrdfFile(test::sharedRobot("panda/panda_collision.urdf"));
  EXPECT_EQ(m.nv, 9);
  EXPECT_EQ(m.joints[0].name, "panda_joint1");
  EXPECT_EQ(m.joints[8].mimic, "panda_finger_joint1");
  EXPECT_EQ(m.joints[7].type, model::JointType::Prismatic);
  EXPECT_NEAR(m.joints[0].lower, -2.8973, 1e-12);
  EXPECT_NEAR(m.joints[0].effort_limit, 87.0, 1e-12);
  EXPECT_EQ(m.root_link, "panda_link0");
  EXPECT_EQ(m.links.size(), 13u);
  EXPECT_EQ(m.links[m.linkIndex("panda_link8")].body, m.jointIndex("panda_joint7"));  // fixed link merged
}

TEST(UrdfLoader, DualArmTreeBranches) {
  const model::Model m = model::loadUrdfFile(test::sharedRobot("yumi/yumi.urdf"));
  EXPECT_EQ(m.nv, 18);
  const int r = m.jointIndex("yumi_joint_1_r"), l = m.jointIndex("yumi_joint_1_l");
  ASSERT_GE(r, 0);
  ASSERT_GE(l, 0);
  EXPECT_EQ(m.parent[r], -1);
  EXPECT_EQ(m.parent[l], -1);
  const int hand_r = m.links[m.linkIndex("gripper_r_base")].body, hand_l = m.links[m.linkIndex("gripper_l_base")].body;
  EXPECT_EQ(m.branchOff(hand_r, hand_l), -1);
  EXPECT_TRUE(m.isAncestor(r, hand_r));
  EXPECT_FALSE(m.isAncestor(l, hand_r));
  for (int k = 0; k < m.nv; ++k) EXPECT_LT(m.parent[k], k);
}

TEST(UrdfLoader, JointOrderIsDepthFirstInFileOrder) {
  // YuMi declares the right arm's joints before the left's; ABB order along a chain is 1,2,7,3,4,5,6.
  const model::Model m = model::loadUrdfFile(test::sharedRobot("yumi/yumi.urdf"));
  EXPECT_LT(m.jointIndex("yumi_joint_2_r"), m.jointIndex("yumi_joint_7_r"));
  EXPECT_LT(m.jointIndex("yumi_joint_7_r"), m.jointIndex("yumi_joint_3_r"));
}

TEST(UrdfLoader, TalosAcceptedWithWarningForTriangleInequality) {
  const model::Model m = model::loadUrdfFile(test::sharedRobot("talos/talos_reduced_box.urdf"));
  EXPECT_EQ(m.nv, 32);
  ASSERT_FALSE(m.warnings.empty());
  EXPECT_THAT(m.warnings.front(), HasSubstr("triangle inequality"));
}

TEST(UrdfLoader, ContinuousJointHasNoLimits) {
  const model::Model m = model::loadUrdfString(twoLinks("continuous", kInertial), "t.urdf");
  EXPECT_TRUE(m.joints[0].continuous);
  EXPECT_TRUE(std::isinf(m.joints[0].upper));
}

TEST(UrdfLoader, MissingFileNamesThePath) {
  EXPECT_THAT(
      [] {
        try {
          model::loadUrdfFile("/nonexistent/robot.urdf");
        } catch (const model::ModelError& e) {
          return std::string(e.what());
        }
        return std::string();
      }(),
      AllOf(HasSubstr("/nonexistent/robot.urdf"), HasSubstr("cannot open")));
}

TEST(UrdfLoader, MalformedXmlNamesLine) {
  EXPECT_THAT(loadError("<robot name=\"r\">\n<link name=\"a\">\n</robot>"), AllOf(HasSubstr("test.urdf:"), HasSubstr("malformed XML")));
}

TEST(UrdfLoader, UnsupportedJointTypeIsNamed) {
  const std::string err = loadError(twoLinks("floating", kInertial));
  EXPECT_THAT(err, AllOf(HasSubstr("test.urdf"), HasSubstr("<joint name=\"j1\">"), HasSubstr("floating"), HasSubstr("not supported")));
}

TEST(UrdfLoader, MovingAMasslessLinkIsAnError) {
  const std::string err = loadError(twoLinks("revolute", ""));
  EXPECT_THAT(err, AllOf(HasSubstr("test.urdf"), HasSubstr("j1"), HasSubstr("arm"), HasSubstr("no mass")));
}

TEST(UrdfLoader, NegativeMassIsAnError) {
  const std::string err = loadError(twoLinks(
      "revolute", R"(<inertial><mass value="-2"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>)"));
  EXPECT_THAT(err, AllOf(HasSubstr("<link name=\"arm\">"), HasSubstr("mass")));
}

TEST(UrdfLoader, IndefiniteInertiaIsAnError) {
  const std::string err = loadError(twoLinks(
      "revolute", R"(<inertial><mass value="2"/><inertia ixx="-0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>)"));
  EXPECT_THAT(err, AllOf(HasSubstr("<link name=\"arm\">"), HasSubstr("positive semi-definite")));
}

TEST(UrdfLoader, UrdfdomErrorsAreReported) {
  // A revolute joint without <limit> is invalid URDF; urdfdom's reason is carried over.
  std::string xml = twoLinks("revolute", kInertial);
  xml.erase(xml.find("<limit"), xml.find("</joint>") - xml.find("<limit"));
  EXPECT_THAT(loadError(xml), AllOf(HasSubstr("test.urdf"), HasSubstr("j1")));
}

TEST(UrdfLoader, ZeroAxisIsAnError) {
  std::string xml = twoLinks("revolute", kInertial);
  xml.replace(xml.find("0 0 1"), 5, "0 0 0");
  EXPECT_THAT(loadError(xml), AllOf(HasSubstr("<joint name=\"j1\">"), HasSubstr("axis")));
}

}  // namespace
}  // namespace tauguard
