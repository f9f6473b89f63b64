// Ground-plane geometry of snake–obstacle contact: the line–circle test of eq. 39, the enclosed
// obstacle test, bisected contact times and the elastic reflection of Stephas (1997) §4.3–4.4
// (digest seeds/000-snake-spring-mesh.md §6.2–6.3). Everything is 2-D in x, y; z is ignored.
#pragma once

#include <array>
#include <optional>

#include <glm/vec3.hpp>

namespace choreo::spring_mesh {

/// A vertical cylinder seen from above.
struct Circle {
  glm::dvec3 centre{0.0};  ///< z ignored
  double radius = 0.5;
};

/// Roots u1 ≤ u2 of |p1 + u(p2 − p1) − c|² = r² (eq. 39), or nothing when the line misses the
/// circle (discriminant < 0) or the edge is degenerate.
std::optional<std::array<double, 2>> LineCircleRoots(const glm::dvec3& p1, const glm::dvec3& p2,
                                                     const Circle& c);

/// Segment-aware intersection (digest §10 item 18): the root interval meets [0, 1].
bool EdgeHitsCircle(const glm::dvec3& p1, const glm::dvec3& p2, const Circle& c);

/// True when point p lies inside the convex quadrilateral a b c d (either winding).
bool PointInQuad(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b,
                 const glm::dvec3& c, const glm::dvec3& d);

/// Result of the contact-time bisection along straight paths within a step.
struct ContactTime {
  double tau = 0.0;  ///< fraction of the step at contact, in [0, 1]
  double u = 0.0;    ///< edge parameter of the contact point, in [0, 1]
};

/// Bisects the step (endpoints move linearly from a0, b0 to a1, b1) for the first fraction at
/// which edge a–b touches circle c; the edge must intersect c at the end of the step. Stops when
/// the interval is below `tolerance` (fraction of the step; digest §10 item 19).
ContactTime BisectContact(const glm::dvec3& a0, const glm::dvec3& a1, const glm::dvec3& b0,
                          const glm::dvec3& b1, const Circle& c, double tolerance = 1e-9);

/// Reflects a contact velocity about the outward unit normal n when it approaches:
/// v − (1 + c)(v·n) n (eq. 41, digest §10 item 17). A separating velocity is returned unchanged.
glm::dvec3 Reflect(const glm::dvec3& v, const glm::dvec3& n, double restitution);

/// One detected (edge, obstacle) pair of the chronological collision list.
struct ContactRecord {
  double tau = 0.0;
  double u = 0.0;
  int edge = 0;
  int obstacle = 0;
};

}  // namespace choreo::spring_mesh
