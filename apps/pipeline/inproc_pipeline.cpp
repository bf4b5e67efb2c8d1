#include "inproc_pipeline.hpp"

#include <cmath>
#include <stdexcept>

#include "controller/parameters.hpp"
#include "services/common/paths.hpp"

namespace tauguard::pipeline {

namespace {
constexpr std::uint64_t kSession = 1;  ///< one bridge session in process
}  // namespace

InprocPipeline::InprocPipeline(const InprocConfig& c)
    : setup_(collision::loadRobot(c.robot)),
      bridge_config_(bridge::loadBridgeConfig(c.bridge_config.empty() ? configDir() + "/bridge.yaml"
                                                                      : c.bridge_config)) {
  const model::Model& m = setup_.model;
  if (!c.scene.empty()) scene_ = controller::loadScene(c.scene, m.nv);
  // Controller parameters: given, else the scene's, else the default file.
  std::string law_path = c.controller_config;
  if (law_path.empty() && scene_) law_path = scene_->controller_config;
  if (law_path.empty()) law_path = configDir() + "/controller.yaml";
  law_config_ = controller::loadConfigFile(law_path);
  if (setup_.collision.options.reportingDistance() < controller::reachDistance(law_config_))
    throw std::invalid_argument(
        setup_.collision.source + ": reports pairs up to " +
        std::to_string(setup_.collision.options.reportingDistance()) + " m, but " + law_path +
        " acts up to max(d0, z2) = " + std::to_string(controller::reachDistance(law_config_)) +
        " m: raise the collision model's d0/z2/margin");
  collision_data_ = std::make_unique<collision::CollisionData>(m, setup_.collision);
  controller_ = std::make_unique<controller::ControllerCore>(
      m, law_config_, scene_ ? &*scene_ : nullptr, bridge_config_.period, c.lock_damping,
      &setup_.collision);
  // Lockstep: every report arrives; the pipelined form uses the one of the state before.
  intake_ = std::make_unique<controller::ContactIntake>(
      m, c.pipelined ? 1 : 0, controller::ContactIntake::kLockstepBudgetNs, c.pipelined ? 1 : 0);
  bridge_ = std::make_unique<bridge::BridgeCore>(m, bridge_config_);
  sim_ = std::make_unique<bridge::MujocoRobot>(setup_.urdf_path, bridge_config_.period);
  sim_->configure(m);
  q_ = qd_ = tau_meas_ = tau_cmd_ = Eigen::VectorXd::Zero(m.nv);
  if (scene_ && !scene_->q0.empty())
    sim_->setState(Eigen::Map<const Eigen::VectorXd>(scene_->q0.data(), m.nv),
                   Eigen::VectorXd::Zero(m.nv));
  const std::string obstacles = !c.obstacles.empty() ? c.obstacles
                                : scene_             ? scene_->obstacles
                                                     : std::string();
  if (!obstacles.empty()) {
    obstacle_scene_ = obstacles::loadObstacleScene(obstacles);
    world_ = std::make_unique<collision::ObstacleWorld>();
    env_data_ = std::make_unique<collision::EnvironmentData>(setup_.collision);
    env_pairs_.resize(collision::kMaxEnvironmentPairsInReport);
    env_obstacles_.resize(collision::kMaxEnvironmentPairsInReport);
  }
}

const Eigen::VectorXd& InprocPipeline::step() {
  const model::Model& m = setup_.model;
  sim_->read(q_, qd_, tau_meas_);
  bridge_->beginCycle(seq_);
  intake_->beginState({kSession, seq_});
  const collision::DistanceReport& r =
      collision::computeDistances(m, setup_.collision, *collision_data_, q_);
  const controller::PairsOffer offered = intake_->offer(
      {kSession, seq_}, static_cast<std::uint32_t>(r.num_pairs),
      std::span<const ContactPair>(r.pairs.data(), static_cast<std::size_t>(r.num_pairs)),
      r.reporting_distance, r.cutoff_distance, static_cast<std::uint32_t>(r.overflow));
  if (obstacle_scene_) {
    // The source's sets at its rate on the sim clock, then the query's environment class with
    // the report, as the collision server does it for each state.
    const auto now_ns = static_cast<std::int64_t>(std::llround(time() * 1e9));
    if (now_ns >= next_set_ns_) {
      obstacles::sceneSetAt(*obstacle_scene_, time(), set_);
      set_.seq = sets_fed_++;
      set_.stamp_ns = set_ns_ = now_ns;
      world_->update(set_, now_ns);
      next_set_ns_ = static_cast<std::int64_t>(
          std::llround(static_cast<double>(sets_fed_) * 1e9 / obstacle_scene_->rate_hz));
    }
    world_->expire(now_ns);
    const collision::EnvironmentReport& env = collision::computeEnvironmentDistances(
        setup_.collision, *collision_data_, *world_, *env_data_);
    if (offered == controller::PairsOffer::Taken) {
      const auto ne = static_cast<std::size_t>(env.num_pairs);
      for (std::size_t p = 0; p < ne; ++p) {
        env_pairs_[p] = env.pairs[p];
        env_obstacles_[p] = world_->placed(env.obstacle[p]).obstacle;
      }
      if (!intake_->offerEnvironment(
              std::span<const ContactPair>(env_pairs_.data(), ne),
              std::span<const collision::Obstacle>(env_obstacles_.data(), ne), env.cutoff_distance,
              static_cast<std::uint32_t>(env.overflow)))
        throw std::logic_error("the in-process environment report was refused");
    }
  }
  controller::ContactReport report;
  const controller::Contacts contacts = intake_->select(report);
  tau_cmd_ = controller_->compute(seq_, q_, qd_, contacts, report);
  bridge_->offerCommand(seq_, static_cast<std::uint32_t>(m.nv), tau_cmd_.data());
  const Eigen::VectorXd& tau = bridge_->update(q_, qd_);
  sim_->write(tau);
  ++seq_;
  return tau;
}

}  // namespace tauguard::pipeline
