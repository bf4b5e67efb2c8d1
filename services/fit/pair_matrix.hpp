#pragma once
/// \file
/// The pair matrix (as MoveIt's setup assistant builds it): which link pairs a collision model
/// needs to check. Random configurations uniform within the joint limits; a link pair is
/// disabled when its links are adjacent (same body, or one movable joint apart: the collision
/// model never checks those), always in contact (closer than `contact_margin` in at least
/// `always_fraction` of the samples: it would push forever and fill the report; MoveIt's
/// "Always" is the case contact_margin = 0), or never closer than `margin`
/// (it never enters the report, checking it costs time for nothing). The rest is kept.
///
/// The geometry is a callback (the distances of every link pair at q), so this library needs no
/// collision engine: apps/cli binds it to the collision model (tauguard::collision).

#include <functional>
#include <string>
#include <vector>

#include "services/model/model.hpp"

namespace tauguard::fit {

enum class PairReason { Kept, Adjacent, Always, Never };
/// SRDF reason attribute: "Adjacent", "Always", "Never" (MoveIt's names), "" for Kept.
const char* pairReasonName(PairReason r);

struct LinkPair {
  int link_a = -1, link_b = -1;  ///< model link indices, link_a < link_b
};

/// Signed distance of every link pair at \p q (d[i] for pairs[i]: the smallest distance of their
/// volumes); adjacent pairs are not asked (their entry is left as is).
using LinkPairDistances =
    std::function<void(const Eigen::VectorXd& q, const std::vector<LinkPair>& pairs,
                       const std::vector<char>& wanted, std::vector<double>& d)>;

struct PairMatrixOptions {
  int samples = 20000;   ///< random configurations
  double margin = 0.15;  ///< "never closer than" [m] (default: the reporting distance)
  double always_fraction =
      0.95;  ///< "always in contact": closer than contact_margin in this fraction of samples
  /// "in contact" below this distance [m]. Fitted volumes of coarse meshes nest at a wrist
  /// (YuMi's link_5 and link_7 are never more than 3 mm apart): within a centimetre a repulsive
  /// field of d0 >> 1 cm can never let go of the pair, which then blocks the task for good.
  double contact_margin = 0.01;
  unsigned seed = 1;
};

struct PairStats {
  LinkPair pair;
  PairReason reason = PairReason::Kept;
  double min_distance = 0.0;    ///< over the samples [m] (adjacent: not sampled, NaN)
  int colliding = 0;            ///< samples with d < 0
  int in_contact = 0;           ///< samples with d < contact_margin
  double max_distance = 0.0;    ///< over the samples [m] (adjacent: NaN)
  double default_distance = 0;  ///< at the default posture (NaN for adjacent)
};

struct PairMatrix {
  std::vector<PairStats> pairs;  ///< every pair of links with volumes
  int samples = 0;
  int kept = 0, adjacent = 0, always = 0, never = 0;
  std::vector<LinkPair> colliding_at_default;  ///< kept pairs penetrating at the default posture
};

/// Adjacent in the collision model's sense: the same body, or one body the parent of the other.
bool adjacentLinks(const model::Model& model, int link_a, int link_b);

/// A configuration uniform within the joint limits (continuous joints: [-pi, pi]).
Eigen::VectorXd sampleConfiguration(const model::Model& model, std::uint64_t& state);

/// \brief Classifies every pair of \p links (links that carry volumes).
/// \param q_default the default posture (warned about pairs in collision there)
/// \throws std::invalid_argument for samples < 1, margin < 0, contact_margin < 0 or a fraction
///         outside (0, 1]
PairMatrix computePairMatrix(const model::Model& model, const std::vector<int>& links,
                             const LinkPairDistances& distances, const Eigen::VectorXd& q_default,
                             const PairMatrixOptions& options);

/// The SRDF: `<disable_collisions link1 link2 reason>` for every disabled pair, and a comment with
/// the counts and the sampling that found them.
std::string srdfText(const model::Model& model, const PairMatrix& m, const PairMatrixOptions& o);

}  // namespace tauguard::fit
