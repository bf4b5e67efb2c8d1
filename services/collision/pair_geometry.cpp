#include "services/collision/pair_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace tauguard::collision {

void placeModelVolume(const CollisionModel& cm, const model::Data& kin, int v, PlacedVolume& out) {
  const auto i = static_cast<std::size_t>(v);
  const int body = cm.volume_body[i];
  if (body < 0)
    placeVolumeFrame(cm.volumes[i], cm.X_body_volume[i], out);  // the base is the world
  else
    placeVolumeFrame(cm.volumes[i], kin.oMi[static_cast<std::size_t>(body)] * cm.X_body_volume[i],
                     out);
}

void fillContactPair(const CollisionModel& cm, int a, int b, const PlacedVolume& pa,
                     const PlacedVolume& pb, const SsvResult& r, ContactPair& out) {
  const Volume& va = cm.volumes[static_cast<std::size_t>(a)];
  const Volume& vb = cm.volumes[static_cast<std::size_t>(b)];
  out.volume_a = a;
  out.volume_b = b;
  out.link_a = va.link;
  out.link_b = vb.link;
  out.body_a = cm.volume_body[static_cast<std::size_t>(a)];
  out.body_b = cm.volume_body[static_cast<std::size_t>(b)];
  out.point_a = r.x_a;
  out.point_b = r.x_b;
  out.normal = r.normal;
  out.distance = r.distance;
  // Link frames: p_link = X_link_volume * (oMv^-1 * p).
  out.point_a_link = va.X_link_volume.act(pa.oMv.R.transpose() * (out.point_a - pa.oMv.p));
  out.point_b_link = vb.X_link_volume.act(pb.oMv.R.transpose() * (out.point_b - pb.oMv.p));
}

void fillEnvironmentPair(const CollisionModel& cm, int a, const PlacedVolume& pa,
                         const PlacedObstacle& o, std::uint64_t source_id, const SsvResult& r,
                         ContactPair& out) {
  const Volume& va = cm.volumes[static_cast<std::size_t>(a)];
  out.volume_a = a;
  out.volume_b = -1;
  out.link_a = va.link;
  out.link_b = -1;
  out.body_a = cm.volume_body[static_cast<std::size_t>(a)];
  out.body_b = -1;
  out.point_a = r.x_a;
  out.point_b = r.x_b;
  out.normal = r.normal;
  out.distance = r.distance;
  out.point_a_link = va.X_link_volume.act(pa.oMv.R.transpose() * (out.point_a - pa.oMv.p));
  out.point_b_link = o.obstacle.oMo.R.transpose() * (out.point_b - o.obstacle.oMo.p);
  out.cls = PairClass::Environment;
  out.velocity_b = o.obstacle.velocityAt(out.point_b);
  out.source_id = source_id;
  out.obstacle_id = o.obstacle.id;
}

bool evaluateEnvironmentPair(const CollisionModel& cm, const model::Data& kin,
                             const PlacedObstacle& o, std::uint64_t source_id, ContactPair& p) {
  const int a = p.volume_a;
  if (a < 0 || a >= static_cast<int>(cm.volumes.size()) ||
      !std::binary_search(cm.environment_volumes.begin(), cm.environment_volumes.end(), a) ||
      cm.volumes[static_cast<std::size_t>(a)].link != p.link_a)
    return false;
  PlacedVolume pa;
  placeModelVolume(cm, kin, a, pa);
  const SsvResult r = obstacleDistance(cm.volumes[static_cast<std::size_t>(a)], pa,
                                       cm.fcl[static_cast<std::size_t>(a)], o);
  fillEnvironmentPair(cm, a, pa, o, source_id, r, p);
  return true;
}

PairEvaluator::PairEvaluator(const CollisionModel& cm)
    : cm_(cm), nv_(static_cast<int>(cm.volumes.size())) {
  checked_.assign(static_cast<std::size_t>(nv_) * static_cast<std::size_t>(nv_), 0);
  for (const VolumePair& p : cm.pairs) {
    checked_[static_cast<std::size_t>(p.a * nv_ + p.b)] = 1;
    checked_[static_cast<std::size_t>(p.b * nv_ + p.a)] = 1;
  }
}

bool PairEvaluator::checked(int a, int b) const {
  if (a < 0 || b < 0 || a >= nv_ || b >= nv_) return false;
  return checked_[static_cast<std::size_t>(a * nv_ + b)] != 0;
}

bool PairEvaluator::evaluate(const model::Data& kin, ContactPair& p) const {
  const int a = p.volume_a, b = p.volume_b;
  if (!checked(a, b)) return false;
  if (cm_.volumes[static_cast<std::size_t>(a)].link != p.link_a ||
      cm_.volumes[static_cast<std::size_t>(b)].link != p.link_b)
    return false;
  PlacedVolume pa, pb;
  placeModelVolume(cm_, kin, a, pa);
  placeModelVolume(cm_, kin, b, pb);
  const auto ua = static_cast<std::size_t>(a), ub = static_cast<std::size_t>(b);
  const SsvResult r =
      volumeDistance(cm_.volumes[ua], pa, cm_.volumes[ub], pb, &cm_.fcl[ua], &cm_.fcl[ub]);
  fillContactPair(cm_, a, b, pa, pb, r, p);
  return true;
}

std::vector<double> urdfVelocityLimits(const model::Model& model) {
  std::vector<double> w(static_cast<std::size_t>(model.nv));
  for (int k = 0; k < model.nv; ++k) {
    const model::JointInfo& j = model.joints[static_cast<std::size_t>(k)];
    if (!(j.velocity_limit > 0.0) || !std::isfinite(j.velocity_limit))
      throw std::invalid_argument(model.source + ": joint '" + j.name +
                                  "' has no velocity limit: the closest approach within the "
                                  "maximum contact age cannot be bounded from the URDF (give "
                                  "the approach speed bound instead)");
    w[static_cast<std::size_t>(k)] = j.velocity_limit;
  }
  return w;
}

namespace {

/// Largest speed of any point of volume \p v when the joints from its body down to (not
/// including) body \p stop move at \p w. The lever of joint k: fixed translations of the
/// bodies between k and the volume's body (plus prismatic travel), then the volume's bounding
/// sphere.
double volumeSpeedBound(const model::Model& model, const CollisionModel& cm, int v, int stop,
                        const std::vector<double>& w) {
  const auto iv = static_cast<std::size_t>(v);
  const int body = cm.volume_body[iv];
  if (body < 0) return 0.0;
  if (cm.volumes[iv].type == VolumeType::Halfspace)
    throw std::invalid_argument(cm.source + ": volume '" + cm.volumes[iv].name +
                                "' is a half-space on a moving link: its closest approach speed "
                                "is unbounded");
  double lever =
      cm.X_body_volume[iv].act(cm.volumes[iv].bs_center).norm() + cm.volumes[iv].bs_radius;
  double speed = 0.0;
  for (int k = body; k >= 0 && k != stop; k = model.parent[static_cast<std::size_t>(k)]) {
    const auto uk = static_cast<std::size_t>(k);
    const model::JointInfo& j = model.joints[uk];
    if (j.type == model::JointType::Prismatic) {
      speed += w[uk];
      const double travel = std::max(std::abs(j.lower), std::abs(j.upper));
      if (!std::isfinite(travel))
        throw std::invalid_argument(model.source + ": prismatic joint '" + j.name +
                                    "' has no position limits: the approach speed is unbounded");
      lever += travel;  // the body's origin moves along the axis by at most this
    } else {
      speed += w[uk] * lever;  // |w x (p - o_k)| <= w |p - o_k| <= w lever
    }
    lever += model.X_parent_joint[uk].p.norm();  // from k's origin to its parent's
  }
  return speed;
}

}  // namespace

double maxApproachSpeed(const model::Model& model, const CollisionModel& cm,
                        const std::vector<double>& joint_speed) {
  if (joint_speed.size() != static_cast<std::size_t>(model.nv))
    throw std::invalid_argument("maxApproachSpeed: " + std::to_string(joint_speed.size()) +
                                " joint speeds for " + std::to_string(model.nv) + " joints");
  double worst = 0.0;
  for (const VolumePair& p : cm.pairs) {
    const int ba = cm.volume_body[static_cast<std::size_t>(p.a)];
    const int bb = cm.volume_body[static_cast<std::size_t>(p.b)];
    const int stop = (ba >= 0 && bb >= 0) ? model.branchOff(ba, bb) : -1;
    worst = std::max(worst, volumeSpeedBound(model, cm, p.a, stop, joint_speed) +
                                volumeSpeedBound(model, cm, p.b, stop, joint_speed));
  }
  return worst;
}

double maxEnvironmentApproachSpeed(const model::Model& model, const CollisionModel& cm,
                                   const std::vector<double>& joint_speed) {
  if (joint_speed.size() != static_cast<std::size_t>(model.nv))
    throw std::invalid_argument("maxEnvironmentApproachSpeed: " +
                                std::to_string(joint_speed.size()) + " joint speeds for " +
                                std::to_string(model.nv) + " joints");
  double worst = 0.0;
  for (int v : cm.environment_volumes)
    worst = std::max(worst, volumeSpeedBound(model, cm, v, -1, joint_speed));
  return worst;
}

}  // namespace tauguard::collision
