// A one-character world for the forces tests: the character (either engine) stepped the way the
// kernel steps it (semi-implicit Euler for the articulated engine, mj_step for MuJoCo), the
// pushes that target it computed first each step, and a joint-space PD of the test's own when a
// test needs the character to hold its pose.
#pragma once

#include <cstdlib>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "choreo/sdk/character_interface.h"
#include "choreo/sdk/controller.h"
#include "choreo/sdk/dynamics.h"
#include "choreo/sdk/kinematics.h"
#include "choreo/sdk/simulator.h"
#include "push.h"

namespace choreo::forces::testing {

/// What a push sees of the kernel: its name, the character it may look up (scene name "body"),
/// the world's step and gravity.
class TestHost final : public sdk::Host {
 public:
  explicit TestHost(sdk::Object* character, double dt = 1e-3) : character_(character), dt_(dt) {}
  void Log(sdk::LogLevel, std::string_view message) override { log += std::string(message) + "\n"; }
  sdk::GeometryService& Geometry() override { std::abort(); }
  uint64_t Seed() const override { return 0; }
  const std::string& Name() const override { return name_; }
  sdk::Object* Lookup(const sdk::ObjectRef& ref) override {
    return ref.name == "body" ? character_ : nullptr;
  }
  glm::dvec3 Gravity() const override { return {0.0, 0.0, -9.81}; }
  double TimeStep() const override { return dt_; }
  std::string log;

 private:
  sdk::Object* character_;
  double dt_;
  std::string name_ = "push";
};

inline sdk::ObjectRef BodyRef() {
  sdk::ObjectRef ref;
  ref.name = "body";
  return ref;
}

/// Push settings aimed at the test world's character.
inline PushSettings PushOn(const std::string& body) {
  PushSettings s;
  s.target = BodyRef();
  s.body = body;
  return s;
}

/// The character (world object 0), its command array `torque` (nv) then `root_force`, and the
/// pushes, stepped together.
class OneCharacterWorld final : public sdk::PrepareContext, public sdk::WorldAccess {
 public:
  OneCharacterWorld(sdk::Simulator& sim, const sdk::CharacterModel& model, double dt)
      : sim_(sim), model_(model), dt(dt) {
    const sdk::StateLayout layout = sim.Layout();
    q.resize(static_cast<size_t>(layout.nq));
    v.resize(static_cast<size_t>(layout.nv));
    aux.resize(static_cast<size_t>(layout.naux));
    sim.InitState({q, v, aux});
    for (bool u : model.UnactuatedVelocities()) roots_ += u ? 1 : 0;
    commands.assign(static_cast<size_t>(model.nv + roots_), 0.0);
    a.resize(static_cast<size_t>(model.nv));
  }

  /// Adds a push (already created against this world's character) and prepares it.
  sdk::Status Add(Push& push) {
    pushes_.push_back(&push);
    push_aux_.emplace_back(static_cast<size_t>(push.Layout().naux), 0.0);
    push.InitState({{}, {}, push_aux_.back()});
    return push.Prepare(*this);
  }
  /// The aux state of push i (its probes read it).
  std::vector<double>& PushState(size_t i) { return push_aux_[i]; }

  /// Holds the pose `target` with a PD of gains kp, kd on every actuated velocity, each lowered
  /// to what an explicit step carries (sdk::StableStiffness at the neutral pose), as the PD
  /// plugin does.
  void HoldPose(std::vector<double> target, double kp, double kd) {
    const Eigen::VectorXd inertia = sdk::EffectiveInertias(model_, target.data());
    const std::vector<bool> unactuated = model_.UnactuatedVelocities();
    hold_target_ = std::move(target);
    hold_kp_.assign(static_cast<size_t>(model_.nv), 0.0);
    hold_kd_.assign(static_cast<size_t>(model_.nv), 0.0);
    for (size_t i = 0; i < hold_kp_.size(); ++i) {
      if (unactuated[i]) continue;
      const double I = inertia[static_cast<Eigen::Index>(i)];
      hold_kp_[i] = std::min(kp, sdk::StableStiffness(I, dt));
      hold_kd_[i] = std::min(kd, sdk::StableDamping(I, dt));
    }
    error_.assign(static_cast<size_t>(model_.nv), 0.0);
  }

  /// The step's context now.
  sdk::StepContext Context() {
    sdk::StepContext ctx;
    ctx.dt = dt;
    ctx.step = step;
    ctx.time = time();
    ctx.gravity = {0.0, 0.0, gravity};
    ctx.world = this;
    return ctx;
  }

  /// The controller phase: fills `commands` from the pushes and the PD at the state now.
  void ComputeCommands() {
    const sdk::StepContext ctx = Context();
    // additive slots start each step at zero
    std::fill(commands.begin(), commands.end(), 0.0);
    const std::span<double> all(commands);
    const sdk::BoundCommand bound[2] = {
        {all.first(static_cast<size_t>(model_.nv)), "torque", "body"},
        {all.subspan(static_cast<size_t>(model_.nv)), "root_force", "body"}};
    const sdk::CommandView view(std::span(bound, roots_ > 0 ? 2 : 1));
    for (size_t i = 0; i < pushes_.size(); ++i) {
      pushes_[i]->Compute(ctx, {{}, {}, push_aux_[i]}, view);
    }
    if (!hold_target_.empty()) {
      model_.Difference(q.data(), hold_target_.data(), 1.0, error_.data());
      for (size_t i = 0; i < error_.size(); ++i) {
        commands[i] += hold_kp_[i] * error_[i] - hold_kd_[i] * v[i];
      }
    }
  }

  /// One world step: the controller phase, then the character's.
  void Step() {
    ComputeCommands();
    const sdk::StepContext ctx = Context();
    if (sim_.SelfIntegrating()) {
      sim_.Step(ctx, {q, v, aux}, commands);
    } else {
      const std::vector<double> before_q = q, before_v = v, before_aux = aux;
      sim_.Accelerations(ctx, {q, v, aux}, commands, a);
      for (size_t i = 0; i < v.size(); ++i) v[i] += dt * a[i];
      sim_.Integrate(q, v, dt);
      sim_.Project(ctx, {before_q, before_v, before_aux}, {q, v, aux});
    }
    ++step;
  }
  void Run(double seconds) {
    const int64_t n = static_cast<int64_t>(std::llround(seconds / dt));
    for (int64_t i = 0; i < n; ++i) Step();
  }
  double time() const { return static_cast<double>(step) * dt; }

  /// Linear momentum (kg·m/s) of the character now.
  Eigen::Vector3d LinearMomentum() const {
    sdk::Kinematics<double> kin;
    sdk::ForwardKinematics(model_, q.data(), kin);
    std::vector<sdk::BodyVelocity<double>> vel;
    sdk::BodyVelocities(model_, kin, v.data(), vel);
    return sdk::LinearMomentum(model_, kin, vel);
  }

  // sdk::PrepareContext
  sdk::Result<sdk::CommandBinding> BindCommand(const sdk::ObjectRef&,
                                               std::string_view slot) override {
    if (slot == "torque") return sdk::CommandBinding{0, model_.nv};
    if (slot == "root_force" && roots_ > 0) return sdk::CommandBinding{1, roots_};
    return sdk::Status::Error("simulator 'body' has no command slot '" + std::string(slot) + "'");
  }
  sdk::Result<sdk::Simulator*> SimulatorOf(const sdk::ObjectRef&) override { return &sim_; }
  sdk::Result<uint32_t> IndexOf(const sdk::ObjectRef&) override { return 0u; }
  // sdk::WorldAccess
  sdk::ConstStateView StateOf(uint32_t) const override { return {q, v, aux}; }

  std::vector<double> q, v, aux, commands, a;
  double gravity = -9.81;
  int64_t step = 0;

 private:
  sdk::Simulator& sim_;
  const sdk::CharacterModel& model_;
  int roots_ = 0;
  std::vector<Push*> pushes_;
  std::vector<std::vector<double>> push_aux_;
  std::vector<double> hold_target_, hold_kp_, hold_kd_, error_;

 public:
  const double dt;
};

/// A force query at (t, q, v) with the source's own state `own` (designated initialisers would
/// leave fields out, which -Wmissing-field-initializers reports).
inline sdk::ForceQuery QueryAt(double t, const double* q, const double* v = nullptr,
                               bool current = false, sdk::ConstStateView own = {}) {
  sdk::ForceQuery query;
  query.time = t;
  query.q = q;
  query.v = v;
  query.current = current;
  query.own = own;
  return query;
}

/// The probe `name` of `object` at `state`.
inline sdk::ProbeValue ReadProbe(sdk::Object& object, const std::string& name,
                                 sdk::ConstStateView state) {
  sdk::Interface api;
  object.DescribeInterface(api);
  sdk::ProbeValue value;
  for (const sdk::Probe& p : api.probes) {
    if (p.name == name) p.read(state, value);
  }
  return value;
}

}  // namespace choreo::forces::testing
