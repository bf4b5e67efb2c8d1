/// \file
/// libFuzzer target: the UDP joint-torque protocol decoders (robot_bridge/udp_protocol.hpp,
/// udp::decode for StatePacket and TorquePacket).
///
/// Input: byte 0 picks expected_n (in -2..69, beyond the valid 0..64 on both sides), the rest
/// is the datagram, passed in a buffer of exactly its size (ASan sees any over-read).
/// A bug: a crash or sanitizer report, an exception (decode is noexcept in spirit: it runs on
/// the receive path), or an accepted datagram that breaks the contract: size, magic, version
/// and n must match, every number must be finite, and encoding the decoded value must give the
/// datagram back byte for byte (for a TorquePacket: except the 7 reserved bytes).

#include <cstdint>
#include <cstring>
#include <vector>

#include "fuzz/fuzz_common.hpp"
#include "robot_bridge/udp_protocol.hpp"

using namespace tauguard::bridge;
using tauguard::fuzz::require;
namespace fuzz = tauguard::fuzz;

namespace {

void run(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return;
  const int expected_n = static_cast<int>(data[0] % 72) - 2;
  // A copy of exactly the datagram's size (no slack after it for an over-read to hide in).
  std::vector<std::uint8_t> dgram(data + 1, data + size);
  const std::uint8_t* buf = dgram.empty() ? nullptr : dgram.data();
  const std::size_t n = dgram.size();
  std::uint8_t out[udp::stateSize(udp::kMaxJoints)];

  udp::State s;
  if (udp::decode(buf, n, expected_n, s)) {
    require(expected_n >= 0 && expected_n <= udp::kMaxJoints,
            "State accepted for an impossible expected_n");
    require(n == udp::stateSize(expected_n) && s.n == expected_n,
            "State accepted with a wrong size or n");
    for (int k = 0; k < s.n; ++k) {
      fuzz::requireFinite(s.q[k], "State q");
      fuzz::requireFinite(s.dq[k], "State dq");
      fuzz::requireFinite(s.tau_measured[k], "State tau_measured");
    }
    require(udp::encode(s, out) == n && std::memcmp(out, buf, n) == 0,
            "State: encode(decode(x)) != x");
  }

  udp::Torque t;
  if (udp::decode(buf, n, expected_n, t)) {
    require(expected_n >= 0 && expected_n <= udp::kMaxJoints,
            "Torque accepted for an impossible expected_n");
    require(n == udp::torqueSize(expected_n) && t.n == expected_n,
            "Torque accepted with a wrong size or n");
    for (int k = 0; k < t.n; ++k) fuzz::requireFinite(t.tau[k], "Torque tau");
    require(udp::encode(t, out) == n, "Torque: encoded size differs");
    require(std::memcmp(out, buf, 17) == 0 && std::memcmp(out + 24, buf + 24, n - 24) == 0,
            "Torque: encode(decode(x)) != x outside the reserved bytes");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fuzz::entry(data, size,
                     [&] { fuzz::runExpecting<>([&] { run(data, size); }, "udp::decode"); });
}
