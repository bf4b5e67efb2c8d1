#include "run_record.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <stdexcept>

namespace tauguard::cli {

LinkDistance::LinkDistance(const collision::RobotSetup& setup, const std::string& link_a,
                           const std::string& link_b)
    : setup_(setup), data_(setup.model, setup.collision) {
  const int la = setup.model.linkIndex(link_a), lb = setup.model.linkIndex(link_b);
  if (la < 0 || lb < 0)
    throw std::runtime_error("robot has no link '" + (la < 0 ? link_a : link_b) + "'");
  const auto& cm = setup.collision;
  auto linkOf = [&](int v) { return cm.volumes[static_cast<std::size_t>(v)].link; };
  for (const auto& p : cm.pairs)
    if ((linkOf(p.a) == la && linkOf(p.b) == lb) || (linkOf(p.a) == lb && linkOf(p.b) == la))
      pairs_.push_back(p);
  if (pairs_.empty())
    throw std::runtime_error("no checked volume pair between '" + link_a + "' and '" + link_b +
                             "'");
  watched_ = link_a + "-" + link_b;
}

LinkDistance::LinkDistance(const collision::RobotSetup& setup)
    : setup_(setup), data_(setup.model, setup.collision), pairs_(setup.collision.pairs) {
  if (pairs_.empty()) throw std::runtime_error(setup.collision.source + ": no checked volume pair");
  watched_ = "all checked pairs";
}

double LinkDistance::operator()(const Eigen::Ref<const Eigen::VectorXd>& q) {
  collision::computeDistances(setup_.model, setup_.collision, data_, q);
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    const double dk = collision::pairDistance(setup_.collision, data_, pairs_[k]).distance;
    if (dk < d) d = dk, closest_ = k;
  }
  return d;
}

std::string LinkDistance::closest() const {
  const auto& cm = setup_.collision;
  const auto& p = pairs_[closest_];
  auto linkName = [&](int v) {
    return setup_.model
        .links[static_cast<std::size_t>(cm.volumes[static_cast<std::size_t>(v)].link)]
        .name;
  };
  return linkName(p.a) + "-" + linkName(p.b);
}

void ObstacleTimeline::add(std::int64_t received_ns, const collision::ObstacleSet& set) {
  const std::string name = set.source.data();
  auto it = std::find_if(sources_.begin(), sources_.end(),
                         [&](const Source& s) { return s.name == name; });
  if (it == sources_.end()) {
    sources_.push_back({name, {}, {}});
    it = sources_.end() - 1;
  }
  if (!it->received.empty() && received_ns < it->received.back()) return;
  it->received.push_back(received_ns);
  it->sets.push_back(set);
}

std::size_t ObstacleTimeline::sets() const {
  std::size_t n = 0;
  for (const auto& s : sources_) n += s.sets.size();
  return n;
}

void ObstacleTimeline::at(std::int64_t t_ns, std::vector<LiveObstacle>& out) const {
  out.clear();
  for (const auto& s : sources_) {
    // The newest set received at or before t.
    const auto it = std::upper_bound(s.received.begin(), s.received.end(), t_ns);
    if (it == s.received.begin()) continue;
    const std::size_t k = static_cast<std::size_t>(it - s.received.begin()) - 1;
    const collision::ObstacleSet& set = s.sets[k];
    const double age = static_cast<double>(t_ns - s.received[k]) * 1e-9;
    if (age > set.lifetime_s) continue;  // expired: the receivers have dropped it
    for (int i = 0; i < set.n; ++i) {
      const collision::Obstacle& o = set.obstacles[static_cast<std::size_t>(i)];
      out.push_back({o.advanced(age), s.name + "/" + std::to_string(o.id)});
    }
  }
}

ObstacleDistance::ObstacleDistance(const collision::RobotSetup& setup)
    : setup_(setup), data_(setup.model, setup.collision) {}

double ObstacleDistance::operator()(const Eigen::Ref<const Eigen::VectorXd>& q,
                                    std::span<const LiveObstacle> obstacles) {
  closest_.clear();
  double d = std::numeric_limits<double>::infinity();
  if (obstacles.empty()) return d;
  const auto& cm = setup_.collision;
  collision::computeDistances(setup_.model, cm, data_, q);  // places every volume at q
  for (const LiveObstacle& o : obstacles) {
    collision::placeObstacle(o.obstacle, placed_);
    for (const int v : cm.environment_volumes) {
      const auto uv = static_cast<std::size_t>(v);
      const double dv =
          collision::obstacleDistance(cm.volumes[uv], data_.placed[uv], cm.fcl[uv], placed_)
              .distance;
      if (dv < d) {
        d = dv;
        closest_ =
            setup_.model.links[static_cast<std::size_t>(cm.volumes[uv].link)].name + " - " + o.name;
      }
    }
  }
  return d;
}

std::optional<std::pair<std::string, std::string>> watchedLinks(
    const std::vector<std::pair<std::string, std::string>>& projected_links) {
  if (projected_links.empty()) return std::nullopt;
  return projected_links.front();
}

namespace {
/// A value, or an empty field if it is unknown (NaN).
void field(std::ostream& out, double v) {
  if (!std::isnan(v)) out << v;
}
}  // namespace

void keepLargest(double (&a)[3], double v) {
  if (v <= a[2]) return;
  a[2] = v;
  if (a[2] > a[1]) std::swap(a[1], a[2]);
  if (a[1] > a[0]) std::swap(a[0], a[1]);
}

RunSummary summariseRun(const std::vector<RunRow>& rows, const std::vector<std::string>& closest,
                        const std::vector<std::string>& closest_obstacle) {
  RunSummary s;
  const RunRow* prev = nullptr;
  int prev_mode = 1;  // the bridge starts in safe torque, before its first command: not a trip
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const RunRow& r = rows[i];
    if (!r.have_state) continue;
    ++s.cycles;
    if (r.link_distance < s.min_link_distance) {
      s.min_link_distance = r.link_distance;
      if (i < closest.size()) s.closest_pair = closest[i];
    }
    // Penetrations (< 0) are kept: only "no pair in range" (NaN) is left out.
    if (r.have_status && !std::isnan(r.min_distance))
      s.min_distance =
          std::isnan(s.min_distance) ? r.min_distance : std::min(s.min_distance, r.min_distance);
    s.cycles_without_command += !r.have_command;
    s.watchdog_trips +=
        r.bridge_mode == 1 && prev_mode != 1;  // running/ramping -> safe: the watchdog fired
    prev_mode = r.bridge_mode;
    s.max_activation = std::max({s.max_activation, r.a[0], r.a[1], r.a[2]});
    s.contacts_none += r.contacts == 2;
    s.contacts_aged += r.contacts == 1;
    s.safe_cycles += r.bridge_mode == 1;
    s.collisions += r.link_distance < 0;
    if (!std::isnan(r.obstacle_distance)) {
      if (std::isnan(s.min_obstacle_distance) || r.obstacle_distance < s.min_obstacle_distance) {
        s.min_obstacle_distance = r.obstacle_distance;
        if (i < closest_obstacle.size()) s.closest_obstacle = closest_obstacle[i];
      }
      s.obstacle_touches += r.obstacle_distance <= 0;
    }
    if (r.have_status) {
      s.max_obstacle_activation = std::max(s.max_obstacle_activation, r.obstacle_activation);
      s.obstacle_pairs_max = std::max(s.obstacle_pairs_max, static_cast<long>(r.obstacle_pairs));
    }
    if (prev && r.have_command && prev->have_command && r.tau.size() == prev->tau.size())
      s.max_tau_step = std::max(s.max_tau_step, (r.tau - prev->tau).cwiseAbs().maxCoeff());
    prev = &r;
  }
  return s;
}

void writeRunCsv(const std::string& path, const std::vector<RunRow>& rows,
                 const std::vector<std::string>& joint_names, bool obstacles) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  out << "t,link_distance,min_distance,n_pairs,a_1,a_2,a_3,r_sec,tau_sec,tau_sec_proj,contacts,"
         "bridge_mode";
  for (const auto& j : joint_names) out << ",tau_" << j;
  if (obstacles) out << ",obstacle_distance,obstacle_activation,obstacle_pairs";
  out << "\n";
  char buf[64];
  for (const auto& r : rows) {
    std::snprintf(buf, sizeof buf, "%.4f", r.t);
    out << buf << ',' << r.link_distance << ',';
    field(out, r.min_distance);
    out << ',' << r.n_pairs << ',' << r.a[0] << ',' << r.a[1] << ',' << r.a[2] << ',' << r.r_sec
        << ',' << r.tau_sec << ',' << r.tau_sec_proj << ',' << r.contacts << ',' << r.bridge_mode;
    for (Eigen::Index k = 0; k < static_cast<Eigen::Index>(joint_names.size()); ++k) {
      out << ',';
      if (r.have_command && k < r.tau.size()) out << r.tau[k];
    }
    if (obstacles) {
      out << ',';
      field(out, r.obstacle_distance);
      out << ',' << r.obstacle_activation << ',' << r.obstacle_pairs;
    }
    out << "\n";
  }
}

void writeLatencyCsv(const std::string& path, const std::vector<LatencySecond>& rows) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  out << "t,e2e_p50_us,e2e_p99_us,e2e_max_us,count,deadline_missed,overruns\n";
  for (const auto& r : rows)
    out << r.t << ',' << r.p50_us << ',' << r.p99_us << ',' << r.max_us << ',' << r.count << ','
        << r.deadline_missed << ',' << r.overruns << "\n";
}

bool runGnuplot(const std::string& script_path, const std::string& script) {
  {
    std::ofstream out(script_path);
    if (!out) {
      std::cerr << script_path << ": cannot write gnuplot script\n";
      return false;
    }
    out << script;
  }
  const std::string cmd = "gnuplot '" + script_path + "' 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return false;
  std::string output;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) output += buf;
  const int rc = pclose(p);
  if (rc != 0) {
    std::cerr << "gnuplot " << script_path << " failed: " << output;
    return false;
  }
  return true;
}

}  // namespace tauguard::cli
