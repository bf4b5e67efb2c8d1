#pragma once
/// \file
/// The bits of torque_command.law_faults / controller_status.law_faults (idl/tauguard_msgs.idl)
/// for the processes that read them (bridge, monitor); the controller sets them from its law's
/// LawFault bits (controller/torque_law.hpp; the controller node asserts that they agree).

#include <cstdint>

namespace tauguard::node {

constexpr std::uint8_t kLawFaultSafeTorque =
    1U << 0;  ///< M(q) not positive definite: tau = g - D_safe dq
constexpr std::uint8_t kLawFaultLevelBDropped =
    1U << 1;  ///< the impedance's damping undefined: no level b

/// "none" or what the bits mean (short, for log lines and the monitor).
inline const char* lawFaultsName(std::uint8_t bits) {
  switch (bits & (kLawFaultSafeTorque | kLawFaultLevelBDropped)) {
    case 0:
      return bits ? "unknown bits" : "none";
    case kLawFaultSafeTorque:
      return "M(q) not SPD: safe torque";
    case kLawFaultLevelBDropped:
      return "impedance failed: level b dropped";
    default:
      return "M(q) not SPD: safe torque; impedance failed";
  }
}

}  // namespace tauguard::node
