#include "services/fit/pair_matrix.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace tauguard::fit {

const char* pairReasonName(PairReason r) {
  switch (r) {
    case PairReason::Kept:
      return "";
    case PairReason::Adjacent:
      return "Adjacent";
    case PairReason::Always:
      return "Always";
    case PairReason::Never:
      return "Never";
  }
  return "";
}

bool adjacentLinks(const model::Model& model, int link_a, int link_b) {
  const int a = model.links[static_cast<std::size_t>(link_a)].body;
  const int b = model.links[static_cast<std::size_t>(link_b)].body;
  if (a == b) return true;
  const auto parentOf = [&](int body) {
    return body < 0 ? -2 : model.parent[static_cast<std::size_t>(body)];
  };
  return parentOf(a) == b || parentOf(b) == a;
}

Eigen::VectorXd sampleConfiguration(const model::Model& model, std::uint64_t& state) {
  Eigen::VectorXd q(model.nv);
  for (int k = 0; k < model.nv; ++k) {
    // splitmix64: the same sequence on every platform (std distributions are not specified).
    state += 0x9e3779b97f4a7c15ull;
    std::uint64_t z = state;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    z ^= z >> 31;
    const double u = static_cast<double>(z >> 11) * (1.0 / 9007199254740992.0);
    const model::JointInfo& j = model.joints[static_cast<std::size_t>(k)];
    const double lo = std::isfinite(j.lower) ? j.lower : -M_PI;
    const double hi = std::isfinite(j.upper) ? j.upper : M_PI;
    q[k] = lo + u * (hi - lo);
  }
  return q;
}

PairMatrix computePairMatrix(const model::Model& model, const std::vector<int>& links,
                             const LinkPairDistances& distances, const Eigen::VectorXd& q_default,
                             const PairMatrixOptions& o) {
  if (o.samples < 1) throw std::invalid_argument("pair matrix: samples must be >= 1");
  if (!(o.margin >= 0)) throw std::invalid_argument("pair matrix: margin must be >= 0");
  if (!(o.contact_margin >= 0))
    throw std::invalid_argument("pair matrix: contact_margin must be >= 0");
  if (!(o.always_fraction > 0 && o.always_fraction <= 1))
    throw std::invalid_argument("pair matrix: always_fraction must be in (0, 1]");
  PairMatrix m;
  m.samples = o.samples;
  std::vector<LinkPair> pairs;
  std::vector<int> sorted = links;
  std::sort(sorted.begin(), sorted.end());
  sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
  for (std::size_t i = 0; i < sorted.size(); ++i)
    for (std::size_t j = i + 1; j < sorted.size(); ++j) pairs.push_back({sorted[i], sorted[j]});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<char> wanted(pairs.size());
  m.pairs.resize(pairs.size());
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    PairStats& s = m.pairs[i];
    s.pair = pairs[i];
    wanted[i] = !adjacentLinks(model, pairs[i].link_a, pairs[i].link_b);
    s.reason = wanted[i] ? PairReason::Kept : PairReason::Adjacent;
    s.min_distance = wanted[i] ? std::numeric_limits<double>::infinity() : nan;
    s.max_distance = wanted[i] ? -std::numeric_limits<double>::infinity() : nan;
    s.default_distance = nan;
  }
  std::vector<double> d(pairs.size(), nan);
  distances(q_default, pairs, wanted, d);
  for (std::size_t i = 0; i < pairs.size(); ++i)
    if (wanted[i]) m.pairs[i].default_distance = d[i];
  std::uint64_t state = o.seed;
  for (int n = 0; n < o.samples; ++n) {
    distances(sampleConfiguration(model, state), pairs, wanted, d);
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      if (!wanted[i]) continue;
      PairStats& s = m.pairs[i];
      s.min_distance = std::min(s.min_distance, d[i]);
      s.max_distance = std::max(s.max_distance, d[i]);
      if (d[i] < 0) ++s.colliding;
      if (d[i] < o.contact_margin) ++s.in_contact;
    }
  }
  for (PairStats& s : m.pairs) {
    if (s.reason == PairReason::Kept) {
      if (s.in_contact >= o.always_fraction * o.samples)
        s.reason = PairReason::Always;
      else if (s.min_distance > o.margin)
        s.reason = PairReason::Never;
    }
    switch (s.reason) {
      case PairReason::Kept:
        ++m.kept;
        if (s.default_distance < 0) m.colliding_at_default.push_back(s.pair);
        break;
      case PairReason::Adjacent:
        ++m.adjacent;
        break;
      case PairReason::Always:
        ++m.always;
        break;
      case PairReason::Never:
        ++m.never;
        break;
    }
  }
  return m;
}

std::string srdfText(const model::Model& model, const PairMatrix& m, const PairMatrixOptions& o) {
  std::ostringstream s;
  s << "<?xml version=\"1.0\"?>\n"
    << "<!-- Written by `tauguard fit` (pair matrix): " << m.samples
    << " random configurations within the joint limits (seed " << o.seed << ").\n"
    << "     Disabled: Adjacent " << m.adjacent << " (same body or one joint apart), Always "
    << m.always << " (closer than " << o.contact_margin << " m in >= " << 100 * o.always_fraction
    << " % of the samples), Never "
    << m.never << " (never closer than " << o.margin << " m). Kept: " << m.kept
    << " link pairs. -->\n"
    << "<robot name=\"" << model.name << "\">\n";
  for (const PairStats& p : m.pairs) {
    if (p.reason == PairReason::Kept) continue;
    s << "  <disable_collisions link1=\""
      << model.links[static_cast<std::size_t>(p.pair.link_a)].name << "\" link2=\""
      << model.links[static_cast<std::size_t>(p.pair.link_b)].name << "\" reason=\""
      << pairReasonName(p.reason) << "\"/>\n";
  }
  s << "</robot>\n";
  return s.str();
}

}  // namespace tauguard::fit
