#include "controller_core.hpp"

#include <cmath>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>

#include "services/config/config_reader.hpp"
#include "services/model/dynamics.hpp"
#include "services/model/kinematics.hpp"

namespace tauguard::controller {
namespace {
/// The law's parameters with the scene's task link (scene.hpp: `task.link`) as level b's link.
Config withSceneTask(Config c, const Scene* scene, const model::Model& model) {
  if (!scene || scene->task_link.empty()) return c;
  checkSceneLinks(*scene, model);
  if (!c.cartesian.enabled)
    throw ConfigError(scene->source, scene->task_line, "task.link",
                      "the controller parameters have cartesian.enabled: false, so no task moves "
                      "the link '" +
                          scene->task_link + "'");
  c.cartesian.link = scene->task_link;
  return c;
}

Config lockedConfig(Config c) {
  c.cartesian.enabled = false;
  c.posture.enabled = false;
  return c;
}
}  // namespace

const char* lawFaultName(std::uint8_t bits) {
  switch (bits & (kInertiaNotPositiveDefinite | kImpedanceFailed)) {
    case kLawFaultNone:
      return "none";
    case kInertiaNotPositiveDefinite:
      return "M(q) not positive definite: safe torque g - D_safe q'";
    case kImpedanceFailed:
      return "impedance damping undefined: level b dropped";
    default:
      return "M(q) not positive definite and impedance failed: safe torque g - D_safe q'";
  }
}

void ControllerCore::recordFaults(std::uint8_t bits) {
  faults_.began = static_cast<std::uint8_t>(bits & ~faults_.faults);
  faults_.ended = static_cast<std::uint8_t>(faults_.faults & ~bits);
  faults_.faults = bits;
  faults_.inertia_cycles += (bits & kInertiaNotPositiveDefinite) != 0;
  faults_.impedance_cycles += (bits & kImpedanceFailed) != 0;
  faults_.fault_cycles += bits != kLawFaultNone;
}

ControllerCore::ControllerCore(const model::Model& model, const Config& config, const Scene* scene,
                               double period, double lock_damping,
                               const collision::CollisionModel* collision)
    : model_(model),
      config_(withSceneTask(config, scene, model)),
      locked_config_(lockedConfig(config_)),
      data_(model, config_),
      locked_data_(model, locked_config_),
      scene_(scene),
      period_(period),
      lock_damping_(lock_damping),
      q_posture_(Eigen::VectorXd::Zero(model.nv)),
      tau_(Eigen::VectorXd::Zero(model.nv)) {
  if (collision) {
    evaluator_.emplace(*collision);
    collision_ = collision;
    fade_.emplace(*collision, config.environment.fade_time);
    collision::Obstacle box;  // allocates the scratch's FCL box once
    box.shape = collision::ObstacleShape::Box;
    box.half_extents = collision::Vec3::Constant(0.1);
    collision::placeObstacle(box, placed_obstacle_);
  }
  evaluated_.reserve(ContactIntake::kMaxReportPairs);
  env_evaluated_.reserve(collision::kMaxEnvironmentPairsInReport);
  env_obstacles_.reserve(collision::kMaxEnvironmentPairsInReport);
  env_used_.reserve(static_cast<std::size_t>(ObstacleFade::kMaxFading * ObstacleFade::kMaxVolumes));
  shifted_.reserve(static_cast<std::size_t>(lawCapacity(config)) +
                   static_cast<std::size_t>(ObstacleFade::kMaxFading * ObstacleFade::kMaxVolumes));
  closest_.reserve(static_cast<std::size_t>(config.max_pairs) + 1);
  if (scene && !scene->q0.empty())
    q_posture_ = Eigen::Map<const Eigen::VectorXd>(scene->q0.data(), model.nv);
}

const Eigen::VectorXd& ControllerCore::compute(std::uint64_t seq,
                                               const Eigen::Ref<const Eigen::VectorXd>& q,
                                               const Eigen::Ref<const Eigen::VectorXd>& qd,
                                               Contacts contacts, const ContactReport& report) {
  if (!started_) {
    // Anchor the scene at the first state: the TCP's initial pose, the posture to hold.
    started_ = true;
    first_seq_ = seq;
    model::Data kin(model_);  // set-up only
    model::forwardKinematics(model_, kin, q);
    if (config_.cartesian.enabled) {
      const model::SE3 X = model::linkPlacement(model_, kin, data_.tcp_link);
      target_.p = X.p;
      target_.R = X.R;
      if (scene_) trajectory_.emplace(*scene_, X.p, X.R);
    }
    if (!scene_ || scene_->q0.empty()) q_posture_ = q;
  }
  scene_time_ = static_cast<double>(seq - first_seq_) * period_;
  if (trajectory_)
    target_ = trajectory_->at(scene_time_);
  else if (have_external_)
    target_ = external_target_;

  // Pairs reported only up to less than the law's reach would enter with a force: not usable.
  if (contacts != Contacts::None && !reportCoversLaw(report)) contacts = Contacts::None;
  // Every reported pair at this state's q (controller_core.hpp, "Re-evaluation at q_k").
  evaluated_.clear();
  const model::Data& kin = data_.model_data;
  if (contacts != Contacts::None) {
    bool ok = report.pairs.size() <= evaluated_.capacity();
    if (ok) evaluated_.assign(report.pairs.begin(), report.pairs.end());  // no allocation
    // The law's model update of this cycle, made here: its kinematics serve the re-evaluation.
    model::computeAll(model_, data_.model_data, q, qd);
    if (ok && evaluator_)
      for (std::size_t i = 0; i < evaluated_.size() && ok; ++i)
        ok = evaluator_->evaluate(kin, evaluated_[i]);
    // Environment pairs at q_k against their obstacles moved on by the report's age (docs/
    // obstacles.md); without the collision model they cannot be re-evaluated: not used.
    env_evaluated_.clear();
    env_obstacles_.clear();
    if (ok && collision_ && !report.environment.empty()) {
      const double age = seq >= report.seq ? static_cast<double>(seq - report.seq) * period_ : 0.0;
      for (std::size_t i = 0; i < report.environment.size() && ok; ++i) {
        env_obstacles_.push_back(report.environment_obstacles[i].advanced(age));
        collision::placeObstacle(env_obstacles_.back(), placed_obstacle_);
        env_evaluated_.push_back(report.environment[i]);
        ok = collision::evaluateEnvironmentPair(*collision_, kin, placed_obstacle_,
                                                report.environment[i].source_id,
                                                env_evaluated_.back());
      }
    }
    if (!ok) {
      ++rejected_reports_;
      evaluated_.clear();
      env_evaluated_.clear();
      env_obstacles_.clear();
      contacts = Contacts::None;
    }
  }
  contacts_ = contacts;
  min_distance_ = std::numeric_limits<double>::infinity();
  min_obstacle_distance_ = std::numeric_limits<double>::infinity();
  // The fade runs every cycle (its clock is the scene time): an obstacle absent now fades.
  env_used_.clear();
  if (fade_ && contacts != Contacts::None) {
    fade_->update(
        scene_time_, std::span<const ContactPair>(env_evaluated_.data(), env_evaluated_.size()),
        std::span<const collision::Obstacle>(env_obstacles_.data(), env_obstacles_.size()), kin,
        env_used_);
    for (const ContactPair& p : env_used_)
      min_obstacle_distance_ = std::min(min_obstacle_distance_, p.distance);
    // Truncation of the environment class, as for the self pairs (reach of its own class).
    if (report.environment_overflow > 0) {
      const double env_shift = std::max(
          0.0, reachDistance(config_, PairClass::Environment) - report.environment_cutoff_distance);
      for (ContactPair& p : env_used_) p.distance += env_shift;
    }
  }
  Targets targets;
  targets.cartesian = target_;
  targets.q_posture = &q_posture_;
  shift_ = 0.0;
  if (contacts == Contacts::None) {
    tau_ = step(model_, locked_config_, locked_data_, q, qd, {}, targets);
    recordFaults(locked_data_.faults);
    if (!locked_data_.safeTorque())
      tau_.noalias() -= lock_damping_ * qd;  // the safe torque is complete: no D_lock on top
    return saturateToEffort();
  }
  // Truncation without a jump. The server's: its report holds the n_p most critical pairs and
  // cutoff_distance is the distance of the closest one it left out. The controller's own, when
  // the report has more pairs than max_pairs: the closest max_pairs are kept and the cutoff is
  // the distance of the closest one left out (the (max_pairs+1)-th smallest). Every kept pair
  // is evaluated at d + (reach - cutoff), reach = max(d0, z2) of the law, so a pair crosses
  // either limit at a shifted distance >= reach: with zero force and activation. (Relative to
  // the law's reach, not the reporting distance: the report's margin beyond the reach, sized
  // for the closest approach within the maximum age, would otherwise weaken every force.)
  const std::span<const ContactPair> pairs(evaluated_.data(), evaluated_.size());
  const std::size_t cap = static_cast<std::size_t>(config_.max_pairs);
  double cutoff = report.overflow > 0 ? report.cutoff_distance : report.reporting_distance;
  double keep_below = std::numeric_limits<double>::infinity();
  for (const ContactPair& p : pairs) min_distance_ = std::min(min_distance_, p.distance);
  if (pairs.size() > cap) {
    closest_.clear();  // the cap + 1 smallest distances, ascending (insertion, no allocation)
    for (const ContactPair& p : pairs) {
      if (closest_.size() == cap + 1) {
        if (!(p.distance < closest_.back())) continue;
        closest_.back() = p.distance;
      } else {
        closest_.push_back(p.distance);
      }
      for (std::size_t k = closest_.size() - 1; k > 0 && closest_[k] < closest_[k - 1]; --k)
        std::swap(closest_[k], closest_[k - 1]);
    }
    keep_below = closest_[cap];
    cutoff = std::min(cutoff, keep_below);
  }
  shift_ = std::max(0.0, reachDistance(config_) - cutoff);
  shifted_.clear();
  for (const ContactPair& p : pairs) {
    if (pairs.size() > cap && !(p.distance < keep_below))
      continue;             // left out (at most cap are kept)
    shifted_.push_back(p);  // within the reserved capacity: no allocation
    shifted_.back().distance += shift_;
  }
  for (const ContactPair& p : env_used_) shifted_.push_back(p);  // reserved too
  // Reached only with contacts, so the model update above was made for this q.
  tau_ =
      stepAfterModelUpdate(model_, config_, data_, q, qd,
                           std::span<const ContactPair>(shifted_.data(), shifted_.size()), targets);
  recordFaults(data_.faults);
  return saturateToEffort();
}

const Eigen::VectorXd& ControllerCore::saturateToEffort() {
  bool saturated = false;
  for (int k = 0; k < model_.nv; ++k) {
    const double limit = model_.joints[static_cast<std::size_t>(k)].effort_limit;
    if (!(limit > 0)) continue;  // no limit in the URDF
    if (tau_[k] > limit) tau_[k] = limit, saturated = true;
    if (tau_[k] < -limit) tau_[k] = -limit, saturated = true;
  }
  saturated_cycles_ += saturated;
  return tau_;
}

std::string defaultCollisionModel(const std::string& urdf_path) {
  const std::filesystem::path urdf(urdf_path);
  std::filesystem::path yaml = urdf;
  yaml.replace_filename(urdf.stem().string() + ".collision.yaml");
  std::error_code ec;
  return std::filesystem::is_regular_file(yaml, ec) ? yaml.string() : urdf_path;
}

ReportReach reportReachOf(const model::Model& model, const collision::CollisionModel& cm,
                          const Config& config, int max_age, double period,
                          double approach_bound) {
  ReportReach reach;
  reach.law_reach = reachDistance(config);
  reach.reporting = cm.options.reportingDistance();
  reach.max_age = max_age;
  reach.period = period;
  reach.urdf_approach_speed =
      collision::maxApproachSpeed(model, cm, collision::urdfVelocityLimits(model));
  reach.approach_speed = approach_bound >= 0 ? approach_bound : reach.urdf_approach_speed;
  // The environment class: the robot side's point speed (the user's bound replaces it as for
  // the self pairs) plus the obstacles' own (environment.max_obstacle_speed).
  if (!cm.environment_volumes.empty()) {
    reach.environment_reach = reachDistance(config, PairClass::Environment);
    reach.environment_robot_speed =
        approach_bound >= 0
            ? approach_bound
            : collision::maxEnvironmentApproachSpeed(model, cm,
                                                     collision::urdfVelocityLimits(model));
    reach.obstacle_speed = config.environment.max_obstacle_speed;
  }
  return reach;
}

void checkReportReach(const ReportReach& r, const std::string& collision_file) {
  if (r.covers()) return;
  // The largest age both classes' reaches cover.
  auto ageCovered = [&](double reach, double speed) {
    if (r.reporting < reach - 1e-12) return 0;
    if (!(speed > 0.0) || !(r.period > 0.0)) return std::numeric_limits<int>::max();
    return static_cast<int>(std::floor((r.reporting - reach + 1e-12) / (speed * r.period)));
  };
  const int age_ok =
      std::min(ageCovered(r.law_reach, r.approach_speed),
               ageCovered(r.environment_reach, r.environment_robot_speed + r.obstacle_speed));
  const bool environment = r.neededEnvironment() > r.neededSelf();
  const double reach = environment ? r.environment_reach : r.law_reach;
  const double speed =
      environment ? r.environment_robot_speed + r.obstacle_speed : r.approach_speed;
  const double approach = speed * r.max_age * r.period;
  const std::string speeds =
      environment ? "(" + std::to_string(r.environment_robot_speed) + " m/s of the robot + " +
                        std::to_string(r.obstacle_speed) +
                        " m/s environment.max_obstacle_speed of the obstacles)"
                  : std::to_string(r.approach_speed) + " m/s";
  throw ConfigError(
      collision_file, 0, "reporting.margin",
      "the report reaches " + std::to_string(r.reporting) + " m but must cover max(d0, z2)" +
          (environment ? " of the environment class = " : " = ") + std::to_string(reach) +
          " m plus the closest approach within the maximum age (" + std::to_string(r.max_age) +
          " states x " + std::to_string(r.period) + " s x " + speeds + " = " +
          std::to_string(approach) + " m): raise the margin by at least " +
          std::to_string(r.needed() - r.reporting) + " m, or lower --max-contact-age to " +
          std::to_string(age_ok) +
          (environment ? " (or a smaller environment.max_obstacle_speed or --max-approach-speed "
                         "that the obstacles and the robot are known to respect)"
                       : " (or give a smaller --max-approach-speed the robot is known to "
                         "respect)"));
}

ContactIntake::ContactIntake(const model::Model& model, int max_age, std::int64_t budget_ns,
                             int lag)
    : model_(model), max_age_(max_age), lag_(lag), budget_ns_(budget_ns) {
  if (max_age < 0)
    throw std::invalid_argument("controller: the maximum contact age must be >= 0 states, got " +
                                std::to_string(max_age));
  if (budget_ns < 0)
    throw std::invalid_argument("controller: the contact budget must be >= 0, got " +
                                std::to_string(budget_ns) + " ns");
  if (lag < 0 || lag > max_age)
    throw std::invalid_argument("controller: the report lag must be in [0, max age " +
                                std::to_string(max_age) + "], got " + std::to_string(lag));
  held_.pairs.reserve(kMaxReportPairs);
  previous_.pairs.reserve(kMaxReportPairs);
  for (Held* h : {&held_, &previous_}) {
    h->environment.reserve(collision::kMaxEnvironmentPairsInReport);
    h->obstacles.reserve(collision::kMaxEnvironmentPairsInReport);
  }
}

bool ContactIntake::beginState(StateId state) {
  const bool restarted = have_state_ && state.session != state_.session;
  state_ = state;
  have_state_ = true;
  return restarted;
}

bool ContactIntake::valid(std::uint32_t n, std::span<const ContactPair> pairs, double reporting,
                          double cutoff) const {
  if (n > pairs.size() || n > kMaxReportPairs || !std::isfinite(reporting) ||
      !std::isfinite(cutoff))
    return false;
  const int links = static_cast<int>(model_.links.size());
  for (std::size_t p = 0; p < n; ++p) {
    const ContactPair& c = pairs[p];
    if (c.link_a < 0 || c.link_b < 0 || c.link_a >= links || c.link_b >= links ||
        !std::isfinite(c.distance))
      return false;
    if (!c.point_a.allFinite() || !c.point_b.allFinite() || !c.normal.allFinite()) return false;
  }
  return true;
}

bool ContactIntake::plausible(const ContactPair& c) const {
  if (volumes_.empty()) return true;
  const int volumes = static_cast<int>(volumes_.size());
  if (c.volume_a < 0 || c.volume_b < 0 || c.volume_a >= volumes || c.volume_b >= volumes)
    return false;
  const VolumeReach& a = volumes_[static_cast<std::size_t>(c.volume_a)];
  const VolumeReach& b = volumes_[static_cast<std::size_t>(c.volume_b)];
  if (a.link != c.link_a || b.link != c.link_b) return false;
  constexpr double kTolerance = 1e-6;  // [m] rounding of the server's geometry
  if (c.distance < -(a.depth + b.depth) - kTolerance) return false;
  if (!c.point_a_link.allFinite() || !c.point_b_link.allFinite()) return false;
  return (c.point_a_link - a.center_link).norm() <= a.radius + kTolerance &&
         (c.point_b_link - b.center_link).norm() <= b.radius + kTolerance;
}

PairsOffer ContactIntake::offer(StateId from, std::uint32_t n, std::span<const ContactPair> pairs,
                                double reporting_distance, double cutoff_distance,
                                std::uint32_t overflow) {
  if (!valid(n, pairs, reporting_distance, cutoff_distance)) {
    ++invalid_;
    return PairsOffer::Invalid;
  }
  if (have_state_ && from.session == state_.session && from.seq > state_.seq &&
      from.seq - state_.seq > kMaxLead) {
    ++invalid_;
    ++future_seq_;
    return PairsOffer::Invalid;
  }
  for (std::size_t p = 0; p < n; ++p)
    if (!plausible(pairs[p])) {
      ++invalid_;
      ++implausible_;
      return PairsOffer::Invalid;
    }
  const bool same_session = have_ && from.session == held_.id.session;
  // A report held before the first state of its session may be far ahead of it: not a report
  // that supersedes others (no lock-out by a future seq either way).
  const bool held_ahead = have_ && have_state_ && held_.id.session == state_.session &&
                          held_.id.seq > state_.seq && held_.id.seq - state_.seq > kMaxLead;
  const bool take = !have_ || held_ahead || (same_session && from.seq >= held_.id.seq) ||
                    (!same_session && have_state_ && from.session == state_.session);
  if (!take) return PairsOffer::Superseded;
  if (same_session && from.seq > held_.id.seq) {
    std::swap(held_, previous_);  // the held report becomes the previous one (no allocation)
    have_previous_ = true;
  } else if (!same_session) {
    have_previous_ = false;  // the first report, or another session's replaced
  }
  held_.pairs.resize(n);  // within the reserved capacity: no allocation
  for (std::size_t p = 0; p < n; ++p) {
    held_.pairs[p] = pairs[p];
    held_.pairs[p].body_a = model_.links[static_cast<std::size_t>(held_.pairs[p].link_a)].body;
    held_.pairs[p].body_b = model_.links[static_cast<std::size_t>(held_.pairs[p].link_b)].body;
  }
  held_.environment.clear();  // until offerEnvironment() gives this report's
  held_.obstacles.clear();
  held_.env_cutoff = reporting_distance;
  held_.env_overflow = 0;
  held_.id = from;
  held_.reporting = reporting_distance;
  held_.cutoff = cutoff_distance;
  held_.overflow = overflow;
  have_ = true;
  return PairsOffer::Taken;
}

bool ContactIntake::offerEnvironment(std::span<const ContactPair> pairs,
                                     std::span<const collision::Obstacle> obstacles,
                                     double cutoff_distance, std::uint32_t overflow) {
  bool ok = have_ && pairs.size() == obstacles.size() &&
            pairs.size() <= static_cast<std::size_t>(collision::kMaxEnvironmentPairsInReport) &&
            std::isfinite(cutoff_distance);
  const int links = static_cast<int>(model_.links.size());
  for (std::size_t p = 0; ok && p < pairs.size(); ++p) {
    const ContactPair& c = pairs[p];
    ok = c.link_a >= 0 && c.link_a < links && std::isfinite(c.distance) && c.normal.allFinite() &&
         c.velocity_b.allFinite();
    collision::ObstacleSet one;  // the set check, on this one primitive
    one.source[0] = 'x';
    one.lifetime_s = 1.0;
    one.n = 1;
    one.obstacles[0] = obstacles[p];
    ok = ok && one.check() == collision::ObstacleFault::kNone;
  }
  if (!ok) {
    ++invalid_;
    return false;
  }
  held_.environment.assign(pairs.begin(), pairs.end());  // within the reserved capacity
  for (ContactPair& c : held_.environment) {
    c.cls = PairClass::Environment;
    c.body_a = model_.links[static_cast<std::size_t>(c.link_a)].body;
    c.body_b = -1;
  }
  held_.obstacles.assign(obstacles.begin(), obstacles.end());
  // The reach's speed bound (docs/obstacles.md "Report reach with moving obstacles"): an
  // obstacle faster than it may have come closer unseen than the reach allows. Each obstacle
  // once per report (pairs of one obstacle are neighbours or not: compare with those before).
  bool any = false;
  Overspeed fastest;
  for (std::size_t p = 0; p < held_.environment.size(); ++p) {
    const double v = collision::obstacleSpeed(held_.obstacles[p]);
    if (!(v > max_obstacle_speed_)) continue;
    const ContactPair& c = held_.environment[p];
    bool seen = false;
    for (std::size_t j = 0; j < p && !seen; ++j)
      seen = held_.environment[j].source_id == c.source_id &&
             held_.environment[j].obstacle_id == c.obstacle_id;
    if (seen) continue;
    ++overspeed_obstacles_;
    any = true;
    if (v > fastest.speed) fastest = {c.source_id, c.obstacle_id, v};
  }
  if (any) {
    ++overspeed_reports_;
    last_overspeed_ = fastest;
  }
  held_.env_cutoff = cutoff_distance;
  held_.env_overflow = overflow;
  return true;
}

std::int64_t ContactIntake::waitLeft(std::int64_t start_ns, std::int64_t now_ns) const {
  if (haveCurrent()) return 0;
  return std::max<std::int64_t>(0, start_ns + budget_ns_ - now_ns);
}

bool ContactIntake::usable(const Held& h) const {
  const std::uint64_t k = state_.seq, lag = static_cast<std::uint64_t>(lag_);
  return h.id.session == state_.session && k >= lag && h.id.seq <= k - lag &&
         h.id.seq + static_cast<std::uint64_t>(max_age_) >= k;
}

Contacts ContactIntake::select(ContactReport& report) const {
  if (!have_ || !have_state_) return Contacts::None;
  const Held* h = usable(held_)                         ? &held_
                  : have_previous_ && usable(previous_) ? &previous_
                                                        : nullptr;
  if (h == nullptr) return Contacts::None;
  report.pairs = std::span<const ContactPair>(h->pairs.data(), h->pairs.size());
  report.reporting_distance = h->reporting;
  report.cutoff_distance = h->cutoff;
  report.overflow = static_cast<int>(h->overflow);
  report.environment = std::span<const ContactPair>(h->environment.data(), h->environment.size());
  report.environment_obstacles =
      std::span<const collision::Obstacle>(h->obstacles.data(), h->obstacles.size());
  report.environment_cutoff_distance = h->env_cutoff;
  report.environment_overflow = static_cast<int>(h->env_overflow);
  report.seq = h->id.seq;
  selected_seq_ = h->id.seq;
  return h->id.seq == state_.seq ? Contacts::Fresh : Contacts::Aged;
}

}  // namespace tauguard::controller
