#pragma once
/// \file
/// Benchmarks left out of this build's run, and why (e.g. a third-party robot of ../shared
/// that a clone of the project alone does not have). Filled at registration (static
/// initialisation, silently); `tauguard bench` prints one line per entry on standard error.

#include <string>
#include <vector>

namespace tauguard::bench {

inline std::vector<std::string>& leftOut() {
  static std::vector<std::string> lines;
  return lines;
}

}  // namespace tauguard::bench
