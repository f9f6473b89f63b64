// The scalar degrees of freedom an actuator drives (digest 002 G5): every revolute, prismatic
// and euler3 coordinate as itself, and a ball joint as the three components of its rotation
// vector φ = log(q) (child frame). The map turns a character's (q, v) into angles θ and rates θ̇,
// generalised forces on velocities into torques on θ and back, exactly (a ball joint through the
// right Jacobian of SO(3): ω = J_r(φ)·φ̇, so a torque τ_θ on φ is J_r⁻ᵀ·τ_θ on ω and a load E_ω
// on ω is J_rᵀ·E_ω on φ), so a static equilibrium in θ is one of the character.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "choreo/sdk/character.h"
#include "choreo/sdk/host.h"
#include "choreo/sdk/params.h"
#include "choreo/sdk/state.h"
#include "gains.h"

namespace choreo::antagonistic {

/// One scalar DOF.
struct Dof {
  std::string name;    ///< "elbow_l", "hip_l:y" (a ball component or euler3 coordinate)
  int body = 0;        ///< the body whose joint it belongs to
  int q = 0;           ///< its coordinate (scalar joints) or the ball's first coordinate
  int v = 0;           ///< its velocity
  int component = -1;  ///< 0, 1, 2 for a ball joint's rotation-vector component, else −1
  double lower = -3.14159265358979;  ///< joint limits, rad (±π where the joint has none)
  double upper = 3.14159265358979;
  SetPoints set_points;  ///< θ_L, θ_H
};

/// The DOFs of a character named by a selection string, and the maps between the character's
/// coordinates and theirs.
class DofMap {
 public:
  /// `joints`: names separated by spaces or commas: a joint ("elbow_l", "hip_l" = its three
  /// components), a coordinate ("hip_l:y", "shoulder_l:x"); "" = every actuated scalar DOF.
  /// Throws sdk::Error naming the parameter, the name and the model's joints when one is unknown,
  /// is a root joint, or repeats. `who` starts messages ("antagonistic actuator 'arm'").
  DofMap(const sdk::CharacterModel& model, std::string_view joints, const std::string& who);

  const std::vector<Dof>& dofs() const { return dofs_; }
  /// Sets DOF d's spring set points (the defaults are G2's, half a radian past the limits).
  void SetSetPoints(size_t d, const SetPoints& set_points) { dofs_[d].set_points = set_points; }
  size_t size() const { return dofs_.size(); }
  /// The index of the DOF named `name` in this map, or −1.
  int Find(std::string_view name) const;

  /// θ and θ̇ of every DOF at the character's (q, v) (v may be nullptr: θ̇ = 0).
  void Angles(const double* q, const double* v, double* theta, double* theta_dot) const;
  /// Writes θ into a copy of q (the other coordinates as they are): the configuration where the
  /// DOFs sit at θ.
  void SetAngles(const double* theta, double* q) const;
  /// Adds the torques τ_θ on the DOFs at configuration q to the generalised forces `tau` (nv).
  void AddTorques(const double* q, const double* torque, double* tau) const;
  /// The generalised forces on velocities (nv) at q seen on the DOFs: E_θ (size()).
  void LoadsOnDofs(const double* q, const double* load, double* out) const;

 private:
  void AddJoint(const sdk::CharacterModel& model, int body, int component);
  std::vector<Dof> dofs_;
  // each ball joint once: its first DOF index in dofs_ (−1 for a component not selected)
  struct Ball {
    int q = 0, v = 0;
    int dof[3] = {-1, -1, -1};
  };
  std::vector<Ball> balls_;
};

/// A per-DOF list from a parameter: [] = `fallback` everywhere, one value = every DOF, else
/// exactly n values (sdk::Error naming `who`, the parameter and both counts).
std::vector<double> PerDof(const std::vector<double>& values, size_t n, const std::string& who,
                           const char* name, double fallback);

/// Applies the `low_set_point` and `high_set_point` parameters to `map` (each [] = G2's default,
/// one value or one per DOF); sdk::Error when a set point is not outside its DOF's joint range.
void ApplySetPoints(DofMap& map, const std::vector<double>& low, const std::vector<double>& high,
                    const std::string& who);

/// A probe's reader of one per-DOF value kept in an object's aux state, `stride` values per DOF,
/// the value at `slot` of each (n values, shape {n}).
std::function<void(sdk::ConstStateView, sdk::ProbeValue&)> AuxColumn(size_t n, size_t stride,
                                                                     size_t slot);

/// J_r(φ) and J_r(φ)⁻¹, the right Jacobian of SO(3) at the rotation vector φ and its inverse.
Eigen::Matrix3d RightJacobian(const Eigen::Vector3d& phi);
Eigen::Matrix3d RightJacobianInverse(const Eigen::Vector3d& phi);

}  // namespace choreo::antagonistic
