// The antagonistic actuator's algebra for one scalar degree of freedom (digest 002 §2–§3): two
// linear springs with fixed set points θ_L < θ_H outside the joint limits, gains k_L, k_H ≥ 0.
// Convention (G1): E is the generalised external torque in the +θ direction, and at equilibrium
// spring torque + E = 0. Everything here is a pure function, tested against the digest's CT-01.
#pragma once

#include <functional>

namespace choreo::antagonistic {

/// The fixed set points of a DOF's two springs, rad: low < θ_min ≤ θ_max < high.
struct SetPoints {
  double low = -3.5;
  double high = 3.5;
};

/// The two spring gains, N·m/rad.
struct Gains {
  double low = 0.0;   ///< k_L, pulls towards SetPoints::low
  double high = 0.0;  ///< k_H, pulls towards SetPoints::high
  /// K = k_L + k_H, the tension (stiffness) of the DOF.
  double Tension() const { return low + high; }
};

/// The springs' torque at θ: k_L(θ_L − θ) + k_H(θ_H − θ) (eq. 4 without the damper).
double SpringTorque(const Gains& g, const SetPoints& s, double theta);
/// The virtual set point θ_s = (k_L θ_L + k_H θ_H) / K (the PD set point of the same springs).
double VirtualSetPoint(const Gains& g, const SetPoints& s);
/// The equilibrium under a constant external torque E: θ_s + E/K.
double Equilibrium(const Gains& g, const SetPoints& s, double external);
/// The slope σ = (θ − θ_L)/(θ_H − θ) of the isoangle line of θ in (k_L, k_H) space (eq. 6).
double IsoangleSlope(const SetPoints& s, double theta);

/// The least tension that holds θ* against E with both gains ≥ 0:
/// max(0, E/(θ* − θ_L), −E/(θ_H − θ*)).
double MinimumTension(const SetPoints& s, double target, double external);

/// The gains whose equilibrium under E is θ* with tension K (§2.5): the isoangle line of θ*
/// meets k_L + k_H = K. Below MinimumTension one gain comes out negative; `feasible` says so and
/// the gains are returned unclamped (the caller applies its policy, G9).
struct GainSolution {
  Gains gains;
  bool feasible = true;
  double minimum_tension = 0.0;
};
GainSolution SolveGains(const SetPoints& s, double target, double tension, double external);

/// The gains moved along the isoangle line through `g` at θ to tension K, knowing nothing of E
/// (§2.4): (k_L + δ, k_H + σδ) with δ = (K − K_now)/(1 + σ). The spring torque at θ is unchanged.
Gains ChangeTensionAtAngle(const Gains& g, const SetPoints& s, double theta, double tension);

/// The exact PD ↔ antagonistic map (Appendix 8.1, eq. 16): k_s = K, θ_d = θ_s.
Gains FromPd(const SetPoints& s, double stiffness, double set_point);
struct PdGains {
  double stiffness = 0.0;  ///< k_s, N·m/rad
  double set_point = 0.0;  ///< θ_d, rad
};
PdGains ToPd(const Gains& g, const SetPoints& s);

/// The number of equilibria of k_L(θ_L − θ) + k_H(θ_H − θ) + E(θ) in [lo, hi] (sign changes on a
/// grid of `samples` points, each a root; §4.3's 1 versus 3 zero-torque points).
int CountEquilibria(const Gains& g, const SetPoints& s,
                    const std::function<double(double)>& external, double lo, double hi,
                    int samples = 20000);

}  // namespace choreo::antagonistic
