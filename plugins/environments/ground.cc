// Ground plane: one plane shape registered with the geometry service.
#include "ground.h"

#include <glm/geometric.hpp>

namespace choreo::environments {

sdk::FieldList<GroundSettings> GroundSettings::Fields() {
  using S = GroundSettings;
  return sdk::Fields<S>(
      sdk::Field("height", &S::height, "m", {-1e6, 1e6}, "Offset of the plane along its normal."),
      sdk::Field("normal", &S::normal, "1", {-1, 1}, "Upward normal of the plane (normalised)."),
      sdk::Field("friction", &S::friction, "1", {0.0, 100.0}, "Coulomb friction coefficient."),
      sdk::Field("restitution", &S::restitution, "1", {0.0, 1.0},
                 "Normal restitution (0: inelastic)."),
      sdk::Field("extent", &S::extent, "m", {1e-3, 1e6},
                 "Side of the square drawn for the plane."));
}

Ground::Ground(const GroundSettings& settings, sdk::Host& host) : extent_(settings.extent) {
  const glm::dvec3 normal = settings.normal;
  if (!(glm::length(normal) > 0.0)) {
    throw sdk::Error("parameter 'normal' = " + sdk::FormatValue(normal) + " must be non-zero");
  }
  plane_.type = sdk::ShapeType::kPlane;
  plane_.axis = glm::normalize(normal);
  plane_.position = plane_.axis * settings.height;
  plane_.friction = settings.friction;
  plane_.restitution = settings.restitution;
  auto id = host.Geometry().Add(plane_);
  if (!id.ok()) throw sdk::Error(id.status().message());
}

void Ground::Draw(sdk::ConstStateView, sdk::DrawList& out) const {
  out.Plane(plane_.position, plane_.axis, extent_, sdk::Color(0.55, 0.55, 0.5, 1.0));
}

}  // namespace choreo::environments
