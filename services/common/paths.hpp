#pragma once
/// \file
/// Where tauguard finds its own configuration (robots, parameters, profiles).

#include <cstdlib>
#include <string>

namespace tauguard {

/// The config/ folder: $TAUGUARD_CONFIG_DIR if set, else the source tree's config/.
inline std::string configDir() {
  if (const char* env = std::getenv("TAUGUARD_CONFIG_DIR"); env && *env) return env;
  return TAUGUARD_CONFIG_DIR_DEFAULT;
}

/// A default robot description in config/robots/.
inline std::string defaultRobotUrdf(const std::string& name) {
  return configDir() + "/robots/" + name + ".urdf";
}

}  // namespace tauguard
