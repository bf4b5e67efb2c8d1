// tauguard_pingpong: the transport baselines of the latency benchmark (docs/latency.md). Two
// processes: ping sends a state-sized message at 1 kHz, pong answers each with a command-sized
// one, and ping measures the round trip on its own clock, cycle by cycle as the bridge does
// (it waits up to the command budget for the answer of its own ping; a cycle is fresh for the
// watchdog when an answer to one of its last max-age pings arrives in it).
//   --transport dds: Fast DDS with the control streams' QoS profiles and message types (ping on
//     bench_ping with profile joint_state, pong on bench_pong with profile torque_command).
//   --transport udp: bare UDP datagrams of the same serialized sizes on loopback, blocking recv:
//     the physical reference.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <cerrno>
#include <functional>
#include <chrono>
#include <cstring>
#include <iostream>
#include <thread>
#include <vector>

#include "apps/bench/round_trip.hpp"
#include "idl/tauguard_msgsPubSubTypes.h"
#include "services/common/cli_args.hpp"
#include "services/common/json_writer.hpp"
#include "services/dds/endpoints.hpp"
#include "services/dds/stall_recovery.hpp"
#include "services/node/node_runtime.hpp"

using namespace tauguard;

namespace {

struct Options {
  std::string role, transport = "dds", pong_wake = "listener", payload = "full";
  long count = 10000;
  double period = 0.001, budget = 0.0007;
  int max_age = 3, port = 0;
};

// ---------------------------------------------------------------- the ping's cycle, any transport

/// Sends ping \p k stamped \p t0; true when sent.
using SendFn = std::function<bool(std::uint64_t k, std::int64_t t0)>;
/// Waits until an answer may be there or \p until_ns passes, then hands every answer waiting
/// (seq, its ping's stamp) to \p on_answer; returns at once when one is already there.
using ReceiveFn = std::function<void(std::int64_t until_ns,
                                     const std::function<void(std::uint64_t, std::int64_t)>&)>;

bench::PingCycles pingLoop(const Options& o, const SendFn& send, const ReceiveFn& receive) {
  bench::PingCycles cycles(o.max_age);
  const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(o.period * 1e9));
  const std::int64_t budget = static_cast<std::int64_t>(o.budget * 1e9);
  auto next = std::chrono::steady_clock::now();
  for (long i = 0; i < o.count && !node::stopRequested(); ++i) {
    const auto k = static_cast<std::uint64_t>(i);
    const std::int64_t t0 = node::monotonicNs();
    cycles.begin(k);
    send(k, t0);
    bool own = false;
    for (;;) {
      receive(t0 + budget, [&](std::uint64_t seq, std::int64_t stamp) {
        const std::int64_t now = node::monotonicNs();
        own = cycles.answer(seq, now - stamp, now - t0 <= budget) || own;
      });
      if (own || node::monotonicNs() - t0 >= budget) break;
    }
    cycles.end();
    next += period;
    const auto now = std::chrono::steady_clock::now();
    if (now > next)
      next = now;  // as the bridge: never catch up with a burst
    else
      std::this_thread::sleep_until(next);
  }
  return cycles;
}

void printResult(const Options& o, const bench::PingCycles& c, std::size_t ping_bytes,
                 std::size_t pong_bytes) {
  JsonWriter w(std::cout);
  w.beginObject().key("transport").value(o.transport);
  w.key("ping_bytes").value(static_cast<long>(ping_bytes));
  w.key("pong_bytes").value(static_cast<long>(pong_bytes));
  w.key("cycles").value(static_cast<long>(c.cycles()));
  w.key("count").value(static_cast<long>(c.roundTrips().count()));
  w.key("lost").value(static_cast<long>(c.cycles() - c.answered()));
  w.key("late_or_lost").value(static_cast<long>(c.cycles() - c.onTime()));
  w.key("p50_us").value(c.roundTrips().quantileUs(0.5));
  w.key("p99_us").value(c.roundTrips().quantileUs(0.99));
  w.key("max_us").value(c.roundTrips().maxUs());
  w.key("budget_us").value(o.budget * 1e6);
  w.key("watchdog_runs").value(c.watchdog().format());
  w.key("late_runs").value(c.late().format());
  w.endObject();
  std::cout << std::endl;
}

// ---------------------------------------------------------------- bare UDP

/// The first bytes of every datagram: the ping's seq and stamp (as StateStamp).
struct Head {
  std::uint64_t seq;
  std::int64_t stamp_ns;
};
constexpr std::uint64_t kProbe = ~std::uint64_t{0};

int udpSocket() {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) throw std::runtime_error(std::string("socket: ") + std::strerror(errno));
  return fd;
}

sockaddr_in loopback(int port) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  return a;
}

int udpPong(const Options& o, std::size_t ping_bytes, std::size_t pong_bytes) {
  const int fd = udpSocket();
  const sockaddr_in a = loopback(o.port);
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0)
    throw std::runtime_error("bind 127.0.0.1:" + std::to_string(o.port) + ": " +
                             std::strerror(errno));
  timeval tv{0, 100000};  // wake every 100 ms to see a stop request
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  std::vector<char> in(ping_bytes + 64), out(pong_bytes, 0);
  while (!node::stopRequested()) {
    sockaddr_in from{};
    socklen_t len = sizeof from;
    const ssize_t n =
        ::recvfrom(fd, in.data(), in.size(), 0, reinterpret_cast<sockaddr*>(&from), &len);
    if (n < static_cast<ssize_t>(sizeof(Head))) continue;  // time-out, signal or runt
    std::memcpy(out.data(), in.data(), sizeof(Head));
    ::sendto(fd, out.data(), out.size(), 0, reinterpret_cast<const sockaddr*>(&from), len);
  }
  ::close(fd);
  return 0;
}

int udpPing(const Options& o, std::size_t ping_bytes, std::size_t pong_bytes) {
  const int fd = udpSocket();
  const sockaddr_in a = loopback(o.port);
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0)
    throw std::runtime_error(std::string("connect: ") + std::strerror(errno));
  std::vector<char> out(ping_bytes, 0), in(pong_bytes + 64);
  // No discovery in UDP: probe until the pong answers (it may not be bound yet).
  bool up = false;
  const std::int64_t give_up = node::monotonicNs() + 30'000'000'000;
  while (!up && node::monotonicNs() < give_up && !node::stopRequested()) {
    const Head h{kProbe, 0};
    std::memcpy(out.data(), &h, sizeof h);
    ::send(fd, out.data(), out.size(), 0);
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 10) > 0) up = ::recv(fd, in.data(), in.size(), 0) > 0;
  }
  if (!up) {
    std::cerr << "pingpong: no UDP pong answered on 127.0.0.1:" << o.port << " within 30 s\n";
    return 1;
  }
  while (::recv(fd, in.data(), in.size(), MSG_DONTWAIT) > 0) {
  }  // late probe answers
  const bench::PingCycles c = pingLoop(
      o,
      [&](std::uint64_t k, std::int64_t t0) {
        const Head h{k, t0};
        std::memcpy(out.data(), &h, sizeof h);
        return ::send(fd, out.data(), out.size(), 0) == static_cast<ssize_t>(out.size());
      },
      [&](std::int64_t until, const std::function<void(std::uint64_t, std::int64_t)>& on) {
        const std::int64_t left = until - node::monotonicNs();
        pollfd p{fd, POLLIN, 0};
        // poll has ms resolution: ppoll with a timespec for the budget's microseconds.
        timespec ts{0, std::max<std::int64_t>(0, left)};
        if (::ppoll(&p, 1, &ts, nullptr) <= 0) return;
        Head h{};
        while (::recv(fd, in.data(), in.size(), MSG_DONTWAIT) >= static_cast<ssize_t>(sizeof h)) {
          std::memcpy(&h, in.data(), sizeof h);
          if (h.seq != kProbe) on(h.seq, h.stamp_ns);
        }
      });
  ::close(fd);
  printResult(o, c, ping_bytes, pong_bytes);
  return 0;
}

// ---------------------------------------------------------------- Fast DDS

/// The pong answering in Fast DDS's receive thread (on_data_available): one thread wake-up per
/// hop, no hand-over to another thread.
class ListenerPong : public eprosima::fastdds::dds::DataReaderListener {
 public:
  explicit ListenerPong(
      tauguard::dds::Writer<msg::TorqueCommand, msg::TorqueCommandPubSubType>& out)
      : out_(out) {
    pong_.n(19);
  }
  void on_data_available(eprosima::fastdds::dds::DataReader* r) override {
    eprosima::fastdds::dds::SampleInfo info;
    while (r->take_next_sample(&ping_, &info) == ReturnCode_t::RETCODE_OK)
      if (info.valid_data) {
        pong_.header(ping_.header());
        out_.write(pong_);
      }
  }

 private:
  tauguard::dds::Writer<msg::TorqueCommand, msg::TorqueCommandPubSubType>& out_;
  msg::JointState ping_;
  msg::TorqueCommand pong_;
};

int ddsPong(const Options& o, tauguard::dds::Participant& participant) {
  tauguard::dds::Writer<msg::TorqueCommand, msg::TorqueCommandPubSubType> out(
      participant, "bench_pong", "torque_command");
  msg::JointState ping;
  msg::TorqueCommand pong;
  pong.n(19);
  if (o.pong_wake == "listener") {
    ListenerPong listener(out);
    auto* topic = participant.topic(
        "bench_ping", eprosima::fastdds::dds::TypeSupport(new msg::JointStatePubSubType()));
    auto* reader =
        participant.subscriber()->create_datareader_with_profile(topic, "joint_state", &listener);
    if (!reader)
      throw tauguard::dds::DdsError("create reader for bench_ping with profile 'joint_state'");
    while (!node::stopRequested()) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    reader->set_listener(nullptr);
    participant.subscriber()->delete_datareader(reader);
    return 0;
  }
  // "thread": listener -> condition variable -> this thread (two wake-ups per hop).
  tauguard::dds::Reader<msg::JointState, msg::JointStatePubSubType> in(participant, "bench_ping",
                                                                       "joint_state");
  while (!node::stopRequested()) {
    in.waitForData(std::chrono::milliseconds(100));
    while (in.take(ping)) {
      pong.header(ping.header());
      out.write(pong);
    }
  }
  return 0;
}

/// The ping's participant and endpoints (recreated together after a stalled handshake).
struct PingEndpoints {
  explicit PingEndpoints(const tauguard::dds::DdsOptions& options)
      : participant(options, "pingpong_ping"),
        out(participant, "bench_ping", "joint_state"),
        in(participant, "bench_pong", "torque_command") {}
  tauguard::dds::Participant participant;
  tauguard::dds::Writer<msg::JointState, msg::JointStatePubSubType> out;
  tauguard::dds::Reader<msg::TorqueCommand, msg::TorqueCommandPubSubType> in;
};

int ddsPing(const Options& o, const tauguard::dds::DdsOptions& options, std::size_t ping_bytes,
            std::size_t pong_bytes) {
  msg::JointState ping;
  msg::TorqueCommand pong;
  ping.n(19);
  // The pong is up when both directions matched and a probe was answered (the pong's writer may
  // still be matching us after our side matched: probes until one is answered, never a sleep).
  // A participant whose pong has not come up within the stall bound is recreated (a stalled
  // DDS Security handshake, services/dds/stall_recovery.hpp).
  tauguard::dds::Recreatable<PingEndpoints> endpoints(
      "pingpong_ping participant", [&](int) { return std::make_unique<PingEndpoints>(options); });
  const bool up = endpoints.waitMatched(
      "the pong (bench_ping reader, bench_pong writer, a probe answered)",
      [&](PingEndpoints& e, std::chrono::milliseconds wait) {
        const std::int64_t until = node::monotonicNs() + wait.count() * 1'000'000;
        const auto slice = std::chrono::milliseconds(200);
        while (!(e.out.waitForMatched(1, slice) && e.in.waitForMatched(1, slice)))
          if (node::monotonicNs() >= until || node::stopRequested()) return node::stopRequested();
        while (node::monotonicNs() < until && !node::stopRequested()) {
          ping.header().seq(kProbe);
          e.out.write(ping);
          e.in.waitForData(std::chrono::milliseconds(20));
          bool answered = false;
          while (e.in.take(pong)) answered = true;
          if (answered) return true;
        }
        return node::stopRequested();
      },
      std::chrono::seconds(120));
  if (!up) {
    std::cerr << "pingpong: the pong never answered within 120 s\n";
    return 1;
  }
  if (node::stopRequested()) return 0;
  auto& out = endpoints.get().out;
  auto& in = endpoints.get().in;
  const bench::PingCycles c = pingLoop(
      o,
      [&](std::uint64_t k, std::int64_t t0) {
        ping.header().seq(k);
        ping.header().stamp_ns(t0);
        return out.write(ping);
      },
      [&](std::int64_t until, const std::function<void(std::uint64_t, std::int64_t)>& on) {
        bool any = false;
        while (in.take(pong)) {
          any = true;
          if (pong.header().seq() != kProbe) on(pong.header().seq(), pong.header().stamp_ns());
        }
        if (any) return;
        const std::int64_t left = until - node::monotonicNs();
        if (left > 0) in.waitForData(std::chrono::nanoseconds(left));
        while (in.take(pong))
          if (pong.header().seq() != kProbe) on(pong.header().seq(), pong.header().stamp_ns());
      });
  printResult(o, c, ping_bytes, pong_bytes);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  constexpr const char* kUsage =
      "usage: tauguard_pingpong --role ping|pong [--transport dds|udp] [--port P] [--pong-wake "
      "listener|thread]\n"
      "                         [--payload full|dof]\n"
      "                         [--count N] [--period S] [--budget S] [--max-age N] [DDS "
      "options]\n";
  Options o;
  node::ProcessOptions options;
  try {
    options = node::processOptions(argc, argv);
    ArgReader args(argc, argv);
    while (args.next()) {
      const std::string& a = args.arg();
      if (args.isHelp()) {
        std::cout
            << kUsage
            << "The transport baselines of `tauguard bench latency` (docs/latency.md): ping sends "
               "a state-sized\n"
               "message every period, pong answers with a command-sized one; ping waits up to the "
               "budget for\n"
               "its answer, as the bridge does, and prints one JSON object: cycles, count, lost, "
               "late_or_lost,\n"
               "p50_us, p99_us, max_us, and the runs of consecutive cycles without a fresh answer "
               "(watchdog_runs)\n"
               "and of consecutive late or lost round trips (late_runs).\n"
               "  --transport dds|udp      Fast DDS with the control streams' QoS profiles "
               "(default), or bare UDP\n"
               "                           datagrams of the same serialized sizes on loopback "
               "(needs --port)\n"
               "  --pong-wake listener|thread  dds: pong answers in Fast DDS's receive thread "
               "(default, the fastest),\n"
               "                           or hands each sample to its main thread\n"
               "  --payload full|dof       udp: the types' serialized sizes (64-entry arrays, "
               "default) or what 19-entry\n"
               "                           arrays would give (the message-size question)\n"
               "  --count N                round trips (default 10000)\n"
               "  --period S               one per S seconds (default 0.001)\n"
               "  --budget S               an answer later than this is late (default 0.0007, "
               "the bridge's command budget)\n"
               "  --max-age N              answers to the last N pings keep the watchdog fed "
               "(default 3, max_command_age_cycles)\n\n"
            << node::processOptionsHelp();
        return 0;
      } else if (a == "--role")
        o.role = args.value();
      else if (a == "--transport")
        o.transport = args.value();
      else if (a == "--pong-wake")
        o.pong_wake = args.value();
      else if (a == "--payload")
        o.payload = args.value();
      else if (a == "--port")
        o.port = static_cast<int>(args.whole());
      else if (a == "--count")
        o.count = args.whole();
      else if (a == "--period")
        o.period = args.number();
      else if (a == "--budget")
        o.budget = args.number();
      else if (a == "--max-age")
        o.max_age = static_cast<int>(args.whole());
      else
        args.unknown();
    }
    if (o.role != "ping" && o.role != "pong") throw UsageError("--role must be ping or pong");
    if (o.transport != "dds" && o.transport != "udp")
      throw UsageError("--transport must be dds or udp");
    if (o.pong_wake != "listener" && o.pong_wake != "thread")
      throw UsageError("--pong-wake must be listener or thread");
    if (o.payload != "full" && o.payload != "dof")
      throw UsageError("--payload must be full or dof");
    if (o.payload == "dof" && o.transport != "udp")
      throw UsageError("--payload dof needs --transport udp (the DDS types are fixed-size)");
    if (o.transport == "udp" && (o.port < 1 || o.port > 65535))
      throw UsageError("--transport udp needs --port 1..65535");
    if (!(o.period > 0) || !(o.budget > 0) || o.budget > o.period || o.max_age < 0 || o.count < 1)
      throw UsageError("need --period > 0, 0 < --budget <= --period, --max-age >= 0, --count >= 1");
  } catch (const std::exception& e) {
    std::cerr << "pingpong: " << e.what() << "\n" << kUsage;
    return 2;
  }
  try {
    node::installStopHandlers();
    node::applyRealtime(options.realtime);
    // The serialized sizes of the control streams' messages (fixed-size types).
    std::size_t ping_bytes = msg::JointStatePubSubType().m_typeSize;
    std::size_t pong_bytes = msg::TorqueCommandPubSubType().m_typeSize;
    if (o.payload == "dof") {  // what 19-entry arrays would serialize to: 45 doubles fewer each
      constexpr std::size_t kUnused = (64 - 19) * sizeof(double);
      ping_bytes -= 3 * kUnused;  // q, dq, tau_measured
      pong_bytes -= kUnused;      // tau
    }
    if (o.transport == "udp")
      return o.role == "pong" ? udpPong(o, ping_bytes, pong_bytes)
                              : udpPing(o, ping_bytes, pong_bytes);
    if (o.role == "ping") return ddsPing(o, options.dds, ping_bytes, pong_bytes);
    tauguard::dds::Participant participant(options.dds, "pingpong_pong");
    return ddsPong(o, participant);
  } catch (const std::exception& e) {
    std::cerr << "pingpong: " << e.what() << "\n";
    return 1;
  }
}
