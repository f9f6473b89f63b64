// Shape control (digest 002 §4, G6–G7, G16): the transition functions that map a pose's
// normalised time to its progress, time warps applied before them, the straight gain path's
// closed form and the quaternion progress of eq. 9. Pure functions (CT-08a, CT-09, CT-15).
#pragma once

#include <Eigen/Geometry>

namespace choreo::antagonistic {

/// How a pose's progress s(u) follows its normalised time u ∈ [0, 1].
enum class Transition : int {
  kHermite,  ///< s(u) = (3u² − 2u³) + m0(u³ − 2u² + u) + m1(u³ − u²): s(0)=0, s(1)=1, s'=m0, m1
  kLinear,  ///< s(u) = u
  kStep,    ///< s = 1 at once (the "actuated" set-point jump)
};

/// The re-parameterisation of time before s(u) (G16).
enum class TimeWarp : int {
  kNone,         ///< u
  kExponential,  ///< (e^{a u} − 1)/(e^a − 1): a > 0 starts slow, a < 0 starts fast
};

/// The cubic Hermite progress with end tangents m0, m1 (§4.2); any u (no clamping).
double Hermite(double u, double m0, double m1);
/// Its derivative ds/du.
double HermiteSlope(double u, double m0, double m1);
/// The time warp of u ∈ [0, 1] with rate a (a = 0 is the identity).
double Warp(TimeWarp warp, double rate, double u);
/// The progress of a transition at normalised time u, clamped to [0, 1] first.
double Progress(Transition transition, double m0, double m1, TimeWarp warp, double rate, double u);

/// The quasi-static equilibrium along the straight gain path from (θ0, K0) to (θ1, K1) at
/// progress u with no external load (§4.4): θ0 + (θ1 − θ0)·uK1/((1−u)K0 + uK1).
double StraightPathAngle(double theta0, double tension0, double theta1, double tension1, double u);

/// The progress p' that makes normalize((1 − p')q0 + p'q1) = slerp(q0, q1, p) (eq. 9, as
/// reconstructed in §4.3): sin(pΩ)/(sin(pΩ) + sin((1 − p)Ω)), Ω = acos(q0·q1) (q1 taken on q0's
/// hemisphere). Ω = 0 gives p.
double QuaternionProgress(const Eigen::Quaterniond& q0, const Eigen::Quaterniond& q1, double p);

}  // namespace choreo::antagonistic
