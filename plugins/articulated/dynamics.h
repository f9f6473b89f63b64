// Forward dynamics in reduced coordinates: the articulated-body algorithm (Featherstone, "Rigid
// Body Dynamics Algorithms", 2008, chapter 7), with fast paths for the common joints. The mass
// matrix, inverse dynamics, effective inertias and stability bounds of any character are the
// SDK's (choreo/sdk/dynamics.h); the tests check this ABA against them.
//
// The character's joints are expanded into links with constant motion subspaces, so no joint
// needs a velocity-product term of its own:
//   fixed → 0 dofs; revolute, prismatic → 1; ball → 3 (child-frame angular velocity);
//   euler3 → three revolute links, the first two massless;
//   free → a massless translation link along the parent's axes, then a ball link;
//   free_euler → a massless translation link along the rotated parent axes, then euler3.
// Spatial vectors are [angular; linear] in link coordinates.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "choreo/sdk/character.h"

namespace choreo::articulated {

using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;

/// A spatial force applied to a link, in that link's coordinates.
struct LinkForce {
  int link = 0;
  Vector6 force = Vector6::Zero();
};

/// Where a link sits in its parent: axes R and origin r in the parent frame. A revolute link
/// about a coordinate axis of an unrotated frame (most joints of most characters) also keeps the
/// axis and the cosine and sine of its angle, so rotations cost a third of a general 3×3 product.
struct LinkTransform {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d r = Eigen::Vector3d::Zero();
  int axis = -1;  // 0, 1, 2 when R is an elementary rotation about x, y, z; -1 otherwise
  double c = 1.0, s = 0.0;
};

/// Per-link scratch of one evaluation; one per thread (or per object: Accelerations runs on one
/// worker at a time for a given simulator).
struct DynamicsWorkspace {
  std::vector<LinkTransform> T;   // parent → link
  std::vector<Eigen::Matrix3d> R; // link orientation in the world
  std::vector<Eigen::Vector3d> p; // link origin in the world
  std::vector<Vector6> v, c, a, pA, u6;
  std::vector<Matrix6> IA;
  std::vector<Eigen::Matrix<double, 6, 3>> U;  // IA·S (ndof columns used)
  std::vector<Eigen::Matrix3d> Dinv;
  std::vector<Eigen::Vector3d> u;
  std::vector<Vector6> f_ext;
};

class Dynamics {
 public:
  enum class LinkKind { kFixed, kRevolute, kPrismatic, kBall, kTranslation3 };
  struct Link {
    LinkKind kind = LinkKind::kFixed;
    int parent = -1;                   // link index, -1 = world
    Eigen::Matrix3d R_tree = Eigen::Matrix3d::Identity();  // fixed part: link axes in parent
    Eigen::Vector3d r_tree = Eigen::Vector3d::Zero();      // fixed part: origin in parent
    Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();       // revolute / prismatic
    int q = 0, v = 0, ndof = 0;        // first coordinate and velocity in the model's q and v
    Matrix6 inertia = Matrix6::Zero(); // spatial inertia in link coordinates
    Eigen::Matrix<double, 6, 3> S = Eigen::Matrix<double, 6, 3>::Zero();  // motion subspace
    int elementary_axis = -1;          // revolute about ±x, ±y, ±z with R_tree = 1: the axis
    double elementary_sign = 1.0;      // and the sign of the axis
    int body = -1;                     // the model body whose frame this link is (its last link)
  };

  explicit Dynamics(const sdk::CharacterModel& model);

  const std::vector<Link>& links() const { return links_; }
  /// The link whose frame is body b's frame.
  int BodyLink(int body) const { return body_link_[static_cast<size_t>(body)]; }
  int nv() const { return nv_; }

  /// Link transforms, spatial velocities and (unless `world_poses` is false) world poses at
  /// (q, v) into `ws`: ABA pass 1, and what contact forces need. Must precede ForwardDynamics
  /// with the same state.
  void Kinematics(const double* q, const double* v, DynamicsWorkspace& ws,
                  bool world_poses = true) const;
  /// Forward dynamics: qdd (nv) for joint forces tau (nv), gravity, and the spatial forces
  /// ws.f_ext (link coordinates); call Kinematics first. Joint armature adds to the D blocks.
  void ForwardDynamics(const double* tau, const Eigen::Vector3d& gravity, DynamicsWorkspace& ws,
                       double* qdd) const;
  /// World velocity of a point fixed in a link (local coordinates), after Kinematics.
  Eigen::Vector3d PointVelocity(const DynamicsWorkspace& ws, int link,
                                const Eigen::Vector3d& local) const;
  /// Adds a world-frame force acting at a world point on `link` to ws.f_ext.
  void AddWorldForce(DynamicsWorkspace& ws, int link, const Eigen::Vector3d& point,
                     const Eigen::Vector3d& force) const;

  void Resize(DynamicsWorkspace& ws) const;

  /// The mass a force along the world direction `n` meets at each contact point of `model` (the
  /// model this was built from): 1/(nᵀ J H⁻¹ Jᵀ n).
  std::vector<double> EffectiveMasses(const sdk::CharacterModel& model, const double* q,
                                      const Eigen::Vector3d& n) const;

 private:
  void JointTransform(const Link& l, const double* q, Eigen::Matrix3d& R, Eigen::Vector3d& r) const;
  std::vector<Link> links_;
  std::vector<int> body_link_;
  std::vector<double> armature_;  // per velocity
  int nv_ = 0;
};

}  // namespace choreo::articulated
