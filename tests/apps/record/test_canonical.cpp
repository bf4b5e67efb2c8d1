// The canonical CDR of a sample (apps/record/canonical.hpp): a sample whose entries beyond its
// counts (and whose character arrays after their NUL) hold a writer's stale values has the same
// canonical CDR as the sample built with those entries zero; the valid entries are kept.
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "apps/record/canonical.hpp"
#include "idl/tauguard_msgsPubSubTypes.h"

namespace {

using namespace tauguard;
using eprosima::fastrtps::rtps::SerializedPayload_t;

/// The type's plain CDR of \p sample into a buffer that was zero (the reference: no
/// canonicalisation).
template <typename T, typename PubSub>
std::vector<std::uint8_t> plainCdr(T sample) {
  PubSub type;
  SerializedPayload_t p(type.getSerializedSizeProvider(&sample)());
  std::memset(p.data, 0, p.max_size);
  EXPECT_TRUE(type.serialize(&sample, &p));
  return {p.data, p.data + p.length};
}

/// serializeCanonical into a buffer full of garbage (as a reused payload is).
template <typename T, typename PubSub>
std::vector<std::uint8_t> canonicalCdr(T sample) {
  PubSub type;
  SerializedPayload_t p(type.getSerializedSizeProvider(&sample)());
  std::memset(p.data, 0xA5, p.max_size);
  EXPECT_TRUE(record::serializeCanonical(sample, type, p));
  return {p.data, p.data + p.length};
}

template <std::size_t N>
void setText(std::array<char, N>& a, const char* text) {
  a.fill(0);
  std::strncpy(a.data(), text, N - 1);
}
/// A longer text written first, a shorter one over it (strncpy-free, as a writer reusing its
/// sample and copying only up to the NUL leaves it): stale characters after the NUL.
template <std::size_t N>
void setTextOverStale(std::array<char, N>& a, const char* text) {
  std::memset(a.data(), 'x', N);
  std::memcpy(a.data(), text, std::strlen(text) + 1);
}

msg::ContactPair pair(int k) {
  msg::ContactPair p;
  p.link_a(static_cast<short>(k));
  p.link_b(static_cast<short>(k + 3));
  p.volume_a(static_cast<short>(2 * k));
  p.volume_b(static_cast<short>(2 * k + 1));
  for (int i = 0; i < 3; ++i) {
    p.point_a()[i] = 0.1 * k + i;
    p.point_b()[i] = -0.2 * k + i;
    p.point_a_link()[i] = 0.01 * k * i;
    p.point_b_link()[i] = 0.03 * k - i;
    p.normal()[i] = i == 2 ? 1.0 : 0.0;
  }
  p.distance(0.05 + 0.01 * k);
  return p;
}

msg::EnvironmentPair environmentPair(int k) {
  msg::EnvironmentPair e;
  e.pair(pair(k));
  e.pair().link_b(-1);
  e.pair().volume_b(-1);
  e.source_id(0x1234567890ull + static_cast<unsigned>(k));
  e.obstacle_id(static_cast<std::uint32_t>(k));
  e.obstacle_index(static_cast<short>(k));
  e.velocity_b({0.1 * k, 0.2, 0.3});
  return e;
}

msg::ReportedObstacle obstacle(int k) {
  msg::ReportedObstacle o;
  o.source_id(77u + static_cast<unsigned>(k));
  o.primitive().id(static_cast<std::uint32_t>(k));
  o.primitive().shape(2);
  o.primitive().position({0.5 * k, 0.1, 0.9});
  o.primitive().orientation({1, 0, 0, 0});
  o.primitive().half_extents({0.1, 0.2, 0.3});
  o.primitive().has_velocity(true);
  o.primitive().linear_velocity({0.01 * k, 0, 0});
  return o;
}

TEST(Canonical, ContactPairsEnvironmentAndObstacleTailsAreZeroed) {
  // The reference: 3 self-collision pairs, 2 environment pairs, 1 obstacle, the rest zero.
  msg::ContactPairs zeroed;
  zeroed.header().seq(42);
  zeroed.header().stamp_ns(123456789);
  zeroed.header().bridge_id(99);
  zeroed.n(3);
  for (int k = 0; k < 3; ++k) zeroed.pairs()[static_cast<std::size_t>(k)] = pair(k + 1);
  zeroed.n_environment(2);
  for (int k = 0; k < 2; ++k) zeroed.environment()[static_cast<std::size_t>(k)] = environmentPair(k + 1);
  zeroed.n_obstacles(1);
  zeroed.obstacles()[0] = obstacle(1);
  setText(zeroed.obstacles()[0].source(), "table");
  setText(zeroed.expired_source(), "cam");
  zeroed.reporting_distance(0.3);
  zeroed.robot_id(0xABCDEFull);

  // The same message as a writer that reused its sample leaves it: an earlier report had more
  // of everything.
  msg::ContactPairs stale = zeroed;
  for (std::size_t k = 3; k < stale.pairs().size(); ++k) stale.pairs()[k] = pair(static_cast<int>(k) + 10);
  for (std::size_t k = 2; k < stale.environment().size(); ++k)
    stale.environment()[k] = environmentPair(static_cast<int>(k) + 10);
  for (std::size_t k = 1; k < stale.obstacles().size(); ++k) {
    stale.obstacles()[k] = obstacle(static_cast<int>(k) + 10);
    setText(stale.obstacles()[k].source(), "old source");
  }
  setTextOverStale(stale.obstacles()[0].source(), "table");
  setTextOverStale(stale.expired_source(), "cam");

  const auto reference = plainCdr<msg::ContactPairs, msg::ContactPairsPubSubType>(zeroed);
  ASSERT_NE((plainCdr<msg::ContactPairs, msg::ContactPairsPubSubType>(stale)), reference)
      << "the stale sample's plain CDR must differ, or the test proves nothing";
  EXPECT_EQ((canonicalCdr<msg::ContactPairs, msg::ContactPairsPubSubType>(stale)), reference);
  // Canonical is a fixed point: the zeroed sample is unchanged.
  EXPECT_EQ((canonicalCdr<msg::ContactPairs, msg::ContactPairsPubSubType>(zeroed)), reference);

  // Each class on its own: a stale tail in only one of them is zeroed too.
  for (int which = 0; which < 3; ++which) {
    msg::ContactPairs one = zeroed;
    if (which == 0) one.pairs()[63] = pair(5);
    if (which == 1) one.environment()[15] = environmentPair(5);
    if (which == 2) one.obstacles()[15] = obstacle(5);
    EXPECT_EQ((canonicalCdr<msg::ContactPairs, msg::ContactPairsPubSubType>(one)), reference)
        << "class " << which;
  }
}

TEST(Canonical, CountsBeyondTheArraysZeroNothing) {
  msg::ContactPairs m;
  m.n(1000);  // invalid: larger than the 64 entries
  m.n_environment(1000);
  m.n_obstacles(1000);
  m.pairs()[63] = pair(1);
  m.environment()[15] = environmentPair(1);
  m.obstacles()[15] = obstacle(1);
  msg::ContactPairs copy = m;
  record::canonicalize(m);
  EXPECT_EQ((plainCdr<msg::ContactPairs, msg::ContactPairsPubSubType>(m)),
            (plainCdr<msg::ContactPairs, msg::ContactPairsPubSubType>(copy)));
}

TEST(Canonical, JointStateTorqueCommandControllerStatusLatencyReport) {
  {
    msg::JointState zeroed;
    zeroed.n(19);
    for (std::size_t k = 0; k < 19; ++k) zeroed.q()[k] = zeroed.dq()[k] = zeroed.tau_measured()[k] = 0.1 * static_cast<double>(k) + 1;
    msg::JointState stale = zeroed;
    for (std::size_t k = 19; k < 64; ++k) stale.q()[k] = stale.dq()[k] = stale.tau_measured()[k] = 7.0;
    EXPECT_EQ((canonicalCdr<msg::JointState, msg::JointStatePubSubType>(stale)),
              (plainCdr<msg::JointState, msg::JointStatePubSubType>(zeroed)));
  }
  {
    msg::TorqueCommand zeroed;
    zeroed.n(7);
    for (std::size_t k = 0; k < 7; ++k) zeroed.tau()[k] = -2.0 * static_cast<double>(k) + 0.5;
    msg::TorqueCommand stale = zeroed;
    for (std::size_t k = 7; k < 64; ++k) stale.tau()[k] = 3.0;
    EXPECT_EQ((canonicalCdr<msg::TorqueCommand, msg::TorqueCommandPubSubType>(stale)),
              (plainCdr<msg::TorqueCommand, msg::TorqueCommandPubSubType>(zeroed)));
  }
  {
    msg::ControllerStatus zeroed;
    zeroed.n_pairs(4);
    for (std::size_t k = 0; k < 4; ++k) {
      zeroed.activation()[k] = 0.25 * static_cast<double>(k);
      zeroed.distance()[k] = 0.1;
      zeroed.link_a()[k] = static_cast<short>(k);
      zeroed.link_b()[k] = static_cast<short>(k + 5);
    }
    msg::ControllerStatus stale = zeroed;
    for (std::size_t k = 4; k < 64; ++k) {
      stale.activation()[k] = stale.distance()[k] = 9;
      stale.link_a()[k] = stale.link_b()[k] = 3;
    }
    EXPECT_EQ((canonicalCdr<msg::ControllerStatus, msg::ControllerStatusPubSubType>(stale)),
              (plainCdr<msg::ControllerStatus, msg::ControllerStatusPubSubType>(zeroed)));
  }
  {
    msg::LatencyReport zeroed;
    setText(zeroed.process(), "controller");
    zeroed.n_stages(2);
    setText(zeroed.stages()[0].name(), "receive");
    setText(zeroed.stages()[1].name(), "law");
    zeroed.stages()[1].p99_us(12.5);
    setText(zeroed.intruder_topic(), "joint_state");
    setText(zeroed.intruder_participant(), "?");
    setText(zeroed.intruder_guid(), "01.02");
    msg::LatencyReport stale = zeroed;
    setTextOverStale(stale.process(), "controller");
    setTextOverStale(stale.stages()[0].name(), "receive");
    setTextOverStale(stale.stages()[1].name(), "law");
    setTextOverStale(stale.intruder_topic(), "joint_state");
    setTextOverStale(stale.intruder_participant(), "?");
    setTextOverStale(stale.intruder_guid(), "01.02");
    for (std::size_t k = 2; k < 8; ++k) {
      setText(stale.stages()[k].name(), "old");
      stale.stages()[k].count(5);
    }
    EXPECT_EQ((canonicalCdr<msg::LatencyReport, msg::LatencyReportPubSubType>(stale)),
              (plainCdr<msg::LatencyReport, msg::LatencyReportPubSubType>(zeroed)));
  }
}

}  // namespace
