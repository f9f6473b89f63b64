// choreo.articulated.character: a CharacterModel simulated in reduced coordinates (ABA), with
// penalty ground contact and Coulomb friction on its contact points, joint limits, joint damping
// and a torque command slot. Every kernel integrator drives it through Accelerations; ball and
// free joints integrate on the quaternion manifold (Integrate).
#pragma once

#include <memory>
#include <vector>

#include "choreo/sdk/character.h"
#include "choreo/sdk/character_interface.h"
#include "choreo/sdk/simulator.h"
#include "dynamics.h"

namespace choreo::articulated {

/// Contact and limit settings, read from the parameters.
struct ContactSettings {
  bool ground = true;            ///< from the character block's ground_contact
  double stiffness = 1e5;        ///< N/m, normal and tangential springs of a contact point
  double damping = 300.0;        ///< N·s/m
  double friction_scale = 1.0;   ///< multiplies the plane's friction coefficient
  bool joint_limits = true;
  double limit_stiffness = 1000.0;  ///< N·m/rad (N/m) past a limit
  double limit_damping = 10.0;      ///< N·m·s/rad while past a limit
};

/// The parameters of choreo.articulated.character: the engines' shared character block, then
/// contact, damping and limits (Fields() names, bounds and docs; defaults are the initialisers).
struct ArticulatedSettings {
  sdk::CharacterSettings character;
  ContactSettings contact;
  double joint_damping = 0.0;  ///< N·m·s/rad added to every joint's own

  /// The field table of the `character` factory.
  static sdk::FieldList<ArticulatedSettings> Fields();
};

class ArticulatedCharacter final : public sdk::Simulator, public sdk::CharacterAbility {
 public:
  using Settings = ArticulatedSettings;
  ArticulatedCharacter(const ArticulatedSettings& settings, sdk::Host& host);
  /// For tests: a model built in code, without a host (no ground unless AddPlane is called).
  ArticulatedCharacter(sdk::CharacterModel model, const ContactSettings& contact);

  sdk::StateLayout Layout() const override;
  void InitState(sdk::StateView state) const override;
  std::vector<sdk::CommandSlot> CommandSlots() const override;
  sdk::Status Prepare(sdk::PrepareContext& scene) override;
  void Accelerations(const sdk::StepContext& ctx, sdk::ConstStateView state,
                     std::span<const double> commands, std::span<double> out_a) override;
  void Integrate(std::span<double> q, std::span<const double> v, double dt) const override;
  bool Jacobian(const sdk::StepContext& ctx, sdk::ConstStateView state,
                std::span<const double> commands, sdk::SparseTriplets& out_dadq,
                sdk::SparseTriplets& out_dadv) override;
  void Project(const sdk::StepContext& ctx, sdk::ConstStateView before,
               sdk::StateView after) override;
  bool NeedsStateBeforeStep() const override { return false; }
  void OnRestore(sdk::ConstStateView state) override;
  void Positions(sdk::ConstStateView state, std::vector<glm::dvec3>& out) const override;
  glm::dvec3 CenterOfMass(sdk::ConstStateView state) const override;
  void DescribeInterface(sdk::Interface& out) override;
  sdk::Status SetLiveParam(std::string_view name, const sdk::Value& value) override;
  void Draw(sdk::ConstStateView state, sdk::DrawList& out) const override;

  // sdk::CharacterAbility
  const sdk::CharacterModel& Model() const override { return model_; }

  const Dynamics& dynamics() const { return dyn_; }
  /// Kinetic + gravitational energy (contact and limit springs excluded), J.
  double Energy(sdk::ConstStateView state, const glm::dvec3& gravity) const;
  /// A ground plane for hosts-free tests.
  void AddPlane(const glm::dvec3& point, const glm::dvec3& normal, double friction);

 protected:
  sdk::Ability* FindAbility(std::string_view id) override;

 private:
  struct Plane {
    Eigen::Vector3d point, normal;
    double friction;
  };
  void RefreshPlanes();
  /// Lowers contact and limit springs to what an explicit step of dt carries (see
  /// sdk::EffectiveInertias); dt = 0 leaves them as set.
  void FitToStep(double dt);
  void JointForces(sdk::ConstStateView state, std::span<const double> commands, double* tau) const;
  void ContactForces(sdk::ConstStateView state, DynamicsWorkspace& ws) const;

  sdk::CharacterModel model_;
  Dynamics dyn_;
  ContactSettings contact_;
  // which fitted values the scene gave (changed from their defaults)
  struct {
    bool contacts = false, limits = false, damping = false;
  } given_;
  sdk::Host* host_ = nullptr;
  std::vector<double> q0_, v0_;
  std::vector<Plane> planes_;
  uint64_t planes_version_ = ~0ull;
  std::vector<bool> unactuated_;
  std::vector<int> root_velocities_;  // the unactuated ones, in order: the 'root_force' slot
  std::vector<int> contact_link_;
  std::vector<double> contact_k_, contact_c_;  // per contact point, after FitToStep
  std::vector<double> limit_k_, limit_c_;      // per velocity, after FitToStep
  std::vector<double> damping_;                // per velocity: joint damping, after FitToStep
  mutable DynamicsWorkspace ws_;  // scratch; a simulator is stepped by one thread at a time
  mutable std::vector<double> tau_;
};

}  // namespace choreo::articulated
