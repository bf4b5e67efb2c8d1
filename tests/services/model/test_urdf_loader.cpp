// URDF -> Model: structure, limits, and errors that name the file, the element and the reason.
#include <gtest/gtest.h>
#include <gmock/gmock.h>

#include <algorithm>
#include <fstream>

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
const std::string kInertial =
    R"(<inertial><mass value="2"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>)";

TEST(UrdfLoader, Panda) {
  TAUGUARD_SKIP_WITHOUT_SHARED(::tauguard::test::sharedRobot("panda/panda_collision.urdf"));
  const model::Model m = model::loadUrdfFile(test::sharedRobot("panda/panda_collision.urdf"));
  EXPECT_EQ(m.nv, 9);
  EXPECT_EQ(m.joints[0].name, "panda_joint1");
  EXPECT_EQ(m.joints[8].mimic, "panda_finger_joint1");
  EXPECT_EQ(m.joints[7].type, model::JointType::Prismatic);
  EXPECT_NEAR(m.joints[0].lower, -2.8973, 1e-12);
  EXPECT_NEAR(m.joints[0].effort_limit, 87.0, 1e-12);
  EXPECT_EQ(m.root_link, "panda_link0");
  EXPECT_EQ(m.links.size(), 13u);
  EXPECT_EQ(m.links[m.linkIndex("panda_link8")].body,
            m.jointIndex("panda_joint7"));  // fixed link merged
}

TEST(UrdfLoader, DualArmTreeBranches) {
  TAUGUARD_SKIP_WITHOUT_SHARED(::tauguard::test::sharedRobot("yumi/yumi.urdf"));
  const model::Model m = model::loadUrdfFile(test::sharedRobot("yumi/yumi.urdf"));
  EXPECT_EQ(m.nv, 18);
  const int r = m.jointIndex("yumi_joint_1_r"), l = m.jointIndex("yumi_joint_1_l");
  ASSERT_GE(r, 0);
  ASSERT_GE(l, 0);
  EXPECT_EQ(m.parent[r], -1);
  EXPECT_EQ(m.parent[l], -1);
  const int hand_r = m.links[m.linkIndex("gripper_r_base")].body,
            hand_l = m.links[m.linkIndex("gripper_l_base")].body;
  EXPECT_EQ(m.branchOff(hand_r, hand_l), -1);
  EXPECT_TRUE(m.isAncestor(r, hand_r));
  EXPECT_FALSE(m.isAncestor(l, hand_r));
  for (int k = 0; k < m.nv; ++k) EXPECT_LT(m.parent[k], k);
}

TEST(UrdfLoader, JointOrderIsDepthFirstInFileOrder) {
  TAUGUARD_SKIP_WITHOUT_SHARED(::tauguard::test::sharedRobot("yumi/yumi.urdf"));
  // YuMi declares the right arm's joints before the left's; ABB order along a chain is
  // 1,2,7,3,4,5,6.
  const model::Model m = model::loadUrdfFile(test::sharedRobot("yumi/yumi.urdf"));
  EXPECT_LT(m.jointIndex("yumi_joint_2_r"), m.jointIndex("yumi_joint_7_r"));
  EXPECT_LT(m.jointIndex("yumi_joint_7_r"), m.jointIndex("yumi_joint_3_r"));
}

TEST(UrdfLoader, TalosAcceptedWithWarningForTriangleInequality) {
  TAUGUARD_SKIP_WITHOUT_SHARED(::tauguard::test::sharedRobot("talos/talos_reduced_box.urdf"));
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
  EXPECT_THAT(loadError("<robot name=\"r\">\n<link name=\"a\">\n</robot>"),
              AllOf(HasSubstr("test.urdf:"), HasSubstr("malformed XML")));
}

TEST(UrdfLoader, UnsupportedJointTypeIsNamed) {
  const std::string err = loadError(twoLinks("floating", kInertial));
  EXPECT_THAT(err, AllOf(HasSubstr("test.urdf"), HasSubstr("<joint name=\"j1\">"),
                         HasSubstr("floating"), HasSubstr("not supported")));
}

TEST(UrdfLoader, MovingAMasslessLinkIsAnError) {
  const std::string err = loadError(twoLinks("revolute", ""));
  EXPECT_THAT(
      err, AllOf(HasSubstr("test.urdf"), HasSubstr("j1"), HasSubstr("arm"), HasSubstr("no mass")));
}

TEST(UrdfLoader, NegativeMassIsAnError) {
  const std::string err = loadError(twoLinks(
      "revolute",
      R"(<inertial><mass value="-2"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>)"));
  EXPECT_THAT(err, AllOf(HasSubstr("<link name=\"arm\">"), HasSubstr("mass")));
}

TEST(UrdfLoader, IndefiniteInertiaIsAnError) {
  const std::string err = loadError(twoLinks(
      "revolute",
      R"(<inertial><mass value="2"/><inertia ixx="-0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>)"));
  EXPECT_THAT(err, AllOf(HasSubstr("<link name=\"arm\">"), HasSubstr("positive semi-definite")));
}

TEST(UrdfLoader, UrdfdomErrorsAreReported) {
  // A revolute joint without <limit> is invalid URDF; urdfdom's reason is carried over, with
  // the line of the joint it names (line 4 of kTwoLinks).
  std::string xml = twoLinks("revolute", kInertial);
  xml.erase(xml.find("<limit"), xml.find("</joint>") - xml.find("<limit"));
  EXPECT_THAT(loadError(xml), AllOf(HasSubstr("test.urdf:4: <joint name=\"j1\">"),
                                    HasSubstr("urdfdom"), HasSubstr("does not specify limits")));
}

TEST(UrdfLoader, ZeroAxisIsAnError) {
  std::string xml = twoLinks("revolute", kInertial);
  xml.replace(xml.find("0 0 1"), 5, "0 0 0");
  EXPECT_THAT(loadError(xml), AllOf(HasSubstr("<joint name=\"j1\">"), HasSubstr("axis")));
}

// ---------------------------------------------------------------------------------------------
// No number silently dropped (issue 11 section 3): every bad number of <inertial>, <origin>,
// <axis>, <limit>, <dynamics>, <mimic> and collision geometry is an error naming the file,
// the line, the element, the attribute and the reason. Each case writes the bad URDF to a
// file and loads it as `inspect model` does.

/// A valid robot with every element that is read strictly, one element per line.
const char* kStrict = R"(<robot name="strict">
  <link name="base">
    <inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
  </link>
  <link name="arm">
    <inertial>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <mass value="8"/>
      <inertia ixx="0.0438" ixy="0" ixz="0" iyy="0.0438" iyz="0" izz="0.01"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><box size="0.1 0.1 0.2"/></geometry>
    </collision>
    <collision><geometry><sphere radius="0.05"/></geometry></collision>
    <collision><geometry><cylinder radius="0.05" length="0.2"/></geometry></collision>
    <collision><geometry><mesh filename="arm.stl" scale="0.001 0.001 0.001"/></geometry></collision>
  </link>
  <link name="tip">
    <inertial><mass value="0.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <joint name="j1" type="revolute">
    <origin xyz="0 0 0.5" rpy="0 0 0"/>
    <parent link="base"/>
    <child link="arm"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="2"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="j2" type="revolute">
    <origin xyz="0 0 0.3" rpy="0 0 0"/>
    <parent link="arm"/>
    <child link="tip"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="5" velocity="2"/>
    <mimic joint="j1" multiplier="1" offset="0"/>
  </joint>
</robot>
)";

/// Writes \p xml to a file of its own and loads it; returns the ModelError's text.
std::string loadFileError(const std::string& xml, const std::string& file) {
  std::ofstream(file) << xml;
  try {
    model::loadUrdfFile(file);
  } catch (const model::ModelError& e) {
    return e.what();
  }
  return "no error";
}

int lineOf(const std::string& text, std::size_t pos) {
  return 1 + static_cast<int>(
                 std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(pos), '\n'));
}

TEST(UrdfStrictNumbers, TheTemplateLoadsWithEveryNumber) {
  const std::string file = ::testing::TempDir() + "tauguard_strict_ok.urdf";
  std::ofstream(file) << kStrict;
  const model::Model m = model::loadUrdfFile(file);
  ASSERT_EQ(m.nv, 2);
  EXPECT_DOUBLE_EQ(m.totalMass(), 9.5);  // none of the 8 kg is lost
  EXPECT_DOUBLE_EQ(m.inertia[0].mass, 8.0);
  EXPECT_DOUBLE_EQ(m.inertia[0].I_com(0, 0), 0.0438);
  EXPECT_DOUBLE_EQ(m.inertia[0].com.z(), 0.1);
  EXPECT_DOUBLE_EQ(m.X_parent_joint[0].p.z(), 0.5);
  EXPECT_DOUBLE_EQ(m.joints[0].damping, 0.1);
  EXPECT_DOUBLE_EQ(m.joints[0].effort_limit, 10.0);
  EXPECT_EQ(m.joints[1].mimic, "j1");
  EXPECT_EQ(m.axis[1], model::Vector3::UnitY());
}

TEST(UrdfStrictNumbers, ExponentsAndALeadingPlusAreNumbers) {
  std::string xml = kStrict;
  xml.replace(xml.find("<mass value=\"8\"/>"), 17, "<mass value=\"+8e0\"/>");
  const std::string file = ::testing::TempDir() + "tauguard_strict_plus.urdf";
  std::ofstream(file) << xml;
  EXPECT_DOUBLE_EQ(model::loadUrdfFile(file).totalMass(), 9.5);
}

struct BadNumber {
  std::string name;      ///< test name
  std::string from, to;  ///< replaced text of kStrict (first occurrence)
  std::string element;   ///< expected in the message: the element path
  std::string detail;    ///< expected in the message: the attribute
  std::string reason;    ///< expected in the message: why
  std::string at = "";   ///< text whose line the message names; empty: the replaced text's
};
void PrintTo(const BadNumber& b, std::ostream* os) {
  *os << b.name;
}

class UrdfBadNumber : public ::testing::TestWithParam<BadNumber> {};

TEST_P(UrdfBadNumber, IsAnErrorNamingFileLineElementAttributeAndReason) {
  const BadNumber& b = GetParam();
  std::string xml = kStrict;
  const std::size_t pos = xml.find(b.from);
  ASSERT_NE(pos, std::string::npos) << b.from;
  xml.replace(pos, b.from.size(), b.to);
  const std::string file = ::testing::TempDir() + "tauguard_bad_" + b.name + ".urdf";
  const std::string err = loadFileError(xml, file);
  const std::size_t at = b.at.empty() ? pos : xml.find(b.at);
  ASSERT_NE(at, std::string::npos) << b.at;
  EXPECT_THAT(err, AllOf(HasSubstr(file + ":" + std::to_string(lineOf(xml, at)) + ": "),
                         HasSubstr(b.element), HasSubstr(b.detail), HasSubstr(b.reason)));
}

const std::string kArmInertial = "<link name=\"arm\"><inertial>";
const std::string kJ1 = "<joint name=\"j1\">";

INSTANTIATE_TEST_SUITE_P(
    Cases, UrdfBadNumber,
    ::testing::Values(
        // <inertial>: the issue's cases, each of which urdfdom dropped without a word.
        BadNumber{"NanMass", "<mass value=\"8\"/>", "<mass value=\"nan\"/>",
                  kArmInertial + "<mass>", "attribute 'value'=\"nan\"", "must be a finite number"},
        BadNumber{"MassWithUnit", "<mass value=\"8\"/>", "<mass value=\"8kg\"/>",
                  kArmInertial + "<mass>", "attribute 'value'",
                  "'8kg' is not a number (a number followed by 'kg')"},
        BadNumber{"DecimalComma", "ixx=\"0.0438\"", "ixx=\"0,0438\"", kArmInertial + "<inertia>",
                  "attribute 'ixx'=\"0,0438\"", "the decimal separator is '.'"},
        BadNumber{"MisspelledMass", "<mass value=\"8\"/>", "<mas value=\"8\"/>", kArmInertial,
                  "unknown element <mas>", "<inertial> holds <origin>, <mass> and <inertia>"},
        BadNumber{"NanInertialRpy", "<origin xyz=\"0 0 0.1\" rpy=\"0 0 0\"/>\n      <mass",
                  "<origin xyz=\"0 0 0.1\" rpy=\"0 nan 0\"/>\n      <mass",
                  kArmInertial + "<origin>", "attribute 'rpy'",
                  "must be a finite number, got 'nan'"},
        BadNumber{"MissingMass", "<mass value=\"8\"/>", "", kArmInertial, "missing <mass",
                  "value=", "<inertial>\n      <origin"},
        BadNumber{"SecondMass", "<mass value=\"8\"/>", "<mass value=\"8\"/><mass value=\"2\"/>",
                  kArmInertial, "a second <mass>", "the first is on line"},
        BadNumber{"MissingIxx", "ixx=\"0.0438\" ", "", kArmInertial + "<inertia>",
                  "attribute 'ixx'", "missing"},
        BadNumber{"MisspelledInertiaAttribute", "iyz=\"0\" izz=\"0.01\"", "iyx=\"0\" izz=\"0.01\"",
                  kArmInertial + "<inertia>", "unknown attribute 'iyx'",
                  "ixx, ixy, ixz, iyy, iyz, izz"},
        BadNumber{"NegativeMass", "<mass value=\"8\"/>", "<mass value=\"-8\"/>",
                  kArmInertial + "<mass>", "attribute 'value'", "mass must be >= 0"},
        BadNumber{"TwoNumberCom", "<origin xyz=\"0 0 0.1\" rpy=\"0 0 0\"/>\n      <mass",
                  "<origin xyz=\"0 0.1\"/>\n      <mass", kArmInertial + "<origin>",
                  "attribute 'xyz'", "expected 3 numbers separated by spaces, got 2 values"},
        // <joint><origin>: urdfdom's "NaN origin" no longer gets that far.
        BadNumber{"NanJointOrigin", "<origin xyz=\"0 0 0.5\"", "<origin xyz=\"0 NaN 0.5\"",
                  kJ1 + "<origin>", "attribute 'xyz'", "must be a finite number, got 'NaN'"},
        BadNumber{"InfJointRpy", "<origin xyz=\"0 0 0.5\" rpy=\"0 0 0\"",
                  "<origin xyz=\"0 0 0.5\" rpy=\"0 0 inf\"", kJ1 + "<origin>", "attribute 'rpy'",
                  "must be a finite number, got 'inf'"},
        BadNumber{"MisspelledOriginAttribute", "<origin xyz=\"0 0 0.5\"", "<origin xzy=\"0 0 0.5\"",
                  kJ1 + "<origin>", "unknown attribute 'xzy'", "origin takes xyz, rpy"},
        BadNumber{"SecondJointOrigin", "<origin xyz=\"0 0 0.5\" rpy=\"0 0 0\"/>",
                  "<origin xyz=\"0 0 0.5\" rpy=\"0 0 0\"/><origin xyz=\"1 0 0\"/>", kJ1,
                  "a second <origin>", "would be lost"},
        // <axis>
        BadNumber{"FourNumberAxis", "<axis xyz=\"0 0 1\"/>", "<axis xyz=\"0 0 1 0\"/>",
                  kJ1 + "<axis>", "attribute 'xyz'",
                  "expected 3 numbers separated by spaces, got 4 values"},
        BadNumber{"CommaAxis", "<axis xyz=\"0 0 1\"/>", "<axis xyz=\"0,0,1\"/>", kJ1 + "<axis>",
                  "attribute 'xyz'", "numbers are separated by spaces"},
        BadNumber{"ZeroAxis", "<axis xyz=\"0 0 1\"/>", "<axis xyz=\"0 0 0\"/>", kJ1 + "<axis>",
                  "attribute 'xyz'", "non-zero"},
        // <limit>
        BadNumber{"EffortWithUnit", "effort=\"10\"", "effort=\"10Nm\"", kJ1 + "<limit>",
                  "attribute 'effort'", "'10Nm' is not a number"},
        BadNumber{"MissingVelocity", " velocity=\"2\"/>\n    <dynamics", "/>\n    <dynamics",
                  kJ1 + "<limit>", "attribute 'velocity'", "missing"},
        BadNumber{"NanLower", "lower=\"-1\" upper=\"1\" effort=\"10\"",
                  "lower=\"-nan\" upper=\"1\" effort=\"10\"", kJ1 + "<limit>", "attribute 'lower'",
                  "'-nan'"},
        BadNumber{"NegativeVelocity", "velocity=\"2\"/>\n    <dynamics",
                  "velocity=\"-2\"/>\n    <dynamics", kJ1 + "<limit>", "attribute 'velocity'",
                  ">= 0"},
        BadNumber{"HugeUpper", "upper=\"1\" effort=\"10\"", "upper=\"1e999\" effort=\"10\"",
                  kJ1 + "<limit>", "attribute 'upper'", "out of the range of a double"},
        // <dynamics>, <mimic>
        BadNumber{"DampingTwoDots", "damping=\"0.1\"", "damping=\"0.1.2\"", kJ1 + "<dynamics>",
                  "attribute 'damping'", "'0.1.2' is not a number"},
        BadNumber{"MimicMultiplierWord", "multiplier=\"1\"", "multiplier=\"two\"",
                  "<joint name=\"j2\"><mimic>", "attribute 'multiplier'", "'two' is not a number"},
        BadNumber{"MimicWithoutJoint", "<mimic joint=\"j1\"", "<mimic",
                  "<joint name=\"j2\"><mimic>", "attribute 'joint'", "missing"},
        // Collision geometry and its origin.
        BadNumber{"TwoNumberBox", "<box size=\"0.1 0.1 0.2\"/>", "<box size=\"0.1 0.2\"/>",
                  "<link name=\"arm\"><collision> #0<geometry><box>", "attribute 'size'",
                  "expected 3 numbers"},
        BadNumber{"ZeroBoxSide", "<box size=\"0.1 0.1 0.2\"/>", "<box size=\"0.1 0 0.2\"/>",
                  "<collision> #0<geometry><box>", "attribute 'size'", "every side must be > 0"},
        BadNumber{"NanCollisionRpy", "<origin xyz=\"0 0 0.1\" rpy=\"0 0 0\"/>\n      <geometry>",
                  "<origin xyz=\"0 0 0.1\" rpy=\"0 nan 0\"/>\n      <geometry>",
                  "<link name=\"arm\"><collision> #0<origin>", "attribute 'rpy'", "finite"},
        BadNumber{"NegativeSphereRadius", "<sphere radius=\"0.05\"/>", "<sphere radius=\"-0.05\"/>",
                  "<collision> #1<geometry><sphere>", "attribute 'radius'", "must be > 0"},
        BadNumber{"CylinderWithoutLength", "<cylinder radius=\"0.05\" length=\"0.2\"/>",
                  "<cylinder radius=\"0.05\"/>", "<collision> #2<geometry><cylinder>",
                  "attribute 'length'", "missing"},
        BadNumber{"CylinderRadiusWithUnit", "<cylinder radius=\"0.05\"", "<cylinder radius=\"5cm\"",
                  "<collision> #2<geometry><cylinder>", "attribute 'radius'",
                  "'5cm' is not a number"},
        BadNumber{"CapsuleNanLength", "<cylinder radius=\"0.05\" length=\"0.2\"/>",
                  "<capsule radius=\"0.05\" length=\"nan\"/>", "<collision> #2<geometry><capsule>",
                  "attribute 'length'", "finite"},
        BadNumber{"CapsuleWithoutRadius", "<cylinder radius=\"0.05\" length=\"0.2\"/>",
                  "<capsule length=\"0.2\"/>", "<collision> #2<geometry><capsule>",
                  "attribute 'radius'", "missing"},
        BadNumber{"MeshScaleComma", "scale=\"0.001 0.001 0.001\"", "scale=\"0,001 0,001 0,001\"",
                  "<collision> #3<geometry><mesh>", "attribute 'scale'", "decimal separator"},
        BadNumber{"MeshScaleZero", "scale=\"0.001 0.001 0.001\"", "scale=\"0.001 0 0.001\"",
                  "<collision> #3<geometry><mesh>", "attribute 'scale'", "flattens"}),
    [](const auto& param_info) { return param_info.param.name; });

TEST(UrdfStrictNumbers, UrdfdomMissingParentLinkNamesTheJointLine) {
  std::string xml = kStrict;
  const std::size_t pos = xml.find("<joint name=\"j2\"");
  xml.replace(xml.find("<parent link=\"arm\"/>"), 19, "<parent link=\"nope\"/>");
  const std::string file = ::testing::TempDir() + "tauguard_missing_parent.urdf";
  EXPECT_THAT(
      loadFileError(xml, file),
      AllOf(HasSubstr(file + ":" + std::to_string(lineOf(xml, pos)) + ": <joint name=\"j2\">"),
            HasSubstr("urdfdom"), HasSubstr("parent link [nope] of joint [j2] not found")));
}

TEST(UrdfStrictNumbers, UrdfdomDuplicateLinkNamesTheLinkLine) {
  std::string xml = kStrict;
  const std::size_t pos = xml.find("<link name=\"tip\">");
  xml.insert(pos, "<link name=\"tip\"/>\n  ");
  const std::string file = ::testing::TempDir() + "tauguard_duplicate_link.urdf";
  const std::string err = loadFileError(xml, file);
  EXPECT_THAT(err, AllOf(HasSubstr(file + ":"), HasSubstr("<link name=\"tip\">"),
                         HasSubstr("urdfdom"), HasSubstr("not unique")));
}

TEST(UrdfStrictNumbers, FixedJointMayHaveAZeroAxis) {
  // TALOS writes <axis xyz="0 0 0"/> on fixed joints: unused there, so accepted.
  std::string xml = kStrict;
  xml.replace(xml.find("<joint name=\"j2\" type=\"revolute\">"), 32,
              "<joint name=\"j2\" type=\"fixed\">   ");
  xml.replace(xml.find("<axis xyz=\"0 1 0\"/>"), 20, "<axis xyz=\"0 0 0\"/>");
  EXPECT_EQ(model::loadUrdfString(xml, "fixed.urdf").nv, 1);
}

}  // namespace
}  // namespace tauguard
