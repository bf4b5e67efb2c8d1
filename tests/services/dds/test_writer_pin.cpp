// The pinning rules of the control streams (services/dds/writer_pin.hpp, issue 13 §1), as a pure
// class: one legitimate writer per stream, another name is an intruder, two candidates at once
// are neither trusted, a restarted process's new writer is accepted, the operator's choice
// overrides the names; every rejected sample is counted against its writer.
#include <gtest/gtest.h>

#include "services/dds/writer_pin.hpp"

namespace {

using namespace tauguard::dds;

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kSilence = WriterPin::kDefaultSilenceNs;

Guid guid(std::uint8_t participant, std::uint8_t entity) {
  Guid g{};
  for (int i = 0; i < 12; ++i) g[static_cast<std::size_t>(i)] = participant;
  g[15] = entity;
  return g;
}

WriterPin commandPin() {
  return WriterPin("torque_command", legitimateWriterNames("torque_command"));
}

TEST(WriterPin, LegitimateNamesOfTheControlStreams) {
  EXPECT_EQ(legitimateWriterNames("torque_command"), std::vector<std::string>{"controller"});
  EXPECT_EQ(legitimateWriterNames("joint_state"),
            (std::vector<std::string>{"sim_bridge", "robot_bridge"}));
  EXPECT_EQ(legitimateWriterNames("contact_pairs"), std::vector<std::string>{"collision_server"});
  EXPECT_THROW(legitimateWriterNames("task_target"), std::invalid_argument);
}

TEST(WriterPin, GuidTextRoundTripsAndBadTextIsRefused) {
  const Guid g = guid(0xab, 0xc1);
  EXPECT_EQ(guidText(g), "abababababababababababab.000000c1");
  EXPECT_EQ(parseGuid(guidText(g)), g);
  EXPECT_EQ(parseGuid("abababababababababababab000000C1"), g);
  EXPECT_THROW(parseGuid("abab"), std::invalid_argument);
  EXPECT_THROW(parseGuid("zzababababababababababab.000000c1"), std::invalid_argument);
}

TEST(WriterPin, OnlyTheLegitimateWriterIsAcceptedOthersCountedPerWriter) {
  WriterPin pin = commandPin();
  const Guid controller = guid(1, 1), intruder = guid(2, 1), other = guid(3, 1);
  EXPECT_EQ(pin.state(0), PinState::NoWriter);
  pin.matched(controller, "controller");
  pin.matched(intruder, "intruder");
  pin.matched(other, "monitor");
  EXPECT_EQ(pin.state(0), PinState::Pinned);
  std::int64_t t = 10 * kMs;
  for (int k = 0; k < 100; ++k, t += kMs) {
    EXPECT_EQ(pin.accept(controller, t), Verdict::Accepted);
    EXPECT_EQ(pin.accept(intruder, t), Verdict::Intruder);
    EXPECT_EQ(pin.accept(intruder, t), Verdict::Intruder);
    if (k % 10 == 0) {
      EXPECT_EQ(pin.accept(other, t), Verdict::Intruder);
    }
  }
  EXPECT_EQ(pin.acceptedTotal(), 100u);
  EXPECT_EQ(pin.droppedTotal(), 210u);
  EXPECT_EQ(pin.droppingWriters(), 2);
  for (const auto& w : pin.writers()) {
    if (w.guid == intruder) {
      EXPECT_EQ(w.dropped, 200u);
    } else if (w.guid == other) {
      EXPECT_EQ(w.dropped, 10u);
    } else {
      EXPECT_EQ(w.guid, controller);
      EXPECT_EQ(w.dropped, 0u);
    }
  }
  ASSERT_NE(pin.newestIntruder(), nullptr);
  EXPECT_EQ(pin.newestIntruder()->participant, "intruder");  // the last dropped sample's
  EXPECT_EQ(pin.pinned(t), controller);
}

TEST(WriterPin, AWriterNeverMatchedIsNotTrusted) {
  WriterPin pin = commandPin();
  EXPECT_EQ(pin.accept(guid(9, 9), 0), Verdict::Unknown);
  EXPECT_EQ(pin.droppedTotal(), 1u);
  ASSERT_NE(pin.newestIntruder(), nullptr);
  EXPECT_EQ(pin.newestIntruder()->guid, guid(9, 9));
}

TEST(WriterPin, ANameLearnedAfterTheMatchMakesTheWriterACandidate) {
  WriterPin pin = commandPin();
  const Guid controller = guid(1, 1);
  pin.matched(controller, "");
  EXPECT_EQ(pin.accept(controller, 0), Verdict::Intruder);
  std::array<std::uint8_t, 12> prefix;
  prefix.fill(1);
  pin.participantNamed(prefix, "controller");
  EXPECT_EQ(pin.accept(controller, kMs), Verdict::Accepted);
}

TEST(WriterPin, TwoCandidatesAtOnceNeitherIsTrustedUntilOneGoes) {
  WriterPin pin = commandPin();
  const Guid a = guid(1, 1), b = guid(2, 1);
  pin.matched(a, "controller");
  std::int64_t t = 0;
  for (int k = 0; k < 10; ++k, t += kMs) EXPECT_EQ(pin.accept(a, t), Verdict::Accepted);
  pin.matched(b, "controller");  // a second process with the controller's name
  EXPECT_EQ(pin.state(t), PinState::Pinned) << "b has not sent yet";
  for (int k = 0; k < 100; ++k, t += kMs) {
    EXPECT_EQ(pin.accept(b, t), Verdict::Ambiguous);
    EXPECT_EQ(pin.accept(a, t), Verdict::Ambiguous);
  }
  EXPECT_EQ(pin.state(t), PinState::Ambiguous);
  EXPECT_FALSE(pin.pinned(t).has_value());
  EXPECT_EQ(pin.droppedTotal(), 200u);
  EXPECT_EQ(pin.droppingWriters(), 2);
  // a leaves (unmatched): b is the one candidate.
  pin.unmatched(a);
  EXPECT_EQ(pin.state(t), PinState::Pinned);
  EXPECT_EQ(pin.accept(b, t), Verdict::Accepted);
  EXPECT_EQ(pin.pinned(t), b);
}

TEST(WriterPin, ARestartedProcessIsAcceptedOnceTheOldWriterIsSilent) {
  // kill -9: the old writer stays matched until its lease expires, but it sends nothing.
  WriterPin pin = commandPin();
  const Guid old_writer = guid(1, 1), new_writer = guid(4, 1);
  pin.matched(old_writer, "controller");
  std::int64_t t = 0;
  for (int k = 0; k < 10; ++k, t += kMs) EXPECT_EQ(pin.accept(old_writer, t), Verdict::Accepted);
  const std::int64_t killed = t;
  t += 4000 * kMs;  // the outage, longer than the silence window
  pin.matched(new_writer, "controller");
  EXPECT_EQ(pin.state(t), PinState::Pinned) << "no false alarm before the new writer sends";
  EXPECT_EQ(pin.pinned(t), old_writer);
  EXPECT_EQ(pin.accept(new_writer, t), Verdict::Accepted);
  EXPECT_EQ(pin.pinned(t), new_writer);
  // The boundary of the window: a new writer within the silence after the old one's last
  // sample is not accepted, one just after it is.
  WriterPin fast = commandPin();
  fast.matched(old_writer, "controller");
  EXPECT_EQ(fast.accept(old_writer, killed), Verdict::Accepted);
  fast.matched(new_writer, "controller");
  EXPECT_EQ(fast.accept(new_writer, killed + kSilence - 1), Verdict::Ambiguous);
  EXPECT_EQ(fast.accept(new_writer, killed + kSilence + 1), Verdict::Accepted);
  // The old writer waking up again (not dead after all) makes it ambiguous: neither trusted.
  EXPECT_EQ(fast.accept(old_writer, killed + kSilence + 2), Verdict::Ambiguous);
  EXPECT_EQ(fast.accept(new_writer, killed + kSilence + 3), Verdict::Ambiguous);
  EXPECT_EQ(fast.state(killed + kSilence + 3), PinState::Ambiguous);
}

TEST(WriterPin, TheOperatorsChoiceOverridesTheNames) {
  const Guid a = guid(1, 1), b = guid(2, 1), renamed = guid(5, 1);
  WriterPin pin("torque_command", legitimateWriterNames("torque_command"), b);
  pin.matched(a, "controller");
  pin.matched(b, "controller");
  pin.matched(renamed, "controller_on_host2");
  for (std::int64_t t = 0; t < 50 * kMs; t += kMs) {
    EXPECT_EQ(pin.accept(a, t), Verdict::Intruder);
    EXPECT_EQ(pin.accept(b, t), Verdict::Accepted);
    EXPECT_EQ(pin.accept(renamed, t), Verdict::Intruder);
  }
  EXPECT_EQ(pin.state(50 * kMs), PinState::Pinned);
  EXPECT_EQ(pin.pinned(50 * kMs), b);
  // A trusted writer of another name is accepted too (the names do not matter then).
  WriterPin by_guid("torque_command", legitimateWriterNames("torque_command"), renamed);
  by_guid.matched(renamed, "controller_on_host2");
  EXPECT_EQ(by_guid.accept(renamed, 0), Verdict::Accepted);
  // The trusted writer gone: no legitimate writer, the others still not trusted.
  pin.unmatched(b);
  EXPECT_EQ(pin.state(60 * kMs), PinState::NoWriter);
  EXPECT_EQ(pin.accept(a, 60 * kMs), Verdict::Intruder);
}

TEST(WriterPin, ManyWritersComeAndGoWithoutLosingTheLegitimateOne) {
  WriterPin pin = commandPin();
  const Guid controller = guid(1, 1);
  pin.matched(controller, "controller");
  std::int64_t t = 0;
  for (int k = 0; k < 3 * static_cast<int>(WriterPin::kMaxWriters); ++k, t += kMs) {
    const Guid g = guid(static_cast<std::uint8_t>(10 + k % 200), static_cast<std::uint8_t>(k));
    pin.matched(g, "intruder");
    EXPECT_EQ(pin.accept(g, t), Verdict::Intruder);
    pin.unmatched(g);
    EXPECT_EQ(pin.accept(controller, t), Verdict::Accepted);
  }
  EXPECT_LE(pin.writers().size(), WriterPin::kMaxWriters);
  EXPECT_EQ(pin.droppedTotal(), 3 * WriterPin::kMaxWriters);
}

}  // namespace
