#pragma once
/// \file
/// The numbers of a URDF, read strictly (tinyxml2) before urdfdom sees the file.
///
/// urdfdom drops what it cannot read without a word (a NaN mass, `8kg`, `ixx="0,0438"`, a
/// misspelled `<mas>` leave the link massless). Here every numeric attribute that tauguard
/// uses is parsed by us, and anything not exactly a finite number in the right place is a
/// ModelError naming file, line, element, attribute and reason:
///  - `<link><inertial>`: `<origin xyz rpy>`, `<mass value>`, `<inertia ixx ixy ixz iyy iyz izz>`
///    (mass and all six moments required); any other child (e.g. `<mas>`) and a second
///    `<origin>`, `<mass>` or `<inertia>` are errors;
///  - `<joint>`: `<origin xyz rpy>`, `<axis xyz>`, `<limit lower upper effort velocity>` (effort
///    and velocity required), `<dynamics damping friction>`, `<mimic joint multiplier offset>`;
///    a second one of these is an error;
///  - `<link><collision>`: `<origin xyz rpy>` and the geometry: `<box size>`, `<sphere radius>`,
///    `<cylinder radius length>`, `<capsule radius length>`, `<mesh filename scale>`.
/// A number is what std::from_chars reads from the whole token (an optional leading '+'
/// allowed), finite; vectors are exactly three numbers separated by white space; unknown
/// attributes of these elements are errors (a misspelled `xzy` would be a dropped number),
/// except on `<dynamics>`, which robot vendors extend (Franka: D, K, mu_coulomb, mu_viscous).
/// A fixed joint may have a zero `<axis>` (it is unused); a moving joint may not.
/// `<visual>`, `<safety_controller>` and `<calibration>` are not used by tauguard and not read.

#include <map>
#include <string>

#include "model.hpp"

namespace tinyxml2 {
class XMLElement;
}

namespace tauguard::model {

/// The numbers of one `<inertial>` as written (link frame).
struct InertialNumbers {
  int line = 0;                   ///< line of the <inertial> element
  double mass = 0.0;              ///< [kg]
  Vector3 xyz = Vector3::Zero();  ///< centre of mass in the link frame [m]
  Vector3 rpy = Vector3::Zero();  ///< orientation of the inertia axes in the link frame [rad]
  double ixx = 0, ixy = 0, ixz = 0, iyy = 0, iyz = 0, izz = 0;  ///< about the com [kg m^2]
};

/// The numbers of one `<joint>` as written, with URDF's defaults where an element is absent.
struct JointNumbers {
  int line = 0;                     ///< line of the <joint> element
  Vector3 xyz = Vector3::Zero();    ///< joint frame origin in the parent link frame [m]
  Vector3 rpy = Vector3::Zero();    ///< joint frame orientation in the parent link frame [rad]
  Vector3 axis = Vector3::UnitX();  ///< joint axis in the joint frame (URDF default 1 0 0)
  bool has_limit = false;
  double lower = 0.0, upper = 0.0, effort = 0.0, velocity = 0.0;
  double damping = 0.0, friction = 0.0;
  bool has_mimic = false;
  std::string mimic_joint;
  double mimic_multiplier = 1.0, mimic_offset = 0.0;
};

struct UrdfNumbers {
  std::map<std::string, InertialNumbers>
      inertial;                                ///< by link name (links without <inertial> absent)
  std::map<std::string, JointNumbers> joints;  ///< by joint name
};

/// \brief Reads every number listed in the file comment from the children of \p robot.
/// \param source  file name used in messages
/// \throws ModelError "<source>:<line>: <element path>: attribute '<name>': <reason>"
UrdfNumbers readUrdfNumbers(const tinyxml2::XMLElement& robot, const std::string& source);

/// Rotation of URDF roll-pitch-yaw angles, R = Rz(yaw) Ry(pitch) Rx(roll), computed as urdfdom
/// does (through the same quaternion) so that the model keeps its numbers to the last bit.
Matrix3 rotationFromRpy(const Vector3& rpy);

}  // namespace tauguard::model
