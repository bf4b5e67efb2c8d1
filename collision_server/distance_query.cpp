#include "collision_server/distance_query.hpp"

#include <algorithm>
#include <cmath>

namespace tauguard::collision {

CollisionData::CollisionData(const model::Model& model, const CollisionModel& cm)
    : kin(model), placed(cm.volumes.size()), candidates(cm.pairs.size()) {}

SsvResult pairDistance(const CollisionModel& cm, const CollisionData& data, const VolumePair& pair) {
  const auto a = static_cast<std::size_t>(pair.a), b = static_cast<std::size_t>(pair.b);
  return volumeDistance(cm.volumes[a], data.placed[a], cm.volumes[b], data.placed[b], &cm.fcl[a], &cm.fcl[b]);
}

namespace {

/// Lower bound of the pair's signed distance from the bounding spheres (step 2).
inline double boundingDistance(const CollisionModel& cm, const CollisionData& data, int a, int b) {
  const Volume& va = cm.volumes[static_cast<std::size_t>(a)];
  const Volume& vb = cm.volumes[static_cast<std::size_t>(b)];
  const PlacedVolume& pa = data.placed[static_cast<std::size_t>(a)];
  const PlacedVolume& pb = data.placed[static_cast<std::size_t>(b)];
  if (va.type == VolumeType::Halfspace) {
    const Vec3 n = pa.oMv.R.col(2);
    return n.dot(pb.bs_center - pa.oMv.p) - vb.bs_radius;
  }
  if (vb.type == VolumeType::Halfspace) {
    const Vec3 n = pb.oMv.R.col(2);
    return n.dot(pa.bs_center - pb.oMv.p) - va.bs_radius;
  }
  return (pa.bs_center - pb.bs_center).norm() - va.bs_radius - vb.bs_radius;
}

inline bool moreCritical(const CollisionData::Candidate& x, const CollisionData::Candidate& y) {
  return x.result.distance < y.result.distance || (x.result.distance == y.result.distance && x.pair < y.pair);
}

}  // namespace

const DistanceReport& computeDistancesFromKinematics(const model::Model& model, const CollisionModel& cm,
                                                     CollisionData& data) {
  // Step 1: world geometry of every volume.
  const std::size_t nv = cm.volumes.size();
  for (std::size_t i = 0; i < nv; ++i) {
    const int body = cm.volume_body[i];
    if (body < 0) {
      placeVolumeFrame(cm.volumes[i], cm.X_body_volume[i], data.placed[i]);  // base = world
    } else {
      placeVolumeFrame(cm.volumes[i], data.kin.oMi[static_cast<std::size_t>(body)] * cm.X_body_volume[i],
                       data.placed[i]);
    }
  }
  // Steps 2 and 3.
  DistanceReport& rep = data.report;
  rep.reporting_distance = cm.options.reportingDistance();
  const double d_rep = rep.reporting_distance;
  int nc = 0, checked = 0;
  for (std::size_t k = 0; k < cm.pairs.size(); ++k) {
    const VolumePair& p = cm.pairs[k];
    if (boundingDistance(cm, data, p.a, p.b) > d_rep) continue;
    ++checked;
    const SsvResult r = pairDistance(cm, data, p);
    if (r.distance <= d_rep) {
      data.candidates[static_cast<std::size_t>(nc)].pair = static_cast<int>(k);
      data.candidates[static_cast<std::size_t>(nc)].result = r;
      ++nc;
    }
  }
  data.num_candidates = nc;
  rep.exact_checked = checked;
  rep.in_range = nc;
  // Step 4: the n_p most critical, sorted.
  const int np = std::min(nc, cm.options.max_pairs);
  auto first = data.candidates.begin();
  if (nc > np) {
    std::nth_element(first, first + np, first + nc, moreCritical);
    rep.cutoff_distance = data.candidates[static_cast<std::size_t>(np)].result.distance;
  } else {
    rep.cutoff_distance = d_rep;
  }
  std::sort(first, first + np, moreCritical);
  rep.num_pairs = np;
  rep.overflow = nc - np;
  for (int i = 0; i < np; ++i) {
    const CollisionData::Candidate& c = data.candidates[static_cast<std::size_t>(i)];
    const VolumePair& p = cm.pairs[static_cast<std::size_t>(c.pair)];
    const Volume& va = cm.volumes[static_cast<std::size_t>(p.a)];
    const Volume& vb = cm.volumes[static_cast<std::size_t>(p.b)];
    ContactPair& out = rep.pairs[static_cast<std::size_t>(i)];
    out.volume_a = p.a;
    out.volume_b = p.b;
    out.link_a = va.link;
    out.link_b = vb.link;
    out.body_a = cm.volume_body[static_cast<std::size_t>(p.a)];
    out.body_b = cm.volume_body[static_cast<std::size_t>(p.b)];
    out.point_a = c.result.x_a;
    out.point_b = c.result.x_b;
    out.normal = c.result.normal;
    out.distance = c.result.distance;
    // Link frames: oMlink = oMv * X_link_volume^-1.
    const SE3 oMla = data.placed[static_cast<std::size_t>(p.a)].oMv * va.X_link_volume.inverse();
    const SE3 oMlb = data.placed[static_cast<std::size_t>(p.b)].oMv * vb.X_link_volume.inverse();
    out.point_a_link.noalias() = oMla.R.transpose() * (out.point_a - oMla.p);
    out.point_b_link.noalias() = oMlb.R.transpose() * (out.point_b - oMlb.p);
  }
  (void)model;
  return rep;
}

const DistanceReport& computeDistances(const model::Model& model, const CollisionModel& cm, CollisionData& data,
                                       const Eigen::Ref<const model::VectorX>& q) {
  model::forwardKinematics(model, data.kin, q);
  return computeDistancesFromKinematics(model, cm, data);
}

}  // namespace tauguard::collision
