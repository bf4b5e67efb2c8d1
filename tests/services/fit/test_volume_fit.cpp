// Fitting swept-sphere volumes on generated meshes whose enclosing volumes are known in closed
// form, and the mesh input (STL / OBJ / COLLADA through assimp, package:// resolution).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>

#include <Eigen/Geometry>

#include "services/config/config_reader.hpp"
#include "services/fit/mesh.hpp"
#include "services/fit/robot_fit.hpp"
#include "services/fit/volume_fit.hpp"

namespace tauguard::fit {
namespace {
namespace fs = std::filesystem;
constexpr double kPi = 3.14159265358979323846;

fs::path tempDir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("tauguard_fit_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

/// Points on a capsule's surface (segment z in [-h, h], radius r), rotated and shifted.
std::vector<Vec3> capsuleSurface(double h, double r, const Eigen::Matrix3d& R, const Vec3& t) {
  std::vector<Vec3> pts;
  for (int i = 0; i < 24; ++i) {
    const double a = 2 * kPi * i / 24;
    for (int k = 0; k <= 6; ++k)
      pts.push_back(Vec3(r * std::cos(a), r * std::sin(a), -h + 2 * h * k / 6));
    for (int k = 1; k <= 6; ++k) {
      const double e = 0.5 * kPi * k / 6;
      pts.push_back(
          Vec3(r * std::cos(e) * std::cos(a), r * std::cos(e) * std::sin(a), h + r * std::sin(e)));
      pts.push_back(
          Vec3(r * std::cos(e) * std::cos(a), r * std::cos(e) * std::sin(a), -h - r * std::sin(e)));
    }
  }
  for (Vec3& p : pts) p = R * p + t;
  return pts;
}

std::vector<Vec3> boxCorners(const Vec3& size) {
  std::vector<Vec3> c;
  for (int k = 0; k < 8; ++k)
    c.push_back(0.5 * Vec3(k & 1 ? size.x() : -size.x(), k & 2 ? size.y() : -size.y(),
                           k & 4 ? size.z() : -size.z()));
  return c;
}

TEST(VolumeFit, CapsuleShapedPointsGiveTheCapsule) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Vec3(1, 2, 0.5).normalized()).toRotationMatrix();
  const std::vector<Vec3> pts = capsuleSurface(0.1, 0.04, R, Vec3(0.3, -0.1, 0.2));
  FitOptions o;
  o.max_volumes = 1;
  const LinkFit f = fitVolumes(pts, o);
  ASSERT_EQ(f.volumes.size(), 1u);
  EXPECT_EQ(f.volumes[0].shape, Shape::Capsule);
  EXPECT_GE(f.worst_margin, 0.0);
  // The true capsule (volume pi r^2 L + 4/3 pi r^3) encloses the points: the fit is no larger
  // than 2 % above it, its axis is the capsule's.
  const double truth = kPi * 0.04 * 0.04 * 0.2 + 4.0 / 3 * kPi * std::pow(0.04, 3);
  EXPECT_LE(f.volume, 1.02 * truth);
  EXPECT_GT(std::abs(f.volumes[0].u.dot(R.col(2))), 0.999);
}

TEST(VolumeFit, SphereShapedPointsGiveTheSphere) {
  std::mt19937 rng(3);
  std::normal_distribution<double> n;
  std::vector<Vec3> pts;
  for (int i = 0; i < 400; ++i)
    pts.push_back(Vec3(0.1, 0.2, 0.3) + 0.05 * Vec3(n(rng), n(rng), n(rng)).normalized());
  const LinkFit f = fitVolumes(pts, FitOptions{});
  ASSERT_EQ(f.volumes.size(), 1u);
  EXPECT_EQ(f.volumes[0].shape, Shape::Sphere);
  EXPECT_NEAR(f.volumes[0].radius, 0.05, 5e-4);
  EXPECT_GE(f.worst_margin, 0.0);
}

TEST(VolumeFit, FlatBoxGivesALozengeAndTheHullVolume) {
  const std::vector<Vec3> pts = boxCorners(Vec3(0.3, 0.2, 0.02));
  const LinkFit f = fitVolumes(pts, FitOptions{});
  EXPECT_NEAR(f.hull_volume, 0.3 * 0.2 * 0.02, 1e-12);
  ASSERT_EQ(f.volumes.size(), 1u);
  EXPECT_EQ(f.volumes[0].shape, Shape::Lozenge);
  EXPECT_GE(f.worst_margin, 0.0);
  // The rectangle 0.3 x 0.2 swept by r = 0.01 encloses the box: the fit is not larger.
  FittedVolume ref;
  ref.shape = Shape::Lozenge;
  ref.hu = 0.15, ref.hv = 0.1, ref.radius = 0.01;
  EXPECT_LE(f.volume, ref.volume() * (1 + 1e-6));
}

TEST(VolumeFit, EnclosesEveryPointOfRandomClouds) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<Vec3> pts;
    const Vec3 scale(0.02 + 0.2 * std::abs(u(rng)), 0.02 + 0.1 * std::abs(u(rng)),
                     0.02 + 0.05 * std::abs(u(rng)));
    for (int i = 0; i < 200; ++i) pts.push_back(Vec3(u(rng), u(rng), u(rng)).cwiseProduct(scale));
    FitOptions o;
    o.max_volumes = 1 + trial % 3;
    o.inflation = trial % 2 ? 0.005 : 0.0;
    const LinkFit f = fitVolumes(pts, o);
    // Checked here independently of the fit's own figure: every point inside some volume.
    for (const Vec3& p : pts) {
      double best = -1;
      for (const FittedVolume& v : f.volumes) best = std::max(best, v.radius - v.coreDistance(p));
      EXPECT_GE(best, o.inflation - 1e-12) << "trial " << trial;
    }
    EXPECT_LE(static_cast<int>(f.volumes.size()), o.max_volumes);
    // What encloses the hull is at least the hull (the union's grid estimate within 0.2 %).
    EXPECT_GE(f.volume, f.hull_volume * (1 - 2e-3)) << "trial " << trial;
    EXPECT_LE(f.volume, f.volume_sum * (1 + 2e-3)) << "trial " << trial;
  }
}

/// A capsule (segment along u), a lozenge (rectangle in u, v) or a sphere, placed and turned.
FittedVolume volumeOf(Shape shape, double hu, double hv, double r, const Vec3& at,
                      const Eigen::Matrix3d& R) {
  FittedVolume v;
  v.shape = shape;
  v.center = at;
  v.u = R.col(0), v.v = R.col(1);
  v.hu = hu, v.hv = hv, v.radius = r;
  return v;
}

TEST(VolumeFit, UnionVolumeOfOneVolumeIsSteinersFormula) {
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.9, Vec3(0.3, -1, 2).normalized()).toRotationMatrix();
  for (const FittedVolume& v :
       {volumeOf(Shape::Sphere, 0, 0, 0.05, Vec3(0.1, 0, 0), R),
        volumeOf(Shape::Capsule, 0.08, 0, 0.03, Vec3(0, 0.2, -0.1), R),
        volumeOf(Shape::Lozenge, 0.06, 0.02, 0.01, Vec3(-0.3, 0.1, 0.2), R)}) {
    const double truth = v.volume();
    EXPECT_NEAR(unionVolume({v}, 64), truth, 5e-3 * truth) << shapeName(v.shape);
    EXPECT_NEAR(unionVolume({v}), truth, 1e-3 * truth) << shapeName(v.shape);
  }
}

TEST(VolumeFit, UnionVolumeCountsOverlapsOnce) {
  // Two spheres of radius r whose centres are d apart overlap in a lens of volume
  // pi (4r + d) (2r - d)^2 / 12.
  const double r = 0.05;
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  const double sphere = 4.0 / 3 * kPi * r * r * r;
  for (double d : {0.0, 0.02, 0.05, 0.09}) {
    const double lens = kPi * (4 * r + d) * std::pow(2 * r - d, 2) / 12;
    const double u = unionVolume({volumeOf(Shape::Sphere, 0, 0, r, Vec3::Zero(), I),
                                  volumeOf(Shape::Sphere, 0, 0, r, Vec3(d, 0, 0), I)});
    EXPECT_NEAR(u, 2 * sphere - lens, 2e-3 * sphere) << "d = " << d;
  }
  // Apart, the union is the sum.
  const FittedVolume a = volumeOf(Shape::Capsule, 0.1, 0, 0.02, Vec3::Zero(), I);
  const FittedVolume b = volumeOf(Shape::Lozenge, 0.03, 0.04, 0.01, Vec3(0, 0.12, 0), I);
  EXPECT_NEAR(unionVolume({a, b}), a.volume() + b.volume(), 5e-3 * (a.volume() + b.volume()));
  EXPECT_EQ(unionVolume({}), 0.0);
}

/// The 12 outward triangles of boxCorners' box (corner index bits: x, y, z).
const int kBoxFaces[12][3] = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                              {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};

TEST(VolumeFit, SplittingAnLShapeSavesVolumeAndStillEncloses) {
  // Two long thin boxes at a right angle (a closed surface each): one volume around the L is
  // far larger than one per arm, and the cut must follow the mesh, not its convex hull.
  std::vector<Vec3> pts;
  std::vector<Eigen::Vector3i> tris;
  for (const auto& [size, at] : {std::pair{Vec3(0.4, 0.04, 0.04), Vec3(0.2, 0, 0)},
                                 std::pair{Vec3(0.04, 0.4, 0.04), Vec3(0, 0.2, 0)}}) {
    const int base = static_cast<int>(pts.size());
    for (const Vec3& c : boxCorners(size)) pts.push_back(c + at);
    for (const auto& f : kBoxFaces) tris.emplace_back(base + f[0], base + f[1], base + f[2]);
  }
  FitOptions one, two;
  one.max_volumes = 1;
  two.max_volumes = 2;
  const LinkFit f1 = fitVolumes(pts, tris, one), f2 = fitVolumes(pts, tris, two);
  EXPECT_EQ(f2.volumes.size(), 2u);
  EXPECT_LT(f2.volume, 0.5 * f1.volume);
  // Both parts enclose the cut's edge: their volumes overlap there, and the fit counts that once.
  EXPECT_LT(f2.volume, f2.volume_sum);
  EXPECT_GE(f2.worst_margin, 0.0);
  // Every point of the two boxes' solids (a grid through them) is inside a volume.
  std::vector<Vec3> solid;
  for (int i = 0; i <= 20; ++i)
    for (int k = 0; k <= 4; ++k)
      for (int l = 0; l <= 4; ++l) {
        solid.push_back(Vec3(0.4 * i / 20, -0.02 + 0.01 * k, -0.02 + 0.01 * l));
        solid.push_back(Vec3(-0.02 + 0.01 * k, 0.4 * i / 20, -0.02 + 0.01 * l));
      }
  EXPECT_GE(worstMargin(f2.volumes, solid), -1e-12);
}

TEST(VolumeFit, RejectsBadOptions) {
  FitOptions o;
  o.inflation = -1;
  EXPECT_THROW(fitVolumes({Vec3::Zero()}, o), std::invalid_argument);
  EXPECT_THROW(fitVolumes({}, FitOptions{}), std::invalid_argument);
}

// ---- mesh files

void writeObjBox(const fs::path& p, const Vec3& size, const Vec3& at) {
  std::ofstream f(p);
  for (const Vec3& c : boxCorners(size))
    f << "v " << c.x() + at.x() << " " << c.y() + at.y() << " " << c.z() + at.z() << "\n";
  // corners: bit0 x, bit1 y, bit2 z (1-based indices)
  const int faces[12][3] = {{1, 3, 4}, {1, 4, 2}, {5, 6, 8}, {5, 8, 7}, {1, 2, 6}, {1, 6, 5},
                            {3, 7, 8}, {3, 8, 4}, {1, 5, 7}, {1, 7, 3}, {2, 4, 8}, {2, 8, 6}};
  for (const auto& t : faces) f << "f " << t[0] << " " << t[1] << " " << t[2] << "\n";
}

void writeAsciiStl(const fs::path& p, const std::vector<Vec3>& tri) {
  std::ofstream f(p);
  f << "solid t\n";
  for (std::size_t i = 0; i + 2 < tri.size(); i += 3) {
    f << "facet normal 0 0 1\nouter loop\n";
    for (int k = 0; k < 3; ++k)
      f << "vertex " << tri[i + k].x() << " " << tri[i + k].y() << " " << tri[i + k].z() << "\n";
    f << "endloop\nendfacet\n";
  }
  f << "endsolid t\n";
}

/// A COLLADA triangle in centimetres (<unit meter="0.01">): assimp must apply the unit.
void writeDae(const fs::path& p) {
  std::ofstream f(p);
  f << R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="centimeter" meter="0.01"/><up_axis>Z_UP</up_axis></asset>
  <library_geometries><geometry id="g"><mesh>
    <source id="p"><float_array id="pa" count="12">0 0 0 10 0 0 0 20 0 0 0 30</float_array>
      <technique_common><accessor source="#pa" count="4" stride="3">
        <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
      </accessor></technique_common></source>
    <vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
    <triangles count="4"><input semantic="VERTEX" source="#v" offset="0"/><p>0 2 1 0 1 3 0 3 2 1 2 3</p></triangles>
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="s"><node id="n">
    <instance_geometry url="#g"/></node></visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>
)";
}

TEST(MeshInput, ReadsObjStlAndColladaWithItsUnit) {
  const fs::path d = tempDir("meshes");
  writeObjBox(d / "box.obj", Vec3(0.1, 0.2, 0.3), Vec3(1, 0, 0));
  TriangleMesh obj = loadMesh((d / "box.obj").string());
  EXPECT_EQ(obj.triangles.size(), 12u);
  EXPECT_NEAR(convexHull(obj.vertices).volume, 0.006, 1e-8);  // assimp reads floats
  writeAsciiStl(d / "t.stl", {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 0),
                              Vec3(0, 0, 1), Vec3(1, 0, 0)});
  EXPECT_EQ(loadMesh((d / "t.stl").string()).triangles.size(), 2u);
  writeDae(d / "t.dae");
  const TriangleMesh dae = loadMesh((d / "t.dae").string());
  double maxz = 0;
  for (const Vec3& v : dae.vertices) maxz = std::max(maxz, v.z());
  EXPECT_NEAR(maxz, 0.30, 1e-6);  // 30 cm, up axis ignored (ROS convention)
  EXPECT_NEAR(convexHull(dae.vertices).volume, 0.1 * 0.2 * 0.3 / 6, 1e-8);
  EXPECT_THROW(loadMesh((d / "absent.stl").string()), std::runtime_error);
}

TEST(MeshInput, ResolvesPackageUrisThroughThePathAndTheEnvironment) {
  const fs::path d = tempDir("pkg");
  fs::create_directories(d / "share" / "my_robot" / "meshes");
  writeObjBox(d / "share" / "my_robot" / "meshes" / "a.obj", Vec3(0.1, 0.1, 0.1), Vec3::Zero());
  const std::string uri = "package://my_robot/meshes/a.obj";
  ::unsetenv("ROS_PACKAGE_PATH");
  EXPECT_THROW(resolveMeshUri(uri, "/", {}), std::runtime_error);
  EXPECT_EQ(resolveMeshUri(uri, "/", {(d / "share").string()}),
            (d / "share/my_robot/meshes/a.obj").string());
  ::setenv("ROS_PACKAGE_PATH", ("/nonexistent:" + (d / "share" / "my_robot").string()).c_str(), 1);
  EXPECT_EQ(resolveMeshUri(uri, "/", {}), (d / "share/my_robot/meshes/a.obj").string());
  ::unsetenv("ROS_PACKAGE_PATH");
  EXPECT_EQ(resolveMeshUri("meshes/a.obj", (d / "share/my_robot").string(), {}),
            (d / "share/my_robot/meshes/a.obj").string());
}

TEST(RobotFit, UrdfWithMeshesAndPrimitivesIsEnclosed) {
  const fs::path d = tempDir("urdf");
  fs::create_directories(d / "pkgs" / "toy" / "meshes");
  writeObjBox(d / "pkgs" / "toy" / "meshes" / "arm.obj", Vec3(0.05, 0.05, 0.3), Vec3(0, 0, 0.15));
  writeDae(d / "pkgs" / "toy" / "meshes" / "tip.dae");
  std::ofstream(d / "toy.urdf") << R"(<robot name="toy">
  <link name="base"><collision><geometry><box size="0.2 0.2 0.1"/></geometry></collision>
    <collision><origin xyz="0 0 0.1"/><geometry><cylinder radius="0.05" length="0.1"/></geometry></collision></link>
  <link name="arm"><collision><origin xyz="0 0 0.02" rpy="0.1 0 0"/><geometry>
    <mesh filename="package://toy/meshes/arm.obj" scale="1 -1 2"/></geometry></collision></link>
  <link name="tip"><visual><geometry><mesh filename="package://toy/meshes/tip.dae"/></geometry></visual></link>
  <link name="ball"><collision><geometry><sphere radius="0.03"/></geometry></collision></link>
  <link name="empty"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 1 0"/>
    <origin xyz="0 0 0.2"/><limit lower="-1" upper="1" effort="10" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="arm"/><child link="tip"/><axis xyz="0 1 0"/>
    <origin xyz="0 0 0.6"/><limit lower="-1" upper="1" effort="10" velocity="1"/></joint>
  <joint name="j3" type="fixed"><parent link="tip"/><child link="ball"/><origin xyz="0 0 0.1"/></joint>
  <joint name="j4" type="fixed"><parent link="tip"/><child link="empty"/></joint>
</robot>)";
  RobotFitOptions o;
  o.package_path = {(d / "pkgs").string()};
  const RobotFit f = fitRobot((d / "toy.urdf").string(), o);
  ASSERT_EQ(f.links.size(), 4u);
  EXPECT_EQ(f.links[2].source, "visual");
  EXPECT_EQ(f.no_geometry, std::vector<std::string>{"empty"});
  // Independent reference points in the link frame: the box corners after scale, rotation and
  // offset, the cylinder's rim, the sphere's poles and equator.
  const Eigen::Matrix3d Rx = Eigen::AngleAxisd(0.1, Vec3::UnitX()).toRotationMatrix();
  std::vector<Vec3> arm_ref;
  for (const Vec3& c : boxCorners(Vec3(0.05, 0.05, 0.3)))
    arm_ref.push_back(Rx * (c + Vec3(0, 0, 0.15)).cwiseProduct(Vec3(1, -1, 2)) + Vec3(0, 0, 0.02));
  std::vector<Vec3> base_ref = boxCorners(Vec3(0.2, 0.2, 0.1));
  for (int i = 0; i < 360; ++i)
    for (double z : {0.05, 0.15})
      base_ref.push_back(Vec3(0.05 * std::cos(i * kPi / 180), 0.05 * std::sin(i * kPi / 180), z));
  std::vector<Vec3> ball_ref;
  for (int i = 0; i < 360; ++i) {
    const double a = i * kPi / 180;
    ball_ref.push_back(0.03 * Vec3(std::cos(a), std::sin(a), 0));
    ball_ref.push_back(0.03 * Vec3(std::cos(a), 0, std::sin(a)));
  }
  EXPECT_GE(worstMargin(f.links[0].fit.volumes, base_ref), -1e-12);
  EXPECT_GE(worstMargin(f.links[1].fit.volumes, arm_ref), -1e-12);
  EXPECT_GE(worstMargin(f.links[3].fit.volumes, ball_ref), -1e-12);
  EXPECT_LT(f.links[3].fit.volumes[0].radius, 1.025 * 0.03);  // the cage is tight around the sphere
  const std::string yaml = collisionYaml(f, "toy.urdf", "", ReportingOptions{});
  EXPECT_NE(yaml.find("robot: toy.urdf"), std::string::npos);
  EXPECT_NE(yaml.find("link: tip"), std::string::npos);
  EXPECT_NE(fitReport(f).find("mean excess"), std::string::npos);
  // A mesh that cannot be found names the URDF, the element's line and the folders tried.
  try {
    fitRobot((d / "toy.urdf").string(), RobotFitOptions{});
    FAIL() << "package:// resolved without a package path";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.line(), 5);  // the <mesh> element
    EXPECT_NE(std::string(e.what()).find("package 'toy' not found"), std::string::npos) << e.what();
  }
  RobotFitOptions skip = o;
  skip.skip_links = {"nope"};
  EXPECT_THROW(fitRobot((d / "toy.urdf").string(), skip), ConfigError);
  // --single: the link gets one volume whatever max_volumes, the others are fitted as before.
  RobotFitOptions many = o;
  many.fit.max_volumes = 3;
  many.fit.split_gain = 0.0;  // every split that saves volume is taken
  const RobotFit split = fitRobot((d / "toy.urdf").string(), many);
  EXPECT_GE(split.links[0].fit.volumes.size(), 2u);
  many.single_links = {"base"};
  const RobotFit single = fitRobot((d / "toy.urdf").string(), many);
  ASSERT_EQ(single.links[0].fit.volumes.size(), 1u);
  EXPECT_GE(worstMargin(single.links[0].fit.volumes, base_ref), -1e-12);
  EXPECT_EQ(single.links[1].fit.volumes.size(), split.links[1].fit.volumes.size());
  many.single_links = {"nope"};
  try {
    fitRobot((d / "toy.urdf").string(), many);
    FAIL() << "--single accepted a link the URDF does not have";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("--single"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no link 'nope'"), std::string::npos) << e.what();
    EXPECT_EQ(e.line(), 1);  // the <robot> element: told before any link is fitted
  }
}

}  // namespace
}  // namespace tauguard::fit
