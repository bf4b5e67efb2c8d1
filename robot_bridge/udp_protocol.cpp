#include "udp_protocol.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <stdexcept>
#include <string>

namespace tauguard::bridge::udp {
namespace {

template <typename T>
void put(std::uint8_t*& p, T v) {
  std::memcpy(p, &v, sizeof(T));  // x86-64 and ARM64 Linux are little-endian; the layout is LE
  p += sizeof(T);
}
template <typename T>
T get(const std::uint8_t*& p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  p += sizeof(T);
  return v;
}
bool finite(const double* v, int n) {
  for (int k = 0; k < n; ++k)
    if (!std::isfinite(v[k])) return false;
  return true;
}

}  // namespace

std::size_t encode(const State& s, std::uint8_t* buf) {
  std::uint8_t* p = buf;
  put(p, kStateMagic);
  put(p, kVersion);
  put(p, static_cast<std::uint16_t>(s.n));
  put(p, s.seq);
  put(p, s.stamp_ns);
  for (const double* a : {s.q, s.dq, s.tau_measured})
    for (int k = 0; k < s.n; ++k) put(p, a[k]);
  return static_cast<std::size_t>(p - buf);
}

std::size_t encode(const Torque& t, std::uint8_t* buf) {
  std::uint8_t* p = buf;
  put(p, kTorqueMagic);
  put(p, kVersion);
  put(p, static_cast<std::uint16_t>(t.n));
  put(p, t.seq);
  put(p, t.mode);
  for (int i = 0; i < 7; ++i) put(p, std::uint8_t{0});
  for (int k = 0; k < t.n; ++k) put(p, t.tau[k]);
  return static_cast<std::size_t>(p - buf);
}

bool decode(const std::uint8_t* buf, std::size_t size, int expected_n, State& out) {
  if (expected_n < 0 || expected_n > kMaxJoints || size != stateSize(expected_n)) return false;
  const std::uint8_t* p = buf;
  if (get<std::uint32_t>(p) != kStateMagic || get<std::uint16_t>(p) != kVersion ||
      get<std::uint16_t>(p) != expected_n)
    return false;
  out.n = expected_n;
  out.seq = get<std::uint64_t>(p);
  out.stamp_ns = get<std::int64_t>(p);
  for (double* a : {out.q, out.dq, out.tau_measured})
    for (int k = 0; k < expected_n; ++k) a[k] = get<double>(p);
  return finite(out.q, expected_n) && finite(out.dq, expected_n) &&
         finite(out.tau_measured, expected_n);
}

bool decode(const std::uint8_t* buf, std::size_t size, int expected_n, Torque& out) {
  if (expected_n < 0 || expected_n > kMaxJoints || size != torqueSize(expected_n)) return false;
  const std::uint8_t* p = buf;
  if (get<std::uint32_t>(p) != kTorqueMagic || get<std::uint16_t>(p) != kVersion ||
      get<std::uint16_t>(p) != expected_n)
    return false;
  out.n = expected_n;
  out.seq = get<std::uint64_t>(p);
  out.mode = get<std::uint8_t>(p);
  p += 7;
  for (int k = 0; k < expected_n; ++k) out.tau[k] = get<double>(p);
  return finite(out.tau, expected_n);
}

Socket::Socket(const char* bind_host, int bind_port) {
  fd_ = ::socket(AF_INET, SOCK_DGRAM, 0);
  if (fd_ < 0) throw std::runtime_error(std::string("udp: socket: ") + std::strerror(errno));
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(bind_port));
  if (inet_pton(AF_INET, bind_host, &a.sin_addr) != 1)
    throw std::runtime_error(std::string("udp: bad address ") + bind_host);
  if (::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) < 0)
    throw std::runtime_error(std::string("udp: bind ") + bind_host + ":" +
                             std::to_string(bind_port) + ": " + std::strerror(errno));
  socklen_t len = sizeof a;
  getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len);
  port_ = ntohs(a.sin_port);
}

Socket::~Socket() {
  if (fd_ >= 0) ::close(fd_);
}

void Socket::setPeer(const char* host, int peer_port) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(peer_port));
  if (inet_pton(AF_INET, host, &a.sin_addr) != 1)
    throw std::runtime_error(std::string("udp: bad peer address ") + host);
  static_assert(sizeof(a) <= sizeof(peer_));
  std::memcpy(peer_, &a, sizeof a);
  have_peer_ = true;
}

bool Socket::send(const std::uint8_t* data, std::size_t size) {
  if (!have_peer_) return false;
  return ::sendto(fd_, data, size, 0, reinterpret_cast<const sockaddr*>(peer_),
                  sizeof(sockaddr_in)) == static_cast<ssize_t>(size);
}

long Socket::receive(std::uint8_t* buf, std::size_t capacity, std::int64_t timeout_ns) {
  pollfd pfd{fd_, POLLIN, 0};
  const int ms = static_cast<int>((timeout_ns + 999'999) / 1'000'000);
  if (::poll(&pfd, 1, ms) <= 0) return -1;
  sockaddr_in from{};
  socklen_t len = sizeof from;
  const ssize_t n = ::recvfrom(fd_, buf, capacity, 0, reinterpret_cast<sockaddr*>(&from), &len);
  if (n < 0) return -1;
  if (!have_peer_) {
    std::memcpy(peer_, &from, sizeof from);
    have_peer_ = true;
  }
  return static_cast<long>(n);
}

}  // namespace tauguard::bridge::udp
