// The antagonistic algebra (gains.h).
#include "gains.h"

#include <algorithm>
#include <cmath>

namespace choreo::antagonistic {

double SpringTorque(const Gains& g, const SetPoints& s, double theta) {
  return g.low * (s.low - theta) + g.high * (s.high - theta);
}

double VirtualSetPoint(const Gains& g, const SetPoints& s) {
  return (g.low * s.low + g.high * s.high) / g.Tension();
}

double Equilibrium(const Gains& g, const SetPoints& s, double external) {
  return (g.low * s.low + g.high * s.high + external) / g.Tension();
}

double IsoangleSlope(const SetPoints& s, double theta) {
  return (theta - s.low) / (s.high - theta);
}

double MinimumTension(const SetPoints& s, double target, double external) {
  return std::max({0.0, external / (target - s.low), -external / (s.high - target)});
}

GainSolution SolveGains(const SetPoints& s, double target, double tension, double external) {
  GainSolution out;
  const double span = s.high - s.low;
  out.gains.low = (tension * (s.high - target) + external) / span;
  out.gains.high = (tension * (target - s.low) - external) / span;
  out.minimum_tension = MinimumTension(s, target, external);
  out.feasible = out.gains.low >= 0.0 && out.gains.high >= 0.0;
  return out;
}

Gains ChangeTensionAtAngle(const Gains& g, const SetPoints& s, double theta, double tension) {
  const double sigma = IsoangleSlope(s, theta);
  const double delta = (tension - g.Tension()) / (1.0 + sigma);
  return {g.low + delta, g.high + sigma * delta};
}

Gains FromPd(const SetPoints& s, double stiffness, double set_point) {
  const double span = s.high - s.low;
  return {stiffness * (s.high - set_point) / span, stiffness * (set_point - s.low) / span};
}

PdGains ToPd(const Gains& g, const SetPoints& s) { return {g.Tension(), VirtualSetPoint(g, s)}; }

int CountEquilibria(const Gains& g, const SetPoints& s,
                    const std::function<double(double)>& external, double lo, double hi,
                    int samples) {
  int roots = 0;
  double f0 = SpringTorque(g, s, lo) + external(lo);
  if (f0 == 0.0) ++roots;
  for (int i = 1; i <= samples; ++i) {
    const double x = lo + (hi - lo) * static_cast<double>(i) / samples;
    const double f = SpringTorque(g, s, x) + external(x);
    if (f == 0.0 || (f0 != 0.0 && (f < 0.0) != (f0 < 0.0))) ++roots;
    f0 = f;
  }
  return roots;
}

}  // namespace choreo::antagonistic
