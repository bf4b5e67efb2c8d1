#pragma once
/// \file
/// One legitimate writer per control stream (issue 13 §1): which writer of a topic a reader
/// accepts, as a pure class (no Fast DDS), so the rules are a plain GoogleTest.
///
/// A stream names the participant names of its legitimate writer (the names the launcher gives
/// the processes: torque_command from "controller", joint_state from "sim_bridge" or
/// "robot_bridge", contact_pairs from "collision_server"). A writer matched from a participant
/// of such a name is a *candidate*; every other writer is an *intruder*. The rules, per sample:
/// - The operator named a writer (`--trust-writer TOPIC=GUID`): that writer only is accepted,
///   whatever the names; every other one is an intruder.
/// - Otherwise a candidate's sample is accepted iff no other candidate still matched sent a
///   sample within the last `silence_ns` (default 1 s). One candidate: it is pinned.
/// - Two candidates sending at once (a second process with the legitimate name): neither is
///   accepted (Ambiguous) until one goes away or the operator says which; the bridge falls
///   into safe torque by its watchdog and the alarm names both.
/// - The legitimate process restarts: the old writer is unmatched by DDS (its participant left,
///   or its lease expired), or it has been silent for `silence_ns` while the new one sends: the
///   new one is accepted. A killed process does not block its successor for a lease duration.
/// Every rejected sample is counted against its writer (per-writer drop counts) and the newest
/// one is remembered (participant name, GUID) for the alarm. Nothing allocates after a writer's
/// match: accept() is the receive thread's hot path. Not thread-safe: the caller locks.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace tauguard::dds {

/// An RTPS GUID: 12-byte participant prefix + 4-byte entity id.
using Guid = std::array<std::uint8_t, 16>;

/// "0102030405060708090a0b0c.000001c1": prefix, dot, entity id, lower-case hex.
std::string guidText(const Guid& g);
/// The same into \p out (at least 34 chars, NUL-terminated): no allocation.
void guidText(const Guid& g, char* out);
/// Parses guidText's form (the dot optional). \throws std::invalid_argument naming the text.
Guid parseGuid(const std::string& text);

enum class Verdict : std::uint8_t {
  Accepted,   ///< the legitimate writer
  Intruder,   ///< a writer that is not a candidate (another name, or not the operator's choice)
  Ambiguous,  ///< a candidate, but another candidate is sending too: neither is trusted
  Unknown,    ///< a writer never matched (no discovery data): not trusted
};

/// What the stream's pin is, for the alarm and latency_report.
enum class PinState : std::uint8_t {
  Pinned = 0,     ///< one candidate sending (or none sending recently and one or more matched)
  NoWriter = 1,   ///< no candidate matched
  Ambiguous = 2,  ///< two or more candidates sending: none trusted until the operator chooses
};
const char* pinStateName(PinState s);

/// The participant names of a control stream's legitimate writer (the launcher's process
/// names): torque_command "controller"; joint_state "sim_bridge", "robot_bridge";
/// contact_pairs "collision_server". \throws std::invalid_argument for another topic.
std::vector<std::string> legitimateWriterNames(const std::string& topic);

class WriterPin {
 public:
  static constexpr std::int64_t kDefaultSilenceNs = 1'000'000'000;
  static constexpr std::size_t kMaxWriters = 64;  ///< writers remembered (counts) per stream

  /// \p legitimate_names: participant names of the legitimate writer; \p trusted: the
  /// operator's choice (then the names do not matter).
  WriterPin(std::string topic, std::vector<std::string> legitimate_names,
            std::optional<Guid> trusted = std::nullopt,
            std::int64_t silence_ns = kDefaultSilenceNs);

  /// A writer matched the reader (discovery); \p participant_name may be empty if not yet known.
  void matched(const Guid& writer, const std::string& participant_name);
  /// The writer is gone (unmatched).
  void unmatched(const Guid& writer);
  /// The participant of GUID prefix \p prefix is named \p name (a late name for its writers).
  void participantNamed(const std::array<std::uint8_t, 12>& prefix, const std::string& name);

  /// The rule for one sample of \p writer at \p now_ns (monotonic); counts what it rejects.
  Verdict accept(const Guid& writer, std::int64_t now_ns);

  struct WriterInfo {
    Guid guid{};
    std::string participant;
    bool candidate = false, alive = false;
    std::uint64_t accepted = 0, dropped = 0;
    std::int64_t last_sample_ns = 0;
    bool sent = false;
  };
  const std::string& topic() const { return topic_; }
  PinState state(std::int64_t now_ns) const;
  /// The accepted writer now, if exactly one candidate is trusted.
  std::optional<Guid> pinned(std::int64_t now_ns) const;
  std::uint64_t droppedTotal() const { return dropped_total_; }
  std::uint64_t acceptedTotal() const { return accepted_total_; }
  /// Writers with at least one dropped sample (intruders, or candidates while ambiguous).
  int droppingWriters() const;
  /// The writer of the newest dropped sample (nullptr: none yet).
  const WriterInfo* newestIntruder() const;
  std::int64_t newestIntruderNs() const { return newest_intruder_ns_; }
  const std::vector<WriterInfo>& writers() const { return writers_; }
  const std::optional<Guid>& trusted() const { return trusted_; }

 private:
  WriterInfo* find(const Guid& g);
  const WriterInfo* find(const Guid& g) const;
  bool isCandidate(const Guid& g, const std::string& name) const;
  /// Candidates other than \p self still matched that sent within the silence window.
  bool otherCandidateSending(const WriterInfo* self, std::int64_t now_ns) const;
  void drop(WriterInfo* w, std::int64_t now_ns);

  std::string topic_;
  std::vector<std::string> names_;
  std::optional<Guid> trusted_;
  std::int64_t silence_ns_;
  std::vector<WriterInfo> writers_;  ///< reserved kMaxWriters: no allocation on match
  WriterInfo unknown_;               ///< samples of writers never matched
  std::uint64_t dropped_total_ = 0, accepted_total_ = 0;
  int newest_intruder_ = -2;  ///< index in writers_, -1 unknown_, -2 none
  std::int64_t newest_intruder_ns_ = 0;
};

}  // namespace tauguard::dds
