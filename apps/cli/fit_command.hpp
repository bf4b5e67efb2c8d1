#pragma once
/// \file
/// `tauguard fit URDF -o DIR`: a collision model fitted to the robot's meshes (services/fit), the
/// pair matrix and its SRDF, and the checks that what was written is what the collision server
/// will read: the YAML is loaded back with the collision model's own loader and every mesh vertex
/// is tested against the loaded volumes with the collision engine's distances.

#include <string>
#include <vector>

#include "services/collision/collision_model.hpp"
#include "services/fit/pair_matrix.hpp"
#include "services/fit/robot_fit.hpp"

namespace tauguard::cli {

/// Worst enclosure margin of the fitted links' points in the volumes of \p cm (loaded from the
/// written YAML), by the collision engine's signed distance of a point (radius-0 sphere) to each
/// volume of its link: >= 0 when every vertex is inside.
double loadedWorstMargin(const model::Model& model, const collision::CollisionModel& cm,
                         const fit::RobotFit& fit, std::string* worst_link = nullptr);

/// The pair matrix of a loaded collision model (its srdf/disable_collisions are ignored: every
/// non-adjacent link pair is sampled), distances by the collision engine.
fit::PairMatrix pairMatrixOf(const model::Model& model, const collision::CollisionModel& cm,
                             const Eigen::VectorXd& q_default, const fit::PairMatrixOptions& o);

/// q = 0 clamped into the joint limits.
Eigen::VectorXd clampedZero(const model::Model& model);

/// \param argv argv[0] is "fit"; 0 ok, 1 bad input or a failed check, 2 usage.
int fitMain(int argc, char** argv);

}  // namespace tauguard::cli
