// sdk::Simulator: declares state, computes accelerations, owns its contact response.
#pragma once

#include <span>
#include <vector>

#include "choreo/sdk/object.h"

namespace choreo::sdk {

/// A sparse matrix as triplets (duplicates are summed). Rows and columns index velocities (the
/// tangent space, nv).
struct SparseTriplets {
  int32_t rows = 0;
  int32_t cols = 0;
  std::vector<int32_t> row;
  std::vector<int32_t> col;
  std::vector<double> value;
  void Clear(int32_t r, int32_t c) {
    rows = r;
    cols = c;
    row.clear();
    col.clear();
    value.clear();
  }
  void Add(int32_t r, int32_t c, double v) {
    row.push_back(r);
    col.push_back(c);
    value.push_back(v);
  }
};

/// A simulated body. The integrator advances (q, v) using Accelerations(); the world calls
/// Project() once per world step afterwards.
class CHOREO_SDK_API Simulator : public Object {
 public:
  ~Simulator() override;
  /// Command slots this simulator reads. Default: none.
  virtual std::vector<CommandSlot> CommandSlots() const { return {}; }

  /// Writes dv/dt (nv reals) for the state (q, v, aux) and the held commands. Called from worker
  /// threads, possibly several times per step (RK4); must not allocate or change members that
  /// affect results.
  virtual void Accelerations(const StepContext& ctx, ConstStateView state,
                             std::span<const double> commands, std::span<double> out_a) = 0;

  /// The retraction: q ← q ⊕ v·dt. Default: q += v·dt (requires nq == nv); quaternion joints
  /// override it.
  virtual void Integrate(std::span<double> q, std::span<const double> v, double dt) const {
    for (size_t i = 0; i < q.size(); ++i) q[i] += v[i] * dt;
  }

  /// Fills ∂a/∂q (tangent space) and ∂a/∂v at the state. Return false (the default) when not
  /// provided; implicit integrators then use finite differences for small systems only.
  virtual bool Jacobian(const StepContext& ctx, ConstStateView state,
                        std::span<const double> commands, SparseTriplets& out_dadq,
                        SparseTriplets& out_dadv) {
    (void)ctx, (void)state, (void)commands, (void)out_dadq, (void)out_dadv;
    return false;
  }

  /// Called by split integrators between the velocity and the position update (directional
  /// friction edits v here). Default: nothing.
  virtual void FilterVelocity(const StepContext& ctx, std::span<const double> q,
                              std::span<double> v) {
    (void)ctx, (void)q, (void)v;
  }

  /// Called once per world step after integration (floor, collisions, joint limits): `before` is
  /// the state at the start of the step (empty views when NeedsStateBeforeStep() is false),
  /// `after` the integrated state to correct in place.
  virtual void Project(const StepContext& ctx, ConstStateView before, StateView after) {
    (void)ctx, (void)before, (void)after;
  }

  /// False when Project never reads `before`, which spares the world a copy of q and v per step.
  virtual bool NeedsStateBeforeStep() const { return true; }

  /// True when the simulator advances itself (Step) and integrator choice does not apply.
  virtual bool SelfIntegrating() const { return false; }
  /// Advances a self-integrating simulator by ctx.dt.
  virtual void Step(const StepContext& ctx, StateView state, std::span<const double> commands) {
    (void)ctx, (void)state, (void)commands;
  }

  /// The points the body consists of (nodes, joint origins), world frame, metres.
  virtual void Positions(ConstStateView state, std::vector<glm::dvec3>& out) const = 0;
  /// The mass-weighted mean position, metres.
  virtual glm::dvec3 CenterOfMass(ConstStateView state) const = 0;
};

}  // namespace choreo::sdk
