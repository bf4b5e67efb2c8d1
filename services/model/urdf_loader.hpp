#pragma once
/// \file
/// URDF (urdfdom) -> tauguard::model::Model.

#include <stdexcept>
#include <string>

#include "model.hpp"

namespace tauguard::model {

/// A bad robot description: what() names the file, the element and the reason.
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// \brief Loads a URDF file into a Model.
/// Supported joints: revolute, continuous, prismatic, fixed (fixed joints are merged into
/// the parent body). floating and planar joints are rejected.
/// A movable joint whose body and subtree carry no mass is rejected: its column of M
/// would be zero.
/// \throws ModelError naming the file, the element and the reason.
Model loadUrdfFile(const std::string& path);

/// Same, from URDF text; \p source_name is used in messages.
Model loadUrdfString(const std::string& xml, const std::string& source_name);

}  // namespace tauguard::model
