// Rigid-body dynamics of any CharacterModel, templated on the scalar like kinematics.h (DESIGN.md
// §3 "Math types"): the joint-space mass matrix (composite-rigid-body algorithm), inverse dynamics
// (recursive Newton-Euler), generalised gravity and bias forces, the centroidal momentum matrix,
// effective inertias and the stability bounds of an explicit step (Featherstone, "Rigid Body
// Dynamics Algorithms", 2008, chapters 5 and 6; Orin, Goswami and Lee, "Centroidal dynamics of a
// humanoid robot", 2013).
//
// Declarations and the double instantiations (compiled into libchoreo_sdk) are here; the bodies
// are in dynamics_impl.h, which a caller with another scalar (ceres::Jet) includes instead.
//
// Conventions. Spatial vectors are [angular; linear] in world coordinates about the world origin
// (Plücker coordinates): a motion [ω; v_O] with v_O the velocity of the body point at the origin,
// a force [n_O; f] with n_O the moment about the origin. τ has one entry per velocity: N·m for a
// rotational velocity, N for a translational one, in the velocity's own frame (a ball joint's
// torque is in the child frame, a free joint's force in the parent frame, as in character.h).
// Joint armature is part of the mass matrix; joint damping, limits and contacts are not part of
// these functions (they are forces a simulator adds).
#pragma once

#include <Eigen/Core>
#include <span>
#include <type_traits>
#include <vector>

#include "choreo/sdk/character.h"
#include "choreo/sdk/export.h"
#include "choreo/sdk/kinematics.h"

namespace choreo::sdk {

/// A spatial vector [angular; linear] (a motion or a force).
template <class T>
using Vector6T = Eigen::Matrix<T, 6, 1>;
/// A spatial inertia or transform.
template <class T>
using Matrix6T = Eigen::Matrix<T, 6, 6>;
/// A vector per velocity (τ, bias forces, effective inertias).
template <class T>
using VectorXT = Eigen::Matrix<T, Eigen::Dynamic, 1>;
/// An nv × nv matrix (the mass matrix).
template <class T>
using MatrixXT = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;
/// A 6 × nv matrix (the centroidal momentum matrix, the world motion axes).
template <class T>
using Matrix6XT = Eigen::Matrix<T, 6, Eigen::Dynamic>;

// ---- stability bounds ----

/// The largest spring stiffness an explicit step of dt (s) carries on an inertia I (kg·m² or kg):
/// k·dt² ≤ I/4 keeps ω·dt ≤ 1/2. Contacts, joint limits and PD gains are fitted with it.
inline double StableStiffness(double inertia, double dt) { return 0.25 * inertia / (dt * dt); }
/// The largest damper an explicit step of dt (s) carries on an inertia I: c·dt ≤ I/2.
inline double StableDamping(double inertia, double dt) { return 0.5 * inertia / dt; }

// ---- spatial algebra (any frame; [angular; linear]) ----

/// The motion cross product v ×m m (the rate of change of a motion vector m carried by v). T is
/// deduced from v alone, so m may be an expression.
template <class T>
Vector6T<T> MotionCross(const Vector6T<T>& v, const std::type_identity_t<Vector6T<T>>& m) {
  Vector6T<T> out;
  const Vector3T<T> w = v.template head<3>(), vo = v.template tail<3>();
  out.template head<3>() = w.cross(Vector3T<T>(m.template head<3>()));
  out.template tail<3>() =
      w.cross(Vector3T<T>(m.template tail<3>())) + vo.cross(Vector3T<T>(m.template head<3>()));
  return out;
}

/// The force cross product v ×f f = −(v ×m)ᵀ f (the rate of change of a force f carried by v).
/// T is deduced from v alone, so f may be an expression.
template <class T>
Vector6T<T> ForceCross(const Vector6T<T>& v, const std::type_identity_t<Vector6T<T>>& f) {
  Vector6T<T> out;
  const Vector3T<T> w = v.template head<3>(), vo = v.template tail<3>();
  out.template head<3>() =
      w.cross(Vector3T<T>(f.template head<3>())) + vo.cross(Vector3T<T>(f.template tail<3>()));
  out.template tail<3>() = w.cross(Vector3T<T>(f.template tail<3>()));
  return out;
}

/// The spatial inertia about a frame's origin of a body of `mass` (kg) with its centre of mass
/// at `c` (m) and rotational inertia `Ic` about the centre of mass (kg·m²), both in that frame:
/// [Ic + m·[c]×[c]×ᵀ, m·[c]×; m·[c]×ᵀ, m·1].
template <class T>
Matrix6T<T> SpatialInertia(double mass, const Vector3T<T>& c, const Matrix3T<T>& Ic) {
  const T m(mass);
  Matrix3T<T> C;
  C << T(0.0), -c.z(), c.y(), c.z(), T(0.0), -c.x(), -c.y(), c.x(), T(0.0);
  Matrix6T<T> I;
  I.template topLeftCorner<3, 3>() = Ic + m * C * C.transpose();
  I.template topRightCorner<3, 3>() = m * C;
  I.template bottomLeftCorner<3, 3>() = m * C.transpose();
  I.template bottomRightCorner<3, 3>() = m * Matrix3T<T>::Identity();
  return I;
}

// ---- dynamics of a character ----

/// A force on one body in world coordinates: `force` (N) acting at the world point `point` (m),
/// plus a pure `torque` (N·m). Contacts, pushes and the wind are of this kind.
template <class T>
struct ExternalForce {
  int body = 0;                              ///< index into CharacterModel::bodies
  Vector3T<T> point = Vector3T<T>::Zero();   ///< where the force acts, world frame, m
  Vector3T<T> force = Vector3T<T>::Zero();   ///< world frame, N
  Vector3T<T> torque = Vector3T<T>::Zero();  ///< a pure moment, world frame, N·m
};

/// Scratch of the dynamics functions at one state. Reuse one per thread (or per object) across
/// calls: once sized for a model, the double path allocates nothing. Its contents after a call
/// are the kinematics and world-frame quantities of that call's q (and v), valid until the next.
template <class T>
struct DynamicsWorkspace {
  Kinematics<T> kin;                 ///< forward kinematics at q
  Matrix6XT<T> S;                    ///< per velocity: its world motion axis (6 × nv)
  std::vector<Matrix6T<T>> inertia;  ///< per body: spatial inertia (composite after MassMatrix)
  std::vector<Vector6T<T>> velocity, acceleration, force;  ///< per body, world frame
};

/// The joint-space mass matrix H(q) (nv × nv, kg·m² / kg), armature on the diagonal, so that
/// ½ vᵀ H v is the kinetic energy. Composite-rigid-body algorithm. `H` is resized as needed.
template <class T>
void MassMatrix(const CharacterModel& model, const T* q, DynamicsWorkspace<T>& ws, MatrixXT<T>& H);
/// MassMatrix with a workspace of its own (allocates; for setup code and tests).
template <class T>
MatrixXT<T> MassMatrix(const CharacterModel& model, const T* q);

/// Inverse dynamics: the joint forces τ (nv) that give the accelerations qdd (nv) at (q, v)
/// under `gravity` (m/s², world) and the `external` forces:
/// τ = H(q)·qdd + C(q, v) + g(q) − Σ Jᵀf_ext. Recursive Newton-Euler. q has nq values; v or qdd
/// may be nullptr for zero. An external force naming a body the model lacks is a programmer
/// error (CHOREO_ASSERT). Writes nv values to `tau`.
template <class T>
void InverseDynamics(const CharacterModel& model, const T* q, std::type_identity_t<const T*> v,
                     std::type_identity_t<const T*> qdd, const Eigen::Vector3d& gravity,
                     std::type_identity_t<std::span<const ExternalForce<T>>> external,
                     DynamicsWorkspace<T>& ws, T* tau);
/// InverseDynamics with a workspace of its own, returning τ (allocates).
template <class T>
VectorXT<T> InverseDynamics(const CharacterModel& model, const T* q,
                            std::type_identity_t<const T*> v, std::type_identity_t<const T*> qdd,
                            const Eigen::Vector3d& gravity,
                            std::type_identity_t<std::span<const ExternalForce<T>>> external = {});

/// The bias forces C(q, v) + g(q) (nv): what τ must be for zero acceleration, so that
/// H·qdd = τ − BiasForces. Writes nv values to `out`.
template <class T>
void BiasForces(const CharacterModel& model, const T* q, const T* v, const Eigen::Vector3d& gravity,
                DynamicsWorkspace<T>& ws, T* out);
/// BiasForces with a workspace of its own (allocates).
template <class T>
VectorXT<T> BiasForces(const CharacterModel& model, const T* q, const T* v,
                       const Eigen::Vector3d& gravity);

/// The generalised gravity g(q) (nv) = ∂V/∂q along each velocity's tangent direction, with
/// V = −Σ m_b gravity·c_b the potential energy: the joint forces that hold the pose still, the
/// g of H·qdd + C + g = τ (the force gravity itself exerts is −g). Writes nv values to `out`.
template <class T>
void GeneralizedGravity(const CharacterModel& model, const T* q, const Eigen::Vector3d& gravity,
                        DynamicsWorkspace<T>& ws, T* out);
/// GeneralizedGravity with a workspace of its own (allocates).
template <class T>
VectorXT<T> GeneralizedGravity(const CharacterModel& model, const T* q,
                               const Eigen::Vector3d& gravity);

/// The centroidal momentum matrix A(q) (6 × nv): A·v = [P; L], the linear momentum (kg·m/s) and
/// the angular momentum about the centre of mass (kg·m²/s), world frame, the same as
/// LinearMomentum and AngularMomentum (kinematics.h). `A` is resized as needed.
template <class T>
void CentroidalMomentumMatrix(const CharacterModel& model, const T* q, DynamicsWorkspace<T>& ws,
                              Matrix6XT<T>& A);
/// CentroidalMomentumMatrix with a workspace of its own (allocates).
template <class T>
Matrix6XT<T> CentroidalMomentumMatrix(const CharacterModel& model, const T* q);

/// The inertia a force at each velocity meets when every other joint moves freely: 1/(H⁻¹)_ii
/// (nv; kg·m² or kg). The stability bounds of a spring or damper on velocity i take it (PD gains,
/// joint limits, joint damping). Allocates; meant for setup, not for every step.
template <class T>
VectorXT<T> EffectiveInertias(const CharacterModel& model, const T* q);

// ---- the double instantiations in libchoreo_sdk ----

extern template CHOREO_SDK_API void MassMatrix<double>(const CharacterModel&, const double*,
                                                       DynamicsWorkspace<double>&,
                                                       MatrixXT<double>&);
extern template CHOREO_SDK_API MatrixXT<double> MassMatrix<double>(const CharacterModel&,
                                                                   const double*);
extern template CHOREO_SDK_API void InverseDynamics<double>(const CharacterModel&, const double*,
                                                            const double*, const double*,
                                                            const Eigen::Vector3d&,
                                                            std::span<const ExternalForce<double>>,
                                                            DynamicsWorkspace<double>&, double*);
extern template CHOREO_SDK_API VectorXT<double> InverseDynamics<double>(
    const CharacterModel&, const double*, const double*, const double*, const Eigen::Vector3d&,
    std::span<const ExternalForce<double>>);
extern template CHOREO_SDK_API void BiasForces<double>(const CharacterModel&, const double*,
                                                       const double*, const Eigen::Vector3d&,
                                                       DynamicsWorkspace<double>&, double*);
extern template CHOREO_SDK_API VectorXT<double> BiasForces<double>(const CharacterModel&,
                                                                   const double*, const double*,
                                                                   const Eigen::Vector3d&);
extern template CHOREO_SDK_API void GeneralizedGravity<double>(const CharacterModel&, const double*,
                                                               const Eigen::Vector3d&,
                                                               DynamicsWorkspace<double>&, double*);
extern template CHOREO_SDK_API VectorXT<double> GeneralizedGravity<double>(const CharacterModel&,
                                                                           const double*,
                                                                           const Eigen::Vector3d&);
extern template CHOREO_SDK_API void CentroidalMomentumMatrix<double>(const CharacterModel&,
                                                                     const double*,
                                                                     DynamicsWorkspace<double>&,
                                                                     Matrix6XT<double>&);
extern template CHOREO_SDK_API Matrix6XT<double> CentroidalMomentumMatrix<double>(
    const CharacterModel&, const double*);
extern template CHOREO_SDK_API VectorXT<double> EffectiveInertias<double>(const CharacterModel&,
                                                                          const double*);

}  // namespace choreo::sdk
