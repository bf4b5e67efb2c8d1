#pragma once
/// \file
/// Incoming-sample checks every process applies before using a sample (DESIGN.md §5): a sample
/// with NaN/Inf or the wrong number of joints is dropped and counted, never forwarded.

#include <cmath>
#include <cstddef>

#include "idl/tauguard_msgsPubSubTypes.h"

namespace tauguard::node {

/// A joint_state for a robot of \p n joints: the right size and finite q and dq.
inline bool validJointState(const msg::JointState& s, int n) {
  if (static_cast<int>(s.n()) != n) return false;
  for (std::size_t k = 0; k < static_cast<std::size_t>(n); ++k)
    if (!std::isfinite(s.q()[k]) || !std::isfinite(s.dq()[k])) return false;
  return true;
}

}  // namespace tauguard::node
