// Identities that relate the independent algorithms (CRBA, RNEA, composite gravity) on every
// robot, TALOS included (MuJoCo refuses it), and the no-allocation rule of the model update.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <sstream>

#include <Eigen/Cholesky>

#include "services/model/dynamics.hpp"
#include "services/model/kinematics.hpp"
#include "services/model/urdf_loader.hpp"
#include "tests/support/alloc_counter.hpp"
#include "tests/support/robots.hpp"

namespace tauguard {
namespace {

using ::testing::AllOf;

class DynamicsIdentities : public ::testing::TestWithParam<test::RobotFile> {};

TEST_P(DynamicsIdentities, RneaEqualsMassMatrixTimesAccelerationPlusBias) {
  TAUGUARD_SKIP_WITHOUT_SHARED(GetParam().path);
  const model::Model m = model::loadUrdfFile(GetParam().path);
  model::Data data(m), data2(m);
  std::mt19937 rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::VectorXd q = test::randomConfiguration(m, rng);
    const Eigen::VectorXd qd = test::randomVector(m.nv, 2.0, rng);
    const Eigen::VectorXd qdd = test::randomVector(m.nv, 5.0, rng);
    model::computeAll(m, data, q, qd);
    model::forwardKinematics(m, data2, q);
    const Eigen::VectorXd tau = model::rnea(m, data2, qd, qdd, true);
    const Eigen::VectorXd expected = data.M * qdd + data.c + data.g;
    ASSERT_LE((tau - expected).norm(), 1e-10 * std::max(1.0, expected.norm())) << GetParam().name;
    // Gravity alone: RNEA at rest equals the composite-mass gravity of crba and computeGravity.
    const Eigen::VectorXd g_rnea =
        model::rnea(m, data2, Eigen::VectorXd::Zero(m.nv), Eigen::VectorXd::Zero(m.nv), true);
    ASSERT_LE((g_rnea - data.g).norm(), 1e-10 * std::max(1.0, g_rnea.norm()));
    ASSERT_LE((model::computeGravity(m, data2) - data.g).norm(),
              1e-10 * std::max(1.0, g_rnea.norm()));
    // M symmetric positive definite.
    ASSERT_LE((data.M - data.M.transpose()).norm(), 1e-14 * data.M.norm());
    Eigen::LLT<Eigen::MatrixXd> llt(data.M);
    ASSERT_EQ(llt.info(), Eigen::Success) << GetParam().name << ": M not positive definite";
  }
}

// The kinetic energy 1/2 qd^T M qd changes at the rate qd^T (tau - g) for the motion that tau
// produces (power balance); with qdd = M^-1 (tau - c - g) this checks c against M's
// configuration dependence: d/dt(1/2 qd^T M qd) = qd^T M qdd + 1/2 qd^T Mdot qd.
TEST_P(DynamicsIdentities, PowerBalanceHolds) {
  TAUGUARD_SKIP_WITHOUT_SHARED(GetParam().path);
  const model::Model m = model::loadUrdfFile(GetParam().path);
  model::Data data(m), dp(m), dm(m);
  std::mt19937 rng(5);
  const double h = 1e-6;
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = test::randomConfiguration(m, rng);
    const Eigen::VectorXd qd = test::randomVector(m.nv, 1.0, rng);
    const Eigen::VectorXd tau = test::randomVector(m.nv, 3.0, rng);
    model::computeAll(m, data, q, qd);
    const Eigen::VectorXd qdd = data.M.llt().solve(tau - data.c - data.g);
    // Energy E = T + U along the trajectory; dE/dt must equal qd^T tau.
    auto energy = [&](model::Data& d, const Eigen::VectorXd& qq, const Eigen::VectorXd& vv) {
      model::computeAll(m, d, qq, vv);
      double U = 0;
      for (int k = 0; k < m.nv; ++k)
        U -= d.m_body[k] * m.gravity.dot(d.h_world[k] / std::max(d.m_body[k], 1e-300));
      return 0.5 * vv.dot(d.M * vv) + U;
    };
    const double Ep = energy(dp, q + h * qd, qd + h * qdd);
    const double Em = energy(dm, q - h * qd, qd - h * qdd);
    const double dEdt = (Ep - Em) / (2 * h);
    ASSERT_NEAR(dEdt, qd.dot(tau), 1e-5 * std::max(1.0, std::abs(qd.dot(tau)))) << GetParam().name;
  }
}

TEST_P(DynamicsIdentities, ModelUpdateAllocatesNothing) {
  TAUGUARD_SKIP_WITHOUT_SHARED(GetParam().path);
  const model::Model m = model::loadUrdfFile(GetParam().path);
  model::Data data(m);
  std::mt19937 rng(9);
  const Eigen::VectorXd q = test::randomConfiguration(m, rng);
  const Eigen::VectorXd qd = test::randomVector(m.nv, 1.0, rng);
  const Eigen::VectorXd qdd = test::randomVector(m.nv, 1.0, rng);
  model::Matrix6X J(6, m.nv);
  model::Matrix3X Jp(3, m.nv);
  Eigen::RowVectorXd row(m.nv);
  Eigen::MatrixXd Minv(m.nv, m.nv);
  test::AllocationCounter::start();
  model::computeAll(m, data, q, qd);
  model::rnea(m, data, qd, qdd);
  model::computeGravity(m, data);
  model::crba(m, data, q);
  model::rnea(m, data, q, qd, qdd);
  model::coriolis(m, data, q, qd);
  model::computeGravity(m, data, q);
  model::linkJacobian(m, data, static_cast<int>(m.links.size()) - 1, J);
  model::pointJacobian(m, data, static_cast<int>(m.links.size()) - 1, model::Vector3(0.1, 0.2, 0.3),
                       Jp);
  model::addDirectionalJacobian(m, data, m.nv - 1, model::Vector3(0.1, 0.2, 0.3),
                                model::Vector3::UnitX(), 1.0, row);
  model::inverseInertia(m, data, Minv);
  const long allocations = test::AllocationCounter::stop();
  EXPECT_EQ(allocations, 0) << GetParam().name;
}

// inverseInertia (the factorization along the tree) against a dense inverse of M, and the
// sparsity it relies on: crba's M is zero for every pair of joints that are not on one chain.
TEST_P(DynamicsIdentities, InverseInertiaAlongTheTreeEqualsTheDenseInverse) {
  TAUGUARD_SKIP_WITHOUT_SHARED(GetParam().path);
  const model::Model m = model::loadUrdfFile(GetParam().path);
  model::Data data(m);
  Eigen::MatrixXd Minv(m.nv, m.nv);
  std::mt19937 rng(11);
  int branched = 0;  // pairs of joints on different branches, whose M entry is zero
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = test::randomConfiguration(m, rng);
    model::crba(m, data, q);
    for (int i = 0; i < m.nv; ++i)
      for (int j = 0; j < m.nv; ++j)
        if (!m.isAncestor(i, j) && !m.isAncestor(j, i)) {
          ASSERT_EQ(data.M(i, j), 0.0) << GetParam().name << ": M(" << i << ", " << j << ")";
          branched += trial == 0;
        }
    ASSERT_TRUE(model::inverseInertia(m, data, Minv)) << GetParam().name;
    const Eigen::MatrixXd dense = data.M.llt().solve(Eigen::MatrixXd::Identity(m.nv, m.nv));
    ASSERT_LE((Minv - dense).norm(), 1e-9 * dense.norm()) << GetParam().name;
    ASSERT_LE((Minv * data.M - Eigen::MatrixXd::Identity(m.nv, m.nv)).norm(), 1e-8)
        << GetParam().name;
    ASSERT_TRUE(Minv == Minv.transpose()) << GetParam().name << ": not exactly symmetric";
  }
  RecordProperty("pairs_on_different_branches", branched);
}

TEST_P(DynamicsIdentities, InverseInertiaRefusesAnInertiaThatIsNotPositiveDefinite) {
  TAUGUARD_SKIP_WITHOUT_SHARED(GetParam().path);
  const model::Model m = model::loadUrdfFile(GetParam().path);
  model::Data data(m);
  Eigen::MatrixXd Minv(m.nv, m.nv);
  std::mt19937 rng(12);
  model::crba(m, data, test::randomConfiguration(m, rng));
  const Eigen::MatrixXd M = data.M;
  // A leaf and the root of the first chain: a pivot that is the entry itself, and one that
  // the whole tree updates first.
  for (const int k : {m.nv - 1, 0}) {
    data.M = M;
    data.M(k, k) = -data.M(k, k);
    EXPECT_FALSE(model::inverseInertia(m, data, Minv))
        << GetParam().name << ": M(" << k << ", " << k << ") < 0";
    data.M = M;
    data.M(k, k) = std::numeric_limits<double>::quiet_NaN();
    EXPECT_FALSE(model::inverseInertia(m, data, Minv)) << GetParam().name << ": NaN";
    data.M = M;
    data.M(k, k) = std::numeric_limits<double>::infinity();
    EXPECT_FALSE(model::inverseInertia(m, data, Minv)) << GetParam().name << ": inf";
  }
  // An off-diagonal NaN between a joint and its parent reaches the parent's pivot.
  const int child = m.nv - 1, parent = m.parent[static_cast<std::size_t>(child)];
  if (parent >= 0) {
    data.M = M;
    data.M(child, parent) = data.M(parent, child) = std::numeric_limits<double>::quiet_NaN();
    EXPECT_FALSE(model::inverseInertia(m, data, Minv)) << GetParam().name << ": off-diagonal NaN";
  }
  data.M = M;
  EXPECT_TRUE(model::inverseInertia(m, data, Minv)) << GetParam().name;
}

INSTANTIATE_TEST_SUITE_P(Robots, DynamicsIdentities, ::testing::ValuesIn(test::allRobots()),
                         [](const auto& param_info) { return param_info.param.name; });

// No hidden preconditions (model.hpp, Data): every violation throws, in every build type.
class DataPreconditions : public ::testing::Test {
 protected:
  static std::string what(const std::function<void()>& f) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "no error";
  }
  const model::Model m = model::loadUrdfFile(test::configRobot("justin19.urdf"));
  const Eigen::VectorXd q = Eigen::VectorXd::Constant(m.nv, 0.3),
                        qd = Eigen::VectorXd::Constant(m.nv, 0.1);
};

/// justin19 with one mass changed: another Model of the same size.
model::Model heavierJustin() {
  std::ifstream in(test::configRobot("justin19.urdf"));
  std::stringstream text;
  text << in.rdbuf();
  std::string xml = text.str();
  const std::size_t at = xml.find("<mass value=\"") + 13;
  xml.insert(at, "1");  // one more leading digit
  return model::loadUrdfString(xml, "heavier_justin19.urdf");
}

TEST_F(DataPreconditions, DataOfAnotherModelIsRefused) {
  // Same size, other numbers: a Data belongs to the Model it was made for.
  const model::Model other = heavierJustin();
  ASSERT_EQ(other.nv, m.nv);
  ASSERT_GT(other.totalMass(), m.totalMass());
  model::Data d_other(other);
  using ::testing::HasSubstr;
  EXPECT_THAT(what([&] { model::forwardKinematics(m, d_other, q); }),
              AllOf(HasSubstr("forwardKinematics"), HasSubstr("another Model")));
  EXPECT_THAT(what([&] { model::computeAll(m, d_other, q, qd); }), HasSubstr("another Model"));
  model::forwardKinematics(other, d_other, q);  // its own Model is fine
  EXPECT_THAT(what([&] { model::crba(m, d_other); }),
              AllOf(HasSubstr("crba"), HasSubstr("another Model")));
  EXPECT_THAT(what([&] { model::computeGravity(m, d_other); }), HasSubstr("another Model"));
  EXPECT_THAT(what([&] { model::rnea(m, d_other, qd, qd); }), HasSubstr("another Model"));
  EXPECT_THAT(what([&] { model::coriolis(m, d_other, qd); }), HasSubstr("another Model"));
  EXPECT_THAT(what([&] { model::linkPlacement(m, d_other, 0); }), HasSubstr("another Model"));
  Eigen::MatrixXd Minv(m.nv, m.nv);
  EXPECT_THAT(what([&] { model::inverseInertia(m, d_other, Minv); }),
              AllOf(HasSubstr("inverseInertia"), HasSubstr("another Model")));
  // A copy of a Model is the same Model (same numbers): its Data is accepted.
  const model::Model copy = other;
  EXPECT_NO_THROW(model::crba(copy, d_other));
  // A Model built by hand has an identity of its own, too.
  model::Model by_hand;
  EXPECT_NE(by_hand.id, model::Model().id);
  EXPECT_THAT(what([&] { model::forwardKinematics(by_hand, d_other, Eigen::VectorXd()); }),
              HasSubstr("another Model"));
}

TEST_F(DataPreconditions, TheSameFileLoadedTwiceIsTheSameModel) {
  // The experiments read the controller's Data with their own copy of the robot.
  const model::Model again = model::loadUrdfFile(test::configRobot("justin19.urdf"));
  EXPECT_EQ(again.id, m.id);
  model::Data d(m);
  model::forwardKinematics(again, d, q);
  EXPECT_EQ(model::crba(m, d), model::crba(again, d));
}

TEST_F(DataPreconditions, DataWithoutKinematicsIsRefused) {
  model::Data d(m);
  using ::testing::HasSubstr;
  const auto no_kinematics =
      AllOf(HasSubstr("forwardKinematics"), HasSubstr("holds no kinematics"));
  EXPECT_THAT(what([&] { model::crba(m, d); }), AllOf(HasSubstr("crba:"), no_kinematics));
  EXPECT_THAT(what([&] { model::computeGravity(m, d); }),
              AllOf(HasSubstr("computeGravity:"), no_kinematics));
  EXPECT_THAT(what([&] { model::rnea(m, d, qd, qd); }), AllOf(HasSubstr("rnea:"), no_kinematics));
  EXPECT_THAT(what([&] { model::coriolis(m, d, qd); }),
              AllOf(HasSubstr("coriolis:"), no_kinematics));
  EXPECT_THAT(what([&] { model::linkPlacement(m, d, 0); }), no_kinematics);
  EXPECT_THAT(what([&] { model::pointPosition(m, d, 0, model::Vector3::Zero()); }), no_kinematics);
  model::Matrix6X J(6, m.nv);
  model::Matrix3X Jp(3, m.nv);
  Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(m.nv);
  EXPECT_THAT(what([&] { model::linkJacobian(m, d, 0, J); }), no_kinematics);
  EXPECT_THAT(what([&] { model::pointJacobian(m, d, 0, model::Vector3::Zero(), Jp); }),
              no_kinematics);
  EXPECT_THAT(what([&] { model::pointJacobianWorld(m, d, m.nv - 1, model::Vector3::Zero(), Jp); }),
              no_kinematics);
  EXPECT_THAT(what([&] {
                model::addDirectionalJacobian(m, d, m.nv - 1, model::Vector3::Zero(),
                                              model::Vector3::UnitX(), 1.0, row);
              }),
              no_kinematics);
  EXPECT_TRUE(d.q.hasNaN());  // no q recorded yet
}

TEST_F(DataPreconditions, OverloadsWithQComputeForThatQ) {
  // The q-taking overloads need no earlier forwardKinematics and give what forwardKinematics
  // followed by the q-less overload gives; the q-less ones compute for data.q.
  model::Data d(m), ref(m);
  model::forwardKinematics(m, ref, q);
  const Eigen::MatrixXd M = model::crba(m, ref);
  const Eigen::VectorXd g = model::computeGravity(m, ref);
  const Eigen::VectorXd c = model::coriolis(m, ref, qd);
  const Eigen::VectorXd tau = model::rnea(m, ref, qd, qd);
  EXPECT_EQ(model::crba(m, d, q), M);
  EXPECT_EQ(d.q, q);
  model::Data d2(m), d3(m), d4(m);
  EXPECT_EQ(model::computeGravity(m, d2, q), g);
  EXPECT_EQ(model::coriolis(m, d3, q, qd), c);
  EXPECT_EQ(model::rnea(m, d4, q, qd, qd), tau);
  // Another q gives another M: the overload with q did not reuse the stored kinematics.
  EXPECT_NE(model::crba(m, d, Eigen::VectorXd::Constant(m.nv, -0.4)), M);
}

TEST_F(DataPreconditions, WrongSizesNameTheSizes) {
  model::Data d(m);
  using ::testing::HasSubstr;
  const Eigen::VectorXd short_q = Eigen::VectorXd::Zero(m.nv - 1);
  const std::string nv = std::to_string(m.nv), nv1 = std::to_string(m.nv - 1);
  EXPECT_THAT(what([&] { model::forwardKinematics(m, d, short_q); }),
              AllOf(HasSubstr("forwardKinematics: q has size " + nv1 + ", the model needs " + nv)));
  EXPECT_FALSE(d.kinematics_valid);
  EXPECT_THAT(what([&] { model::computeAll(m, d, q, short_q); }),
              HasSubstr("computeAll: qd has size " + nv1));
  EXPECT_THAT(what([&] { model::crba(m, d, short_q); }), HasSubstr("q has size " + nv1));
  model::forwardKinematics(m, d, q);
  EXPECT_THAT(what([&] { model::rnea(m, d, qd, short_q); }),
              HasSubstr("rnea: qdd has size " + nv1 + ", the model needs " + nv));
  EXPECT_THAT(what([&] { model::rnea(m, d, short_q, qd); }), HasSubstr("rnea: qd has size " + nv1));
  EXPECT_THAT(what([&] { model::coriolis(m, d, short_q); }),
              HasSubstr("coriolis: qd has size " + nv1));
  model::Matrix6X J(6, m.nv + 1);
  model::Matrix3X Jp(3, m.nv - 1);
  Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(m.nv + 2);
  EXPECT_THAT(
      what([&] { model::linkJacobian(m, d, 0, J); }),
      HasSubstr("J has size 6 x " + std::to_string(m.nv + 1) + ", the model needs 6 x " + nv));
  EXPECT_THAT(what([&] { model::pointJacobian(m, d, 0, model::Vector3::Zero(), Jp); }),
              HasSubstr("J has size 3 x " + nv1));
  EXPECT_THAT(what([&] {
                model::addDirectionalJacobian(m, d, 0, model::Vector3::Zero(),
                                              model::Vector3::UnitX(), 1.0, row);
              }),
              HasSubstr("J_row has size"));
  Eigen::MatrixXd Minv_short(m.nv - 1, m.nv);
  EXPECT_THAT(what([&] { model::inverseInertia(m, d, Minv_short); }),
              HasSubstr("inverseInertia: Minv has size " + nv1 + " x " + nv));
  // Indices out of range.
  model::Matrix6X J_ok(6, m.nv);
  model::Matrix3X Jp_ok(3, m.nv);
  const std::string nlinks = std::to_string(m.links.size());
  EXPECT_THAT(what([&] { model::linkPlacement(m, d, static_cast<int>(m.links.size())); }),
              HasSubstr("link " + nlinks + " is out of range [0, " + nlinks + ")"));
  EXPECT_THAT(what([&] { model::linkJacobian(m, d, -1, J_ok); }),
              HasSubstr("link -1 is out of range"));
  EXPECT_THAT(what([&] { model::pointJacobianWorld(m, d, m.nv, model::Vector3::Zero(), Jp_ok); }),
              HasSubstr("body " + nv + " is out of range [-1, " + nv + ")"));
}

TEST(AllocationCounter, SeesEigenAllocations) {
  // The counter must be able to fail: a dynamic Eigen temporary is counted.
  test::AllocationCounter::start();
  Eigen::VectorXd v = Eigen::VectorXd::Ones(100);
  const long n = test::AllocationCounter::stop();
  EXPECT_GE(n, 1);
  EXPECT_EQ(v.size(), 100);
}

}  // namespace
}  // namespace tauguard
