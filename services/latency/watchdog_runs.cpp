#include "watchdog_runs.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>

namespace tauguard::latency {

void MissRuns::cycle(bool fresh) {
  if (fresh) {
    if (open_ > 0) ++runs_[static_cast<std::size_t>(std::min(open_, kMaxLength))];
    open_ = 0;
    started_ = true;
    ++cycles_;
    return;
  }
  if (!started_) return;
  ++cycles_;
  ++missed_;
  if (open_ < kMaxLength) ++open_;  // saturates: longer runs share the last bin
}

std::uint64_t MissRuns::trips(int watchdog_cycles) const {
  if (watchdog_cycles < 1 || watchdog_cycles > kMaxLength)
    throw std::invalid_argument("MissRuns::trips: watchdog_cycles must be 1 .. 64");
  std::uint64_t n = open_ >= watchdog_cycles;
  for (int l = watchdog_cycles; l <= kMaxLength; ++l) n += runs_[static_cast<std::size_t>(l)];
  return n;
}

void MissRuns::merge(const MissRuns& other) {
  for (int l = 1; l <= kMaxLength; ++l)
    runs_[static_cast<std::size_t>(l)] += other.runs_[static_cast<std::size_t>(l)];
  if (other.open_ > 0) ++runs_[static_cast<std::size_t>(other.open_)];
  cycles_ += other.cycles_;
  missed_ += other.missed_;
  started_ = started_ || other.started_;
}

std::string MissRuns::format() const {
  std::ostringstream s;
  s << "cycles " << cycles_ << " missed " << missed_ << " runs";
  std::array<std::uint64_t, kMaxLength + 1> r = runs_;
  if (open_ > 0) ++r[static_cast<std::size_t>(open_)];
  for (int l = 1; l <= kMaxLength; ++l)
    if (r[static_cast<std::size_t>(l)]) s << ' ' << l << ':' << r[static_cast<std::size_t>(l)];
  return s.str();
}

MissRuns MissRuns::parse(const std::string& text) {
  std::istringstream s(text);
  std::string w1, w2, w3;
  MissRuns m;
  if (!(s >> w1 >> m.cycles_ >> w2 >> m.missed_ >> w3) || w1 != "cycles" || w2 != "missed" ||
      w3 != "runs")
    throw std::invalid_argument("miss runs: expected 'cycles C missed M runs ...', got '" + text +
                                "'");
  std::string item;
  std::uint64_t missed = 0;
  while (s >> item) {
    const std::size_t colon = item.find(':');
    std::size_t used_l = 0, used_n = 0;
    int l = 0;
    std::uint64_t n = 0;
    try {
      if (colon == std::string::npos) throw std::invalid_argument("no colon");
      l = std::stoi(item.substr(0, colon), &used_l);
      n = std::stoull(item.substr(colon + 1), &used_n);
    } catch (const std::exception&) {
      throw std::invalid_argument("miss runs: '" + item + "' is not LENGTH:COUNT");
    }
    if (used_l != colon || used_n != item.size() - colon - 1 || l < 1 || l > kMaxLength)
      throw std::invalid_argument("miss runs: '" + item + "' is not LENGTH:COUNT, 1 <= LENGTH <= " +
                                  std::to_string(kMaxLength));
    m.runs_[static_cast<std::size_t>(l)] += n;
    missed += static_cast<std::uint64_t>(l) * n;
  }
  // Runs in the last bin may be longer than kMaxLength: then the lengths add up to at most M.
  if (m.runs_[kMaxLength] ? missed > m.missed_ : missed != m.missed_)
    throw std::invalid_argument("miss runs: the runs' lengths do not add up to 'missed' in '" +
                                text + "'");
  m.started_ = m.cycles_ > 0;
  return m;
}

}  // namespace tauguard::latency
