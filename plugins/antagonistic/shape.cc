// Transition functions and progress mappings (shape.h).
#include "shape.h"

#include <algorithm>
#include <cmath>

namespace choreo::antagonistic {

double Hermite(double u, double m0, double m1) {
  const double u2 = u * u, u3 = u2 * u;
  return (3.0 * u2 - 2.0 * u3) + m0 * (u3 - 2.0 * u2 + u) + m1 * (u3 - u2);
}

double HermiteSlope(double u, double m0, double m1) {
  const double u2 = u * u;
  return (6.0 * u - 6.0 * u2) + m0 * (3.0 * u2 - 4.0 * u + 1.0) + m1 * (3.0 * u2 - 2.0 * u);
}

double Warp(TimeWarp warp, double rate, double u) {
  if (warp == TimeWarp::kNone || std::abs(rate) < 1e-12) return u;
  return std::expm1(rate * u) / std::expm1(rate);
}

double Progress(Transition transition, double m0, double m1, TimeWarp warp, double rate, double u) {
  if (transition == Transition::kStep) return 1.0;
  const double w = Warp(warp, rate, std::clamp(u, 0.0, 1.0));
  return transition == Transition::kLinear ? w : Hermite(w, m0, m1);
}

double StraightPathAngle(double theta0, double tension0, double theta1, double tension1, double u) {
  return theta0 + (theta1 - theta0) * u * tension1 / ((1.0 - u) * tension0 + u * tension1);
}

double QuaternionProgress(const Eigen::Quaterniond& q0, const Eigen::Quaterniond& q1, double p) {
  const double dot = std::abs(q0.coeffs().dot(q1.coeffs()));
  const double omega = std::acos(std::min(1.0, dot));
  if (omega < 1e-9) return p;
  const double a = std::sin(p * omega), b = std::sin((1.0 - p) * omega);
  return a / (a + b);
}

}  // namespace choreo::antagonistic
