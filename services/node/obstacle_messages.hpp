#pragma once
/// \file
/// The obstacles topic and the environment pairs of contact_pairs between their IDL types
/// (idl/tauguard_msgs.idl) and the collision engine's (services/collision/obstacles.hpp,
/// services/contact/contact_pair.hpp). Copies only; validation is ObstacleSet::check. No
/// allocation.

#include "idl/tauguard_msgs.h"
#include "services/collision/obstacles.hpp"
#include "services/contact/contact_pair.hpp"

namespace tauguard::node {

/// A primitive as published. The quaternion is taken as given (a non-unit one gives a rotation
/// matrix that ObstacleSet::check refuses); has_velocity = 0 gives zero velocities.
void obstacleFromMsg(const msg::Obstacle& m, collision::Obstacle& o);
void obstacleToMsg(const collision::Obstacle& o, msg::Obstacle& m);

/// A set as published; n is kept as sent (check() refuses n > kMaxObstacles), at most
/// kMaxObstacles primitives are copied. source_id is filled from the name.
void obstacleSetFromMsg(const msg::ObstacleSet& m, collision::ObstacleSet& s);
void obstacleSetToMsg(const collision::ObstacleSet& s, msg::ObstacleSet& m);

/// An environment pair of a report (its obstacle's index into ContactPairs.obstacles).
void environmentPairToMsg(const ContactPair& p, int obstacle_index, msg::EnvironmentPair& m);
/// \return the obstacle index the pair names
int environmentPairFromMsg(const msg::EnvironmentPair& m, ContactPair& p);

}  // namespace tauguard::node
