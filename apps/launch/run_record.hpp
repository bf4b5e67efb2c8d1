#pragma once
/// \file
/// A run's record (demo, experiments): one row per control cycle, written as CSV, summarised
/// as JSON and plotted with gnuplot.

#include <Eigen/Core>

#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "services/collision/collision_model.hpp"
#include "services/collision/obstacles.hpp"
#include "collision_server/distance_query.hpp"

namespace tauguard::cli {

struct RunRow {
  double t = 0;  ///< scene time [s]
  double link_distance =
      0;  ///< distance between the two watched links (e.g. the hands) [m], < 0: penetration
  /// Smallest reported pair distance [m] (< 0: penetration); NaN when no pair was in range or
  /// the cycle's status is unknown (written as an empty field).
  double min_distance = std::numeric_limits<double>::quiet_NaN();
  int n_pairs = 0;
  double a[3] = {0, 0, 0};  ///< activations of the three most critical pairs
  double r_sec = 1, tau_sec = 0, tau_sec_proj = 0;
  int contacts = 0, bridge_mode = 0;
  /// Obstacles (a scene with obstacles): the smallest robot-obstacle distance [m] at this state
  /// (ObstacleDistance; NaN: no live obstacle), the largest activation of an environment pair
  /// the controller used (status pairs with link_b < 0) and their count.
  double obstacle_distance = std::numeric_limits<double>::quiet_NaN();
  double obstacle_activation = 0;
  int obstacle_pairs = 0;
  Eigen::VectorXd
      tau;  ///< commanded torque (only if have_command; the tau fields are empty otherwise)
  bool have_status = false, have_command = false, have_state = false;
};

struct LatencySecond {
  double t = 0, p50_us = 0, p99_us = 0, max_us = 0;
  long count = 0, deadline_missed = 0, overruns = 0;
};

/// Distance between the volumes of two links, from q (an independent check of the pipeline);
/// or, without links, the smallest distance of all checked pairs. closest() names the links of
/// the closest pair at the last call.
class LinkDistance {
 public:
  LinkDistance(const collision::RobotSetup& setup, const std::string& link_a,
               const std::string& link_b);
  /// All checked pairs of the robot.
  explicit LinkDistance(const collision::RobotSetup& setup);
  double operator()(const Eigen::Ref<const Eigen::VectorXd>& q);
  /// "link_a-link_b" of the closest pair at the last call.
  std::string closest() const;
  /// What is watched: "link_a-link_b", or "all checked pairs".
  const std::string& watched() const { return watched_; }

 private:
  const collision::RobotSetup& setup_;
  collision::CollisionData data_;
  std::vector<collision::VolumePair> pairs_;
  std::string watched_;
  std::size_t closest_ = 0;
};

/// An obstacle live at a time, with its name "source/id".
struct LiveObstacle {
  collision::Obstacle obstacle;
  std::string name;
};

/// The obstacles of a run as one receiver saw them: every source's sets with their receipt
/// times (one clock). at(t) is what a receiver holds at t: per source, the newest set received
/// at or before t, unless its lifetime has passed since its receipt (then the source has none,
/// as the receivers drop it), each primitive moved on rigidly by its velocity over the set's
/// age (Obstacle::advanced).
class ObstacleTimeline {
 public:
  /// Sets in receipt order (a set received earlier than the source's last is refused).
  void add(std::int64_t received_ns, const collision::ObstacleSet& set);
  bool empty() const { return sources_.empty(); }
  std::size_t sets() const;
  /// The live obstacles at \p t_ns into \p out (cleared first).
  void at(std::int64_t t_ns, std::vector<LiveObstacle>& out) const;

 private:
  struct Source {
    std::string name;
    std::vector<std::int64_t> received;
    std::vector<collision::ObstacleSet> sets;
  };
  std::vector<Source> sources_;
};

/// The smallest signed distance between the robot at q and obstacles, computed by brute force
/// (every volume the collision model pairs with obstacles, CollisionModel::environment_volumes,
/// against every obstacle, with the collision model's own geometry: collision::obstacleDistance,
/// no culling, no report): an independent check of what the collision server reported and the
/// controller used.
class ObstacleDistance {
 public:
  explicit ObstacleDistance(const collision::RobotSetup& setup);
  /// +inf without obstacles.
  double operator()(const Eigen::Ref<const Eigen::VectorXd>& q,
                    std::span<const LiveObstacle> obstacles);
  /// "link - source/id" of the closest pair at the last call ("" without obstacles).
  const std::string& closest() const { return closest_; }

 private:
  const collision::RobotSetup& setup_;
  collision::CollisionData data_;
  collision::PlacedObstacle placed_;
  std::string closest_;
};

/// The link pair a run watches: the first pair of the controller's collision.project
/// (Config::projected_links: the pair the scene is about, e.g. Exp. #2's hands), or none
/// (nullopt: the run watches all checked pairs) if the controller projects every pair.
std::optional<std::pair<std::string, std::string>> watchedLinks(
    const std::vector<std::pair<std::string, std::string>>& projected_links);

/// What a run amounts to (summary.json): penetrations kept, unknowns as NaN.
struct RunSummary {
  std::string mode;
  double duration = 0, period = 0.001;
  long cycles = 0;
  std::string watched;  ///< the watched link pair ("left_hand-right_hand") or "all checked pairs"
  std::string closest_pair;  ///< the link pair at the smallest watched distance
  double min_link_distance = std::numeric_limits<double>::infinity();
  double min_distance = std::numeric_limits<double>::quiet_NaN();  ///< NaN: no pair ever in range
  double max_activation = 0, max_tau_step = 0;
  /// Obstacles: the smallest robot-obstacle distance (NaN: none was live), the pair that had
  /// it, the largest environment activation, the most environment pairs in one status, and the
  /// states at which the robot touched an obstacle (distance <= 0).
  double min_obstacle_distance = std::numeric_limits<double>::quiet_NaN();
  std::string closest_obstacle;
  double max_obstacle_activation = 0;
  long obstacle_pairs_max = 0, obstacle_touches = 0;
  long contacts_none = 0, contacts_aged = 0, safe_cycles = 0, watchdog_trips = 0, collisions = 0,
       cycles_without_command = 0;
  std::string process_failure;  ///< "" or what failed (which process, its code, its log)
  /// Samples of writers other than a control stream's legitimate one (services/dds/
  /// writer_pin.hpp), dropped: by the processes (their last latency_report) and by the recorder
  /// (not recorded as the system's); the newest such writer of any.
  struct Intruders {
    long samples = 0, recorder_samples = 0, writers = 0;
    std::string topic, participant, guid;
  } intruders;
  LatencySecond e2e_overall;
  std::vector<std::string> files;
};

/// Keeps the three largest activations in \p a, largest first.
void keepLargest(double (&a)[3], double v);

/// Summarises \p rows (cycles without a state are left out). \p closest: the closest pair's
/// name of each row (same order; may be empty); \p closest_obstacle likewise for the obstacle
/// distance. Counts a watchdog trip at each change of the bridge mode into Safe, a touch at each
/// cycle whose watched distance is < 0, an obstacle touch at each whose obstacle distance is
/// <= 0.
RunSummary summariseRun(const std::vector<RunRow>& rows, const std::vector<std::string>& closest,
                        const std::vector<std::string>& closest_obstacle = {});

/// Writes rows as CSV (t, link_distance, min_distance, n_pairs, a_1..a_3, r_sec, tau_sec,
/// tau_sec_proj, contacts, bridge_mode, tau_<joint>..., and with \p obstacles:
/// obstacle_distance, obstacle_activation, obstacle_pairs). Unknown values are empty fields:
/// min_distance without a pair in range, the torques of a cycle without a command, the
/// obstacle distance without a live obstacle.
void writeRunCsv(const std::string& path, const std::vector<RunRow>& rows,
                 const std::vector<std::string>& joint_names, bool obstacles = false);
void writeLatencyCsv(const std::string& path, const std::vector<LatencySecond>& rows);

/// Runs gnuplot on \p script (written next to the PNGs). Returns false (and says why on stderr)
/// if gnuplot fails.
bool runGnuplot(const std::string& script_path, const std::string& script);

}  // namespace tauguard::cli
