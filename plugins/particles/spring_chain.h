// The reference simulator of the kernel: point masses joined by damped springs, under gravity,
// with an inelastic, frictional contact against the planes of the geometry service and optional
// pinned points. Its sparse Jacobian lets implicit Euler take large steps.
#pragma once

#include <vector>

#include "choreo/sdk/settings.h"
#include "choreo/sdk/simulator.h"

namespace choreo::particles {

/// Settings of a chain: its parameters, one declaration each (Fields() gives names, bounds and
/// docs; the defaults are the member initialisers).
struct SpringChainSettings {
  int masses = 10;
  double mass = 0.1;          ///< kg per point
  double spacing = 0.1;       ///< m, also the rest length of every spring
  double stiffness = 100.0;   ///< N/m
  double damping = 0.1;       ///< N·s/m along each spring
  glm::dvec3 start{0.0, 0.0, 1.0};
  glm::dvec3 direction{1.0, 0.0, 0.0};
  std::vector<double> pinned;  ///< mass indices (whole numbers below `masses`)
  bool ground_contact = true;

  /// The field table of the `spring_chain` factory.
  static sdk::FieldList<SpringChainSettings> Fields();
};

class SpringChain final : public sdk::Simulator {
 public:
  using Settings = SpringChainSettings;
  /// Checks what the schema cannot (a non-zero direction, pinned indices below `masses`).
  SpringChain(const SpringChainSettings& settings, sdk::Host& host)
      : SpringChain(settings, &host) {}
  explicit SpringChain(const SpringChainSettings& settings, sdk::Host* host = nullptr);

  sdk::StateLayout Layout() const override;
  void InitState(sdk::StateView state) const override;
  std::vector<sdk::CommandSlot> CommandSlots() const override;
  void Accelerations(const sdk::StepContext& ctx, sdk::ConstStateView state,
                     std::span<const double> commands, std::span<double> out_a) override;
  bool Jacobian(const sdk::StepContext& ctx, sdk::ConstStateView state,
                std::span<const double> commands, sdk::SparseTriplets& out_dadq,
                sdk::SparseTriplets& out_dadv) override;
  void Project(const sdk::StepContext& ctx, sdk::ConstStateView before,
               sdk::StateView after) override;
  bool NeedsStateBeforeStep() const override { return false; }
  void Positions(sdk::ConstStateView state, std::vector<glm::dvec3>& out) const override;
  glm::dvec3 CenterOfMass(sdk::ConstStateView state) const override;
  void DescribeInterface(sdk::Interface& out) override;
  sdk::Status SetLiveParam(std::string_view name, const sdk::Value& value) override;
  void Draw(sdk::ConstStateView state, sdk::DrawList& out) const override;

  /// Total mechanical energy (kinetic + spring + gravitational about z = 0), J.
  double Energy(sdk::ConstStateView state, const glm::dvec3& gravity) const;
  const SpringChainSettings& settings() const { return s_; }

 private:
  struct Plane {
    glm::dvec3 point, normal;
    double friction, restitution;
  };
  void RefreshPlanes();

  SpringChainSettings s_;
  sdk::Host* host_ = nullptr;
  std::vector<char> is_pinned_;
  std::vector<Plane> planes_;
  uint64_t planes_version_ = ~0ull;
};

}  // namespace choreo::particles
