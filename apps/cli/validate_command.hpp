#pragma once
/// \file
/// `tauguard validate FILE...`: offline checks of tauguard's files, each read by the loader its
/// process uses (URDF, collision YAML, SRDF, controller, bridge, scene), then cross-checked:
/// the collision model's robot is the URDF's (name, joints, links in model order), the SRDF's and
/// the controller's links exist, a scene's q0 has one value per joint and lies inside the joint
/// limits, the controller's reach max(d0, z2) is within the collision model's reporting distance,
/// the task link is present, every joint has the effort limit the bridge saturates to.

#include <string>
#include <vector>

namespace tauguard::cli {

struct Problem {
  std::string file;
  int line = 0;  ///< 0: the file as a whole
  std::string reason;
};

/// What a file was taken for: "urdf", "srdf", "collision", "controller", "bridge", "scene".
struct CheckedFile {
  std::string path, kind;
};

struct Validation {
  std::vector<CheckedFile> files;
  std::vector<Problem> problems;
};

/// Checks \p paths together (files a scene or a collision YAML names are checked too).
Validation validateFiles(const std::vector<std::string>& paths);

/// \param argv argv[0] is "validate"; 0 no problem, 1 problems (each listed), 2 usage.
int validateMain(int argc, char** argv);

}  // namespace tauguard::cli
