// choreo.articulated.character: a CharacterModel simulated in reduced coordinates (ABA), with
// penalty ground contact and Coulomb friction on its contact points, joint limits, joint damping
// and a torque command slot. Every kernel integrator drives it through Accelerations; ball and
// free joints integrate on the quaternion manifold (Integrate).
#pragma once

#include <memory>
#include <mutex>
#include <vector>

#include "choreo/sdk/character.h"
#include "choreo/sdk/character_interface.h"
#include "choreo/sdk/force_source.h"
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

/// Also a force source (sdk::ForceSourceAbility): the ground's penalty and friction forces on its
/// contact points, by the same law its steps apply, at any (q, v).
class ArticulatedCharacter final : public sdk::Simulator,
                                   public sdk::CharacterAbility,
                                   public sdk::ForceSourceAbility {
 public:
  using Settings = ArticulatedSettings;
  ArticulatedCharacter(const ArticulatedSettings& settings, sdk::Host& host);
  /// For tests: a model built in code, without a host (no ground unless AddPlane is called);
  /// with dt > 0 the contact and limit springs are fitted to a step of dt as in a scene.
  ArticulatedCharacter(sdk::CharacterModel model, const ContactSettings& contact, double dt = 0.0);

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

  // sdk::ForceSourceAbility: the ground pushing this character
  const sdk::ObjectRef& ForceTarget() const override { return self_; }
  /// The ground's forces at (query.q, query.v) with the friction anchors of query.own.aux (this
  /// character's aux state; empty = no anchor set, so friction is the tangential damper alone).
  /// Exact at any state: the penalty law is a function of (q, v, anchors). Thread-safe.
  void ForcesAt(const sdk::ForceQuery& query, sdk::ForceReport& out) const override;

  /// The ground's force on each contact point (world, N; zero when it does not touch) and the
  /// world point it acts at (the lowest point of the sphere), at (q, v; nullptr = at rest) with
  /// the friction anchors `aux` (the aux state; empty = none): what Accelerations applies.
  /// `out` gets one entry per contact point. Thread-safe (a guarded workspace of its own).
  void GroundForces(const double* q, const double* v, std::span<const double> aux,
                    std::vector<sdk::ExternalForce<double>>& out) const;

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
  // the ground's force on contact point c (world) and the point it acts at, after Kinematics
  // with world poses in `ws`; false when the point does not touch a plane
  bool ContactForce(size_t c, const double* anchor, const DynamicsWorkspace& ws,
                    Eigen::Vector3d& out_force, Eigen::Vector3d& out_point) const;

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
  // probes and force queries come from any thread: their scratch is guarded
  sdk::ObjectRef self_;
  mutable std::mutex query_mutex_;
  mutable DynamicsWorkspace query_ws_;
  mutable std::vector<double> query_v_;
};

}  // namespace choreo::articulated
