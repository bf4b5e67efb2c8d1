#pragma once
/// \file
/// The rigid-body robot model shared by the controller and the collision server.
///
/// Model is constant after loading (topology, placements, inertias, limits); Data holds
/// every buffer an algorithm writes, sized once from the Model, so that no algorithm
/// allocates after set-up (one Data per thread).
///
/// Conventions (used everywhere in tauguard):
///  - A *body* is what one movable joint moves: the joint's child link plus every link
///    attached to it by fixed joints. Body k is moved by joint k; the fixed root
///    (the URDF root link and what is fixed to it) is body -1, "the base".
///  - Joint order (= order of q, dq, tau, rows/cols of M) is depth-first over the URDF
///    tree, children in the order their <joint> elements appear in the file. A parent
///    always comes before its children: parent[k] < k.
///  - Spatial vectors are ordered [linear; angular]. Spatial motion vectors in the world
///    frame give the linear velocity of the point at the world origin O; frame Jacobians give
///    the linear velocity of the frame's origin, in the world frame (Pinocchio's
///    LOCAL_WORLD_ALIGNED).
///  - Frame notation (one for all of tauguard; docs/model.md):
///      X_A_B      pose of frame B in frame A (rotation R_A_B, position p_A_B): x_A =
///      X_A_B.act(x_B) oM<B>      pose of frame B in the world frame o (Pinocchio's oMi): oMi, oMk,
///      oMv <q>_<F>    any other quantity names the frame F of its coordinates last:
///                 p_world, p_link, axis_world, h_world; F = world, body, link, volume, ...
///      comments   "world frame" / "body frame" / "link frame" (not "in world", "world
///                 coordinates", _W or ^W); "about O" = about the world origin.
///    A member whose frame is fixed for all its entries gives it in its comment instead
///    (Data::oMi, Inertia::com: "body frame").
///  - Mimic joints are modelled as independent joints (as MuJoCo's URDF import does);
///    the tag is recorded in JointInfo::mimic for whoever wants to couple them.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <string>
#include <vector>

namespace tauguard::model {

using Vector3 = Eigen::Vector3d;
using Matrix3 = Eigen::Matrix3d;
using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix6X = Eigen::Matrix<double, 6, Eigen::Dynamic>;
using Matrix3X = Eigen::Matrix<double, 3, Eigen::Dynamic>;
using VectorX = Eigen::VectorXd;
using MatrixX = Eigen::MatrixXd;

/// A rigid transform: the pose of a frame B in a frame A (x_A = R * x_B + p).
struct SE3 {
  Matrix3 R = Matrix3::Identity();
  Vector3 p = Vector3::Zero();

  static SE3 Identity() { return {}; }
  SE3 operator*(const SE3& B) const { return {R * B.R, R * B.p + p}; }
  Vector3 act(const Vector3& x) const { return R * x + p; }
  SE3 inverse() const { return {R.transpose(), -R.transpose() * p}; }
};

/// Mass properties of a body in its own (joint) frame.
struct Inertia {
  double mass = 0.0;
  Vector3 com = Vector3::Zero();    ///< centre of mass, body frame
  Matrix3 I_com = Matrix3::Zero();  ///< rotational inertia about the com, body frame axes
};

enum class JointType { Revolute, Prismatic };

struct JointInfo {
  std::string name;
  JointType type = JointType::Revolute;
  bool continuous = false;          ///< revolute without position limits
  double lower = 0.0, upper = 0.0;  ///< position limits [rad or m] (±inf when continuous)
  double velocity_limit = 0.0;      ///< [rad/s or m/s], 0 when the URDF gives none
  double effort_limit = 0.0;        ///< [Nm or N], 0 when the URDF gives none
  double damping = 0.0;             ///< URDF <dynamics damping>, [Nms/rad]
  double friction = 0.0;            ///< URDF <dynamics friction>
  std::string mimic;                ///< URDF <mimic joint>, empty if none (modelled as independent)
  std::string parent_link, child_link;
};

/// A URDF link, located on a body: pose of the link frame in the body's joint frame.
struct Link {
  std::string name;
  int body = -1;    ///< movable joint index that moves it, -1 for the base
  SE3 X_body_link;  ///< pose of the link frame in the body frame
};

/// A fresh identity for every Model constructed (see Model::id).
std::uint64_t newModelId();

struct Model {
  /// Identity of this Model's numbers. Data remembers it, and every algorithm checks that it
  /// is given the Model its Data was made for. loadUrdf* sets it from the URDF text (a 64-bit
  /// fingerprint with the top bit set), so the same file loaded twice is the same Model (the
  /// loader is deterministic): a controller's Data may be read with another copy of the robot
  /// loaded from the same file. Any other Model gets a fresh number (newModelId); copies keep it.
  std::uint64_t id = newModelId();
  std::string name;    ///< robot name from the URDF
  std::string source;  ///< file it was loaded from (for messages)
  int nv = 0;          ///< number of movable joints = size of q, dq, tau

  // Per movable joint / body k (size nv):
  std::vector<JointInfo> joints;
  std::vector<int> parent;          ///< parent body, -1 for the base; parent[k] < k
  std::vector<SE3> X_parent_joint;  ///< joint frame at q=0 in the parent body frame
  std::vector<Vector3> axis;        ///< unit joint axis in the joint frame
  std::vector<Inertia> inertia;  ///< body inertia (child link + fixed-attached links), body frame
  std::vector<int> depth;        ///< number of movable ancestors (0 for a child of the base)

  std::vector<Link> links;  ///< every URDF link (including massless, fixed-attached ones)
  std::string root_link;
  Vector3 gravity{0.0, 0.0, -9.81};  ///< world frame [m/s^2]

  /// Index of a link by name, -1 if absent. Not real-time: resolve names once at set-up.
  int linkIndex(const std::string& name) const;
  /// Index of a movable joint by name, -1 if absent. Not real-time.
  int jointIndex(const std::string& name) const;
  /// Names of the movable joints, in model order.
  std::vector<std::string> jointNames() const;
  /// True if body a is b or an ancestor of b (a = -1, the base, is ancestor of all).
  bool isAncestor(int a, int b) const;
  /// Deepest common ancestor body of bodies a and b (-1: the base). The joints of a's and
  /// b's chains strictly below it are the ones "after the branch-off point" (paper, Eq. (5)).
  int branchOff(int a, int b) const;
  /// Total mass of all bodies and of the base [kg].
  double totalMass() const;
  double baseMass = 0.0;  ///< mass fixed to the world (not in any body)
  std::vector<std::string>
      warnings;  ///< questionable but accepted data (e.g. inertia triangle inequality)
};

/// Every buffer the algorithms write, sized once from the Model.
///
/// No hidden preconditions: a Data belongs to the Model it was made from (model_id), and
/// forwardKinematics records the q it stored poses and axes for (q, kinematics_valid). Every
/// algorithm checks, in every build type and without allocating, that it was given that Model,
/// that the algorithms reading oMi and S (crba, computeGravity, rnea, coriolis, the Jacobians,
/// linkPlacement) run after a forwardKinematics, and that every vector has the Model's size;
/// a violation throws std::invalid_argument naming the function, the sizes or the reason.
/// The overloads of crba, computeGravity, rnea and coriolis that take q run forwardKinematics
/// themselves; those without q compute for data.q, the q of the last forwardKinematics.
struct Data {
  explicit Data(const Model& model);

  // Identity (checked by every algorithm; written by the constructor and forwardKinematics):
  std::uint64_t model_id;         ///< Model::id of the Model this Data was sized for
  bool kinematics_valid = false;  ///< forwardKinematics has filled oMi and S (for q)
  VectorX q;                      ///< nv configuration of the last forwardKinematics (NaN before)

  // Forward kinematics (forwardKinematics):
  std::vector<SE3> oMi;  ///< world pose of body frame k, size nv
  Matrix6X S;  ///< 6 x nv joint motion axes, world frame (the joint Jacobian at the world origin O)

  // Dynamics:
  MatrixX M;    ///< nv x nv joint-space inertia (crba), full symmetric
  VectorX g;    ///< nv gravity torques (computeGravity / crba)
  VectorX c;    ///< nv Coriolis and centrifugal torques c(q, dq) (coriolis)
  VectorX tau;  ///< nv result of rnea

  // Workspace (world frame, about the world origin O):
  std::vector<double> m_c;       ///< composite mass of subtree k
  std::vector<Vector3> h_c;      ///< composite first moment m*com of subtree k, world frame
  std::vector<Matrix3> I_c;      ///< composite rotational inertia about O, world frame
  std::vector<double> m_body;    ///< body mass
  std::vector<Vector3> h_world;  ///< body first moment m*com, world frame
  std::vector<Matrix3> I_world;  ///< body rotational inertia about O, world frame
  std::vector<Vector6> v, a, f;  ///< spatial velocity, acceleration, force per body, world frame
  MatrixX L;  ///< nv x nv, inverseInertia: the tree factor of M = L^T L, then L^-1 (lower)
  /// One past the last body of body k's subtree: its descendants are k+1 .. subtree_end[k]-1
  /// (depth-first order). Set by the constructor from Model::parent.
  std::vector<int> subtree_end;
  std::vector<int> path;  ///< nv, inverseInertia: a joint's ancestors, root first
};

}  // namespace tauguard::model
