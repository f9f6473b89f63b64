// Forces an object applies to a character, evaluated at any state of that character (digest 002
// G14): a push, a carried load, ground contact, a balance controller's torques. The antagonistic
// actuator's compensation adds them to gravity to estimate the external torque E at a target
// pose it has not reached yet (prediction) or at the current state (sampling).
#pragma once

#include <functional>
#include <string_view>
#include <vector>

#include "choreo/sdk/dynamics.h"
#include "choreo/sdk/export.h"
#include "choreo/sdk/object.h"

namespace choreo::sdk {

/// Where a force source is asked for its forces. Bundled so the ABI can grow.
struct ForceQuery {
  double time = 0.0;          ///< s (the world time of the state asked about)
  const double* q = nullptr;  ///< the character's coordinates (nq), any configuration
  const double* v = nullptr;  ///< its velocities (nv); nullptr = at rest
  bool current = false;       ///< q and v are the character's state now (sampling)
  /// The source's own state now (empty when it declares none). A character reporting its
  /// ground contact is its own source: pass its state (the articulated engine reads the friction
  /// anchors from own.aux).
  ConstStateView own;
};

/// What a force source reports. Sources append; the caller clears.
struct ForceReport {
  std::vector<ExternalForce<double>> forces;  ///< world-frame forces on the character's bodies
  /// Generalised forces (nv) a source adds directly (a balance controller's joint torques that
  /// the actuator should carry); empty = none. A source that writes resizes it to nv with zeros.
  std::vector<double> generalized;
  void Clear() {
    forces.clear();
    generalized.clear();
  }
};

/// The ability of an object that exerts forces on a character
/// (Object::As<ForceSourceAbility>()). ForcesAt must not change the object and must be safe to
/// call from any thread while the world steps: it reads its parameters and `query.own`, and
/// guards any scratch it keeps. docs/techniques/forces.md lists what each shipped source reports.
class CHOREO_SDK_API ForceSourceAbility : public Ability {
 public:
  static constexpr const char* kAbilityId = "choreo.ability.force_source";
  ~ForceSourceAbility() override;
  /// The character simulator these forces act on.
  virtual const ObjectRef& ForceTarget() const = 0;
  /// Appends the forces at the queried state. A source that cannot evaluate a hypothetical
  /// state (measured forces only) reports what it measures now and says so in its docs.
  virtual void ForcesAt(const ForceQuery& query, ForceReport& out) const = 0;
  /// False for a load that is only told to estimators (a box the character believes heavier
  /// than it is): the source reports it but does not apply it. Default true.
  virtual bool Applied() const { return true; }
};

/// The generalised force (nv) that gravity and `forces` exert on `model` held at rest at q: what
/// the joints must balance, −g(q) + Σ Jᵢᵀ fᵢ (the negative of InverseDynamics at rest). O(n):
/// forward kinematics into `kin`, each body's gravity and external wrench summed up the tree, each
/// velocity's world axis against its subtree's wrench. Writes nv values to `out`.
CHOREO_SDK_API void StaticLoads(const CharacterModel& model, const double* q,
                                const Eigen::Vector3d& gravity,
                                std::span<const ExternalForce<double>> forces,
                                Kinematics<double>& kin, double* out);

/// The generalised force (nv) of `forces` on `model` at q: τ = Σ Jᵢᵀ fᵢ (what the forces do to
/// each velocity), added to `out`. StaticLoads without gravity; `ws.kin` is the scratch.
CHOREO_SDK_API void AddGeneralizedForce(const CharacterModel& model, const double* q,
                                        std::span<const ExternalForce<double>> forces,
                                        DynamicsWorkspace<double>& ws, double* out);

/// The ground's force on each contact point of a character at a state (world N, one per
/// ContactPoint, in order): what an engine computes for AddContactForceProbes.
using ContactForcesFn = std::function<void(ConstStateView, std::vector<ExternalForce<double>>&)>;

/// Adds the recorded probes `contact_forces` (contacts × 3, world N) and `contact_force_total`
/// (3) of a character engine, both from `forces`; `how` ends the first probe's doc (how the
/// engine evaluates the forces at a state).
CHOREO_SDK_API void AddContactForceProbes(ContactForcesFn forces, std::string_view how,
                                          Interface& out);

}  // namespace choreo::sdk
