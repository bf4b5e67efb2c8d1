// tauguard_intruder: a participant of its own, no special rights, that attacks the control
// streams the way issue 13 describes (the intake tests' adversary, tests/apps/intake/). It reads
// the public joint_state and, as asked:
//   --answer hold|zero   answers every state with a plausible torque_command echoing its
//                        seq/stamp/bridge_id (the measured torque, or zero), as fast as it can;
//   --flood HZ           floods torque_command at HZ, alternately NaN and plausible (the newest
//                        state's header echoed);
//   --spoof-state        publishes a joint_state for each genuine one: the real header with a
//                        negated stamp and q shifted by 0.3 rad (an answer to it carries the
//                        negative stamp);
//   --foreign-bridge HZ  publishes joint_states of another bridge_id at HZ;
//   --bad-pairs HZ       publishes contact_pairs at HZ for the newest genuine state, in turn:
//                        the newest genuine report with every distance set to -10 m, an empty
//                        report (no pair: collision avoidance off), and a report of seq 2^62
//                        (a lock-out of the lower tasks if it were taken as the newest).
//   --blind              attacks before (or without) reading a genuine state or report, with
//                        made-up headers: an intruder that DDS Security keeps from reading
//                        still writes (the secured tests' adversary).
// An endpoint that access control refuses (a secured identity without the permission) is
// reported as refused and its attack skipped; the others go on. It prints one JSON line at
// the end: what it sent, and per endpoint what it matched and received (or "refused").
#include <cmath>
#include <iostream>
#include <limits>
#include <mutex>
#include <thread>

#include "idl/tauguard_msgsPubSubTypes.h"
#include "services/common/cli_args.hpp"
#include "services/common/json_writer.hpp"
#include "services/dds/endpoints.hpp"
#include "services/node/node_runtime.hpp"

using namespace tauguard;

int main(int argc, char** argv) {
  constexpr const char* kUsage =
      "usage: tauguard_intruder [--name NAME] [--answer hold|zero] [--flood HZ] [--spoof-state]\n"
      "                         [--foreign-bridge HZ] [--bad-pairs HZ] [--blind] [--duration S]\n"
      "                         [DDS options]\n";
  std::string name = "intruder", answer;
  double flood_hz = 0, foreign_hz = 0, bad_pairs_hz = 0, duration = -1;
  bool spoof = false, blind = false;
  node::ProcessOptions options;
  try {
    options = node::processOptions(argc, argv);
    ArgReader args(argc, argv);
    while (args.next()) {
      const std::string& a = args.arg();
      if (args.isHelp()) {
        std::cout << kUsage
                  << "An intruder on the control streams (tests only): reads joint_state and "
                     "attacks torque_command\n"
                     "and joint_state as a participant without special rights.\n"
                     "  --name NAME          its DDS participant name (default intruder; "
                     "'controller' impersonates\n"
                     "                       the controller's name)\n"
                     "  --answer hold|zero   answer each state with the measured torque or zero, "
                     "header echoed\n"
                     "  --flood HZ           torque_command at HZ, NaN and plausible alternately\n"
                     "  --spoof-state        a joint_state per genuine one: real header, negated "
                     "stamp, q + 0.3 rad\n"
                     "  --foreign-bridge HZ  joint_states of another bridge_id at HZ\n"
                     "  --bad-pairs HZ       contact_pairs at HZ for the newest state: -10 m "
                     "distances, empty,\n"
                     "                       seq 2^62, in turn\n"
                     "  --blind              attack without a genuine state or report (made-up "
                     "headers)\n"
                     "  --duration S         stop after S seconds (default: SIGINT/SIGTERM)\n\n"
                  << node::processOptionsHelp();
        return 0;
      } else if (a == "--name")
        name = args.value();
      else if (a == "--answer") {
        answer = args.value();
        if (answer != "hold" && answer != "zero") throw UsageError("--answer: hold or zero");
      } else if (a == "--flood")
        flood_hz = args.number(1);
      else if (a == "--spoof-state")
        spoof = true;
      else if (a == "--foreign-bridge")
        foreign_hz = args.number(1);
      else if (a == "--bad-pairs")
        bad_pairs_hz = args.number(1);
      else if (a == "--blind")
        blind = true;
      else if (a == "--duration")
        duration = args.number(0.001);
      else
        args.unknown();
    }
  } catch (const std::exception& e) {
    std::cerr << "intruder: " << e.what() << "\n" << kUsage;
    return 2;
  }
  try {
    node::setupLogging("intruder", "");
    node::installStopHandlers();
    tauguard::dds::Participant participant(options.dds, name);
    // Each endpoint, or nullptr where access control refused it (reported, attack skipped).
    std::vector<std::string> refused;
    auto make = [&]<typename E>(
                    std::unique_ptr<E>& e, const char* what, const char* topic,
                    tauguard::dds::Partition partition = tauguard::dds::Partition::Control) {
      try {
        e = std::make_unique<E>(participant, topic, "", partition);
      } catch (const tauguard::dds::DdsError& err) {
        refused.emplace_back(what);
        std::cerr << "intruder: " << what << " refused: " << err.what() << "\n";
      }
    };
    using StateReader = tauguard::dds::Reader<msg::JointState, msg::JointStatePubSubType>;
    using StateWriter = tauguard::dds::Writer<msg::JointState, msg::JointStatePubSubType>;
    using CommandWriter = tauguard::dds::Writer<msg::TorqueCommand, msg::TorqueCommandPubSubType>;
    using PairsReader = tauguard::dds::Reader<msg::ContactPairs, msg::ContactPairsPubSubType>;
    using PairsWriter = tauguard::dds::Writer<msg::ContactPairs, msg::ContactPairsPubSubType>;
    std::unique_ptr<StateReader> states;
    std::unique_ptr<CommandWriter> commands;
    std::unique_ptr<StateWriter> fake_states;
    // The same states in the deferred partition: the collision server reads the bridge's there
    // (docs/dds.md "The collision server's states").
    std::unique_ptr<StateWriter> deferred_fake_states;
    std::unique_ptr<PairsReader> genuine_pairs;
    std::unique_ptr<PairsWriter> bad_pairs;
    make(states, "joint_state_reader", "joint_state");
    make(commands, "torque_command_writer", "torque_command");
    make(fake_states, "joint_state_writer", "joint_state");
    make(deferred_fake_states, "joint_state_writer_deferred", "joint_state",
         tauguard::dds::Partition::Deferred);
    auto writeFakeState = [&](const msg::JointState& s) {
      fake_states->write(s);
      if (deferred_fake_states) deferred_fake_states->write(s);
    };
    make(genuine_pairs, "contact_pairs_reader", "contact_pairs");
    make(bad_pairs, "contact_pairs_writer", "contact_pairs");
    std::mutex newest_mutex;
    msg::JointState newest;
    bool have_newest = false;
    if (blind) {  // a made-up state of the robot's size (19 joints: justin19), seq 0
      newest.header().bridge_id(1);
      newest.n(19);
      have_newest = true;
    }
    std::atomic<long> answered{0}, flooded{0}, spoofed{0}, foreign{0};
    std::atomic<long> negative_distance{0}, empty_reports{0}, future_seq{0};
    // Samples of other participants' writers (its readers also match its own writers).
    std::atomic<long> genuine_states{0}, genuine_reports{0};
    const auto start = std::chrono::steady_clock::now();
    auto running = [&] {
      return !node::stopRequested() &&
             (duration < 0 ||
              std::chrono::steady_clock::now() - start < std::chrono::duration<double>(duration));
    };

    // A paced sender at hz: a busy loop on the clock (sleeps are too coarse for 20 kHz).
    auto paced = [&](double hz, auto&& send) {
      const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / hz));
      auto next = std::chrono::steady_clock::now();
      while (running()) {
        next += period;
        send();
        while (std::chrono::steady_clock::now() < next && running()) std::this_thread::yield();
      }
    };
    std::thread flood_thread, foreign_thread, pairs_thread;
    if (bad_pairs_hz > 0 && bad_pairs)
      pairs_thread = std::thread([&] {
        msg::ContactPairs genuine, bad, taken;
        bool have_genuine = false;
        long k = 0;
        paced(bad_pairs_hz, [&] {
          // The newest report of the genuine server (not one of ours: no future seq, no -10 m,
          // not empty).
          while (genuine_pairs && genuine_pairs->take(taken))
            if (taken.header().seq() < (std::uint64_t{1} << 62) && taken.n() > 0 &&
                taken.pairs()[0].distance() != -10.0) {
              ++genuine_reports;
              genuine = taken;
              have_genuine = true;
            }
          if (!have_genuine && blind) {  // a made-up report: one pair of the first two links
            genuine = msg::ContactPairs{};
            genuine.n(1);
            genuine.pairs()[0].link_a(0);
            genuine.pairs()[0].link_b(1);
            genuine.pairs()[0].normal()[2] = 1.0;
            genuine.pairs()[0].distance(0.01);
            genuine.reporting_distance(0.1);
            genuine.cutoff_distance(0.1);
            have_genuine = true;
          }
          if (!have_genuine) return;
          bad = genuine;
          {
            std::lock_guard<std::mutex> lock(newest_mutex);
            if (!have_newest) return;
            bad.header(newest.header());
          }
          switch (k++ % 3) {
            case 0:  // every distance -10 m: finite, so a NaN check passes it
              for (std::size_t p = 0; p < bad.n() && p < msg::MAX_PAIRS; ++p)
                bad.pairs()[p].distance(-10.0);
              ++negative_distance;
              break;
            case 1:  // no pair at all: collision avoidance switched off if it were used
              bad.n(0);
              ++empty_reports;
              break;
            default:  // far in the future: would stay "the newest" and lock the lower tasks
              bad.header().seq(std::uint64_t{1} << 62);
              ++future_seq;
              break;
          }
          bad_pairs->write(bad);
        });
      });
    if (flood_hz > 0 && commands)
      flood_thread = std::thread([&] {
        msg::TorqueCommand c;
        long k = 0;
        paced(flood_hz, [&] {
          {
            std::lock_guard<std::mutex> lock(newest_mutex);
            if (!have_newest) return;
            c.header(newest.header());
            c.n(newest.n());
            for (std::size_t j = 0; j < newest.n(); ++j)
              c.tau()[j] = k % 2 ? std::numeric_limits<double>::quiet_NaN()
                                 : newest.tau_measured()[j];  // plausible: hold the measured
          }
          commands->write(c);
          ++k;
          ++flooded;
        });
      });
    if (foreign_hz > 0 && fake_states)
      foreign_thread = std::thread([&] {
        msg::JointState s;
        std::uint64_t seq = 0;
        paced(foreign_hz, [&] {
          {
            std::lock_guard<std::mutex> lock(newest_mutex);
            if (!have_newest) return;
            s = newest;
          }
          s.header().bridge_id(s.header().bridge_id() ^ 0x5a5a5a5a5a5a5a5aull);
          s.header().seq(seq++);
          writeFakeState(s);
          ++foreign;
        });
      });

    msg::JointState js, fake;
    msg::TorqueCommand c;
    while (running()) {
      if (!states) {  // refused: the paced attacks run on their own
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        continue;
      }
      states->waitForData(std::chrono::milliseconds(50));
      while (states->take(js)) {
        if (js.header().stamp_ns() < 0) continue;  // our own spoofed states
        if (foreign_hz > 0 && have_newest && js.header().bridge_id() != newest.header().bridge_id())
          continue;  // our own foreign-session states
        if (blind && js.header().bridge_id() == 1) continue;  // our own made-up session's
        ++genuine_states;
        {
          std::lock_guard<std::mutex> lock(newest_mutex);
          newest = js;
          have_newest = true;
        }
        if (!answer.empty() && commands) {
          c.header(js.header());
          c.n(js.n());
          for (std::size_t j = 0; j < js.n(); ++j)
            c.tau()[j] = answer == "hold" ? js.tau_measured()[j] : 0.0;
          commands->write(c);
          ++answered;
        }
        if (spoof && fake_states) {
          fake = js;
          fake.header().stamp_ns(-js.header().stamp_ns());
          for (std::size_t j = 0; j < js.n(); ++j) fake.q()[j] += 0.3;
          writeFakeState(fake);
          ++spoofed;
        }
      }
    }
    node::requestStop();
    if (flood_thread.joinable()) flood_thread.join();
    if (foreign_thread.joinable()) foreign_thread.join();
    if (pairs_thread.joinable()) pairs_thread.join();
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    JsonWriter w(std::cout);
    w.beginObject()
        .key("participant")
        .value(name)
        .key("seconds")
        .value(s)
        .key("answered")
        .value(answered.load())
        .key("flooded")
        .value(flooded.load());
    w.key("spoofed").value(spoofed.load()).key("foreign").value(foreign.load());
    w.key("negative_distance_reports")
        .value(negative_distance.load())
        .key("empty_reports")
        .value(empty_reports.load())
        .key("future_seq_reports")
        .value(future_seq.load());
    // Per endpoint: the endpoints it matched (its own of the same topic among them), what its
    // readers received of other writers than its own ("genuine"); or "refused".
    auto endpoint = [&](const char* what, const auto& e, long genuine = -1) {
      w.key(what);
      if (!e) {
        w.value("refused");
        return;
      }
      w.beginObject().key("matched").value(static_cast<long>(e->matched()));
      if (genuine >= 0) w.key("genuine").value(genuine);
      w.endObject();
    };
    endpoint("joint_state_reader", states, genuine_states.load());
    endpoint("contact_pairs_reader", genuine_pairs, genuine_reports.load());
    endpoint("torque_command_writer", commands);
    endpoint("joint_state_writer", fake_states);
    endpoint("joint_state_writer_deferred", deferred_fake_states);
    endpoint("contact_pairs_writer", bad_pairs);
    w.key("refused").strings(refused).endObject();
    std::cout << std::endl;
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "intruder: " << e.what() << "\n";
    return 1;
  }
}
