#include "canonical.hpp"

#include <cstring>

namespace tauguard::record {
namespace {

/// Entries [n, size) of a std::array set to the value type's zero.
template <typename A>
void zeroFrom(A& array, std::size_t n) {
  for (std::size_t i = n; i < array.size(); ++i) array[i] = typename A::value_type{};
}

/// A character array's bytes after its first NUL (none: the array is full, nothing to zero).
template <std::size_t N>
void zeroAfterNul(std::array<char, N>& text) {
  const void* nul = std::memchr(text.data(), 0, N);
  if (!nul) return;
  const std::size_t at = static_cast<std::size_t>(static_cast<const char*>(nul) - text.data());
  std::memset(text.data() + at, 0, N - at);
}

}  // namespace

void canonicalize(msg::JointState& m) {
  zeroFrom(m.q(), m.n());
  zeroFrom(m.dq(), m.n());
  zeroFrom(m.tau_measured(), m.n());
}

void canonicalize(msg::TorqueCommand& m) { zeroFrom(m.tau(), m.n()); }

void canonicalize(msg::ContactPairs& m) {
  zeroFrom(m.pairs(), m.n());
  zeroFrom(m.environment(), m.n_environment());
  zeroFrom(m.obstacles(), m.n_obstacles());
  for (auto& o : m.obstacles()) zeroAfterNul(o.source());
  zeroAfterNul(m.expired_source());
}

void canonicalize(msg::ControllerStatus& m) {
  zeroFrom(m.activation(), m.n_pairs());
  zeroFrom(m.distance(), m.n_pairs());
  zeroFrom(m.link_a(), m.n_pairs());
  zeroFrom(m.link_b(), m.n_pairs());
}

void canonicalize(msg::LatencyReport& m) {
  zeroFrom(m.stages(), m.n_stages());
  for (auto& s : m.stages()) zeroAfterNul(s.name());
  zeroAfterNul(m.process());
  zeroAfterNul(m.intruder_topic());
  zeroAfterNul(m.intruder_participant());
  zeroAfterNul(m.intruder_guid());
}

void canonicalize(msg::ObstacleSet& m) {
  zeroFrom(m.obstacles(), m.n());
  zeroAfterNul(m.source());
}

}  // namespace tauguard::record
