#include "demo_command.hpp"

#include <iostream>

namespace tauguard::cli {
int demoMain(int, char**) {
  std::cerr << "tauguard demo: being written\n";
  return 2;
}
}  // namespace tauguard::cli
