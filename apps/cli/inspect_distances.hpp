#pragma once
/// \file
/// `tauguard inspect distances --robot <path> --q a,b,c [--json] [--max-pairs N] [--all]`:
/// the collision model's volumes and pair counts and the reported pairs at one or more
/// configurations. JSON keys (DESIGN §7): volumes, checked_pairs, pairs (link_a, link_b,
/// distance, point_a, point_b (world), normal), overflow. Format in docs/collision.md.

namespace tauguard::collision {

/// \param argv argv[0] is "distances"; returns the process exit code (0 ok, 1 bad input, 2 usage).
int inspectDistancesMain(int argc, char** argv);

}  // namespace tauguard::collision
