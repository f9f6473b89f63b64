// The conformance kit's reference oscillator and integrator.
#include "reference_systems.h"

#include <cmath>

#include "choreo/sdk/plugin.h"

namespace choreo::conformance {

namespace {

// x'' = −ω²x, one coordinate; energy ½v² + ½ω²x² is conserved exactly by the flow
class Oscillator final : public sdk::Simulator {
 public:
  Oscillator(const sdk::Params& p, sdk::Host&) : omega_(p.Real("omega")), x0_(p.Real("x0")) {}
  sdk::StateLayout Layout() const override { return {1, 1, 0}; }
  void InitState(sdk::StateView s) const override {
    s.q[0] = x0_;
    s.v[0] = 0.0;
  }
  void Accelerations(const sdk::StepContext&, sdk::ConstStateView s, std::span<const double>,
                     std::span<double> a) override {
    a[0] = -omega_ * omega_ * s.q[0];
  }
  bool Jacobian(const sdk::StepContext&, sdk::ConstStateView, std::span<const double>,
                sdk::SparseTriplets& dadq, sdk::SparseTriplets& dadv) override {
    dadq.Clear(1, 1);
    dadv.Clear(1, 1);
    dadq.Add(0, 0, -omega_ * omega_);
    return true;
  }
  void Positions(sdk::ConstStateView s, std::vector<glm::dvec3>& out) const override {
    out = {glm::dvec3(s.q[0], 0.0, 0.0)};
  }
  glm::dvec3 CenterOfMass(sdk::ConstStateView s) const override { return {s.q[0], 0.0, 0.0}; }

 private:
  double omega_, x0_;
};

class KitEuler final : public sdk::Integrator {
 public:
  KitEuler(const sdk::Params&, sdk::Host&) {}
  int Order() const override { return 1; }
  bool Symplectic() const override { return true; }
  sdk::Status Advance(const sdk::StepContext& ctx, sdk::Simulator& sim, sdk::StateView s,
                      std::span<const double> commands, double dt) override {
    a_.resize(s.v.size());
    sim.Accelerations(ctx, s, commands, a_);
    for (size_t i = 0; i < s.v.size(); ++i) s.v[i] += a_[i] * dt;
    sim.FilterVelocity(ctx, s.q, s.v);
    sim.Integrate(s.q, s.v, dt);
    return sdk::Status::Ok();
  }

 private:
  std::vector<double> a_;
};

constexpr sdk::ParamSpec kOscillatorParams[] = {
    sdk::Real("omega", "rad/s", 1.0, {1e-6, 1e6}, "Angular frequency."),
    sdk::Real("x0", "m", 1.0, {-1e6, 1e6}, "Initial displacement (released at rest)."),
};

const ChoreoFactory kFactories[] = {
    sdk::MakeFactory<Oscillator>("oscillator", kOscillatorParams,
                                 "Harmonic oscillator x'' = -omega^2 x (conformance reference)"),
    sdk::MakeFactory<KitEuler>("symplectic_euler", "The conformance kit's own integrator"),
};

const ChoreoPluginDescriptor kDescriptor = {
    CHOREO_ABI_VERSION, sizeof(ChoreoPluginDescriptor), CHOREO_BUILD_TAG, "choreo.conformance",
    "1.0.0", kFactories, 2};

}  // namespace

void RegisterReferenceSystems(core::PluginRegistry& registry) {
  if (registry.Find(kOscillatorId).ok()) return;
  (void)registry.RegisterBuiltin(&kDescriptor, "<conformance kit>");
}

}  // namespace choreo::conformance
