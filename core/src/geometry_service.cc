// Shape storage and the brute-force geometry backend.
#include "geometry_service.h"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>

#include <glm/geometric.hpp>

#include "shape_queries.h"
#ifdef CHOREO_HAVE_EMBREE
#include "embree_geometry.h"
#endif

namespace choreo::core {

sdk::Result<sdk::ShapeId> ShapeStore::AddOwned(const sdk::Shape& shape, uint32_t owner) {
  sdk::Shape normalized = shape;
  sdk::Status ok = shapes::Normalize(normalized);
  if (!ok.ok()) return ok;
  uint32_t index = 0;
  while (index < slots_.size() && slots_[index].used) ++index;
  if (index == slots_.size()) slots_.emplace_back();
  Slot& slot = slots_[index];
  slot.shape = std::move(normalized);
  slot.shape.owner = owner;
  slot.used = true;
  ++version_;
  OnChanged(index);
  return sdk::ShapeId{index, slot.generation};
}

sdk::Status ShapeStore::Move(sdk::ShapeId id, const sdk::Shape& shape) {
  if (!Get(id)) return sdk::Status::Error("stale or unknown shape id " + std::to_string(id.index));
  sdk::Shape normalized = shape;
  sdk::Status ok = shapes::Normalize(normalized);
  if (!ok.ok()) return ok;
  if (normalized.type != slots_[id.index].shape.type) {
    return sdk::Status::Error("Move cannot change a shape's type; remove it and add a new one");
  }
  normalized.owner = slots_[id.index].shape.owner;
  slots_[id.index].shape = std::move(normalized);
  ++version_;
  OnChanged(id.index);
  return sdk::Status::Ok();
}

sdk::Status ShapeStore::Remove(sdk::ShapeId id) {
  if (!Get(id)) return sdk::Status::Error("stale or unknown shape id " + std::to_string(id.index));
  slots_[id.index].used = false;
  ++slots_[id.index].generation;
  ++version_;
  OnChanged(id.index);
  return sdk::Status::Ok();
}

const sdk::Shape* ShapeStore::Get(sdk::ShapeId id) const {
  if (id.index >= slots_.size()) return nullptr;
  const Slot& s = slots_[id.index];
  return s.used && s.generation == id.generation ? &s.shape : nullptr;
}

void ShapeStore::ForEach(const std::function<void(sdk::ShapeId, const sdk::Shape&)>& fn) const {
  for (uint32_t i = 0; i < slots_.size(); ++i) {
    if (slots_[i].used) fn({i, slots_[i].generation}, slots_[i].shape);
  }
}

std::optional<sdk::RayHit> BruteForceGeometry::RayCast(const glm::dvec3& origin,
                                                       const glm::dvec3& direction,
                                                       double max_distance) const {
  const double len = glm::length(direction);
  if (!(len > 0.0) || !std::isfinite(len)) return std::nullopt;
  const glm::dvec3 d = direction / len;
  std::optional<sdk::RayHit> best;
  for (uint32_t i = 0; i < slots_.size(); ++i) {
    if (!slots_[i].used) continue;
    const sdk::Shape& s = slots_[i].shape;
    for (int p = 0; p < shapes::PrimitiveCount(s); ++p) {
      auto hit = shapes::Ray(s, p, origin, d, best ? best->distance : max_distance);
      if (hit && (!best || hit->t < best->distance)) {
        best = sdk::RayHit{{i, slots_[i].generation}, s.type == sdk::ShapeType::kMesh ? p : -1,
                           hit->t, origin + hit->t * d, hit->normal};
      }
    }
  }
  return best;
}

std::optional<sdk::ClosestPoint> BruteForceGeometry::Closest(const glm::dvec3& point,
                                                             double radius) const {
  std::optional<sdk::ClosestPoint> best;
  for (uint32_t i = 0; i < slots_.size(); ++i) {
    if (!slots_[i].used) continue;
    const sdk::Shape& s = slots_[i].shape;
    for (int p = 0; p < shapes::PrimitiveCount(s); ++p) {
      sdk::ClosestPoint c = shapes::Closest(s, p, point);
      if (std::fabs(c.distance) <= radius && (!best || std::fabs(c.distance) < std::fabs(best->distance))) {
        c.shape = {i, slots_[i].generation};
        best = c;
      }
    }
  }
  return best;
}

void BruteForceGeometry::OverlapSphere(
    const glm::dvec3& centre, double radius,
    const std::function<void(sdk::ShapeId, const sdk::Shape&)>& fn) const {
  for (uint32_t i = 0; i < slots_.size(); ++i) {
    if (!slots_[i].used) continue;
    const sdk::Shape& s = slots_[i].shape;
    for (int p = 0; p < shapes::PrimitiveCount(s); ++p) {
      if (shapes::Closest(s, p, centre).distance <= radius) {
        fn({i, slots_[i].generation}, s);
        break;  // each shape once
      }
    }
  }
}

std::unique_ptr<ShapeStore> MakeGeometryService() {
  const char* choice = std::getenv("CHOREO_GEOMETRY");
  if (choice && std::strcmp(choice, "brute") == 0) return std::make_unique<BruteForceGeometry>();
#ifdef CHOREO_HAVE_EMBREE
  return std::make_unique<EmbreeGeometry>();
#else
  return std::make_unique<BruteForceGeometry>();
#endif
}

}  // namespace choreo::core
