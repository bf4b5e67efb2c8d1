// Model update of one control cycle, tauguard against MuJoCo 2.2.2 on the same URDF, same run.
//   tauguard: forwardKinematics + crba (M and g) + coriolis (c) + the 6 x n Jacobians of both TCPs.
//   MuJoCo:   mj_kinematics + mj_comPos + mj_crb (qM) + mj_comVel + mj_rne (c + g in one vector)
//             + mj_jacBody of both hand bodies. MuJoCo is loaded with its own URDF default
//             (static links fused), its fastest form; it does not separate g from c, tauguard does.
#include <benchmark/benchmark.h>

#include <random>

#include "services/mujoco/mujoco_urdf.hpp"
#include "services/common/paths.hpp"
#include "services/model/dynamics.hpp"
#include "services/model/kinematics.hpp"
#include "services/model/urdf_loader.hpp"

namespace tauguard {
namespace {

constexpr int kStates = 64;

struct States {
  std::vector<Eigen::VectorXd> q, qd;
};

States randomStates(const model::Model& m) {
  std::mt19937 rng(42);
  States s;
  for (int i = 0; i < kStates; ++i) {
    Eigen::VectorXd q(m.nv), qd(m.nv);
    for (int k = 0; k < m.nv; ++k) {
      const double lo = std::isfinite(m.joints[k].lower) ? m.joints[k].lower : -3.0;
      const double hi = std::isfinite(m.joints[k].upper) ? m.joints[k].upper : 3.0;
      q[k] = std::uniform_real_distribution<double>(lo, hi)(rng);
      qd[k] = std::uniform_real_distribution<double>(-1.0, 1.0)(rng);
    }
    s.q.push_back(q);
    s.qd.push_back(qd);
  }
  return s;
}

void modelUpdateTauguard(benchmark::State& state, const std::string& robot) {
  const model::Model m = model::loadUrdfFile(defaultRobotUrdf(robot));
  model::Data data(m);
  const States s = randomStates(m);
  const int left = m.linkIndex("left_tcp"), right = m.linkIndex("right_tcp");
  if (left < 0 || right < 0) {
    state.SkipWithError("robot has no left_tcp/right_tcp links");
    return;
  }
  model::Matrix6X J_left(6, m.nv), J_right(6, m.nv);
  int i = 0;
  for (auto _ : state) {
    model::computeAll(m, data, s.q[i], s.qd[i]);
    model::linkJacobian(m, data, left, J_left);
    model::linkJacobian(m, data, right, J_right);
    benchmark::DoNotOptimize(data.M.data());
    benchmark::DoNotOptimize(J_right.data());
    i = (i + 1) % kStates;
  }
  state.counters["dof"] = m.nv;
}

void modelUpdateMujoco(benchmark::State& state, const std::string& robot) {
  const std::string path = defaultRobotUrdf(robot);
  const model::Model m = model::loadUrdfFile(path);
  sim::MujocoUrdfOptions opt;
  opt.fuse_static = true;
  const sim::MujocoModelPtr mj = sim::loadMujocoFromUrdf(path, opt);
  const sim::MujocoDataPtr d(mj_makeData(mj.get()));
  const States s = randomStates(m);
  // Bodies carrying the TCPs (fused into the hands); located by the hands' joints' bodies.
  const int left_body = mj->jnt_bodyid[mj_name2id(
      mj.get(), mjOBJ_JOINT, m.joints[m.links[m.linkIndex("left_tcp")].body].name.c_str())];
  const int right_body = mj->jnt_bodyid[mj_name2id(
      mj.get(), mjOBJ_JOINT, m.joints[m.links[m.linkIndex("right_tcp")].body].name.c_str())];
  std::vector<mjtNum> jacp(3 * mj->nv), jacr(3 * mj->nv);
  std::vector<int> qadr(m.nv), dadr(m.nv);
  for (int k = 0; k < m.nv; ++k) {
    const int id = mj_name2id(mj.get(), mjOBJ_JOINT, m.joints[k].name.c_str());
    qadr[k] = mj->jnt_qposadr[id];
    dadr[k] = mj->jnt_dofadr[id];
  }
  int i = 0;
  for (auto _ : state) {
    for (int k = 0; k < m.nv; ++k) {
      d->qpos[qadr[k]] = s.q[i][k];
      d->qvel[dadr[k]] = s.qd[i][k];
    }
    mj_kinematics(mj.get(), d.get());
    mj_comPos(mj.get(), d.get());
    mj_crb(mj.get(), d.get());
    mj_comVel(mj.get(), d.get());
    mj_rne(mj.get(), d.get(), 0, d->qfrc_bias);
    mj_jacBody(mj.get(), d.get(), jacp.data(), jacr.data(), left_body);
    mj_jacBody(mj.get(), d.get(), jacp.data(), jacr.data(), right_body);
    benchmark::DoNotOptimize(d->qM);
    benchmark::DoNotOptimize(jacp.data());
    i = (i + 1) % kStates;
  }
  state.counters["dof"] = m.nv;
}

BENCHMARK_CAPTURE(modelUpdateTauguard, justin19, std::string("justin19"));
BENCHMARK_CAPTURE(modelUpdateMujoco, justin19, std::string("justin19"));
BENCHMARK_CAPTURE(modelUpdateTauguard, justin_hands, std::string("justin_hands"));
BENCHMARK_CAPTURE(modelUpdateMujoco, justin_hands, std::string("justin_hands"));

}  // namespace
}  // namespace tauguard
