#pragma once
/// \file
/// CPU lists (`--cpus 0,1`) and the calling process's affinity: header-only and free of DDS, so
/// that a tool outside the services (tauguard_viz_client) places itself the same way.

#include <sched.h>

#include <cerrno>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace tauguard::node {

/// "0,1" -> {0, 1}. \throws std::invalid_argument naming \p from (the option or variable).
inline std::vector<int> parseCpuList(const std::string& text, const std::string& from) {
  std::vector<int> cpus;
  std::stringstream s(text);
  std::string item;
  while (std::getline(s, item, ',')) {
    char* end = nullptr;
    const long v = std::strtol(item.c_str(), &end, 10);
    if (item.empty() || *end != '\0' || v < 0 || v >= CPU_SETSIZE)
      throw std::invalid_argument(
          from + ": CPU list must be comma-separated CPU numbers (e.g. 0,1), got '" + text + "'");
    cpus.push_back(static_cast<int>(v));
  }
  if (cpus.empty()) throw std::invalid_argument(from + ": empty CPU list");
  return cpus;
}

/// The CPUs the calling process may run on (sched_getaffinity), ascending; empty if the call
/// fails.
inline std::vector<int> allowedCpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  std::vector<int> cpus;
  if (sched_getaffinity(0, sizeof(set), &set) != 0) return cpus;
  for (int c = 0; c < CPU_SETSIZE; ++c)
    if (CPU_ISSET(c, &set)) cpus.push_back(c);
  return cpus;
}

/// Restricts the calling process (and the threads it creates afterwards) to \p cpus. Returns 0
/// or the errno of the refusal.
inline int setCpuAffinity(const std::vector<int>& cpus) {
  cpu_set_t set;
  CPU_ZERO(&set);
  for (int c : cpus) CPU_SET(c, &set);
  return sched_setaffinity(0, sizeof(set), &set) != 0 ? errno : 0;
}

}  // namespace tauguard::node
