#include "writer_pin.hpp"

#include <algorithm>
#include <stdexcept>

namespace tauguard::dds {

void guidText(const Guid& g, char* out) {
  static constexpr char kHex[] = "0123456789abcdef";
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (i == 12) *out++ = '.';
    *out++ = kHex[g[i] >> 4];
    *out++ = kHex[g[i] & 0xf];
  }
  *out = '\0';
}

std::string guidText(const Guid& g) {
  char text[34];
  guidText(g, text);
  return text;
}

Guid parseGuid(const std::string& text) {
  std::string hex;
  for (std::size_t i = 0; i < text.size(); ++i)
    if (!(text[i] == '.' && i == 24)) hex.push_back(text[i]);
  auto bad = [&]() {
    return std::invalid_argument("'" + text +
                                 "' is not a writer GUID (32 hex digits, a dot after the 24th "
                                 "allowed, as the alarm prints it)");
  };
  if (hex.size() != 32) throw bad();
  Guid g{};
  for (std::size_t i = 0; i < 16; ++i) {
    auto nibble = [&](char c) -> int {
      if (c >= '0' && c <= '9') return c - '0';
      if (c >= 'a' && c <= 'f') return c - 'a' + 10;
      if (c >= 'A' && c <= 'F') return c - 'A' + 10;
      throw bad();
    };
    g[i] = static_cast<std::uint8_t>(nibble(hex[2 * i]) << 4 | nibble(hex[2 * i + 1]));
  }
  return g;
}

const char* pinStateName(PinState s) {
  switch (s) {
    case PinState::Pinned:
      return "pinned";
    case PinState::NoWriter:
      return "no legitimate writer";
    case PinState::Ambiguous:
      return "AMBIGUOUS (two candidates, none trusted)";
  }
  return "?";
}

std::vector<std::string> legitimateWriterNames(const std::string& topic) {
  if (topic == "torque_command") return {"controller"};
  if (topic == "joint_state") return {"sim_bridge", "robot_bridge"};
  if (topic == "contact_pairs") return {"collision_server"};
  throw std::invalid_argument("no legitimate writer defined for topic '" + topic + "'");
}

WriterPin::WriterPin(std::string topic, std::vector<std::string> legitimate_names,
                     std::optional<Guid> trusted, std::int64_t silence_ns)
    : topic_(std::move(topic)),
      names_(std::move(legitimate_names)),
      trusted_(trusted),
      silence_ns_(silence_ns) {
  writers_.reserve(kMaxWriters);
  unknown_.participant = "?";
}

bool WriterPin::isCandidate(const Guid& g, const std::string& name) const {
  if (trusted_) return g == *trusted_;
  return std::find(names_.begin(), names_.end(), name) != names_.end();
}

WriterPin::WriterInfo* WriterPin::find(const Guid& g) {
  for (auto& w : writers_)
    if (w.guid == g) return &w;
  return nullptr;
}
const WriterPin::WriterInfo* WriterPin::find(const Guid& g) const {
  for (const auto& w : writers_)
    if (w.guid == g) return &w;
  return nullptr;
}

void WriterPin::matched(const Guid& writer, const std::string& participant_name) {
  WriterInfo* w = find(writer);
  if (!w) {
    if (writers_.size() < kMaxWriters) {
      writers_.emplace_back();
      w = &writers_.back();
    } else {
      // Full: reuse the entry of a writer that is gone (the one that left first in the list);
      // its counts stay in the totals.
      auto gone = std::find_if(writers_.begin(), writers_.end(),
                               [](const WriterInfo& x) { return !x.alive; });
      if (gone == writers_.end()) return;  // 64 live writers: the rest count as unknown
      if (newest_intruder_ == static_cast<int>(gone - writers_.begin())) newest_intruder_ = -2;
      *gone = WriterInfo{};
      w = &*gone;
    }
    w->guid = writer;
  }
  w->alive = true;
  if (!participant_name.empty()) w->participant = participant_name;
  w->candidate = isCandidate(writer, w->participant);
}

void WriterPin::unmatched(const Guid& writer) {
  if (WriterInfo* w = find(writer)) w->alive = false;
}

void WriterPin::participantNamed(const std::array<std::uint8_t, 12>& prefix,
                                 const std::string& name) {
  for (auto& w : writers_)
    if (std::equal(prefix.begin(), prefix.end(), w.guid.begin()) && w.participant != name) {
      w.participant = name;
      w.candidate = isCandidate(w.guid, name);
    }
}

bool WriterPin::otherCandidateSending(const WriterInfo* self, std::int64_t now_ns) const {
  for (const auto& w : writers_)
    if (&w != self && w.candidate && w.alive && w.sent && now_ns - w.last_sample_ns < silence_ns_)
      return true;
  return false;
}

void WriterPin::drop(WriterInfo* w, std::int64_t now_ns) {
  ++w->dropped;
  ++dropped_total_;
  newest_intruder_ = w == &unknown_ ? -1 : static_cast<int>(w - writers_.data());
  newest_intruder_ns_ = now_ns;
}

Verdict WriterPin::accept(const Guid& writer, std::int64_t now_ns) {
  WriterInfo* w = find(writer);
  if (!w) {
    drop(&unknown_, now_ns);
    unknown_.guid = writer;
    return Verdict::Unknown;
  }
  if (!w->candidate) {
    drop(w, now_ns);
    return Verdict::Intruder;
  }
  const bool other = !trusted_ && otherCandidateSending(w, now_ns);
  w->last_sample_ns = now_ns;
  w->sent = true;
  if (other) {
    drop(w, now_ns);
    return Verdict::Ambiguous;
  }
  ++w->accepted;
  ++accepted_total_;
  return Verdict::Accepted;
}

PinState WriterPin::state(std::int64_t now_ns) const {
  int alive = 0, sending = 0;
  for (const auto& w : writers_)
    if (w.candidate && w.alive) {
      ++alive;
      sending += w.sent && now_ns - w.last_sample_ns < silence_ns_;
    }
  if (trusted_) return alive > 0 ? PinState::Pinned : PinState::NoWriter;
  if (sending >= 2) return PinState::Ambiguous;
  if (sending == 1) return PinState::Pinned;
  // None sending: the first candidate to send is accepted (a restarted process's new writer
  // beside its killed predecessor's, still matched until its lease expires).
  return alive == 0 ? PinState::NoWriter : PinState::Pinned;
}

std::optional<Guid> WriterPin::pinned(std::int64_t now_ns) const {
  if (state(now_ns) != PinState::Pinned) return std::nullopt;
  const WriterInfo* best = nullptr;
  for (const auto& w : writers_)
    if (w.candidate && w.alive &&
        (!best || (w.sent && (!best->sent || w.last_sample_ns > best->last_sample_ns))))
      best = &w;
  if (!best) return std::nullopt;
  return best->guid;
}

int WriterPin::droppingWriters() const {
  int n = unknown_.dropped > 0;
  for (const auto& w : writers_) n += w.dropped > 0;
  return n;
}

const WriterPin::WriterInfo* WriterPin::newestIntruder() const {
  if (newest_intruder_ == -1) return &unknown_;
  if (newest_intruder_ < 0) return nullptr;
  return &writers_[static_cast<std::size_t>(newest_intruder_)];
}

}  // namespace tauguard::dds
