/// \file
/// libFuzzer target: the bridge config loader (robot_bridge/bridge_core.hpp,
/// bridge::loadBridgeConfig, which takes a path: each input is written to a private directory
/// in /dev/shm) and the BridgeCore it configures.
///
/// Fine: a tauguard::ConfigError from the loader, std::invalid_argument from the BridgeCore
/// constructor (its documented refusal of an inconsistent config). A bug: any other exception,
/// a crash or sanitizer report, an accepted config with non-finite or out-of-range values, or a
/// BridgeCore built from it (justin19, q = 0) whose applied torque over a few cycles - safe
/// torque, then a zero command, then silence - is not finite, exceeds the effort limits or
/// jumps by more than torque_rate_limit * period.

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>

#include "fuzz/fuzz_common.hpp"
#include "robot_bridge/bridge_core.hpp"
#include "services/config/config_reader.hpp"
#include "services/model/urdf_loader.hpp"

#ifndef TAUGUARD_SOURCE_DIR
#error "TAUGUARD_SOURCE_DIR must name the source tree (for config/robots)"
#endif

using namespace tauguard;
using tauguard::fuzz::require;

namespace {

struct Fixture {
  fuzz::ScratchDir dir{"bridge-config"};
  model::Model model =
      model::loadUrdfFile(std::string(TAUGUARD_SOURCE_DIR) + "/config/robots/justin19.urdf");
  std::string path = dir.file("bridge.yaml");
};
Fixture* g_fixture = nullptr;

void checkConfig(const bridge::BridgeConfig& c) {
  fuzz::requireFinite(c.period, "period");
  fuzz::requireFinite(c.ramp_time, "ramp_time");
  fuzz::requireFinite(c.torque_rate_limit, "torque_rate_limit");
  fuzz::requireFinite(c.safe_damping, "safe_damping");
  fuzz::requireFinite(c.lockstep_timeout, "lockstep_timeout");
  require(c.period > 0 && c.ramp_time > 0 && c.torque_rate_limit > 0 && c.lockstep_timeout > 0,
          "a value that must be > 0 is not");
  require(c.safe_damping >= 0, "safe_damping < 0");
  require(c.watchdog_cycles >= 1 && c.max_command_age_cycles >= 0, "cycle counts out of range");
}

void runCore(const model::Model& m, const bridge::BridgeConfig& c) {
  std::unique_ptr<bridge::BridgeCore> core;
  if (!fuzz::runExpecting<std::invalid_argument>(
          [&] { core = std::make_unique<bridge::BridgeCore>(m, c); },
          "bridge::BridgeCore::BridgeCore"))
    return;
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(m.nv), qd = Eigen::VectorXd::Zero(m.nv);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(m.nv);
  Eigen::VectorXd prev = Eigen::VectorXd::Zero(m.nv);
  const double max_step = c.torque_rate_limit * c.period;
  for (std::uint64_t seq = 0; seq < 8; ++seq) {
    core->beginCycle(seq);
    if (seq >= 2 && seq < 5) core->offerCommand(seq, static_cast<std::uint32_t>(m.nv), zero.data());
    const Eigen::VectorXd& tau = core->update(q, qd);
    fuzz::requireAllFinite(tau, "applied torque");
    for (int k = 0; k < m.nv; ++k) {
      require(std::abs(tau[k]) <= m.joints[static_cast<std::size_t>(k)].effort_limit,
              "applied torque above the effort limit");
      if (seq > 0)
        require(std::abs(tau[k] - prev[k]) <= max_step * (1 + 1e-12) + 1e-12,
                "applied torque jumps more than the rate limit");
    }
    prev = tau;
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  static Fixture fixture;
  g_fixture = &fixture;
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fuzz::entry(data, size, [&] {
    Fixture& f = *g_fixture;
    f.dir.write("bridge.yaml", data, size);
    bridge::BridgeConfig c;
    if (!fuzz::runExpecting<ConfigError>([&] { c = bridge::loadBridgeConfig(f.path); },
                                         "bridge::loadBridgeConfig"))
      return;
    checkConfig(c);
    runCore(f.model, c);
  });
}
