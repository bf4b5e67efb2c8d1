#include "collision_server/distance_query.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <tuple>

namespace tauguard::collision {

CollisionData::CollisionData(const model::Model& model, const CollisionModel& cm)
    : kin(model), placed(cm.volumes.size()), candidates(cm.pairs.size()), order(cm.pairs.size()) {
  const std::size_t nv = cm.volumes.size();
  int nb = 0;
  for (int body : cm.volume_body) nb = std::max(nb, body + 1);
  nb = std::max(nb, model.nv);
  // Body bounding spheres (body frame) around the volumes' bounding spheres; half-spaces excluded.
  std::vector<Vec3> lo(static_cast<std::size_t>(nb + 1), Vec3::Constant(1e300)),
      hi(lo.size(), Vec3::Constant(-1e300));
  std::vector<Vec3> c_body(nv);
  for (std::size_t i = 0; i < nv; ++i) {
    if (cm.volumes[i].type == VolumeType::Halfspace) continue;
    c_body[i] = cm.X_body_volume[i].act(cm.volumes[i].bs_center);
    const auto k = static_cast<std::size_t>(cm.volume_body[i] + 1);
    lo[k] = lo[k].cwiseMin(c_body[i]);
    hi[k] = hi[k].cwiseMax(c_body[i]);
  }
  body_center.assign(lo.size(), Vec3::Zero());
  body_radius.assign(lo.size(), -1.0);
  body_center_world.assign(lo.size(), Vec3::Zero());
  for (std::size_t k = 0; k < lo.size(); ++k)
    if (lo[k][0] <= hi[k][0]) body_center[k] = 0.5 * (lo[k] + hi[k]);
  for (std::size_t i = 0; i < nv; ++i) {
    if (cm.volumes[i].type == VolumeType::Halfspace) continue;
    const auto k = static_cast<std::size_t>(cm.volume_body[i] + 1);
    body_radius[k] =
        std::max(body_radius[k], (c_body[i] - body_center[k]).norm() + cm.volumes[i].bs_radius);
  }
  bs_world.assign(nv, Eigen::Vector4d::Zero());
  box_lo.assign(nv, Eigen::Vector4d::Constant(-1e300));
  box_hi.assign(nv, Eigen::Vector4d::Constant(1e300));
  // Pairs grouped by (body pair, half-space volume); pair order inside a group is kept.
  struct Key {
    int ba, bb, hs;
    bool operator<(const Key& o) const { return std::tie(ba, bb, hs) < std::tie(o.ba, o.bb, o.hs); }
  };
  std::vector<std::pair<Key, GroupPair>> all;
  all.reserve(cm.pairs.size());
  for (std::size_t k = 0; k < cm.pairs.size(); ++k) {
    const VolumePair& p = cm.pairs[k];
    const auto ua = static_cast<std::size_t>(p.a), ub = static_cast<std::size_t>(p.b);
    GroupPair g;
    g.pair = static_cast<int>(k);
    Key key{cm.volume_body[ua], cm.volume_body[ub], -1};
    if (cm.volumes[ua].type == VolumeType::Halfspace ||
        cm.volumes[ub].type == VolumeType::Halfspace) {
      const bool a_hs = cm.volumes[ua].type == VolumeType::Halfspace;
      g.a = a_hs ? p.a : p.b;
      g.b = a_hs ? p.b : p.a;
      g.radius_sum = cm.volumes[static_cast<std::size_t>(g.b)].bs_radius;
      key = {cm.volume_body[static_cast<std::size_t>(g.a)],
             cm.volume_body[static_cast<std::size_t>(g.b)], g.a};
    } else {
      g.a = p.a;
      g.b = p.b;
      g.radius_sum = cm.volumes[ua].bs_radius + cm.volumes[ub].bs_radius;
      if (key.bb < key.ba) std::swap(key.ba, key.bb);
    }
    all.emplace_back(key, g);
  }
  std::stable_sort(all.begin(), all.end(),
                   [](const auto& x, const auto& y) { return x.first < y.first; });
  group_pairs.reserve(all.size());
  for (std::size_t k = 0; k < all.size(); ++k) {
    if (k == 0 || all[k].first < all[k - 1].first || all[k - 1].first < all[k].first) {
      PairGroup g;
      g.body_a = all[k].first.ba;
      g.body_b = all[k].first.bb;
      g.halfspace = all[k].first.hs;
      g.begin = g.end = static_cast<int>(k);
      groups.push_back(g);
    }
    group_pairs.push_back(all[k].second);
    groups.back().end = static_cast<int>(k + 1);
  }
  const double d_rep = cm.options.reportingDistance();
  for (PairGroup& g : groups) {
    if (g.halfspace >= 0) {
      g.limit = d_rep + body_radius[static_cast<std::size_t>(g.body_b + 1)];
    } else {
      g.limit = d_rep + body_radius[static_cast<std::size_t>(g.body_a + 1)] +
                body_radius[static_cast<std::size_t>(g.body_b + 1)];
    }
  }
}

SsvResult pairDistance(const CollisionModel& cm, const CollisionData& data,
                       const VolumePair& pair) {
  const auto a = static_cast<std::size_t>(pair.a), b = static_cast<std::size_t>(pair.b);
  return volumeDistance(cm.volumes[a], data.placed[a], cm.volumes[b], data.placed[b], &cm.fcl[a],
                        &cm.fcl[b]);
}

namespace {

/// (distance, pair index) order on integers (no floating-point compare in the sort).
inline bool moreCritical(const CollisionData::SortKey& x, const CollisionData::SortKey& y) {
  return x.key < y.key || (x.key == y.key && x.pair < y.pair);
}

/// Maps a (non-NaN) double to an unsigned integer of the same order (-0 and +0 excepted).
inline std::uint64_t orderedBits(double d) {
  std::uint64_t u;
  std::memcpy(&u, &d, sizeof u);
  return (u >> 63) != 0 ? ~u : u | (std::uint64_t{1} << 63);
}

}  // namespace

const DistanceReport& computeDistancesFromKinematics(const model::Model& model,
                                                     const CollisionModel& cm,
                                                     CollisionData& data) {
  // Step 1: world geometry of every volume, and the bounding spheres (volumes, bodies).
  const std::size_t nv = cm.volumes.size();
  for (std::size_t i = 0; i < nv; ++i) {
    placeModelVolume(cm, data.kin, static_cast<int>(i), data.placed[i]);
    data.bs_world[i].head<3>() = data.placed[i].bs_center;
    data.bs_world[i][3] = cm.volumes[i].bs_radius;
    if (isSsv(cm.volumes[i].type)) {  // world AABB of the SSV: core vertices +- radius
      const SsvCore& c = data.placed[i].core;
      Eigen::Vector3d lo = c.v[0], hi = c.v[0];
      for (int j = 1; j < c.n; ++j) {
        lo = lo.cwiseMin(c.v[j]);
        hi = hi.cwiseMax(c.v[j]);
      }
      data.box_lo[i].head<3>() = lo.array() - cm.volumes[i].radius;
      data.box_hi[i].head<3>() = hi.array() + cm.volumes[i].radius;
    }
  }
  for (std::size_t k = 0; k < data.body_center.size(); ++k) {
    if (data.body_radius[k] < 0.0) continue;
    data.body_center_world[k] =
        k == 0 ? data.body_center[k] : data.kin.oMi[k - 1].act(data.body_center[k]);
  }
  // Steps 2 and 3: body-pair culling, volume bounding spheres, exact distance.
  DistanceReport& rep = data.report;
  rep.reporting_distance = cm.options.reportingDistance();
  const double d_rep = rep.reporting_distance;
  int nc = 0, checked = 0;
  const auto bodyIndex = [](int body) { return static_cast<std::size_t>(body + 1); };
  const CollisionData::GroupPair* gp = data.group_pairs.data();
  const Eigen::Vector4d* bs = data.bs_world.data();
  for (const CollisionData::PairGroup& g : data.groups) {
    const std::size_t kb = bodyIndex(g.body_b);
    if (g.halfspace >= 0) {
      // Height of the body sphere / volume spheres over the plane bounds d from below.
      const PlacedVolume& ph = data.placed[static_cast<std::size_t>(g.halfspace)];
      const Vec3 n = ph.oMv.R.col(2);
      const double off = n.dot(ph.oMv.p);
      if (n.dot(data.body_center_world[kb]) - off > g.limit) continue;
      for (int j = g.begin; j < g.end; ++j) {
        const CollisionData::GroupPair& p = gp[j];
        if (n.dot(bs[p.b].head<3>()) - off - p.radius_sum > d_rep) continue;
        ++checked;
        const SsvResult r = pairDistance(cm, data, cm.pairs[static_cast<std::size_t>(p.pair)]);
        if (r.distance <= d_rep) {
          data.candidates[static_cast<std::size_t>(nc)].pair = p.pair;
          data.candidates[static_cast<std::size_t>(nc)].result = r;
          ++nc;
        }
      }
      continue;
    }
    const std::size_t ka = bodyIndex(g.body_a);
    if ((data.body_center_world[ka] - data.body_center_world[kb]).squaredNorm() > g.limit * g.limit)
      continue;
    for (int j = g.begin; j < g.end; ++j) {
      const CollisionData::GroupPair& p = gp[j];
      const double lim = d_rep + p.radius_sum;
      if ((bs[p.a] - bs[p.b]).head<3>().squaredNorm() > lim * lim) continue;
      // Axis-aligned boxes: the largest gap along an axis is a lower bound of the distance
      // (boxes of non-SSV volumes are infinite, so this never culls them).
      const Eigen::Vector4d gap =
          (data.box_lo[static_cast<std::size_t>(p.a)] - data.box_hi[static_cast<std::size_t>(p.b)])
              .cwiseMax(data.box_lo[static_cast<std::size_t>(p.b)] -
                        data.box_hi[static_cast<std::size_t>(p.a)]);
      if (gap.head<3>().maxCoeff() > d_rep) continue;
      ++checked;
      const SsvResult r = pairDistance(cm, data, cm.pairs[static_cast<std::size_t>(p.pair)]);
      if (r.distance <= d_rep) {
        data.candidates[static_cast<std::size_t>(nc)].pair = p.pair;
        data.candidates[static_cast<std::size_t>(nc)].result = r;
        ++nc;
      }
    }
  }
  data.num_candidates = nc;
  rep.exact_checked = checked;
  rep.in_range = nc;
  // Step 4: the n_p most critical, sorted (on small keys).
  for (int i = 0; i < nc; ++i) {
    const CollisionData::Candidate& c = data.candidates[static_cast<std::size_t>(i)];
    data.order[static_cast<std::size_t>(i)] = {orderedBits(c.result.distance + 0.0), c.pair, i};
  }
  const int np = std::min(nc, cm.options.max_pairs);
  auto first = data.order.begin();
  if (nc > np) {
    std::nth_element(first, first + np, first + nc,
                     [](const CollisionData::SortKey& x, const CollisionData::SortKey& y) {
                       return moreCritical(x, y);
                     });
    rep.cutoff_distance = data.candidates[static_cast<std::size_t>(
                                              data.order[static_cast<std::size_t>(np)].candidate)]
                              .result.distance;
  } else {
    rep.cutoff_distance = d_rep;
  }
  std::sort(first, first + np,
            [](const CollisionData::SortKey& x, const CollisionData::SortKey& y) {
              return moreCritical(x, y);
            });
  rep.num_pairs = np;
  rep.overflow = nc - np;
  for (int i = 0; i < np; ++i) {
    const CollisionData::Candidate& c = data.candidates[static_cast<std::size_t>(
        data.order[static_cast<std::size_t>(i)].candidate)];
    const VolumePair& p = cm.pairs[static_cast<std::size_t>(c.pair)];
    fillContactPair(cm, p.a, p.b, data.placed[static_cast<std::size_t>(p.a)],
                    data.placed[static_cast<std::size_t>(p.b)], c.result,
                    rep.pairs[static_cast<std::size_t>(i)]);
  }
  (void)model;
  return rep;
}

const DistanceReport& computeDistances(const model::Model& model, const CollisionModel& cm,
                                       CollisionData& data,
                                       const Eigen::Ref<const model::VectorX>& q) {
  model::forwardKinematics(model, data.kin, q);
  return computeDistancesFromKinematics(model, cm, data);
}

}  // namespace tauguard::collision
