#include "controller/obstacle_fade.hpp"

#include <algorithm>
#include <stdexcept>

#include "services/collision/pair_geometry.hpp"

namespace tauguard::controller {

double fadeWeight(double phi) {
  const double x = std::clamp(phi, 0.0, 1.0);
  return 1.0 - x * x * (3.0 - 2.0 * x);
}

ObstacleFade::ObstacleFade(const collision::CollisionModel& cm, double fade_time)
    : cm_(cm), T_(fade_time) {
  if (!(fade_time > 0.0)) throw std::invalid_argument("environment.fade_time must be > 0");
  collision::Obstacle box;  // allocates the scratch's FCL box once
  box.shape = collision::ObstacleShape::Box;
  box.half_extents = collision::Vec3::Constant(0.1);
  collision::placeObstacle(box, placed_);
}

int ObstacleFade::find(std::uint64_t source_id, std::uint32_t obstacle_id) const {
  for (int i = 0; i < n_; ++i)
    if (entries_[static_cast<std::size_t>(i)].source_id == source_id &&
        entries_[static_cast<std::size_t>(i)].obstacle_id == obstacle_id)
      return i;
  return -1;
}

double ObstacleFade::weight(std::uint64_t source_id, std::uint32_t obstacle_id) const {
  const int i = find(source_id, obstacle_id);
  return i < 0 ? 1.0 : fadeWeight(entries_[static_cast<std::size_t>(i)].phi);
}

int ObstacleFade::update(double t, std::span<const ContactPair> current,
                         std::span<const collision::Obstacle> obstacles, const model::Data& kin,
                         std::vector<ContactPair>& out) {
  const double dt = started_ ? std::max(0.0, t - t_last_) : 0.0;
  started_ = true;
  t_last_ = t;
  for (int i = 0; i < n_; ++i) entries_[static_cast<std::size_t>(i)].present = false;
  // This cycle's obstacles: present (volumes paired now are what a fade would re-evaluate).
  for (std::size_t k = 0; k < current.size(); ++k) {
    const ContactPair& p = current[k];
    int i = find(p.source_id, p.obstacle_id);
    if (i < 0) {
      if (n_ == kMaxFading) {
        ++overflow_;
        continue;
      }
      i = n_++;
      Entry& e = entries_[static_cast<std::size_t>(i)];
      e = Entry{};
      e.source_id = p.source_id;
      e.obstacle_id = p.obstacle_id;
    }
    Entry& e = entries_[static_cast<std::size_t>(i)];
    if (!e.present) e.n_volumes = 0;  // first pair of it this cycle: its volumes anew
    e.present = true;
    e.obstacle = obstacles[k];
    e.t_seen = t;
    if (e.n_volumes < kMaxVolumes) {
      e.volumes[static_cast<std::size_t>(e.n_volumes)] = p.volume_a;
      e.links[static_cast<std::size_t>(e.n_volumes)] = p.link_a;
      ++e.n_volumes;
    }
  }
  // Phases: towards 0 while present, towards 1 while absent; gone entries are dropped.
  for (int i = 0; i < n_;) {
    Entry& e = entries_[static_cast<std::size_t>(i)];
    e.phi = std::clamp(e.phi + (e.present ? -dt : dt) / T_, 0.0, 1.0);
    if (!e.present && e.phi >= 1.0) {
      e = entries_[static_cast<std::size_t>(--n_)];
      continue;
    }
    ++i;
  }
  out.clear();
  for (const ContactPair& p : current) {
    if (out.size() == out.capacity()) break;
    out.push_back(p);
    out.back().weight = weight(p.source_id, p.obstacle_id);
  }
  int fading = 0;
  for (int i = 0; i < n_; ++i) {
    const Entry& e = entries_[static_cast<std::size_t>(i)];
    if (e.present) continue;
    ++fading;
    collision::placeObstacle(e.obstacle.advanced(t - e.t_seen), placed_);
    for (int v = 0; v < e.n_volumes && out.size() < out.capacity(); ++v) {
      ContactPair p;
      p.volume_a = e.volumes[static_cast<std::size_t>(v)];
      p.link_a = e.links[static_cast<std::size_t>(v)];
      if (!collision::evaluateEnvironmentPair(cm_, kin, placed_, e.source_id, p)) continue;
      p.weight = fadeWeight(e.phi);
      out.push_back(p);
    }
  }
  return fading;
}

}  // namespace tauguard::controller
