// Character kinematics templated on the scalar (DESIGN.md §3 "Math types"): forward kinematics,
// body and point Jacobians, centre of mass, linear momentum and angular momentum about the centre
// of mass. `double` is instantiated in libchoreo_sdk; ceres::Jet (or any Eigen-compatible scalar
// with sin, cos, sqrt) instantiates in the caller. GLM cannot hold Jets, hence Eigen.
//
// Every rotational velocity of a joint turns about an axis through its body's origin, and every
// translational one moves the origin along an axis; the Kinematics struct lists each velocity's
// world axis, which is all the Jacobians and momenta need.
#pragma once

#include <cmath>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "choreo/sdk/character.h"
#include "choreo/sdk/export.h"

namespace choreo::sdk {

template <class T>
using Vector3T = Eigen::Matrix<T, 3, 1>;
template <class T>
using Matrix3T = Eigen::Matrix<T, 3, 3>;

/// A rigid transform: world = R·local + p.
template <class T>
struct Pose {
  Matrix3T<T> R = Matrix3T<T>::Identity();
  Vector3T<T> p = Vector3T<T>::Zero();
};

/// World poses of every body frame and the world axis of every velocity, at one configuration.
template <class T>
struct Kinematics {
  std::vector<Pose<T>> body;       ///< per body: its frame (at its joint) in the world
  std::vector<Vector3T<T>> axis;       ///< per velocity: world axis (unit)
  std::vector<char> rotational;    ///< per velocity: 1 = turns about axis, 0 = slides along it
  std::vector<int> velocity_body;  ///< per velocity: the body whose joint owns it
};

/// World-frame velocity of one body: angular velocity and the velocity of the body frame's origin.
template <class T>
struct BodyVelocity {
  Vector3T<T> omega = Vector3T<T>::Zero();
  Vector3T<T> v = Vector3T<T>::Zero();
};

namespace detail {

template <class T>
Matrix3T<T> AxisAngle(const Eigen::Vector3d& axis, const T& angle) {
  using std::cos;
  using std::sin;
  const T c = cos(angle), s = sin(angle), t = T(1.0) - c;
  const T x = T(axis.x()), y = T(axis.y()), z = T(axis.z());
  Matrix3T<T> R;
  R << t * x * x + c, t * x * y - s * z, t * x * z + s * y,  //
      t * x * y + s * z, t * y * y + c, t * y * z - s * x,   //
      t * x * z - s * y, t * y * z + s * x, t * z * z + c;
  return R;
}

/// Rotation of a quaternion (w, x, y, z), normalised first (so an optimizer may leave the unit
/// sphere without changing the pose).
template <class T>
Matrix3T<T> QuaternionMatrix(const T* q) {
  using std::sqrt;
  const T n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  const T w = q[0] / n, x = q[1] / n, y = q[2] / n, z = q[3] / n;
  Matrix3T<T> R;
  R << T(1) - T(2) * (y * y + z * z), T(2) * (x * y - w * z), T(2) * (x * z + w * y),  //
      T(2) * (x * y + w * z), T(1) - T(2) * (x * x + z * z), T(2) * (y * z - w * x),   //
      T(2) * (x * z - w * y), T(2) * (y * z + w * x), T(1) - T(2) * (x * x + y * y);
  return R;
}

template <class T>
Matrix3T<T> Cast(const Eigen::Matrix3d& m) {
  return m.template cast<T>();
}
template <class T>
Vector3T<T> Cast(const Eigen::Vector3d& v) {
  return v.template cast<T>();
}

}  // namespace detail

/// Forward kinematics at configuration q (nq values). `out` is resized as needed; reuse it across
/// calls to avoid allocation.
template <class T>
void ForwardKinematics(const CharacterModel& model, const T* q, Kinematics<T>& out) {
  const size_t nb = model.bodies.size();
  out.body.resize(nb);
  out.axis.resize(static_cast<size_t>(model.nv));
  out.rotational.resize(static_cast<size_t>(model.nv));
  out.velocity_body.resize(static_cast<size_t>(model.nv));
  for (size_t b = 0; b < nb; ++b) {
    const Body& body = model.bodies[b];
    const Joint& joint = body.joint;
    Pose<T> parent;
    if (body.parent >= 0) parent = out.body[static_cast<size_t>(body.parent)];
    const T* qb = q + model.q_index[b];
    const int v0 = model.v_index[b];
    // the joint frame before the joint moves it
    const Matrix3T<T> R0 = parent.R * detail::Cast<T>(body.orientation.toRotationMatrix());
    Pose<T>& pose = out.body[b];
    auto set_axis = [&](int k, const Vector3T<T>& a, bool rot) {
      out.axis[static_cast<size_t>(v0 + k)] = a;
      out.rotational[static_cast<size_t>(v0 + k)] = rot ? 1 : 0;
      out.velocity_body[static_cast<size_t>(v0 + k)] = static_cast<int>(b);
    };
    switch (joint.type) {
      case JointType::kFixed:
        pose.R = R0;
        pose.p = parent.p + parent.R * detail::Cast<T>(body.offset);
        break;
      case JointType::kRevolute:
        pose.R = R0 * detail::AxisAngle(joint.axis, qb[0]);
        pose.p = parent.p + parent.R * detail::Cast<T>(body.offset);
        set_axis(0, R0 * detail::Cast<T>(joint.axis), true);
        break;
      case JointType::kPrismatic: {
        const Vector3T<T> a = R0 * detail::Cast<T>(joint.axis);
        pose.R = R0;
        pose.p = parent.p + parent.R * detail::Cast<T>(body.offset) + a * qb[0];
        set_axis(0, a, false);
        break;
      }
      case JointType::kBall:
        pose.R = R0 * detail::QuaternionMatrix(qb);
        pose.p = parent.p + parent.R * detail::Cast<T>(body.offset);
        for (int k = 0; k < 3; ++k) set_axis(k, pose.R.col(k), true);
        break;
      case JointType::kEuler3:
      case JointType::kFreeEuler: {
        Vector3T<T> origin = parent.p + parent.R * detail::Cast<T>(body.offset);
        int k0 = 0;
        if (joint.type == JointType::kFreeEuler) {
          for (int k = 0; k < 3; ++k) {
            const Vector3T<T> a = R0.col(k);
            origin += a * qb[k];
            set_axis(k, a, false);
          }
          k0 = 3;
        }
        Matrix3T<T> R = R0;
        for (int k = 0; k < 3; ++k) {
          const Eigen::Vector3d& ak = joint.axes[static_cast<size_t>(k)];
          set_axis(k0 + k, R * detail::Cast<T>(ak), true);
          R = R * detail::AxisAngle(ak, qb[k0 + k]);
        }
        pose.R = R;
        pose.p = origin;
        break;
      }
      case JointType::kFree:
        // q holds the body's position and orientation in the parent frame directly (MuJoCo's
        // qpos); offset and orientation only give the neutral values.
        pose.p = parent.p + parent.R * Vector3T<T>(qb[0], qb[1], qb[2]);
        pose.R = parent.R * detail::QuaternionMatrix(qb + 3);
        for (int k = 0; k < 3; ++k) set_axis(k, parent.R.col(k), false);
        for (int k = 0; k < 3; ++k) set_axis(3 + k, pose.R.col(k), true);
        break;
    }
  }
}

/// The world pose of one body from its parent's world pose and its joint coordinates `qb` (the
/// joint conventions of ForwardKinematics), for code that walks one chain rather than the whole
/// tree (IK of a limb, a leg's cleanup). `orientation` is body.orientation as a matrix (callers
/// that step often keep it); `joint_frame`, when given, gets the joint frame's world rotation
/// before the joint moves it (R0).
inline void StepBodyPose(const Body& body, const Eigen::Matrix3d& orientation, const double* qb,
                         const Pose<double>& parent, Pose<double>& pose,
                         Eigen::Matrix3d* joint_frame = nullptr) {
  const Joint& joint = body.joint;
  // most bodies of a skeleton read from BVH sit unturned in their parent
  const Eigen::Matrix3d R0 = body.orientation.coeffs() == Eigen::Vector4d(0, 0, 0, 1)
                                 ? parent.R
                                 : Eigen::Matrix3d(parent.R * orientation);
  if (joint_frame) *joint_frame = joint.type == JointType::kFree ? parent.R : R0;
  pose.p = parent.p + parent.R * body.offset;
  switch (joint.type) {
    case JointType::kFixed:
      pose.R = R0;
      break;
    case JointType::kRevolute:
      pose.R = R0 * detail::AxisAngle(joint.axis, qb[0]);
      break;
    case JointType::kPrismatic:
      pose.R = R0;
      pose.p += R0 * joint.axis * qb[0];
      break;
    case JointType::kBall:
      pose.R = R0 * detail::QuaternionMatrix(qb);
      break;
    case JointType::kEuler3:
    case JointType::kFreeEuler: {
      int k0 = 0;
      if (joint.type == JointType::kFreeEuler) {
        for (int k = 0; k < 3; ++k) pose.p += R0.col(k) * qb[k];
        k0 = 3;
      }
      Eigen::Matrix3d R = R0;
      for (int k = 0; k < 3; ++k) {
        R = R * detail::AxisAngle(joint.axes[static_cast<size_t>(k)], qb[k0 + k]);
      }
      pose.R = R;
      break;
    }
    case JointType::kFree:
      pose.p = parent.p + parent.R * Eigen::Vector3d(qb[0], qb[1], qb[2]);
      pose.R = parent.R * detail::QuaternionMatrix(qb + 3);
      break;
  }
}

/// True when body `ancestor` is `body` or lies on its path to the world.
inline bool IsAncestorOrSelf(const CharacterModel& model, int ancestor, int body) {
  for (int b = body; b >= 0; b = model.bodies[static_cast<size_t>(b)].parent) {
    if (b == ancestor) return true;
  }
  return false;
}

/// World velocities of every body, from forward kinematics at q and the velocities v (nv).
template <class T>
void BodyVelocities(const CharacterModel& model, const Kinematics<T>& kin, const T* v,
                    std::vector<BodyVelocity<T>>& out) {
  const size_t nb = model.bodies.size();
  out.resize(nb);
  for (size_t b = 0; b < nb; ++b) {
    const Body& body = model.bodies[b];
    BodyVelocity<T> bv;
    if (body.parent >= 0) {
      const BodyVelocity<T>& pv = out[static_cast<size_t>(body.parent)];
      const Vector3T<T> r = kin.body[b].p - kin.body[static_cast<size_t>(body.parent)].p;
      bv.omega = pv.omega;
      bv.v = pv.v + pv.omega.cross(r);
    }
    const int v0 = model.v_index[b];
    const int nv = JointNv(body.joint.type);
    for (int k = 0; k < nv; ++k) {
      const size_t i = static_cast<size_t>(v0 + k);
      if (kin.rotational[i]) {
        bv.omega += kin.axis[i] * v[i];
      } else {
        bv.v += kin.axis[i] * v[i];
      }
    }
    out[b] = bv;
  }
}

/// World position of a point fixed in a body.
template <class T>
Vector3T<T> PointPosition(const Kinematics<T>& kin, int body, const Eigen::Vector3d& local) {
  const Pose<T>& pose = kin.body[static_cast<size_t>(body)];
  return pose.p + pose.R * detail::Cast<T>(local);
}

/// The whole character's centre of mass, world frame.
template <class T>
Vector3T<T> CenterOfMass(const CharacterModel& model, const Kinematics<T>& kin) {
  Vector3T<T> sum = Vector3T<T>::Zero();
  double mass = 0.0;
  for (size_t b = 0; b < model.bodies.size(); ++b) {
    const Body& body = model.bodies[b];
    if (body.mass <= 0.0) continue;
    sum += PointPosition(kin, static_cast<int>(b), body.com) * T(body.mass);
    mass += body.mass;
  }
  return mass > 0.0 ? Vector3T<T>(sum / T(mass)) : sum;
}

/// Linear momentum Σ m_b ċ_b, kg·m/s.
template <class T>
Vector3T<T> LinearMomentum(const CharacterModel& model, const Kinematics<T>& kin,
                       const std::vector<BodyVelocity<T>>& vel) {
  Vector3T<T> P = Vector3T<T>::Zero();
  for (size_t b = 0; b < model.bodies.size(); ++b) {
    const Body& body = model.bodies[b];
    if (body.mass <= 0.0) continue;
    const Vector3T<T> r = kin.body[b].R * detail::Cast<T>(body.com);
    P += (vel[b].v + vel[b].omega.cross(r)) * T(body.mass);
  }
  return P;
}

/// Angular momentum about the centre of mass: Σ R I Rᵀ ω + m (c − C) × (ċ − Ċ), kg·m²/s.
template <class T>
Vector3T<T> AngularMomentum(const CharacterModel& model, const Kinematics<T>& kin,
                        const std::vector<BodyVelocity<T>>& vel) {
  const Vector3T<T> C = CenterOfMass(model, kin);
  const double M = model.TotalMass();
  const Vector3T<T> Cdot = M > 0.0 ? Vector3T<T>(LinearMomentum(model, kin, vel) / T(M)) : Vector3T<T>::Zero();
  Vector3T<T> L = Vector3T<T>::Zero();
  for (size_t b = 0; b < model.bodies.size(); ++b) {
    const Body& body = model.bodies[b];
    if (body.mass <= 0.0) continue;
    const Matrix3T<T>& R = kin.body[b].R;
    const Vector3T<T> r = R * detail::Cast<T>(body.com);
    const Vector3T<T> c = kin.body[b].p + r;
    const Vector3T<T> cdot = vel[b].v + vel[b].omega.cross(r);
    L += R * (detail::Cast<T>(body.inertia) * (R.transpose() * vel[b].omega));
    L += (c - C).cross(cdot - Cdot) * T(body.mass);
  }
  return L;
}

/// The 3 × nv Jacobian of a body-fixed point's world velocity with respect to v.
template <class T>
void PointJacobian(const CharacterModel& model, const Kinematics<T>& kin, int body,
                   const Eigen::Vector3d& local, Eigen::Matrix<T, 3, Eigen::Dynamic>& out) {
  out.setZero(3, model.nv);
  const Vector3T<T> x = PointPosition(kin, body, local);
  for (int b = body; b >= 0; b = model.bodies[static_cast<size_t>(b)].parent) {
    const int v0 = model.v_index[static_cast<size_t>(b)];
    const int nv = JointNv(model.bodies[static_cast<size_t>(b)].joint.type);
    for (int k = 0; k < nv; ++k) {
      const size_t i = static_cast<size_t>(v0 + k);
      out.col(static_cast<Eigen::Index>(i)) =
          kin.rotational[i] ? Vector3T<T>(kin.axis[i].cross(x - kin.body[static_cast<size_t>(b)].p))
                            : kin.axis[i];
    }
  }
}

/// The 6 × nv Jacobian of a body's world angular velocity (rows 0–2) and of its origin's world
/// velocity (rows 3–5) with respect to v.
template <class T>
void BodyJacobian(const CharacterModel& model, const Kinematics<T>& kin, int body,
                  Eigen::Matrix<T, 6, Eigen::Dynamic>& out) {
  out.setZero(6, model.nv);
  const Vector3T<T> x = kin.body[static_cast<size_t>(body)].p;
  for (int b = body; b >= 0; b = model.bodies[static_cast<size_t>(b)].parent) {
    const int v0 = model.v_index[static_cast<size_t>(b)];
    const int nv = JointNv(model.bodies[static_cast<size_t>(b)].joint.type);
    for (int k = 0; k < nv; ++k) {
      const size_t i = static_cast<size_t>(v0 + k);
      if (kin.rotational[i]) {
        out.template block<3, 1>(0, static_cast<Eigen::Index>(i)) = kin.axis[i];
        out.template block<3, 1>(3, static_cast<Eigen::Index>(i)) =
            kin.axis[i].cross(x - kin.body[static_cast<size_t>(b)].p);
      } else {
        out.template block<3, 1>(3, static_cast<Eigen::Index>(i)) = kin.axis[i];
      }
    }
  }
}

/// Centre of mass, linear and angular momentum of a state in one call (what probes need).
struct MomentumSummary {
  Eigen::Vector3d center_of_mass = Eigen::Vector3d::Zero();
  Eigen::Vector3d linear = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular = Eigen::Vector3d::Zero();
};
CHOREO_SDK_API MomentumSummary ComputeMomentum(const CharacterModel& model, const double* q,
                                               const double* v);

extern template CHOREO_SDK_API void ForwardKinematics<double>(const CharacterModel&, const double*,
                                               Kinematics<double>&);
extern template CHOREO_SDK_API void BodyVelocities<double>(const CharacterModel&, const Kinematics<double>&,
                                            const double*, std::vector<BodyVelocity<double>>&);
extern template CHOREO_SDK_API Vector3T<double> CenterOfMass<double>(const CharacterModel&, const Kinematics<double>&);
extern template CHOREO_SDK_API Vector3T<double> LinearMomentum<double>(const CharacterModel&,
                                                    const Kinematics<double>&,
                                                    const std::vector<BodyVelocity<double>>&);
extern template CHOREO_SDK_API Vector3T<double> AngularMomentum<double>(const CharacterModel&,
                                                     const Kinematics<double>&,
                                                     const std::vector<BodyVelocity<double>>&);
extern template CHOREO_SDK_API void PointJacobian<double>(const CharacterModel&, const Kinematics<double>&, int,
                                           const Eigen::Vector3d&,
                                           Eigen::Matrix<double, 3, Eigen::Dynamic>&);
extern template CHOREO_SDK_API void BodyJacobian<double>(const CharacterModel&, const Kinematics<double>&, int,
                                          Eigen::Matrix<double, 6, Eigen::Dynamic>&);

}  // namespace choreo::sdk
