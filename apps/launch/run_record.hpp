#pragma once
/// \file
/// A run's record (demo, experiments): one row per control cycle, written as CSV, summarised
/// as JSON and plotted with gnuplot.

#include <Eigen/Core>

#include <map>
#include <string>
#include <vector>

#include "collision_server/collision_model.hpp"
#include "collision_server/distance_query.hpp"

namespace tauguard::cli {

struct RunRow {
  double t = 0;                 ///< scene time [s]
  double link_distance = 0;     ///< distance between the two watched links (e.g. the hands) [m]
  double min_distance = -1;     ///< smallest reported pair distance (-1: none in range or unknown)
  int n_pairs = 0;
  double a[3] = {0, 0, 0};      ///< activations of the three most critical pairs
  double r_sec = 1, tau_sec = 0, tau_sec_proj = 0;
  int contacts = 0, bridge_mode = 0;
  Eigen::VectorXd tau;          ///< commanded torque
  bool have_status = false, have_command = false, have_state = false;
};

struct LatencySecond {
  double t = 0, p50_us = 0, p99_us = 0, max_us = 0;
  long count = 0, deadline_missed = 0, overruns = 0;
};

/// Distance between the volumes of two links, from q (an independent check of the pipeline).
class LinkDistance {
 public:
  LinkDistance(const collision::RobotSetup& setup, const std::string& link_a, const std::string& link_b);
  double operator()(const Eigen::Ref<const Eigen::VectorXd>& q);

 private:
  const collision::RobotSetup& setup_;
  collision::CollisionData data_;
  std::vector<collision::VolumePair> pairs_;
};

/// Writes rows as CSV (t, link_distance, min_distance, n_pairs, a_1..a_3, r_sec, tau_sec,
/// tau_sec_proj, contacts, bridge_mode, tau_<joint>...).
void writeRunCsv(const std::string& path, const std::vector<RunRow>& rows, const std::vector<std::string>& joint_names);
void writeLatencyCsv(const std::string& path, const std::vector<LatencySecond>& rows);

/// Runs gnuplot on \p script (written next to the PNGs). Returns false (and says why on stderr)
/// if gnuplot fails.
bool runGnuplot(const std::string& script_path, const std::string& script);

}  // namespace tauguard::cli
