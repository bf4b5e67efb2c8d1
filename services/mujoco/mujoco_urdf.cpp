#include "mujoco_urdf.hpp"

#include <tinyxml2.h>
#include <unistd.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace tauguard::sim {
namespace {

Eigen::Vector3d readTriple(const tinyxml2::XMLElement* e, const char* attr) {
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  if (e && e->Attribute(attr)) std::sscanf(e->Attribute(attr), "%lf %lf %lf", &v[0], &v[1], &v[2]);
  return v;
}

std::string triple(const Eigen::Vector3d& v) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g", v[0], v[1], v[2]);
  return buf;
}

/// Rewrites an <inertial> into its principal axes (diagonal inertia, rotated origin),
/// computed here in double precision. MuJoCo diagonalises a full inertia itself with an
/// iterative 3x3 eigensolver whose tolerance limits M(q) to about 1e-8 relative; given a
/// diagonal inertia it keeps it exactly. The physics is unchanged.
void toPrincipalAxes(tinyxml2::XMLElement* inertial) {
  auto* origin = inertial->FirstChildElement("origin");
  auto* inertia = inertial->FirstChildElement("inertia");
  if (!inertia) return;
  const Eigen::Vector3d rpy = readTriple(origin, "rpy");
  const Eigen::Matrix3d R_link_inertial = (Eigen::AngleAxisd(rpy[2], Eigen::Vector3d::UnitZ()) *
                                           Eigen::AngleAxisd(rpy[1], Eigen::Vector3d::UnitY()) *
                                           Eigen::AngleAxisd(rpy[0], Eigen::Vector3d::UnitX()))
                                              .toRotationMatrix();
  auto get = [&](const char* a) { return inertia->DoubleAttribute(a, 0.0); };
  Eigen::Matrix3d I;
  I << get("ixx"), get("ixy"), get("ixz"), get("ixy"), get("iyy"), get("iyz"), get("ixz"),
      get("iyz"), get("izz");
  const Eigen::Matrix3d I_link = R_link_inertial * I * R_link_inertial.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(I_link);
  Eigen::Matrix3d V = eig.eigenvectors();
  if (V.determinant() < 0) V.col(2) = -V.col(2);
  const Eigen::Vector3d ypr = V.eulerAngles(2, 1, 0);  // R = Rz(yaw) Ry(pitch) Rx(roll)
  if (!origin) {
    origin = inertial->GetDocument()->NewElement("origin");
    inertial->InsertFirstChild(origin);
  }
  origin->SetAttribute("rpy", triple(Eigen::Vector3d(ypr[2], ypr[1], ypr[0])).c_str());
  const Eigen::Vector3d lambda = eig.eigenvalues();
  char buf[64];
  const char* diag[3] = {"ixx", "iyy", "izz"};
  for (int k = 0; k < 3; ++k) {
    std::snprintf(buf, sizeof buf, "%.17g", lambda[k]);
    inertia->SetAttribute(diag[k], buf);
  }
  for (const char* off : {"ixy", "ixz", "iyz"}) inertia->SetAttribute(off, "0");
}

}  // namespace

MujocoModelPtr loadMujocoFromUrdf(const std::string& urdf_path, const MujocoUrdfOptions& options) {
  namespace fs = std::filesystem;
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(urdf_path.c_str()) != tinyxml2::XML_SUCCESS)
    throw MujocoLoadError(urdf_path + ":" + std::to_string(doc.ErrorLineNum()) + ": " +
                          doc.ErrorStr());
  auto* robot = doc.FirstChildElement("robot");
  if (!robot) throw MujocoLoadError(urdf_path + ": no <robot> element");

  while (auto* old = robot->FirstChildElement("mujoco")) robot->DeleteChild(old);
  if (options.strip_geometry) {
    for (auto* link = robot->FirstChildElement("link"); link;
         link = link->NextSiblingElement("link")) {
      while (auto* e = link->FirstChildElement("collision")) link->DeleteChild(e);
      while (auto* e = link->FirstChildElement("visual")) link->DeleteChild(e);
    }
  }
  for (auto* link = robot->FirstChildElement("link"); link; link = link->NextSiblingElement("link"))
    if (auto* inertial = link->FirstChildElement("inertial")) toPrincipalAxes(inertial);
  const std::string dir = fs::absolute(fs::path(urdf_path)).parent_path().string() + "/";
  auto* mj = doc.NewElement("mujoco");
  auto* compiler = doc.NewElement("compiler");
  compiler->SetAttribute("inertiafromgeom", "false");
  compiler->SetAttribute("fusestatic", options.fuse_static ? "true" : "false");
  compiler->SetAttribute("balanceinertia", "false");
  compiler->SetAttribute("discardvisual", "true");
  compiler->SetAttribute("strippath", "false");
  compiler->SetAttribute("meshdir", dir.c_str());
  mj->InsertEndChild(compiler);
  robot->InsertFirstChild(mj);

  tinyxml2::XMLPrinter printer;
  doc.Print(&printer);
  // MuJoCo reads from a file: write the adjusted copy to a private temporary file.
  char tmpl[] = "/tmp/tauguard-mujoco-XXXXXX.urdf";
  const int fd = mkstemps(tmpl, 5);
  if (fd < 0) throw MujocoLoadError(urdf_path + ": cannot create a temporary file for MuJoCo");
  {
    std::ofstream out(tmpl);
    out << printer.CStr();
  }
  close(fd);
  char error[1000] = "";
  mjModel* m = mj_loadXML(tmpl, nullptr, error, sizeof(error));
  std::remove(tmpl);
  if (!m)
    throw MujocoLoadError(urdf_path + ": MuJoCo " + mj_versionString() +
                          " cannot load it: " + error);
  m->opt.timestep = options.timestep;
  m->opt.gravity[0] = 0.0;
  m->opt.gravity[1] = 0.0;
  m->opt.gravity[2] = -9.81;
  return MujocoModelPtr(m);
}

}  // namespace tauguard::sim
