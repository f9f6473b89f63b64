// The draw list: what every simulator and environment describes itself as each frame.
// Renderers know only these primitives, never plugin types (DESIGN.md §3 "Draw list").
#pragma once

#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace choreo::sdk {

/// Linear RGBA colour, components in [0, 1].
using Color = glm::dvec4;

/// Kinds of primitive.
enum class PrimitiveType : int {
  kSphere,    ///< centre `a`, radius `radius`
  kCapsule,   ///< segment `a`–`b`, radius `radius`
  kBox,       ///< centre `a`, half extents `size`, orientation `rotation`
  kCylinder,  ///< axis segment `a`–`b`, radius `radius`
  kLine,      ///< segment `a`–`b`, width `radius` (pixels for viewers, metres for tracers)
  kPlane,     ///< point `a`, normal `b` (unit), drawn as a large square of side `size.x`
  kMesh,      ///< triangles `vertices` (3 per triangle) in world coordinates
  kLabel,     ///< text `text` anchored at `a`
};

/// One primitive, in world coordinates (metres).
struct Primitive {
  PrimitiveType type = PrimitiveType::kSphere;
  glm::dvec3 a{0.0};
  glm::dvec3 b{0.0};
  glm::dvec3 size{0.0};
  glm::dquat rotation{1.0, 0.0, 0.0, 0.0};
  double radius = 0.0;
  Color color{0.8, 0.8, 0.8, 1.0};
  std::vector<glm::dvec3> vertices;
  std::string text;
};

/// The frame's primitives. Appending is cheap; renderers read `primitives` in order.
class DrawList {
 public:
  void Sphere(const glm::dvec3& c, double r, const Color& col) {
    Primitive& p = Push(PrimitiveType::kSphere, col);
    p.a = c;
    p.radius = r;
  }
  void Capsule(const glm::dvec3& a, const glm::dvec3& b, double r, const Color& col) {
    Primitive& p = Push(PrimitiveType::kCapsule, col);
    p.a = a;
    p.b = b;
    p.radius = r;
  }
  void Box(const glm::dvec3& c, const glm::dvec3& half, const glm::dquat& rot, const Color& col) {
    Primitive& p = Push(PrimitiveType::kBox, col);
    p.a = c;
    p.size = half;
    p.rotation = rot;
  }
  void Cylinder(const glm::dvec3& a, const glm::dvec3& b, double r, const Color& col) {
    Primitive& p = Push(PrimitiveType::kCylinder, col);
    p.a = a;
    p.b = b;
    p.radius = r;
  }
  void Line(const glm::dvec3& a, const glm::dvec3& b, double width, const Color& col) {
    Primitive& p = Push(PrimitiveType::kLine, col);
    p.a = a;
    p.b = b;
    p.radius = width;
  }
  void Plane(const glm::dvec3& point, const glm::dvec3& normal, double extent, const Color& col) {
    Primitive& p = Push(PrimitiveType::kPlane, col);
    p.a = point;
    p.b = normal;
    p.size = glm::dvec3(extent);
  }
  void Mesh(std::vector<glm::dvec3> triangles, const Color& col) {
    Push(PrimitiveType::kMesh, col).vertices = std::move(triangles);
  }
  void Label(const glm::dvec3& at, std::string text, const Color& col) {
    Primitive& p = Push(PrimitiveType::kLabel, col);
    p.a = at;
    p.text = std::move(text);
  }
  void Add(Primitive p) { primitives.push_back(std::move(p)); }
  void Clear() { primitives.clear(); }

  std::vector<Primitive> primitives;

 private:
  Primitive& Push(PrimitiveType type, const Color& col) {
    Primitive& p = primitives.emplace_back();
    p.type = type;
    p.color = col;
    return p;
  }
};

}  // namespace choreo::sdk
