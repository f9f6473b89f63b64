// sdk::CharacterModel: an articulated character as every character plugin sees it (DESIGN.md §3
// "Characters"): bodies in a tree, one joint per body, mass properties, contact points. The
// articulated and mujoco simulators, the momentum optimizer and the path warper share it.
//
// Conventions (the same as MuJoCo's, so the two engines agree coordinate by coordinate):
// - Each body's frame sits at its joint. `offset` and `orientation` place that frame in the parent
//   body's frame when every coordinate is at its neutral value.
// - Quaternions are stored w, x, y, z. A ball joint's velocity is the angular velocity in the
//   child frame. A free joint's velocity is the world-frame linear velocity of the body origin,
//   then the angular velocity in the body frame.
// - euler3 applies its three axes intrinsically in the order listed: R = R(a0,q0)·R(a1,q1)·R(a2,q2).
//   free_euler (a BVH root) is three translations along the parent's x, y, z followed by euler3.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "choreo/sdk/export.h"
#include "choreo/sdk/status.h"

namespace choreo::sdk {

/// How a body moves relative to its parent.
enum class JointType : int {
  kFixed,      ///< welded: nq = nv = 0
  kRevolute,   ///< rotation about `axis`: nq = nv = 1 (rad)
  kPrismatic,  ///< translation along `axis`: nq = nv = 1 (m)
  kBall,       ///< quaternion: nq = 4, nv = 3 (child-frame angular velocity)
  kEuler3,     ///< three rotations about `axes` in order: nq = nv = 3 (rad)
  kFree,       ///< translation + quaternion: nq = 7, nv = 6
  kFreeEuler,  ///< translation x, y, z + euler3: nq = nv = 6 (BVH roots)
};

/// The name scene files and error messages use ("revolute", "ball", ...).
CHOREO_SDK_API std::string_view JointTypeName(JointType type);
/// Coordinates (nq) and velocities (nv) of a joint type.
CHOREO_SDK_API int JointNq(JointType type);
CHOREO_SDK_API int JointNv(JointType type);

/// One body and the joint that connects it to its parent.
struct Joint {
  std::string name;  ///< unique among joints; also names the coordinates ("knee_l", "hip_l:x")
  JointType type = JointType::kFixed;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< revolute/prismatic, body frame, unit
  /// euler3/free_euler rotation axes in application order, body frame, unit.
  std::array<Eigen::Vector3d, 3> axes{Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX(),
                                      Eigen::Vector3d::UnitY()};
  /// Per-velocity limits (rad or m) for revolute, prismatic and euler3 coordinates; empty = none.
  /// A ball or free joint takes no limits.
  std::vector<double> lower, upper;
  double damping = 0.0;   ///< viscous joint damping, N·m·s/rad (or N·s/m), per velocity
  double armature = 0.0;  ///< rotor inertia added to the mass matrix diagonal, kg·m²
};

/// A visual and collision shape fixed to a body (body frame).
struct BodyShape {
  enum class Kind : int { kSphere, kCapsule, kBox };
  Kind kind = Kind::kCapsule;
  Eigen::Vector3d from = Eigen::Vector3d::Zero();  ///< centre (sphere, box) or first end (capsule)
  Eigen::Vector3d to = Eigen::Vector3d::Zero();    ///< second end (capsule)
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();  ///< box, in the body frame axes
  double radius = 0.05;
};

struct Body {
  std::string name;  ///< unique among bodies
  int parent = -1;   ///< index of the parent body; -1 = the world. Parents come before children.
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();                ///< joint frame in parent, m
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  ///< joint frame in parent
  Joint joint;
  double mass = 0.0;                                      ///< kg; 0 only for a massless link
  Eigen::Vector3d com = Eigen::Vector3d::Zero();          ///< centre of mass, body frame, m
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();      ///< about the com, body frame, kg·m²
  std::vector<BodyShape> shapes;                          ///< for drawing (and MuJoCo geoms)
};

/// A point that can touch the ground: a sphere of `radius` at `position` in the body's frame.
struct ContactPoint {
  int body = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double radius = 0.0;  ///< m; the point touches when its height falls below the radius
};

/// Bodies in parent-before-child order, contact points, and the coordinate layout derived by
/// Finalize(). Build one, call Validate(), then use it read-only (it is shared across threads).
struct CHOREO_SDK_API CharacterModel {
  std::string name;
  std::string source;  ///< where it came from (file or built-in name), for messages
  std::vector<Body> bodies;
  std::vector<ContactPoint> contacts;

  // ---- derived by Finalize() ----
  int nq = 0;
  int nv = 0;
  std::vector<int> q_index;  ///< first coordinate of each body's joint
  std::vector<int> v_index;  ///< first velocity of each body's joint

  /// Checks the model and derives the layout. Every problem is reported at once, each naming the
  /// body or joint, the field, the bad value and what is allowed (a missing parent, a repeated
  /// name, zero or negative mass, an inertia that is not symmetric positive definite or breaks the
  /// triangle inequality, a zero axis, limits of the wrong length or with lower > upper).
  Status Validate();
  /// Derives nq, nv, q_index, v_index without checking (Validate calls it).
  void Finalize();

  /// Index of the body or joint called `name`, or -1.
  int FindBody(std::string_view name) const;
  int FindJoint(std::string_view name) const;
  /// The total mass, kg.
  double TotalMass() const;
  /// Names of the nq coordinates ("root:x", "root:qw", "knee_l") and of the nv velocities.
  std::vector<std::string> CoordinateNames() const;
  std::vector<std::string> VelocityNames() const;
  /// The neutral configuration: zeros, identity quaternions.
  Eigen::VectorXd NeutralQ() const;
  /// Integrates q ← q ⊕ v·dt on the manifold (quaternions by the exponential map, renormalised).
  void Integrate(double* q, const double* v, double dt) const;
  /// The tangent difference v = (q1 ⊖ q0) / dt, the inverse of Integrate.
  void Difference(const double* q0, const double* q1, double dt, double* v) const;
  /// Normalises the quaternions in q in place.
  void NormalizeQuaternions(double* q) const;
  /// True for the velocities that belong to a root joint (a free or free_euler joint of a body
  /// whose parent is the world): what actuators and PD controllers leave alone.
  std::vector<bool> UnactuatedVelocities() const;
};

/// The reference rigs and the human built in to the SDK: "human" (de Leva 1996 male, 75 kg,
/// 1.75 m, 46 velocities with a free root), "rig_hinge", "rig_arm2", "rig_torso_arm" (digest 002 §8).
CHOREO_SDK_API std::vector<std::string> BuiltinCharacterNames();
/// A built-in character by name, or an error listing the names.
CHOREO_SDK_API Result<CharacterModel> BuiltinCharacter(std::string_view name);

}  // namespace choreo::sdk
