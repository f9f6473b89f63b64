// Ground plane: one plane shape registered with the geometry service.
#include "ground.h"

#include <glm/geometric.hpp>

namespace choreo::environments {

Ground::Ground(const sdk::Params& params, sdk::Host& host) : extent_(params.Real("extent")) {
  const glm::dvec3 normal = params.Vec3("normal");
  if (!(glm::length(normal) > 0.0)) {
    throw sdk::Error("parameter 'normal' = " + sdk::FormatValue(normal) + " must be non-zero");
  }
  plane_.type = sdk::ShapeType::kPlane;
  plane_.axis = glm::normalize(normal);
  plane_.position = plane_.axis * params.Real("height");
  plane_.friction = params.Real("friction");
  plane_.restitution = params.Real("restitution");
  auto id = host.Geometry().Add(plane_);
  if (!id.ok()) throw sdk::Error(id.status().message());
}

void Ground::Draw(sdk::ConstStateView, sdk::DrawList& out) const {
  out.Plane(plane_.position, plane_.axis, extent_, sdk::Color(0.55, 0.55, 0.5, 1.0));
}

}  // namespace choreo::environments
