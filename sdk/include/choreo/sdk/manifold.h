// The configuration manifold of a character, templated on the scalar (DESIGN.md §3 "Math types"):
// q ⊕ v·dt (Integrate) and (q1 ⊖ q0)/dt (Difference). Ball and free joints hold unit quaternions
// (w, x, y, z) and move by the exponential map of the child-frame angular velocity, so a Jet that
// flows through a quaternion joint carries the derivative on the manifold, not on R⁴.
// CharacterModel::Integrate and CharacterModel::Difference are the double instantiations.
//
// Small angles take a Taylor series in θ² instead of θ = √(θ²): √ has no derivative at 0, and a
// Jet at zero velocity (the common linearisation point) would otherwise carry NaN.
#pragma once

#include <cmath>

#include "choreo/sdk/character.h"
#include "choreo/sdk/export.h"

namespace choreo::sdk {

namespace detail {

/// q ← q ⊗ exp(ω·dt/2) for a child-frame angular velocity ω (rad/s), renormalised.
template <class T>
void RotateQuaternion(T* q, const T* w, double dt) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const T wx = w[0] * dt, wy = w[1] * dt, wz = w[2] * dt;
  const T angle2 = wx * wx + wy * wy + wz * wz;
  T c, s;  // exp(θ/2 · n) = (cos θ/2, sin θ/2 · n); s = sin(θ/2)/θ
  if (angle2 < 1e-16) {
    c = T(1.0) - angle2 / 8.0;
    s = T(0.5) - angle2 / 48.0;
  } else {
    const T angle = sqrt(angle2);
    c = cos(0.5 * angle);
    s = sin(0.5 * angle) / angle;
  }
  const T dw = c, dx = s * wx, dy = s * wy, dz = s * wz;
  const T a = q[0], b = q[1], cc = q[2], d = q[3];
  const T r[4] = {a * dw - b * dx - cc * dy - d * dz, a * dx + b * dw + cc * dz - d * dy,
                  a * dy - b * dz + cc * dw + d * dx, a * dz + b * dy - cc * dx + d * dw};
  const T n = sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2] + r[3] * r[3]);
  for (int k = 0; k < 4; ++k) q[k] = r[k] / n;
}

/// ω·dt such that q1 = q0 ⊗ exp(ω·dt/2), the shorter way round; scale-invariant in q0 and q1.
template <class T>
void QuaternionLog(const T* q0, const T* q1, T* out) {
  using std::atan2;
  using std::sqrt;
  // d = conj(q0) ⊗ q1
  const T a = q0[0], b = -q0[1], c = -q0[2], e = -q0[3];
  T d[4] = {a * q1[0] - b * q1[1] - c * q1[2] - e * q1[3],   // w
            a * q1[1] + b * q1[0] + c * q1[3] - e * q1[2],   // x
            a * q1[2] - b * q1[3] + c * q1[0] + e * q1[1],   // y
            a * q1[3] + b * q1[2] - c * q1[1] + e * q1[0]};  // z
  if (d[0] < 0.0) {
    for (T& x : d) x = -x;
  }
  const T s2 = d[1] * d[1] + d[2] * d[2] + d[3] * d[3];
  T k;  // angle / s, with angle = 2·atan2(s, d0) → 2/d0 as s → 0
  if (s2 < 1e-24) {
    k = T(2.0) / d[0];
  } else {
    const T s = sqrt(s2);
    k = T(2.0) * atan2(s, d[0]) / s;
  }
  for (int i = 0; i < 3; ++i) out[i] = k * d[i + 1];
}

}  // namespace detail

/// q ← q ⊕ v·dt on the manifold: q (nq) in place, v (nv), dt in s (negative steps back). Ball and
/// free quaternions turn by the exponential map and are renormalised; every other coordinate
/// moves by v·dt. Allocates nothing.
template <class T>
void Integrate(const CharacterModel& model, T* q, const T* v, double dt) {
  for (size_t b = 0; b < model.bodies.size(); ++b) {
    const JointType t = model.bodies[b].joint.type;
    T* qb = q + model.q_index[b];
    const T* vb = v + model.v_index[b];
    if (t == JointType::kBall) {
      detail::RotateQuaternion(qb, vb, dt);
    } else if (t == JointType::kFree) {
      for (int k = 0; k < 3; ++k) qb[k] += vb[k] * dt;
      detail::RotateQuaternion(qb + 3, vb + 3, dt);
    } else {
      for (int k = 0; k < JointNv(t); ++k) qb[k] += vb[k] * dt;
    }
  }
}

/// The tangent difference v = (q1 ⊖ q0)/dt (nv), the inverse of Integrate: Integrate(q0, v, dt)
/// gives q1. A quaternion pair takes the shorter of the two rotations (q and −q are one pose).
/// dt must not be 0. Allocates nothing.
template <class T>
void Difference(const CharacterModel& model, const T* q0, const T* q1, double dt, T* v) {
  for (size_t b = 0; b < model.bodies.size(); ++b) {
    const JointType t = model.bodies[b].joint.type;
    const int iq = model.q_index[b], iv = model.v_index[b];
    if (t == JointType::kBall) {
      detail::QuaternionLog(q0 + iq, q1 + iq, v + iv);
      for (int k = 0; k < 3; ++k) v[iv + k] /= dt;
    } else if (t == JointType::kFree) {
      for (int k = 0; k < 3; ++k) v[iv + k] = (q1[iq + k] - q0[iq + k]) / dt;
      detail::QuaternionLog(q0 + iq + 3, q1 + iq + 3, v + iv + 3);
      for (int k = 3; k < 6; ++k) v[iv + k] /= dt;
    } else {
      for (int k = 0; k < JointNv(t); ++k) v[iv + k] = (q1[iq + k] - q0[iq + k]) / dt;
    }
  }
}

extern template CHOREO_SDK_API void Integrate<double>(const CharacterModel&, double*, const double*,
                                                      double);
extern template CHOREO_SDK_API void Difference<double>(const CharacterModel&, const double*,
                                                       const double*, double, double*);

}  // namespace choreo::sdk
