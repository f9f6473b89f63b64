// The ground plane every world gets by default (World(ground=None) removes it).
#pragma once

#include "choreo/sdk/environment.h"
#include "choreo/sdk/settings.h"

namespace choreo::environments {

/// The parameters of the ground (Fields() names, bounds and docs; defaults are the initialisers).
struct GroundSettings {
  double height = 0.0;               ///< m, offset along the normal
  glm::dvec3 normal{0.0, 0.0, 1.0};  ///< upward normal, normalised on use
  double friction = 0.8;             ///< Coulomb coefficient
  double restitution = 0.0;          ///< normal restitution
  double extent = 400.0;             ///< m, side of the drawn square

  /// The field table of the `ground` factory.
  static sdk::FieldList<GroundSettings> Fields();
};

class Ground final : public sdk::Environment {
 public:
  using Settings = GroundSettings;
  /// Refuses a zero normal (bounds cannot say "non-zero").
  Ground(const GroundSettings& settings, sdk::Host& host);
  void Draw(sdk::ConstStateView state, sdk::DrawList& out) const override;

 private:
  sdk::Shape plane_;
  double extent_;
};

}  // namespace choreo::environments
