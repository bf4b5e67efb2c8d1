#pragma once
/// \file
/// A per-cycle state (a bit set: law faults, a mode) that is logged when it changes, at most
/// once per interval: a state that flickers at the control rate gives one line per interval,
/// which says how many changes it stands for, instead of a line per cycle. No allocation.

#include <cstdint>

namespace tauguard::node {

class ThrottledTransitions {
 public:
  /// \p interval_ns between two lines; \p initial: the state taken as logged at the start.
  explicit ThrottledTransitions(std::int64_t interval_ns, std::uint8_t initial = 0)
      : interval_ns_(interval_ns), logged_(initial), state_(initial) {}

  /// The state of this cycle at \p now_ns. Returns true if a line is due now: the state
  /// differs from the last logged one, or it changed and changed back since, and the interval
  /// since the last line has passed. After true, previous() is the state of the last line,
  /// changes() the changes it covers; the line is then taken as written.
  bool update(std::uint8_t state, std::int64_t now_ns) {
    if (state != state_) ++pending_;
    state_ = state;
    if (pending_ == 0 || (have_line_ && now_ns < last_line_ns_ + interval_ns_)) return false;
    previous_ = logged_;
    logged_ = state;
    changes_ = pending_;
    pending_ = 0;
    last_line_ns_ = now_ns;
    have_line_ = true;
    return true;
  }
  std::uint8_t previous() const { return previous_; }
  std::uint8_t current() const { return logged_; }
  std::uint64_t changes() const { return changes_; }

 private:
  std::int64_t interval_ns_, last_line_ns_ = 0;
  std::uint8_t logged_, state_, previous_ = 0;
  std::uint64_t pending_ = 0, changes_ = 0;
  bool have_line_ = false;
};

}  // namespace tauguard::node
