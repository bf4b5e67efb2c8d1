#pragma once
/// \file
/// Incoming-sample checks every process applies before using a sample (DESIGN.md §5): a sample
/// with NaN/Inf or the wrong number of joints is dropped and counted, never forwarded.

#include <cmath>
#include <cstddef>

#include "idl/tauguard_msgsPubSubTypes.h"
#include "services/node/node_runtime.hpp"
#include "services/model/state_plausibility.hpp"

namespace tauguard::node {

/// A joint_state for a robot of \p n joints: the right size and finite q and dq.
inline bool validJointState(const msg::JointState& s, int n) {
  if (static_cast<int>(s.n()) != n) return false;
  for (std::size_t k = 0; k < static_cast<std::size_t>(n); ++k)
    if (!std::isfinite(s.q()[k]) || !std::isfinite(s.dq()[k])) return false;
  return true;
}

/// A valid joint_state (above) that \p plausibility accepts (issue 13 §3: within the joint limits
/// up to a margin, no jump faster than the velocity limits), received now.
inline bool plausibleJointState(const msg::JointState& s, int n,
                                model::StatePlausibility& plausibility) {
  return validJointState(s, n) &&
         plausibility.check(s.header().bridge_id(), s.q().data(), s.header().stamp_ns(),
                            monotonicNs()) == model::StateCheck::Ok;
}

}  // namespace tauguard::node
