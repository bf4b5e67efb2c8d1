#include "collision_server/environment_query.hpp"

#include <algorithm>
#include <bit>
#include <cstring>
#include <limits>

namespace tauguard::collision {

namespace {

inline std::uint64_t orderedBits(double d) {
  std::uint64_t u;
  std::memcpy(&u, &d, sizeof u);
  return (u >> 63) != 0 ? ~u : u | (std::uint64_t{1} << 63);
}

inline bool moreCritical(const EnvironmentData::SortKey& x, const EnvironmentData::SortKey& y) {
  return x.key < y.key || (x.key == y.key && x.tie < y.tie);
}

}  // namespace

EnvironmentData::EnvironmentData(const CollisionModel& cm) {
  int nb = 0;
  for (int body : cm.volume_body) nb = std::max(nb, body + 2);
  body_begin.assign(static_cast<std::size_t>(nb + 1), 0);
  for (int v : cm.environment_volumes)
    ++body_begin[static_cast<std::size_t>(cm.volume_body[static_cast<std::size_t>(v)] + 2)];
  for (std::size_t k = 1; k < body_begin.size(); ++k) body_begin[k] += body_begin[k - 1];
  body_volumes.assign(cm.environment_volumes.size(), -1);
  std::vector<int> fill(body_begin.begin(), body_begin.end());
  for (int v : cm.environment_volumes)  // volume order kept within a body
    body_volumes[static_cast<std::size_t>(
        fill[static_cast<std::size_t>(cm.volume_body[static_cast<std::size_t>(v)] + 1)]++)] = v;
  const std::size_t cap = cm.environment_volumes.size() * kMaxObstacleSources * kMaxObstacles;
  candidates.resize(cap);
  order.resize(cap);
  for (std::size_t k = 0; k + 1 < body_begin.size(); ++k)
    if (body_begin[k] != body_begin[k + 1]) bodies.push_back(static_cast<int>(k));
  for (auto* a : {&body_x, &body_y, &body_z, &body_r, &body_gap}) a->assign(bodies.size(), 0.0);
  body_pass.assign(body_begin.size(), -1);
  volume_pass.assign(body_volumes.size() + 1, -1);
}

const EnvironmentReport& computeEnvironmentDistances(const CollisionModel& cm,
                                                     const CollisionData& self,
                                                     const ObstacleWorld& world,
                                                     EnvironmentData& env) {
  EnvironmentReport& rep = env.report;
  const double d_rep = cm.options.reportingDistance();
  rep.reporting_distance = d_rep;
  rep.obstacles = world.size();
  int nc = 0, checked = 0;
  // Step 0, once per query: the box around every environment volume (their boxes of this q);
  // an obstacle whose box is farther from it than the reporting distance on one axis meets
  // no volume (the same gap test as step 2, for all of them at once).
  Vec3 robot_lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 robot_hi = -robot_lo;
  for (int v : cm.environment_volumes) {
    const auto uv = static_cast<std::size_t>(v);
    robot_lo = robot_lo.cwiseMin(self.box_lo[uv].head<3>());
    robot_hi = robot_hi.cwiseMax(self.box_hi[uv].head<3>());
  }
  const int nbody = static_cast<int>(env.bodies.size());
  double* __restrict bx = env.body_x.data();
  double* __restrict by = env.body_y.data();
  double* __restrict bz = env.body_z.data();
  double* __restrict br = env.body_r.data();
  double* __restrict gap2 = env.body_gap.data();
  for (int b = 0; b < nbody; ++b) {
    const auto k = static_cast<std::size_t>(env.bodies[static_cast<std::size_t>(b)]);
    bx[b] = self.body_center_world[k].x();
    by[b] = self.body_center_world[k].y();
    bz[b] = self.body_center_world[k].z();
    br[b] = self.body_radius[k];
  }
  const ObstacleBounds* bounds = world.bounds();
  int* body_pass = env.body_pass.data();
  int* volume_pass = env.volume_pass.data();
  for (int oi = 0; oi < world.size(); ++oi) {
    const ObstacleBounds& o = bounds[oi];  // the PlacedObstacle only for exact distances
    if ((robot_lo - o.box_hi).cwiseMax(o.box_lo - robot_hi).maxCoeff() > d_rep) continue;
    // Step 1: the bodies' spheres (CollisionData's body index k: body k - 1, 0 = base), the
    // passing ones listed without a branch on the outcome.
    const double ox = o.bs_center.x(), oy = o.bs_center.y(), oz = o.bs_center.z();
    const double lim0 = d_rep + o.bs_radius;
    using Arr = Eigen::Map<Eigen::ArrayXd>;  // Eigen's packets: two bodies per instruction
    Arr(gap2, nbody) = (Arr(bx, nbody) - ox).square() + (Arr(by, nbody) - oy).square() +
                       (Arr(bz, nbody) - oz).square() - (Arr(br, nbody) + lim0).square();
    int nb = 0;
    for (int b = 0; b < nbody; ++b) {
      body_pass[nb] = env.bodies[static_cast<std::size_t>(b)];
      nb += gap2[b] <= 0.0 ? 1 : 0;
    }
    // Step 2: their volumes' spheres, then the boxes' largest axis gap (listed the same way).
    int nv = 0;
    for (int b = 0; b < nb; ++b) {
      const std::size_t k = static_cast<std::size_t>(body_pass[b]);
      for (int j = env.body_begin[k]; j < env.body_begin[k + 1]; ++j) {
        const int v = env.body_volumes[static_cast<std::size_t>(j)];
        const auto uv = static_cast<std::size_t>(v);
        const double lim = d_rep + self.bs_world[uv][3] + o.bs_radius;
        const Vec3 gap =
            (self.box_lo[uv].head<3>() - o.box_hi).cwiseMax(o.box_lo - self.box_hi[uv].head<3>());
        const bool pass = ((self.bs_world[uv].head<3>() - o.bs_center).squaredNorm() <= lim * lim) &
                          (gap.maxCoeff() <= d_rep);
        volume_pass[nv] = v;
        nv += pass ? 1 : 0;
      }
    }
    // Step 3: the exact distances.
    const PlacedObstacle& po = world.placed(oi);
    for (int i = 0; i < nv; ++i) {
      const int v = volume_pass[i];
      const auto uv = static_cast<std::size_t>(v);
      ++checked;
      const SsvResult r = obstacleDistance(cm.volumes[uv], self.placed[uv], cm.fcl[uv], po);
      if (r.distance <= d_rep) {
        EnvironmentData::Candidate& c = env.candidates[static_cast<std::size_t>(nc++)];
        c.volume = v;
        c.obstacle = oi;
        c.result = r;
      }
    }
  }
  rep.exact_checked = checked;
  rep.in_range = nc;
  const int nvol = static_cast<int>(cm.volumes.size());
  for (int i = 0; i < nc; ++i) {
    const EnvironmentData::Candidate& c = env.candidates[static_cast<std::size_t>(i)];
    env.order[static_cast<std::size_t>(i)] = {orderedBits(c.result.distance + 0.0),
                                              c.obstacle * nvol + c.volume, i};
  }
  const int np = std::min(nc, cm.options.max_environment_pairs);
  auto first = env.order.begin();
  if (nc > np) {
    std::nth_element(first, first + np, first + nc, moreCritical);
    rep.cutoff_distance =
        env.candidates[static_cast<std::size_t>(env.order[static_cast<std::size_t>(np)].candidate)]
            .result.distance;
  } else {
    rep.cutoff_distance = d_rep;
  }
  std::sort(first, first + np, moreCritical);
  rep.num_pairs = np;
  rep.overflow = nc - np;
  for (int i = 0; i < np; ++i) {
    const EnvironmentData::Candidate& c =
        env.candidates[static_cast<std::size_t>(env.order[static_cast<std::size_t>(i)].candidate)];
    const PlacedObstacle& o = world.placed(c.obstacle);
    const ObstacleSet* set = world.sourceSet(o.source);
    fillEnvironmentPair(cm, c.volume, self.placed[static_cast<std::size_t>(c.volume)], o,
                        set ? set->source_id : 0, c.result, rep.pairs[static_cast<std::size_t>(i)]);
    rep.obstacle[static_cast<std::size_t>(i)] = c.obstacle;
  }
  return rep;
}

}  // namespace tauguard::collision
