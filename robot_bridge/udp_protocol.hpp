#pragma once
/// \file
/// The UDP joint-torque protocol between robot_bridge and a robot (docs/udp_protocol.md).
/// One datagram per message, fixed little-endian layout, no padding:
///
///   StatePacket (robot -> bridge), 24 + 24 n bytes:
///     u32 magic = 0x54475354 ("TGST")   u16 version = 1   u16 n (joints)
///     u64 seq (robot's state counter)    i64 stamp_ns (robot clock, informational)
///     f64 q[n]  f64 dq[n]  f64 tau_measured[n]
///   TorquePacket (bridge -> robot), 24 + 8 n bytes:
///     u32 magic = 0x54475451 ("TGTQ")   u16 version = 1   u16 n
///     u64 seq (the StatePacket seq this torque answers)
///     u8 mode (0 running, 1 safe, 2 ramping)  u8[7] reserved (0)
///     f64 tau[n]
/// A receiver drops a datagram whose size, magic, version or n does not match, or which
/// holds a NaN/Inf, and counts it.

#include <cstdint>
#include <cstring>
#include <vector>

namespace tauguard::bridge::udp {

constexpr std::uint32_t kStateMagic = 0x54475354;
constexpr std::uint32_t kTorqueMagic = 0x54475451;
constexpr std::uint16_t kVersion = 1;
constexpr int kMaxJoints = 64;

constexpr std::size_t stateSize(int n) {
  return 24 + 24 * static_cast<std::size_t>(n);
}
constexpr std::size_t torqueSize(int n) {
  return 24 + 8 * static_cast<std::size_t>(n);
}

struct State {
  std::uint64_t seq = 0;
  std::int64_t stamp_ns = 0;
  int n = 0;
  double q[kMaxJoints]{}, dq[kMaxJoints]{}, tau_measured[kMaxJoints]{};
};

struct Torque {
  std::uint64_t seq = 0;
  std::uint8_t mode = 0;
  int n = 0;
  double tau[kMaxJoints]{};
};

/// Encoders write into \p buf (at least stateSize/torqueSize bytes); return the size.
std::size_t encode(const State& s, std::uint8_t* buf);
std::size_t encode(const Torque& t, std::uint8_t* buf);
/// Decoders check size, magic, version, n == expected_n and finiteness.
bool decode(const std::uint8_t* buf, std::size_t size, int expected_n, State& out);
bool decode(const std::uint8_t* buf, std::size_t size, int expected_n, Torque& out);

/// A bound UDP socket on 127.0.0.1-style addresses with a receive time-out.
class Socket {
 public:
  /// Binds to \p bind_host:\p bind_port (port 0: any free port) and sends to peer_host:peer_port.
  Socket(const char* bind_host, int bind_port);
  ~Socket();
  Socket(const Socket&) = delete;
  Socket& operator=(const Socket&) = delete;
  int port() const { return port_; }
  void setPeer(const char* host, int port);
  bool hasPeer() const { return have_peer_; }
  /// Sends to the peer. Returns false on error.
  bool send(const std::uint8_t* data, std::size_t size);
  /// Waits up to timeout_ns for a datagram; returns its size, or -1 on time-out. Learns the
  /// peer's address from the first datagram if no peer is set.
  long receive(std::uint8_t* buf, std::size_t capacity, std::int64_t timeout_ns);

 private:
  int fd_ = -1;
  int port_ = 0;
  bool have_peer_ = false;
  unsigned char peer_[16]{};  // sockaddr_in
};

}  // namespace tauguard::bridge::udp
