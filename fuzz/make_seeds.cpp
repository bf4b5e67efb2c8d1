/// \file
/// Writes the binary seed inputs of fuzz_udp_decode and fuzz_bridge_command into
/// <out>/udp_decode and <out>/bridge_command (scripts/fuzz.sh runs it before fuzzing). The
/// datagrams come from the real encoders, so the seeds follow the protocol when it changes.
///
/// usage: fuzz_make_seeds OUT_DIR

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "robot_bridge/udp_protocol.hpp"

namespace fs = std::filesystem;
using namespace tauguard::bridge;

namespace {

void writeFile(const fs::path& p, const std::vector<std::uint8_t>& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
  if (!out) {
    std::fprintf(stderr, "fuzz_make_seeds: cannot write %s\n", p.c_str());
    std::exit(1);
  }
}

template <typename T>
void put(std::vector<std::uint8_t>& v, T x) {
  const auto* p = reinterpret_cast<const std::uint8_t*>(&x);
  v.insert(v.end(), p, p + sizeof(T));
}

/// fuzz_udp_decode input: byte 0 selects expected_n = byte % 72 - 2, then the datagram.
std::vector<std::uint8_t> udpInput(int expected_n, const std::uint8_t* dgram, std::size_t size) {
  std::vector<std::uint8_t> v;
  v.push_back(static_cast<std::uint8_t>(expected_n + 2));
  v.insert(v.end(), dgram, dgram + size);
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUT_DIR\n", argv[0]);
    return 2;
  }
  const fs::path out = argv[1];
  fs::create_directories(out / "udp_decode");
  fs::create_directories(out / "bridge_command");

  std::uint8_t buf[udp::stateSize(udp::kMaxJoints)];
  for (int n : {0, 1, 7, 19, 51, udp::kMaxJoints}) {
    udp::State s;
    s.n = n;
    s.seq = 1000 + static_cast<std::uint64_t>(n);
    s.stamp_ns = 123456789;
    for (int k = 0; k < n; ++k) s.q[k] = 0.1 * k, s.dq[k] = -0.01 * k, s.tau_measured[k] = 2.0 * k;
    std::size_t size = udp::encode(s, buf);
    writeFile(out / "udp_decode" / ("state_n" + std::to_string(n)), udpInput(n, buf, size));
    udp::Torque t;
    t.n = n;
    t.seq = 1000 + static_cast<std::uint64_t>(n);
    t.mode = static_cast<std::uint8_t>(n % 3);
    for (int k = 0; k < n; ++k) t.tau[k] = 1.5 * k - 3.0;
    size = udp::encode(t, buf);
    writeFile(out / "udp_decode" / ("torque_n" + std::to_string(n)), udpInput(n, buf, size));
  }
  // A state with a NaN (must be refused) and a torque for the wrong n.
  {
    udp::State s;
    s.n = 19;
    s.q[3] = std::numeric_limits<double>::quiet_NaN();
    const std::size_t size = udp::encode(s, buf);
    writeFile(out / "udp_decode" / "state_nan", udpInput(19, buf, size));
    udp::Torque t;
    t.n = 7;
    const std::size_t tsize = udp::encode(t, buf);
    writeFile(out / "udp_decode" / "torque_wrong_n", udpInput(19, buf, tsize));
  }

  // fuzz_bridge_command programs (opcodes: 0 beginCycle, 1 offerCommand, 2 update; see there).
  constexpr int nv = 19;  // justin19
  auto begin = [](std::vector<std::uint8_t>& v) { v.push_back(0); };
  auto offer = [](std::vector<std::uint8_t>& v, std::uint8_t age, std::uint8_t n, double value) {
    v.push_back(1);
    v.push_back(age);
    v.push_back(n);
    for (int k = 0; k < n; ++k) put(v, value * (k + 1));
  };
  auto update = [](std::vector<std::uint8_t>& v, double q, double qd) {
    v.push_back(2);
    for (int k = 0; k < nv; ++k) put(v, q);
    for (int k = 0; k < nv; ++k) put(v, qd);
  };
  {
    // Safe start, commands, ramp to running, then silence: watchdog trip.
    std::vector<std::uint8_t> v;
    for (int c = 0; c < 16; ++c) {
      begin(v);
      if (c >= 2 && c < 10) offer(v, 0, nv, 5.0);
      update(v, 0.1, 0.0);
    }
    writeFile(out / "bridge_command" / "ramp_then_watchdog", v);
  }
  {
    // Bad commands: wrong size, NaN, Inf, stale.
    std::vector<std::uint8_t> v;
    for (int c = 0; c < 4; ++c) {
      begin(v);
      offer(v, 0, nv - 1, 1.0);
      offer(v, 0, nv, std::numeric_limits<double>::quiet_NaN());
      offer(v, 0, nv, std::numeric_limits<double>::infinity());
      offer(v, 7, nv, 1.0);
      update(v, -0.5, 1.0);
    }
    writeFile(out / "bridge_command" / "invalid_commands", v);
  }
  {
    // Huge commands: saturation and the rate limit.
    std::vector<std::uint8_t> v;
    for (int c = 0; c < 10; ++c) {
      begin(v);
      offer(v, 0, nv, c % 2 ? 1e300 : -1e300);
      update(v, 1.0, -2.0);
    }
    writeFile(out / "bridge_command" / "saturation", v);
  }
  return 0;
}
