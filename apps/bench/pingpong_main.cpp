// tauguard_pingpong: the raw Fast DDS baseline for the latency benchmark. Two processes with
// the control streams' QoS profiles and message types: ping publishes a JointState at 1 kHz
// on bench_ping (profile joint_state), pong answers each with a TorqueCommand on bench_pong
// (profile torque_command); ping measures the round trip on its own clock.
#include <chrono>
#include <iostream>
#include <thread>

#include "idl/tauguard_msgsPubSubTypes.h"
#include "services/common/cli_args.hpp"
#include "services/common/json_writer.hpp"
#include "services/dds/endpoints.hpp"
#include "services/latency/latency_histogram.hpp"
#include "services/node/node_runtime.hpp"

using namespace tauguard;

int main(int argc, char** argv) {
  constexpr const char* kUsage =
      "usage: tauguard_pingpong --role ping|pong [--count N] [--period S] [DDS options]\n";
  std::string role;
  long count = 10000;
  double period = 0.001;
  node::ProcessOptions options;
  try {
    options = node::processOptions(argc, argv);
    ArgReader args(argc, argv);
    while (args.next()) {
      const std::string& a = args.arg();
      if (args.isHelp()) {
        std::cout << kUsage
                  << "Raw Fast DDS round trip with the control streams' QoS and message sizes (the "
                     "latency\n"
                     "benchmark's baseline). ping prints {count, lost, p50_us, p99_us, max_us} as "
                     "JSON.\n\n"
                  << node::processOptionsHelp();
        return 0;
      } else if (a == "--role")
        role = args.value();
      else if (a == "--count")
        count = args.whole();
      else if (a == "--period")
        period = args.number();
      else
        args.unknown();
    }
    if (role != "ping" && role != "pong") throw UsageError("--role must be ping or pong");
  } catch (const std::exception& e) {
    std::cerr << "pingpong: " << e.what() << "\n" << kUsage;
    return 2;
  }
  try {
    node::installStopHandlers();
    node::applyRealtime(options.realtime);
    tauguard::dds::Participant participant(options.dds, "pingpong_" + role);
    msg::JointState ping;
    msg::TorqueCommand pong;
    ping.n(19);
    pong.n(19);
    if (role == "pong") {
      tauguard::dds::Reader<msg::JointState, msg::JointStatePubSubType> in(
          participant, "bench_ping", "joint_state");
      tauguard::dds::Writer<msg::TorqueCommand, msg::TorqueCommandPubSubType> out(
          participant, "bench_pong", "torque_command");
      while (!node::stopRequested()) {
        in.waitForData(std::chrono::milliseconds(100));
        while (in.take(ping)) {
          pong.header(ping.header());
          out.write(pong);
        }
      }
      return 0;
    }
    tauguard::dds::Writer<msg::JointState, msg::JointStatePubSubType> out(participant, "bench_ping",
                                                                          "joint_state");
    tauguard::dds::Reader<msg::TorqueCommand, msg::TorqueCommandPubSubType> in(
        participant, "bench_pong", "torque_command");
    if (!out.waitForMatched(1, std::chrono::seconds(30)) ||
        !in.waitForMatched(1, std::chrono::seconds(30))) {
      std::cerr << "pingpong: no pong matched within 30 s\n";
      return 1;
    }
    std::this_thread::sleep_for(
        std::chrono::milliseconds(200));  // let the pong's writer match us too
    latency::LatencyHistogram rtt;
    long lost = 0;
    auto next = std::chrono::steady_clock::now();
    for (long i = 0; i < count && !node::stopRequested(); ++i) {
      const std::int64_t t0 = node::monotonicNs();
      ping.header().seq(static_cast<std::uint64_t>(i));
      ping.header().stamp_ns(t0);
      out.write(ping);
      bool got = false;
      const std::int64_t until = t0 + static_cast<std::int64_t>(period * 0.9e9);
      while (!got) {
        while (in.take(pong))
          if (pong.header().seq() == static_cast<std::uint64_t>(i)) {
            rtt.record(node::monotonicNs() - t0);
            got = true;
          }
        const std::int64_t left = until - node::monotonicNs();
        if (got || left <= 0) break;
        in.waitForData(std::chrono::nanoseconds(left));
      }
      lost += !got;
      next += std::chrono::nanoseconds(static_cast<std::int64_t>(period * 1e9));
      std::this_thread::sleep_until(next);
    }
    JsonWriter w(std::cout);
    w.beginObject().key("count").value(static_cast<long>(rtt.count())).key("lost").value(lost);
    w.key("p50_us")
        .value(rtt.quantileUs(0.5))
        .key("p99_us")
        .value(rtt.quantileUs(0.99))
        .key("max_us")
        .value(rtt.maxUs())
        .endObject();
    std::cout << std::endl;
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "pingpong: " << e.what() << "\n";
    return 1;
  }
}
