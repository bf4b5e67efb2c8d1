// The pair matrix on a planar arm with spheres, where the closest approach of each link pair
// within the joint limits is known in closed form.
#include <gtest/gtest.h>

#include <cmath>

#include "services/fit/pair_matrix.hpp"
#include "services/model/kinematics.hpp"
#include "services/model/urdf_loader.hpp"

namespace tauguard::fit {
namespace {

// base (sphere r 0.05 at 0) + shield fixed to it (r 0.5 at 0); link1, link2, link3 of length 0.3
// about z; spheres r 0.05 at the middle of link1 and link2 and at the end of link3.
const char* kArm = R"(<robot name="arm">
  <link name="base"/><link name="shield"/><link name="link1"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="link2"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link><link name="link3"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="fix" type="fixed"><parent link="base"/><child link="shield"/></joint>
  <joint name="j1" type="revolute"><parent link="base"/><child link="link1"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="link1"/><child link="link2"/><axis xyz="0 0 1"/>
    <origin xyz="0.3 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j3" type="revolute"><parent link="link2"/><child link="link3"/><axis xyz="0 0 1"/>
    <origin xyz="0.3 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
</robot>)";

struct Sphere {
  const char* link;
  model::Vector3 center;
  double radius;
};
const Sphere kSpheres[] = {{"base", {0, 0, 0}, 0.05},
                           {"shield", {0, 0, 0}, 0.5},
                           {"link1", {0.15, 0, 0}, 0.05},
                           {"link2", {0.15, 0, 0}, 0.05},
                           {"link3", {0.3, 0, 0}, 0.05}};

struct Fixture {
  model::Model m = model::loadUrdfString(kArm, "arm.urdf");
  model::Data data{m};
  std::vector<int> links;
  Fixture() {
    for (const Sphere& s : kSpheres) links.push_back(m.linkIndex(s.link));
  }
  double distance(const Eigen::VectorXd& q, int la, int lb) {
    model::forwardKinematics(m, data, q);
    const Sphere *a = nullptr, *b = nullptr;
    for (const Sphere& s : kSpheres) {
      if (m.linkIndex(s.link) == la) a = &s;
      if (m.linkIndex(s.link) == lb) b = &s;
    }
    return (model::pointPosition(m, data, la, a->center) -
            model::pointPosition(m, data, lb, b->center))
               .norm() -
           a->radius - b->radius;
  }
  LinkPairDistances fn() {
    return [this](const Eigen::VectorXd& q, const std::vector<LinkPair>& pairs,
                  const std::vector<char>& wanted, std::vector<double>& d) {
      for (std::size_t i = 0; i < pairs.size(); ++i)
        if (wanted[i]) d[i] = distance(q, pairs[i].link_a, pairs[i].link_b);
    };
  }
  const PairStats& stats(const PairMatrix& pm, const char* a, const char* b) const {
    const int la = std::min(m.linkIndex(a), m.linkIndex(b)),
              lb = std::max(m.linkIndex(a), m.linkIndex(b));
    for (const PairStats& s : pm.pairs)
      if (s.pair.link_a == la && s.pair.link_b == lb) return s;
    throw std::runtime_error("no pair");
  }
};

TEST(PairMatrix, ClassifiesAgainstTheClosedFormClosestApproach) {
  Fixture f;
  PairMatrixOptions o;
  o.samples = 20000;
  o.margin = 0.15;
  const Eigen::VectorXd q_default = Eigen::Vector3d(0, 1, 3);  // link3 folded back
  const PairMatrix pm = computePairMatrix(f.m, f.links, f.fn(), q_default, o);
  ASSERT_EQ(pm.pairs.size(), 10u);
  // Adjacent: same body (base, shield) or one joint apart.
  for (auto [a, b] : {std::pair{"base", "shield"},
                      {"base", "link1"},
                      {"shield", "link1"},
                      {"link1", "link2"},
                      {"link2", "link3"}})
    EXPECT_EQ(f.stats(pm, a, b).reason, PairReason::Adjacent) << a << "-" << b;
  // base-link2: |(0.3, 0) + R(q2) (0.15, 0)| - 0.1 is smallest at |q2| = 1.
  const double closest = std::sqrt(0.09 + 0.0225 + 0.09 * std::cos(1.0)) - 0.1;
  const PairStats& b2 = f.stats(pm, "base", "link2");
  EXPECT_EQ(b2.reason, PairReason::Never);
  EXPECT_GE(b2.min_distance, closest - 1e-12);  // never below the true closest approach
  EXPECT_LT(b2.min_distance, closest + 2e-3);   // and found by the sampling
  // shield-link2: at most 0.45 - 0.55 < 0 apart: always in collision.
  EXPECT_EQ(f.stats(pm, "shield", "link2").reason, PairReason::Always);
  EXPECT_EQ(f.stats(pm, "shield", "link2").colliding, o.samples);
  // link1-link3 and base-link3: link3's end folds back over link1 and the base.
  EXPECT_EQ(f.stats(pm, "link1", "link3").reason, PairReason::Kept);
  EXPECT_EQ(f.stats(pm, "base", "link3").reason, PairReason::Kept);
  EXPECT_EQ(pm.adjacent, 5);
  EXPECT_EQ(pm.adjacent + pm.always + pm.never + pm.kept, 10);
  // Warned: the kept pairs penetrating at the default posture, by the distance itself.
  std::vector<std::pair<int, int>> expected, got;
  for (const PairStats& s : pm.pairs)
    if (s.reason == PairReason::Kept && f.distance(q_default, s.pair.link_a, s.pair.link_b) < 0)
      expected.emplace_back(s.pair.link_a, s.pair.link_b);
  for (const LinkPair& p : pm.colliding_at_default) got.emplace_back(p.link_a, p.link_b);
  EXPECT_EQ(got, expected);
  EXPECT_FALSE(expected.empty());
  const std::string srdf = srdfText(f.m, pm, o);
  EXPECT_NE(srdf.find("link1=\"base\" link2=\"link2\" reason=\"Never\""), std::string::npos)
      << srdf;
  EXPECT_NE(srdf.find("link1=\"shield\" link2=\"link2\" reason=\"Always\""), std::string::npos)
      << srdf;
  EXPECT_NE(srdf.find("link1=\"link2\" link2=\"link3\" reason=\"Adjacent\""), std::string::npos);
  EXPECT_EQ(srdf.find("link1=\"link1\" link2=\"link3\""), std::string::npos);  // kept
  EXPECT_EQ(srdf.find("link1=\"base\" link2=\"link3\""), std::string::npos);
}

TEST(PairMatrix, APairNeverFartherThanTheContactMarginIsAlwaysInContact) {
  // link1-link3 as nested volumes would be: between 2 and 8 mm apart in every posture (never
  // penetrating), the distance varying with q3. In contact at the default margin (1 cm), kept
  // when only penetration counts (contact_margin 0, MoveIt's "Always").
  Fixture f;
  const int l1 = f.m.linkIndex("link1"), l3 = f.m.linkIndex("link3");
  const LinkPairDistances base = f.fn();
  const LinkPairDistances nested = [&](const Eigen::VectorXd& q, const std::vector<LinkPair>& pairs,
                                       const std::vector<char>& wanted, std::vector<double>& d) {
    base(q, pairs, wanted, d);
    for (std::size_t i = 0; i < pairs.size(); ++i)
      if (pairs[i].link_a == std::min(l1, l3) && pairs[i].link_b == std::max(l1, l3))
        d[i] = 0.005 + 0.003 * std::sin(q[2]);
  };
  PairMatrixOptions o;
  o.samples = 2000;
  const PairMatrix in_contact = computePairMatrix(f.m, f.links, nested, Eigen::Vector3d(0, 0, 1), o);
  const PairStats& s = f.stats(in_contact, "link1", "link3");
  EXPECT_EQ(s.reason, PairReason::Always);
  EXPECT_EQ(s.colliding, 0);
  EXPECT_EQ(s.in_contact, o.samples);
  EXPECT_GE(s.min_distance, 0.002 - 1e-12);
  EXPECT_LE(s.max_distance, 0.008 + 1e-12);
  EXPECT_GT(s.max_distance - s.min_distance, 0.005);  // sampled over q3's range [-3, 3]
  EXPECT_NE(srdfText(f.m, in_contact, o).find("closer than 0.01 m in >= 95 % of the samples"),
            std::string::npos);
  o.contact_margin = 0.0;
  const PairMatrix penetration = computePairMatrix(f.m, f.links, nested, Eigen::Vector3d(0, 0, 1), o);
  EXPECT_EQ(f.stats(penetration, "link1", "link3").reason, PairReason::Kept);
  EXPECT_EQ(f.stats(penetration, "link1", "link3").in_contact, 0);
  // Just outside the margin in some postures: 5 mm +- 3 mm against a 6 mm margin is in contact
  // in about 70 % of the samples, below the 95 % of "always".
  o.contact_margin = 0.006;
  EXPECT_EQ(f.stats(computePairMatrix(f.m, f.links, nested, Eigen::Vector3d(0, 0, 1), o), "link1",
                    "link3")
                .reason,
            PairReason::Kept);
}

TEST(PairMatrix, SamplesInsideTheLimitsReproducibly) {
  Fixture f;
  std::uint64_t s1 = 5, s2 = 5;
  for (int i = 0; i < 1000; ++i) {
    const Eigen::VectorXd q = sampleConfiguration(f.m, s1);
    EXPECT_EQ(q, sampleConfiguration(f.m, s2));
    for (int k = 0; k < f.m.nv; ++k) {
      EXPECT_GE(q[k], f.m.joints[k].lower);
      EXPECT_LE(q[k], f.m.joints[k].upper);
    }
  }
  PairMatrixOptions bad;
  bad.always_fraction = 0;
  EXPECT_THROW(computePairMatrix(f.m, f.links, f.fn(), Eigen::Vector3d::Zero(), bad),
               std::invalid_argument);
  bad = {};
  bad.contact_margin = -0.001;
  EXPECT_THROW(computePairMatrix(f.m, f.links, f.fn(), Eigen::Vector3d::Zero(), bad),
               std::invalid_argument);
}

}  // namespace
}  // namespace tauguard::fit
