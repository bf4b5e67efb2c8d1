#include "run_record.hpp"

#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <stdexcept>

namespace tauguard::cli {

LinkDistance::LinkDistance(const collision::RobotSetup& setup, const std::string& link_a, const std::string& link_b)
    : setup_(setup), data_(setup.model, setup.collision) {
  const int la = setup.model.linkIndex(link_a), lb = setup.model.linkIndex(link_b);
  if (la < 0 || lb < 0) throw std::runtime_error("robot has no link '" + (la < 0 ? link_a : link_b) + "'");
  const auto& cm = setup.collision;
  auto linkOf = [&](int v) { return cm.volumes[static_cast<std::size_t>(v)].link; };
  for (const auto& p : cm.pairs)
    if ((linkOf(p.a) == la && linkOf(p.b) == lb) || (linkOf(p.a) == lb && linkOf(p.b) == la)) pairs_.push_back(p);
  if (pairs_.empty()) throw std::runtime_error("no checked volume pair between '" + link_a + "' and '" + link_b + "'");
}

double LinkDistance::operator()(const Eigen::Ref<const Eigen::VectorXd>& q) {
  collision::computeDistances(setup_.model, setup_.collision, data_, q);
  double d = std::numeric_limits<double>::infinity();
  for (const auto& p : pairs_) d = std::min(d, collision::pairDistance(setup_.collision, data_, p).distance);
  return d;
}

void writeRunCsv(const std::string& path, const std::vector<RunRow>& rows, const std::vector<std::string>& joint_names) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  out << "t,link_distance,min_distance,n_pairs,a_1,a_2,a_3,r_sec,tau_sec,tau_sec_proj,contacts,bridge_mode";
  for (const auto& j : joint_names) out << ",tau_" << j;
  out << "\n";
  char buf[64];
  for (const auto& r : rows) {
    std::snprintf(buf, sizeof buf, "%.4f", r.t);
    out << buf << ',' << r.link_distance << ',' << r.min_distance << ',' << r.n_pairs << ',' << r.a[0] << ',' << r.a[1] << ',' << r.a[2] << ','
        << r.r_sec << ',' << r.tau_sec << ',' << r.tau_sec_proj << ',' << r.contacts << ',' << r.bridge_mode;
    for (Eigen::Index k = 0; k < static_cast<Eigen::Index>(joint_names.size()); ++k) out << ',' << (k < r.tau.size() ? r.tau[k] : 0.0);
    out << "\n";
  }
}

void writeLatencyCsv(const std::string& path, const std::vector<LatencySecond>& rows) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  out << "t,e2e_p50_us,e2e_p99_us,e2e_max_us,count,deadline_missed,overruns\n";
  for (const auto& r : rows)
    out << r.t << ',' << r.p50_us << ',' << r.p99_us << ',' << r.max_us << ',' << r.count << ',' << r.deadline_missed << ',' << r.overruns << "\n";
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
