// Brute-force exact geometry queries for planes and spheres.
#include "geometry_service.h"

#include <cmath>
#include <string>

#include <glm/geometric.hpp>

namespace choreo::core {

namespace {

// signed distance and closest surface point of one shape
sdk::ClosestPoint ClosestOn(const sdk::Shape& s, const glm::dvec3& p) {
  sdk::ClosestPoint c;
  if (s.type == sdk::ShapeType::kPlane) {
    double d = glm::dot(p - s.position, s.axis);
    c.distance = d;
    c.normal = s.axis;
    c.point = p - d * s.axis;
  } else {  // sphere
    glm::dvec3 r = p - s.position;
    double len = glm::length(r);
    c.normal = len > 0.0 ? r / len : glm::dvec3(0.0, 0.0, 1.0);
    c.distance = len - s.radius;
    c.point = s.position + s.radius * c.normal;
  }
  return c;
}

// the first hit of origin + t·dir (dir unit) with t in (0, max]
std::optional<sdk::RayHit> RayOn(const sdk::Shape& s, const glm::dvec3& o, const glm::dvec3& d,
                                 double max_t) {
  sdk::RayHit hit;
  if (s.type == sdk::ShapeType::kPlane) {
    double denom = glm::dot(d, s.axis);
    if (denom == 0.0) return std::nullopt;
    double t = glm::dot(s.position - o, s.axis) / denom;
    if (!(t > 0.0 && t <= max_t)) return std::nullopt;
    hit.distance = t;
    hit.normal = denom < 0.0 ? s.axis : -s.axis;
  } else {
    glm::dvec3 oc = o - s.position;
    double b = glm::dot(oc, d);
    double c = glm::dot(oc, oc) - s.radius * s.radius;
    double disc = b * b - c;
    if (disc < 0.0) return std::nullopt;
    double sq = std::sqrt(disc);
    double t = -b - sq;
    if (!(t > 0.0)) t = -b + sq;  // origin inside the sphere
    if (!(t > 0.0 && t <= max_t)) return std::nullopt;
    hit.distance = t;
    hit.normal = glm::normalize(o + t * d - s.position);
  }
  hit.point = o + hit.distance * d;
  return hit;
}

}  // namespace

sdk::Status GeometryServiceImpl::Check(const sdk::Shape& shape) {
  switch (shape.type) {
    case sdk::ShapeType::kPlane: {
      double n = glm::length(shape.axis);
      if (!(std::fabs(n - 1.0) < 1e-9)) {
        return sdk::Status::Error("plane normal must be a unit vector, its length is " +
                                  std::to_string(n));
      }
      return sdk::Status::Ok();
    }
    case sdk::ShapeType::kSphere:
      if (!(shape.radius > 0.0) || !std::isfinite(shape.radius)) {
        return sdk::Status::Error("sphere radius must be positive and finite, got " +
                                  std::to_string(shape.radius));
      }
      return sdk::Status::Ok();
    default:
      return sdk::Status::Error(
          "the kernel's geometry service answers queries for planes and spheres only so far; "
          "capsules, cylinders and boxes arrive with the Embree-backed service");
  }
}

sdk::Result<sdk::ShapeId> GeometryServiceImpl::AddOwned(const sdk::Shape& shape, uint32_t owner) {
  sdk::Status ok = Check(shape);
  if (!ok.ok()) return ok;
  uint32_t index = 0;
  while (index < slots_.size() && slots_[index].used) ++index;
  if (index == slots_.size()) slots_.emplace_back();
  Slot& slot = slots_[index];
  slot.shape = shape;
  slot.shape.owner = owner;
  slot.used = true;
  ++version_;
  return sdk::ShapeId{index, slot.generation};
}

sdk::Status GeometryServiceImpl::Move(sdk::ShapeId id, const sdk::Shape& shape) {
  if (!Get(id)) return sdk::Status::Error("stale or unknown shape id " + std::to_string(id.index));
  sdk::Status ok = Check(shape);
  if (!ok.ok()) return ok;
  uint32_t owner = slots_[id.index].shape.owner;
  slots_[id.index].shape = shape;
  slots_[id.index].shape.owner = owner;
  ++version_;
  return sdk::Status::Ok();
}

sdk::Status GeometryServiceImpl::Remove(sdk::ShapeId id) {
  if (!Get(id)) return sdk::Status::Error("stale or unknown shape id " + std::to_string(id.index));
  slots_[id.index].used = false;
  ++slots_[id.index].generation;
  ++version_;
  return sdk::Status::Ok();
}

const sdk::Shape* GeometryServiceImpl::Get(sdk::ShapeId id) const {
  if (id.index >= slots_.size()) return nullptr;
  const Slot& s = slots_[id.index];
  return s.used && s.generation == id.generation ? &s.shape : nullptr;
}

void GeometryServiceImpl::ForEach(
    const std::function<void(sdk::ShapeId, const sdk::Shape&)>& fn) const {
  for (uint32_t i = 0; i < slots_.size(); ++i) {
    if (slots_[i].used) fn({i, slots_[i].generation}, slots_[i].shape);
  }
}

std::optional<sdk::RayHit> GeometryServiceImpl::RayCast(const glm::dvec3& origin,
                                                        const glm::dvec3& direction,
                                                        double max_distance) const {
  double len = glm::length(direction);
  if (!(len > 0.0)) return std::nullopt;
  glm::dvec3 d = direction / len;
  std::optional<sdk::RayHit> best;
  for (uint32_t i = 0; i < slots_.size(); ++i) {
    if (!slots_[i].used) continue;
    auto hit = RayOn(slots_[i].shape, origin, d, best ? best->distance : max_distance);
    if (hit) {
      hit->shape = {i, slots_[i].generation};
      best = hit;
    }
  }
  return best;
}

std::optional<sdk::ClosestPoint> GeometryServiceImpl::Closest(const glm::dvec3& point,
                                                              double radius) const {
  std::optional<sdk::ClosestPoint> best;
  for (uint32_t i = 0; i < slots_.size(); ++i) {
    if (!slots_[i].used) continue;
    sdk::ClosestPoint c = ClosestOn(slots_[i].shape, point);
    if (std::fabs(c.distance) <= radius && (!best || std::fabs(c.distance) < std::fabs(best->distance))) {
      c.shape = {i, slots_[i].generation};
      best = c;
    }
  }
  return best;
}

void GeometryServiceImpl::OverlapSphere(
    const glm::dvec3& centre, double radius,
    const std::function<void(sdk::ShapeId, const sdk::Shape&)>& fn) const {
  for (uint32_t i = 0; i < slots_.size(); ++i) {
    if (!slots_[i].used) continue;
    if (ClosestOn(slots_[i].shape, centre).distance <= radius) fn({i, slots_[i].generation}, slots_[i].shape);
  }
}

}  // namespace choreo::core
