// The bodies of dynamics.h, for any scalar with Eigen's NumTraits (double, ceres::Jet). Include
// this header to instantiate the dynamics with a scalar other than double.
//
// Everything is computed in world coordinates about the world origin, straight from the SDK's
// forward kinematics: each velocity i has a world motion axis S_i ([a; p × a] for a turn about the
// unit axis a through the body origin p, [0; a] for a slide along a), and a body's velocity is its
// parent's plus Σ S_i v_i. The axis of a velocity is fixed in some frame that moves with the
// spatial velocity V_f, so dS_i/dt = V_f ×m S_i, the velocity-product term of the recursion:
// - revolute, prismatic, a free joint's translations: fixed in the parent, V_f = V_parent;
// - euler3 (and free_euler) axis k: fixed in the frame after the axes before it, V_f = V_parent +
//   Σ_{j<k} S_j v_j (free_euler's translations come first);
// - a ball joint's (or a free joint's) three rotations: fixed in the child frame; their sum
//   crossed with itself vanishes, so V_f = the velocity before the rotations, for all three.
#pragma once

#include <Eigen/Cholesky>

#include "choreo/sdk/assert.h"
#include "choreo/sdk/dynamics.h"
#include "choreo/sdk/kinematics.h"

namespace choreo::sdk {

namespace detail {

/// The first velocity of a joint's quaternion rotations (ball: 0, free: 3), or its nv if none:
/// those velocities share one frame velocity in the recursion (see above).
inline int QuaternionVelocitiesBegin(JointType type) {
  switch (type) {
    case JointType::kBall:
      return 0;
    case JointType::kFree:
      return 3;
    default:
      return JointNv(type);
  }
}

/// Forward kinematics at q, the world motion axis of every velocity and the world spatial
/// inertia of every body, into ws.
template <class T>
void PrepareDynamics(const CharacterModel& model, const T* q, DynamicsWorkspace<T>& ws) {
  ForwardKinematics(model, q, ws.kin);
  const Kinematics<T>& kin = ws.kin;
  ws.S.resize(6, model.nv);
  for (int i = 0; i < model.nv; ++i) {
    const size_t k = static_cast<size_t>(i);
    const Vector3T<T>& a = kin.axis[k];
    if (kin.rotational[k]) {
      // a turn about a through the body origin p moves the point at the world origin by p × a
      const Vector3T<T>& p = kin.body[static_cast<size_t>(kin.velocity_body[k])].p;
      ws.S.template block<3, 1>(0, i) = a;
      ws.S.template block<3, 1>(3, i) = p.cross(a);
    } else {
      ws.S.template block<3, 1>(0, i).setZero();
      ws.S.template block<3, 1>(3, i) = a;
    }
  }
  const size_t nb = model.bodies.size();
  ws.inertia.resize(nb);
  for (size_t b = 0; b < nb; ++b) {
    const Body& body = model.bodies[b];
    const Pose<T>& pose = kin.body[b];
    const Vector3T<T> c = pose.p + pose.R * Cast<T>(body.com);
    const Matrix3T<T> Ic = pose.R * Cast<T>(body.inertia) * pose.R.transpose();
    ws.inertia[b] = SpatialInertia(body.mass, c, Ic);
  }
}

/// Turns ws.inertia into composite inertias: each body's plus all its descendants'.
template <class T>
void CompositeInertias(const CharacterModel& model, DynamicsWorkspace<T>& ws) {
  for (size_t b = model.bodies.size(); b-- > 0;) {
    const int parent = model.bodies[b].parent;
    if (parent >= 0) ws.inertia[static_cast<size_t>(parent)] += ws.inertia[b];
  }
}

}  // namespace detail

template <class T>
void MassMatrix(const CharacterModel& model, const T* q, DynamicsWorkspace<T>& ws, MatrixXT<T>& H) {
  detail::PrepareDynamics(model, q, ws);
  detail::CompositeInertias(model, ws);
  H.setZero(model.nv, model.nv);
  for (size_t b = 0; b < model.bodies.size(); ++b) {
    const Body& body = model.bodies[b];
    const int v0 = model.v_index[b], n = JointNv(body.joint.type);
    for (int i = v0; i < v0 + n; ++i) {
      // velocity i moves the subtree of b, so H_ij = S_jᵀ Ic_b S_i for the velocities j of b and
      // of its ancestors; only j ≤ i is computed, and mirrored, so H is exactly symmetric
      const Vector6T<T> F = ws.inertia[b] * ws.S.col(i);
      for (int a = static_cast<int>(b); a >= 0; a = model.bodies[static_cast<size_t>(a)].parent) {
        const int u0 = model.v_index[static_cast<size_t>(a)];
        const int u1 = a == static_cast<int>(b)
                           ? i + 1
                           : u0 + JointNv(model.bodies[static_cast<size_t>(a)].joint.type);
        for (int j = u0; j < u1; ++j) {
          H(i, j) = ws.S.col(j).dot(F);
          H(j, i) = H(i, j);
        }
      }
      H(i, i) += T(body.joint.armature);
    }
  }
}

template <class T>
MatrixXT<T> MassMatrix(const CharacterModel& model, const T* q) {
  DynamicsWorkspace<T> ws;
  MatrixXT<T> H;
  MassMatrix(model, q, ws, H);
  return H;
}

template <class T>
void InverseDynamics(const CharacterModel& model, const T* q, std::type_identity_t<const T*> v,
                     std::type_identity_t<const T*> qdd, const Eigen::Vector3d& gravity,
                     std::type_identity_t<std::span<const ExternalForce<T>>> external,
                     DynamicsWorkspace<T>& ws, T* tau) {
  detail::PrepareDynamics(model, q, ws);
  const size_t nb = model.bodies.size();
  ws.velocity.resize(nb);
  ws.acceleration.resize(nb);
  ws.force.resize(nb);
  // gravity acts through the base: the world accelerates upwards at −g instead
  Vector6T<T> a_base = Vector6T<T>::Zero();
  a_base.template tail<3>() = -gravity.template cast<T>();
  // outward: velocities, accelerations, and the force each body needs for its motion
  for (size_t b = 0; b < nb; ++b) {
    const Body& body = model.bodies[b];
    Vector6T<T> V = Vector6T<T>::Zero(), A = a_base;
    if (body.parent >= 0) {
      V = ws.velocity[static_cast<size_t>(body.parent)];
      A = ws.acceleration[static_cast<size_t>(body.parent)];
    }
    const int v0 = model.v_index[b], n = JointNv(body.joint.type);
    const int group = detail::QuaternionVelocitiesBegin(body.joint.type);
    Vector6T<T> V_group = V;
    for (int k = 0; k < n; ++k) {
      const int i = v0 + k;
      if (qdd) A += ws.S.col(i) * qdd[i];
      if (!v) continue;
      if (k == group) V_group = V;
      const Vector6T<T> Sv = ws.S.col(i) * v[i];
      A += MotionCross(k >= group ? V_group : V, Sv);
      V += Sv;
    }
    ws.velocity[b] = V;
    ws.acceleration[b] = A;
    const Matrix6T<T>& I = ws.inertia[b];
    ws.force[b] = I * A + ForceCross(V, I * V);
  }
  for (const ExternalForce<T>& e : external) {
    CHOREO_ASSERT(e.body >= 0 && static_cast<size_t>(e.body) < nb,
                  "InverseDynamics: an external force names a body the character lacks");
    Vector6T<T>& f = ws.force[static_cast<size_t>(e.body)];
    f.template head<3>() -= e.point.cross(e.force) + e.torque;
    f.template tail<3>() -= e.force;
  }
  // inward: each joint carries its subtree's force; τ is its component along the joint's axes
  for (size_t b = nb; b-- > 0;) {
    const Body& body = model.bodies[b];
    const int v0 = model.v_index[b], n = JointNv(body.joint.type);
    for (int i = v0; i < v0 + n; ++i) {
      tau[i] = ws.S.col(i).dot(ws.force[b]);
      if (qdd) tau[i] += T(body.joint.armature) * qdd[i];
    }
    if (body.parent >= 0) ws.force[static_cast<size_t>(body.parent)] += ws.force[b];
  }
}

template <class T>
VectorXT<T> InverseDynamics(const CharacterModel& model, const T* q,
                            std::type_identity_t<const T*> v, std::type_identity_t<const T*> qdd,
                            const Eigen::Vector3d& gravity,
                            std::type_identity_t<std::span<const ExternalForce<T>>> external) {
  DynamicsWorkspace<T> ws;
  VectorXT<T> tau(model.nv);
  InverseDynamics(model, q, v, qdd, gravity, external, ws, tau.data());
  return tau;
}

template <class T>
void BiasForces(const CharacterModel& model, const T* q, const T* v, const Eigen::Vector3d& gravity,
                DynamicsWorkspace<T>& ws, T* out) {
  InverseDynamics<T>(model, q, v, nullptr, gravity, {}, ws, out);
}

template <class T>
VectorXT<T> BiasForces(const CharacterModel& model, const T* q, const T* v,
                       const Eigen::Vector3d& gravity) {
  return InverseDynamics<T>(model, q, v, nullptr, gravity, {});
}

template <class T>
void GeneralizedGravity(const CharacterModel& model, const T* q, const Eigen::Vector3d& gravity,
                        DynamicsWorkspace<T>& ws, T* out) {
  InverseDynamics<T>(model, q, nullptr, nullptr, gravity, {}, ws, out);
}

template <class T>
VectorXT<T> GeneralizedGravity(const CharacterModel& model, const T* q,
                               const Eigen::Vector3d& gravity) {
  return InverseDynamics<T>(model, q, nullptr, nullptr, gravity, {});
}

template <class T>
void CentroidalMomentumMatrix(const CharacterModel& model, const T* q, DynamicsWorkspace<T>& ws,
                              Matrix6XT<T>& A) {
  detail::PrepareDynamics(model, q, ws);
  detail::CompositeInertias(model, ws);
  const Vector3T<T> C = CenterOfMass(model, ws.kin);
  A.resize(6, model.nv);
  for (size_t b = 0; b < model.bodies.size(); ++b) {
    const int v0 = model.v_index[b], n = JointNv(model.bodies[b].joint.type);
    for (int i = v0; i < v0 + n; ++i) {
      // the momentum [L_O; P] of the subtree velocity i moves, then L about C = L_O − C × P
      const Vector6T<T> h = ws.inertia[b] * ws.S.col(i);
      const Vector3T<T> P = h.template tail<3>();
      A.template block<3, 1>(0, i) = P;
      A.template block<3, 1>(3, i) = Vector3T<T>(h.template head<3>()) - C.cross(P);
    }
  }
}

template <class T>
Matrix6XT<T> CentroidalMomentumMatrix(const CharacterModel& model, const T* q) {
  DynamicsWorkspace<T> ws;
  Matrix6XT<T> A;
  CentroidalMomentumMatrix(model, q, ws, A);
  return A;
}

template <class T>
VectorXT<T> EffectiveInertias(const CharacterModel& model, const T* q) {
  const MatrixXT<T> H = MassMatrix(model, q);
  const MatrixXT<T> Hinv = H.ldlt().solve(MatrixXT<T>::Identity(model.nv, model.nv));
  VectorXT<T> out(model.nv);
  for (int i = 0; i < model.nv; ++i) out[i] = T(1.0) / Hinv(i, i);
  return out;
}

}  // namespace choreo::sdk
