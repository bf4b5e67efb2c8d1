#pragma once
/// \file
/// The whole system in one process, without DDS, cycle for cycle what the lockstep services
/// do: simulator (MuJoCo) -> collision query -> controller (law (45)) -> bridge core (safety,
/// limits) -> simulator. Used by `tauguard demo --inproc`, the experiments' --inproc mode and
/// as the reference the multi-process tests compare against.
///
/// Both lockstep forms (docs/collision.md "Lockstep forms"): same-state (state k's own report,
/// as `controller --lockstep`) and pipelined (state k - 1's report re-evaluated at q_k, as
/// `controller --lockstep --pipelined`: the real-time path, deterministic). The report goes
/// through the controller's ContactIntake as in the process, so the same rules pick it.
///
/// Obstacles (docs/obstacles.md): a scene that names an obstacle scene (`obstacles:`) is fed
/// into an ObstacleWorld from the same scripted scene as `tauguard obstacles` publishes, at sim
/// time (a set every 1 / rate_hz from t = 0, received at its sim time, expired on the sim
/// clock), and the environment class of the query goes with each report to the intake, as the
/// collision server sends it.

#include <memory>
#include <string>

#include "apps/obstacles/obstacle_scene.hpp"
#include "services/collision/collision_model.hpp"
#include "services/collision/obstacles.hpp"
#include "collision_server/distance_query.hpp"
#include "collision_server/environment_query.hpp"
#include "controller/controller_core.hpp"
#include "robot_bridge/bridge_core.hpp"
#include "robot_bridge/mujoco_robot.hpp"

namespace tauguard::pipeline {

struct InprocConfig {
  std::string robot = "justin19";  ///< collision_server::loadRobot form (name, yaml, urdf, dir)
  std::string controller_config;   ///< controller YAML
  std::string bridge_config;       ///< bridge YAML
  std::string scene;               ///< scene YAML ("" -> hold the initial pose)
  double lock_damping = 2.0;
  /// Which report serves state k: its own (same-state) or state k - 1's (pipelined; the first
  /// state then has none: lower tasks locked for one cycle, as the process).
  bool pipelined = false;
  /// Obstacle scene ("": the scene's `obstacles`, if it names one).
  std::string obstacles;
};

class InprocPipeline {
 public:
  explicit InprocPipeline(const InprocConfig& config);

  /// One cycle. Returns the applied torque.
  const Eigen::VectorXd& step();

  std::uint64_t seq() const { return seq_; }
  double time() const { return static_cast<double>(seq_) * bridge_config_.period; }
  double period() const { return bridge_config_.period; }
  const model::Model& model() const { return setup_.model; }
  const collision::CollisionModel& collisionModel() const { return setup_.collision; }
  /// The distance query's report of this cycle's state (in the pipelined form the controller
  /// used the previous one, re-evaluated).
  const collision::DistanceReport& report() const { return collision_data_->report; }
  const controller::ContactIntake& intake() const { return *intake_; }
  const controller::ControllerCore& controller() const { return *controller_; }
  const bridge::BridgeCore& bridge() const { return *bridge_; }
  const Eigen::VectorXd& q() const { return q_; }
  const Eigen::VectorXd& qd() const { return qd_; }
  const Eigen::VectorXd& commanded() const { return tau_cmd_; }
  const controller::Scene* scene() const { return scene_ ? &*scene_ : nullptr; }
  bridge::MujocoRobot& sim() { return *sim_; }
  /// The scripted obstacles fed (nullptr: none).
  const obstacles::ObstacleScene* obstacleScene() const {
    return obstacle_scene_ ? &*obstacle_scene_ : nullptr;
  }
  /// Sets fed so far; the last one and its sim time [ns] (valid when obstacleSets() > 0).
  std::uint64_t obstacleSets() const { return sets_fed_; }
  const collision::ObstacleSet& lastObstacleSet() const { return set_; }
  std::int64_t lastObstacleSetNs() const { return set_ns_; }
  /// The environment class of this cycle's query (empty without obstacles).
  const collision::EnvironmentReport* environmentReport() const {
    return env_data_ ? &env_data_->report : nullptr;
  }

 private:
  collision::RobotSetup setup_;
  std::optional<controller::Scene> scene_;
  controller::Config law_config_;
  bridge::BridgeConfig bridge_config_;
  std::unique_ptr<collision::CollisionData> collision_data_;
  std::unique_ptr<controller::ContactIntake> intake_;
  std::unique_ptr<controller::ControllerCore> controller_;
  std::unique_ptr<bridge::BridgeCore> bridge_;
  std::unique_ptr<bridge::MujocoRobot> sim_;
  Eigen::VectorXd q_, qd_, tau_meas_, tau_cmd_;
  std::uint64_t seq_ = 0;
  // Obstacles: the scripted scene, the world the query reads, the intake's input.
  std::optional<obstacles::ObstacleScene> obstacle_scene_;
  std::unique_ptr<collision::ObstacleWorld> world_;
  std::unique_ptr<collision::EnvironmentData> env_data_;
  collision::ObstacleSet set_;
  std::int64_t set_ns_ = 0, next_set_ns_ = 0;
  std::uint64_t sets_fed_ = 0;
  std::vector<ContactPair> env_pairs_;
  std::vector<collision::Obstacle> env_obstacles_;
};

}  // namespace tauguard::pipeline
