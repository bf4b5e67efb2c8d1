// collision.project: pairs not listed repel but leave level b unprojected; listed pairs project.
#include <gtest/gtest.h>

#include "controller/parameters.hpp"
#include "controller/torque_law.hpp"
#include "law_fixture.hpp"

namespace tauguard::controller {
namespace {

TEST(ProjectedLinks, OnlyListedPairsProjectTheLowerLevel) {
  const test::TestRobot robot = test::loadTwoArmRobot();
  const model::Model& m = robot.model;
  Eigen::VectorXd q = Eigen::VectorXd::Zero(m.nv), qd = Eigen::VectorXd::Zero(m.nv);
  const std::vector<double> home = {0,    0,    0,    -0.60, 1.40,  -0.65, 1.55,  0.85, -0.95, 0.25,
                                    0.60, 1.40, 0.65, 1.55,  -0.85, -0.95, -0.25, 0,    0};
  q = Eigen::Map<const Eigen::VectorXd>(home.data(), m.nv);
  model::Data d(m);
  model::forwardKinematics(m, d, q);
  // One active pair between the hands (well inside z1: full activation) and one head-hand pair.
  test::SpherePair hands;
  hands.link_a = m.linkIndex("left_hand");
  hands.link_b = m.linkIndex("right_hand");
  const double gap = (model::pointPosition(m, d, hands.link_a, hands.c_a) -
                      model::pointPosition(m, d, hands.link_b, hands.c_b))
                         .norm();
  hands.radius = gap - 0.03;  // d = 0.03 m < z1 = 0.05 m: a = 1
  test::SpherePair head;
  head.link_a = m.linkIndex("head");
  head.link_b = m.linkIndex("right_hand");
  const double gap2 = (model::pointPosition(m, d, head.link_a, head.c_a) -
                       model::pointPosition(m, d, head.link_b, head.c_b))
                          .norm();
  head.radius = gap2 - 0.03;
  const std::vector<ContactPair> pairs = {test::makeContact(m, d, hands),
                                          test::makeContact(m, d, head)};

  Config all;  // defaults: every pair projects
  Config only_hands = all;
  only_hands.projected_links = {{"right_hand", "left_hand"}};  // either order
  Targets t;
  LawData da(m, all), dh(m, only_hands);
  model::forwardKinematics(m, d, q);
  t.cartesian.p =
      model::linkPlacement(m, d, m.linkIndex("right_tcp")).p + Eigen::Vector3d(0.05, -0.05, 0.05);
  t.cartesian.R = model::linkPlacement(m, d, m.linkIndex("right_tcp")).R;
  step(m, all, da, q, qd, pairs, t);
  step(m, only_hands, dh, q, qd, pairs, t);
  ASSERT_EQ(da.n_pairs, 2);
  ASSERT_EQ(dh.n_pairs, 2);
  // The same repulsion either way.
  EXPECT_LE((da.tau_coll - dh.tau_coll).norm(), 1e-12);
  EXPECT_GT(da.tau_coll.norm(), 0.0);
  // The head pair no longer projects: level b keeps more.
  int head_slot = dh.pairs[0].input_index == 1 ? 0 : 1;
  EXPECT_EQ(dh.pairs[static_cast<std::size_t>(head_slot)].a_des, 0.0);
  EXPECT_GT(dh.pairs[static_cast<std::size_t>(1 - head_slot)].a_des, 0.99);
  // Level b is projected exactly as if the head pair were not there at all.
  LawData d1(m, all);
  step(m, all, d1, q, qd, std::vector<ContactPair>{pairs[0]}, t);
  EXPECT_LE((dh.tau_b_proj - d1.tau_b_proj).norm(), 1e-12 * std::max(1.0, d1.tau_b_proj.norm()));
  EXPECT_GT((da.tau_b_proj - d1.tau_b_proj).norm(), 1e-6);  // ... whereas projecting both differs
  // Nothing of level b passes along the hand pair's directions (a = 1) in both.
  for (const LawData* ld : {&da, &dh}) {
    const int s = ld->pairs[0].input_index == 0 ? 0 : 1;
    const auto J = ld->J_rows.middleRows(2 * s, 2);
    EXPECT_LE((J * ld->tau_b_proj).norm(), 1e-9 * std::max(1.0, ld->tau_b.norm()));
  }
}

TEST(ProjectedLinks, UnknownLinkIsAnError) {
  const test::TestRobot robot = test::loadTwoArmRobot();
  Config c;
  c.projected_links = {{"left_hand", "no_such_link"}};
  EXPECT_THROW(LawData(robot.model, c), std::invalid_argument);
}

TEST(ProjectedLinks, ParsedFromYaml) {
  const Config c = loadConfigString(
      "collision: {F_max: 30, d0: 0.1, zeta: 0.5, max_pairs: 35, project: [[left_hand, "
      "right_hand]]}\n"
      "transition: {z1: 0.05, z2: 0.13}\ncartesian: {enabled: true, link: right_tcp, K_t: 500, "
      "K_r: 100}\n",
      "inline.yaml");
  ASSERT_EQ(c.projected_links.size(), 1u);
  EXPECT_EQ(c.projected_links[0].first, "left_hand");
  EXPECT_THROW(loadConfigString("collision: {F_max: 30, d0: 0.1, zeta: 0.5, max_pairs: 35, "
                                "project: 3}\ntransition: {z1: 0.05, z2: 0.13}\n"
                                "cartesian: {enabled: false, K_t: 0, K_r: 0}\n",
                                "inline.yaml"),
               tauguard::ConfigError);
}

}  // namespace
// priority: project (Exp. #3's cpp 1..3): the listed link pairs first, in the list's order,
// whatever their link indices and the input order; the unlisted after, in identity order.
TEST(ProjectedLinks, ProjectPriorityFollowsTheProjectList) {
  const test::TestRobot robot = test::loadTwoArmRobot();
  const model::Model& m = robot.model;
  const std::vector<double> home = {0,    0,    0,    -0.60, 1.40,  -0.65, 1.55,  0.85, -0.95, 0.25,
                                    0.60, 1.40, 0.65, 1.55,  -0.85, -0.95, -0.25, 0,    0};
  const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(home.data(), m.nv),
                        qd = Eigen::VectorXd::Zero(m.nv);
  model::Data md(m);
  model::forwardKinematics(m, md, q);
  auto pairOf = [&](const std::string& a, const std::string& b, double dist) {
    test::SpherePair sp;  // centred at the link origins (the members' default: zero)
    sp.link_a = m.linkIndex(a);
    sp.link_b = m.linkIndex(b);
    const double gap = (model::pointPosition(m, md, sp.link_a, sp.c_a) -
                        model::pointPosition(m, md, sp.link_b, sp.c_b))
                           .norm();
    sp.radius = gap - dist;
    return test::makeContact(m, md, sp);
  };
  // Input order: head pair, cpp 3, cpp 2, cpp 1 (the paper's Exp. #3 names).
  std::vector<ContactPair> pairs = {
      pairOf("head", "right_hand", 0.06), pairOf("left_arm_link_7", "right_hand", 0.08),
      pairOf("left_hand", "right_arm_link_7", 0.07), pairOf("left_hand", "right_hand", 0.09)};
  Config c = loadConfigString(
      "collision: {F_max: 30, d0: 0.1, zeta: 0.5, max_pairs: 35, priority: project,\n"
      "            project: [[right_hand, left_hand], [left_hand, right_arm_link_7], "
      "[left_arm_link_7, right_hand]]}\n"
      "transition: {z1: 0.02, z2: 0.18}\ncartesian: {enabled: true, link: right_tcp, K_t: 500, "
      "K_r: 100}\n",
      "inline.yaml");
  ASSERT_EQ(c.priority, PriorityOrder::Project);
  Targets t;
  t.cartesian.p =
      model::linkPlacement(m, md, m.linkIndex("right_tcp")).p + Eigen::Vector3d(0.0, 0.1, 0.0);
  t.cartesian.R = model::linkPlacement(m, md, m.linkIndex("right_tcp")).R;
  LawData d(m, c);
  step(m, c, d, q, qd, pairs, t);
  ASSERT_EQ(d.n_pairs, 4);
  std::vector<int> order;
  for (int s = 0; s < d.n_pairs; ++s)
    order.push_back(d.pairs[static_cast<std::size_t>(s)].input_index);
  EXPECT_EQ(order, (std::vector<int>{3, 2, 1, 0}));
  // The same with the input shuffled and the distances changed: the order is fixed.
  std::swap(pairs[0], pairs[3]);  // cpp 1, cpp 3, cpp 2, head
  pairs[1].distance = 0.03;
  step(m, c, d, q, qd, pairs, t);
  order.clear();
  for (int s = 0; s < d.n_pairs; ++s)
    order.push_back(d.pairs[static_cast<std::size_t>(s)].input_index);
  EXPECT_EQ(order, (std::vector<int>{0, 2, 1, 3}));
  // Identity sorts by link index instead: cpp 3 (left_arm_link_7 < left_hand) before cpp 1.
  Config ci = c;
  ci.priority = PriorityOrder::Identity;
  LawData di(m, ci);
  step(m, ci, di, q, qd, pairs, t);
  int pos_cpp1 = -1, pos_cpp3 = -1;
  for (int s = 0; s < di.n_pairs; ++s) {
    if (di.pairs[static_cast<std::size_t>(s)].input_index == 0) pos_cpp1 = s;
    if (di.pairs[static_cast<std::size_t>(s)].input_index == 1) pos_cpp3 = s;
  }
  EXPECT_EQ(m.linkIndex("left_arm_link_7") < m.linkIndex("left_hand"), pos_cpp3 < pos_cpp1);
  // Only the order differs: the same repulsion.
  EXPECT_LE((d.tau_coll - di.tau_coll).norm(), 1e-12);
  // 'project' needs the list.
  EXPECT_THROW(
      loadConfigString(
          "collision: {F_max: 30, d0: 0.1, zeta: 0.5, max_pairs: 35, priority: project}\n"
          "transition: {z1: 0.05, z2: 0.13}\ncartesian: {enabled: false, K_t: 0, K_r: 0}\n",
          "inline.yaml"),
      tauguard::ConfigError);
}

}  // namespace tauguard::controller
