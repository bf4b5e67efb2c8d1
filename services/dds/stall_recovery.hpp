#pragma once
/// \file
/// Detection of, and recovery from, a discovery that never completes: Fast DDS 2.9's
/// authentication handshake can stall for good under CPU starvation (docs/security.md,
/// Limits), and then a peer that should match never does. A participant (with its endpoints)
/// that has not matched its peers within a bound is destroyed and created anew: a new GUID, so
/// a new handshake with every peer. Each recreation is reported (a line naming what did not
/// match, after how long, and the attempt) and counted.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <utility>

#include "participant.hpp"

namespace tauguard::dds {

/// How long a peer may take to match before the participant is recreated, and how often.
struct StallPolicy {
  /// A secured handshake takes well under a second; tens of seconds mean it stalled.
  std::chrono::milliseconds bound{30000};
  /// Participants created at most (the first one included).
  int attempts = 4;
};

/// One participant and what hangs on it (a T made by a factory), recreated when it does not
/// match within the policy's bound. T owns its participant; references into T are valid only
/// until the next recreation (after waitMatched, take them anew).
template <typename T>
class Recreatable {
 public:
  using Make = std::function<std::unique_ptr<T>(int attempt)>;
  using Report = std::function<void(const std::string&)>;

  /// \p what names the participant in reports; \p make(attempt) creates it (attempt counts from
  /// 1); \p report receives one line per recreation (default: stderr).
  Recreatable(std::string what, Make make, StallPolicy policy = {}, Report report = {})
      : what_(std::move(what)),
        make_(std::move(make)),
        policy_(policy),
        report_(report ? std::move(report) : Report([](const std::string& line) {
          std::fprintf(stderr, "%s\n", line.c_str());
        })) {
    if (policy_.bound <= std::chrono::milliseconds::zero() || policy_.attempts < 1)
      throw DdsError(what_ + ": stall policy needs a positive bound and at least one attempt");
    current_ = make_(++attempt_);
  }

  T& get() { return *current_; }
  const T& get() const { return *current_; }

  /// Waits up to \p timeout in all until \p matched(T&, wait) is true, \p peer naming what should
  /// match (in reports). \p matched blocks at most \p wait and returns whether the peers matched.
  /// Each policy bound without a match destroys the T and makes a new one (reported), up to the
  /// policy's attempts in the T's life; false (reported) when time or attempts run out.
  template <typename Matched>
  bool waitMatched(const std::string& peer, Matched&& matched, std::chrono::milliseconds timeout) {
    using Clock = std::chrono::steady_clock;
    const auto until = Clock::now() + timeout;
    for (;;) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(until - Clock::now());
      const auto wait = std::max(std::chrono::milliseconds::zero(), std::min(left, policy_.bound));
      const auto started = Clock::now();
      if (matched(*current_, wait)) return true;
      const auto waited =
          std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - started);
      if (Clock::now() >= until) return giveUp(peer, waited);
      if (!recreate(peer, waited)) return false;
    }
  }

  /// For a caller that watches the match itself (the monitor, which waits for nothing): \p peer
  /// has not matched within \p waited. Destroys the T and makes a new one (reported) while the
  /// policy's attempts last; false (reported: giving up) when they are spent.
  bool recreate(const std::string& peer, std::chrono::milliseconds waited) {
    if (attempt_ >= policy_.attempts) return giveUp(peer, waited);
    report_(what_ + ": " + peer + " not matched within " + seconds(waited) +
            " s (a stalled DDS handshake, docs/security.md): participant recreated, attempt " +
            std::to_string(attempt_ + 1) + " of " + std::to_string(policy_.attempts));
    current_.reset();  // the old participant leaves first: its GUID is gone for the peers
    current_ = make_(++attempt_);
    ++recreations_;
    return true;
  }

  /// Participants recreated so far (0: the first one matched).
  int recreations() const { return recreations_; }
  int attempt() const { return attempt_; }

 private:
  /// Reports that \p peer did not match and no participant follows; false.
  bool giveUp(const std::string& peer, std::chrono::milliseconds waited) {
    report_(what_ + ": " + peer + " not matched within " + seconds(waited) + " s on attempt " +
            std::to_string(attempt_) + " of " + std::to_string(policy_.attempts) + ": giving up");
    return false;
  }

  static std::string seconds(std::chrono::milliseconds d) {
    char text[32];
    std::snprintf(text, sizeof text, "%.1f", static_cast<double>(d.count()) * 1e-3);
    return text;
  }

  std::string what_;
  Make make_;
  StallPolicy policy_;
  Report report_;
  std::unique_ptr<T> current_;
  int attempt_ = 0;
  int recreations_ = 0;
};

}  // namespace tauguard::dds
