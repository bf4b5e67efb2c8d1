/// \file
/// libFuzzer target: incoming torque commands at the bridge core (robot_bridge/bridge_core.hpp:
/// BridgeCore::check, offerCommand, beginCycle, update) on justin19 with the default config,
/// except a ramp of 5 cycles instead of 200, so that short inputs go through every mode.
///
/// The input is a program: each step reads an opcode byte, then its operands from the input
/// (raw IEEE doubles, so NaN, Inf, denormals and huge values all occur):
///   0: beginCycle(seq)                     seq: the next cycle, or (opcode bit 7) any u64
///   1: offerCommand(answered_seq, n, tau)  n: u8, or (bit 7) any u32; tau: min(n, 128) doubles
///   2: update(q, qd)                       nv + nv finite doubles (non-finite ones become 0:
///                                          the hardware backends never deliver them)
/// Nothing here may throw. A bug: any exception, a crash or sanitizer report, check() and
/// offerCommand() disagreeing with the contract (size == nv, all finite), a counter that does
/// not count, or an applied torque that is not finite, exceeds the effort limit or (after the
/// first cycle) changes by more than torque_rate_limit * period.

#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "fuzz/fuzz_common.hpp"
#include "robot_bridge/bridge_core.hpp"
#include "services/model/urdf_loader.hpp"

#ifndef TAUGUARD_SOURCE_DIR
#error "TAUGUARD_SOURCE_DIR must name the source tree (for config/robots)"
#endif

using namespace tauguard;
using tauguard::fuzz::require;

namespace {

const model::Model& robot() {
  static const model::Model m =
      model::loadUrdfFile(std::string(TAUGUARD_SOURCE_DIR) + "/config/robots/justin19.urdf");
  return m;
}

void run(const std::uint8_t* data, std::size_t size) {
  const model::Model& m = robot();
  bridge::BridgeConfig config;  // the defaults (= config/bridge.yaml) ...
  config.ramp_time =
      5 * config.period;  // ... with a short ramp: Safe -> Ramping -> Running in 5 cycles
  bridge::BridgeCore core(m, config);
  fuzz::ByteReader in(data, size);
  const int nv = m.nv;
  const double max_step = config.torque_rate_limit * config.period;
  Eigen::VectorXd q(nv), qd(nv), prev = Eigen::VectorXd::Zero(nv);
  std::vector<double> tau;
  std::uint64_t seq = 0;
  bool updated = false;
  int steps = 0;
  while (in.remaining() > 0 && steps++ < 64) {
    const auto op = in.get<std::uint8_t>();
    switch (op % 3) {
      case 0: {
        seq = (op & 0x80) ? in.get<std::uint64_t>() : seq + 1;
        core.beginCycle(seq);
        break;
      }
      case 1: {
        const auto delta = in.get<std::uint8_t>();
        const std::uint64_t answered = (op & 0x40) ? in.get<std::uint64_t>() : seq - (delta % 8);
        const std::uint32_t n = (op & 0x80) ? in.get<std::uint32_t>() : in.get<std::uint8_t>();
        tau.assign(std::min<std::uint32_t>(n, 128), 0.0);
        for (double& t : tau) t = in.get<double>();
        // check() reads n entries only when n == nv <= 128; a shorter buffer for a larger n
        // is safe only if it looks at n first (an ASan report otherwise: a real bug).
        const double* p = tau.empty() ? nullptr : tau.data();
        const bridge::CommandCheck expected =
            static_cast<int>(n) != nv ? bridge::CommandCheck::WrongSize : [&] {
              for (int k = 0; k < nv; ++k)
                if (!std::isfinite(tau[static_cast<std::size_t>(k)]))
                  return bridge::CommandCheck::NotFinite;
              for (int k = 0; k < nv; ++k)
                if (std::abs(tau[static_cast<std::size_t>(k)]) >
                    m.joints[static_cast<std::size_t>(k)].effort_limit *
                        (1.0 + bridge::kEffortTolerance))
                  return bridge::CommandCheck::AboveEffort;
              return bridge::CommandCheck::Ok;
            }();
        require(core.check(n, p) == expected,
                "BridgeCore::check disagrees with its contract (size == nv, all finite, within "
                "effort)");
        const std::uint64_t invalid = core.commandsInvalid(), stale = core.commandsStale();
        const bool accepted = core.offerCommand(answered, n, p);
        if (expected != bridge::CommandCheck::Ok) {
          require(!accepted, "offerCommand accepted a command that check() refuses");
          require(core.commandsInvalid() == invalid + 1,
                  "offerCommand did not count an invalid command");
        } else if (!accepted) {
          require(core.commandsStale() == stale + 1,
                  "offerCommand refused a valid command without counting it stale");
        }
        break;
      }
      case 2: {
        for (int k = 0; k < nv; ++k) {
          const double a = in.get<double>();
          q[k] = std::isfinite(a) ? a : 0.0;
        }
        for (int k = 0; k < nv; ++k) {
          const double a = in.get<double>();
          qd[k] = std::isfinite(a) ? a : 0.0;
        }
        const Eigen::VectorXd& out = core.update(q, qd);
        require(out.size() == nv, "applied torque has the wrong size");
        fuzz::requireAllFinite(
            out, "applied torque (mode " + std::string(bridge::modeName(core.mode())) + ")");
        for (int k = 0; k < nv; ++k) {
          const double effort = m.joints[static_cast<std::size_t>(k)].effort_limit;
          require(std::abs(out[k]) <= effort,
                  "applied torque above the effort limit of joint " + std::to_string(k));
          if (updated)
            require(
                std::abs(out[k] - prev[k]) <= max_step * (1 + 1e-12) + 1e-12,
                "applied torque of joint " + std::to_string(k) + " jumps more than the rate limit");
        }
        prev = out;
        updated = true;
        break;
      }
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  robot();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fuzz::entry(data, size,
                     [&] { fuzz::runExpecting<>([&] { run(data, size); }, "BridgeCore"); });
}
