// Cross-check of M(q), g(q) and c(q, qd) against MuJoCo 2.2.2 loading the same URDF.
//
// MuJoCo quantities compared (joint columns matched by joint name through jnt_dofadr, q
// through jnt_qposadr):
//   M(q)      <- mj_fullM(d->qM) after mj_kinematics, mj_comPos, mj_crb;
//   g(q)      <- d->qfrc_bias after mj_rne with qvel = 0 (bias = gravity only);
//   c(q, qd)  <- d->qfrc_bias(qvel = qd) - g(q)  (mj_comVel + mj_rne).
// Conventions matched (see services/mujoco/mujoco_urdf.hpp): inertias only from <inertial>,
// fixed links fused, no armature (it would add to qM's diagonal), damping/friction are
// passive forces outside qM and qfrc_bias, gravity (0, 0, -9.81).
#include <gtest/gtest.h>

#include "services/mujoco/mujoco_urdf.hpp"
#include "services/model/dynamics.hpp"
#include "services/model/kinematics.hpp"
#include "services/model/urdf_loader.hpp"
#include "tests/support/robots.hpp"

namespace tauguard {
namespace {

constexpr int kConfigurations = 120;
constexpr double kRelTol = 1e-8;

double relErr(const Eigen::MatrixXd& ours, const Eigen::MatrixXd& ref) {
  return (ours - ref).norm() / std::max(ref.norm(), 1e-12);
}

class DynamicsVsMujoco : public ::testing::TestWithParam<test::RobotFile> {};

TEST_P(DynamicsVsMujoco, MassMatrixGravityCoriolisAgree) {
  TAUGUARD_SKIP_WITHOUT_SHARED(GetParam().path);
  const auto& robot = GetParam();
  const model::Model m = model::loadUrdfFile(robot.path);
  model::Data data(m);
  sim::MujocoUrdfOptions opt;
  opt.strip_geometry = robot.strip_geometry;
  const sim::MujocoModelPtr mj = sim::loadMujocoFromUrdf(robot.path, opt);
  const sim::MujocoDataPtr d(mj_makeData(mj.get()));
  ASSERT_EQ(mj->nv, m.nv) << robot.name << ": MuJoCo and tauguard disagree on the number of joints";

  std::vector<int> dof(m.nv), qadr(m.nv);
  for (int k = 0; k < m.nv; ++k) {
    const int id = mj_name2id(mj.get(), mjOBJ_JOINT, m.joints[k].name.c_str());
    ASSERT_GE(id, 0) << "MuJoCo has no joint " << m.joints[k].name;
    dof[k] = mj->jnt_dofadr[id];
    qadr[k] = mj->jnt_qposadr[id];
    ASSERT_EQ(mj->dof_armature[dof[k]], 0.0);
  }

  std::mt19937 rng(20121);
  Eigen::MatrixXd M_mj(m.nv, m.nv), M_dense(m.nv, m.nv);
  Eigen::VectorXd g_mj(m.nv), c_mj(m.nv);
  double worst_M = 0, worst_g = 0, worst_c = 0;
  for (int trial = 0; trial < kConfigurations; ++trial) {
    const Eigen::VectorXd q = test::randomConfiguration(m, rng);
    const Eigen::VectorXd qd = test::randomVector(m.nv, 2.0, rng);
    for (int k = 0; k < m.nv; ++k) {
      d->qpos[qadr[k]] = q[k];
      d->qvel[dof[k]] = 0.0;
    }
    mj_kinematics(mj.get(), d.get());
    mj_comPos(mj.get(), d.get());
    mj_crb(mj.get(), d.get());
    mj_comVel(mj.get(), d.get());
    mj_rne(mj.get(), d.get(), 0, d->qfrc_bias);
    mj_fullM(mj.get(), M_dense.data(), d->qM);  // row-major dense; M is symmetric
    for (int i = 0; i < m.nv; ++i) {
      g_mj[i] = d->qfrc_bias[dof[i]];
      for (int j = 0; j < m.nv; ++j) M_mj(i, j) = M_dense(dof[i], dof[j]);
    }
    for (int k = 0; k < m.nv; ++k) d->qvel[dof[k]] = qd[k];
    mj_comVel(mj.get(), d.get());
    mj_rne(mj.get(), d.get(), 0, d->qfrc_bias);
    for (int i = 0; i < m.nv; ++i) c_mj[i] = d->qfrc_bias[dof[i]] - g_mj[i];

    model::computeAll(m, data, q, qd);
    worst_M = std::max(worst_M, relErr(data.M, M_mj));
    worst_g = std::max(worst_g, relErr(data.g, g_mj));
    worst_c = std::max(worst_c, relErr(data.c, c_mj));
    ASSERT_LE(relErr(data.M, M_mj), kRelTol) << robot.name << " trial " << trial << "\nours\n"
                                             << data.M << "\nmujoco\n"
                                             << M_mj;
    ASSERT_LE(relErr(data.g, g_mj), kRelTol)
        << robot.name << " trial " << trial << "\nours " << data.g.transpose() << "\nmujoco "
        << g_mj.transpose();
    ASSERT_LE(relErr(data.c, c_mj), kRelTol)
        << robot.name << " trial " << trial << "\nours " << data.c.transpose() << "\nmujoco "
        << c_mj.transpose();
  }
  RecordProperty("worst_rel_err_M", std::to_string(worst_M));
  std::printf("%s (%d DOF): worst relative error over %d configurations: M %.2e  g %.2e  c %.2e\n",
              robot.name.c_str(), m.nv, kConfigurations, worst_M, worst_g, worst_c);
}

std::vector<test::RobotFile> mujocoRobots() {
  std::vector<test::RobotFile> r;
  for (const auto& f : test::allRobots())
    if (f.mujoco_loads) r.push_back(f);
  return r;
}

INSTANTIATE_TEST_SUITE_P(Robots, DynamicsVsMujoco, ::testing::ValuesIn(mujocoRobots()),
                         [](const auto& param_info) { return param_info.param.name; });

TEST(MujocoUrdf, TalosIsRefusedByMujocoForItsInertia) {
  TAUGUARD_SKIP_WITHOUT_SHARED(::tauguard::test::sharedRobot("talos/talos_reduced_box.urdf"));
  // Documents why TALOS is not in the MuJoCo comparison: if a later MuJoCo accepts it, add it.
  EXPECT_THROW(
      sim::loadMujocoFromUrdf(test::sharedRobot("talos/talos_reduced_box.urdf"), {true, 0.001}),
      sim::MujocoLoadError);
}

}  // namespace
}  // namespace tauguard
