// choreo.forces.push: a force on one body of a character (a shove, a steady load, a scripted
// force curve) applied through the character's command slots and told to whoever estimates the
// character's external forces (sdk::ForceSourceAbility; digest 002 §2.5 "known loads", §4.4
// "Calibration", G14, G15). The generalised force is exactly Jᵀf of the body's Jacobian at the
// point (sdk::AddGeneralizedForce), split between the additive 'torque' slot and, on a free root,
// the 'root_force' slot, so a push on a standing human moves its root too.
#pragma once

#include <mutex>
#include <string>
#include <vector>

#include "choreo/sdk/character_interface.h"
#include "choreo/sdk/controller.h"
#include "choreo/sdk/dynamics.h"
#include "choreo/sdk/force_source.h"
#include "choreo/sdk/kinematics.h"
#include "choreo/sdk/settings.h"

namespace choreo::forces {

/// The axes `force` (and `forces`) are given in.
enum class PushFrame : int { kWorld, kBody };
/// When the force is on.
enum class PushProfile : int {
  kStep,     ///< `force` from `start` on, held
  kPulse,    ///< `force` for `duration` from `start`
  kProfile,  ///< piecewise linear through (`times`, `forces`), shifted by `start`; zero outside
};

/// The parameters of choreo.forces.push (Fields() names, bounds and docs; defaults are the
/// initialisers).
struct PushSettings {
  sdk::ObjectRef target;  ///< the character simulator pushed (required)
  std::string body;       ///< body name; "" = the model's first body (its root)
  glm::dvec3 point{0.0};  ///< m, body frame: where the force acts (default its origin)
  glm::dvec3 force{0.0};  ///< N, in `frame` axes (step and pulse)
  PushFrame frame = PushFrame::kWorld;
  PushProfile profile = PushProfile::kStep;
  double start = 0.0;              ///< s, world time the step or pulse begins; profile offset
  double duration = 0.1;           ///< s, pulse length
  std::vector<double> times;       ///< s, profile knots, strictly increasing (after `start`)
  std::vector<glm::dvec3> forces;  ///< N, one per knot, in `frame` axes
  bool applied = true;             ///< false: reported to estimators only, never pushes

  /// The field table of the `push` factory.
  static sdk::FieldList<PushSettings> Fields();
};

class Push final : public sdk::Controller, public sdk::ForceSourceAbility {
 public:
  using Settings = PushSettings;
  /// Checks what the schema cannot: the target is a character, the body is one of its bodies,
  /// the profile's knots increase and match the forces one to one. Throws sdk::Error naming the
  /// parameter and the value.
  Push(const PushSettings& settings, sdk::Host& host);

  /// aux: the world force (3, N) and its world point of application (3, m) of the last Compute
  /// (probes 'world_force' and 'world_point': 'force' and 'point' are parameter names, which
  /// Python's object attributes would find first).
  sdk::StateLayout Layout() const override { return {0, 0, 6}; }
  void InitState(sdk::StateView state) const override;
  sdk::Status Prepare(sdk::PrepareContext& scene) override;
  /// Adds Jᵀf at the target's state to its command slots (none when `applied` is false) and
  /// keeps f and the point in the aux state for the probes and the drawing.
  void Compute(const sdk::StepContext& ctx, sdk::StateView state,
               sdk::CommandView commands) override;
  void DescribeInterface(sdk::Interface& out) override;
  sdk::Status SetLiveParam(std::string_view name, const sdk::Value& value) override;
  /// An arrow ending at the point of application, 1 cm per newton, while the force is on.
  void Draw(sdk::ConstStateView state, sdk::DrawList& out) const override;

  // sdk::ForceSourceAbility
  const sdk::ObjectRef& ForceTarget() const override { return settings_.target; }
  /// The push at (query.time, query.q): body axes and the point from q; nothing while it is off.
  void ForcesAt(const sdk::ForceQuery& query, sdk::ForceReport& out) const override;
  bool Applied() const override { return settings_.applied; }

  /// The force at world time t in the `frame` axes (zero while off).
  Eigen::Vector3d ForceInFrame(double t) const;
  /// The world force and point at (t, q), using `kin` as scratch.
  sdk::ExternalForce<double> WorldForce(double t, const double* q,
                                        sdk::Kinematics<double>& kin) const;
  /// The index of the pushed body in the target's model.
  int body() const { return body_; }

 protected:
  sdk::Ability* FindAbility(std::string_view id) override;

 private:
  PushSettings settings_;
  const sdk::CharacterModel* model_ = nullptr;
  int body_ = 0;
  uint32_t target_index_ = 0;
  sdk::CommandBinding torque_, root_force_;
  std::vector<int> root_velocities_;
  // scratch of Compute (one thread at a time) and of ForcesAt (any thread: guarded)
  sdk::Kinematics<double> kin_;
  sdk::DynamicsWorkspace<double> ws_;
  std::vector<double> tau_;
  mutable std::mutex query_mutex_;
  mutable sdk::Kinematics<double> query_kin_;
};

}  // namespace choreo::forces
