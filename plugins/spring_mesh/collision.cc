// Snake–obstacle contact geometry (see collision.h).
#include "collision.h"

#include <algorithm>
#include <cmath>

namespace choreo::spring_mesh {

namespace {

double Cross2(const glm::dvec3& a, const glm::dvec3& b) { return a.x * b.y - a.y * b.x; }

glm::dvec3 Lerp(const glm::dvec3& a, const glm::dvec3& b, double t) { return a + t * (b - a); }

}  // namespace

std::optional<std::array<double, 2>> LineCircleRoots(const glm::dvec3& p1, const glm::dvec3& p2,
                                                     const Circle& c) {
  const double wx = p2.x - p1.x, wy = p2.y - p1.y;
  const double cx = p1.x - c.centre.x, cy = p1.y - c.centre.y;
  const double a = wx * wx + wy * wy;
  if (!(a > 0.0)) return std::nullopt;
  const double half_b = wx * cx + wy * cy;
  const double cc = cx * cx + cy * cy - c.radius * c.radius;
  const double disc = half_b * half_b - a * cc;
  if (disc < 0.0) return std::nullopt;
  // the numerically stable pair of roots (no cancellation between −b and √disc)
  const double root = std::sqrt(disc);
  const double qq = half_b >= 0.0 ? -(half_b + root) : -(half_b - root);
  double u1, u2;
  if (qq == 0.0) {
    u1 = u2 = 0.0;
  } else {
    u1 = qq / a;
    u2 = cc / qq;
  }
  if (u1 > u2) std::swap(u1, u2);
  return std::array<double, 2>{u1, u2};
}

bool EdgeHitsCircle(const glm::dvec3& p1, const glm::dvec3& p2, const Circle& c) {
  auto roots = LineCircleRoots(p1, p2, c);
  if (!roots) return false;
  return (*roots)[0] <= 1.0 && (*roots)[1] >= 0.0;
}

bool PointInQuad(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b,
                 const glm::dvec3& c, const glm::dvec3& d) {
  const glm::dvec3 v[4] = {a, b, c, d};
  int positive = 0, negative = 0;
  for (int i = 0; i < 4; ++i) {
    const double s = Cross2(v[(i + 1) % 4] - v[i], p - v[i]);
    if (s > 0.0) ++positive;
    if (s < 0.0) ++negative;
  }
  return positive == 0 || negative == 0;
}

ContactTime BisectContact(const glm::dvec3& a0, const glm::dvec3& a1, const glm::dvec3& b0,
                          const glm::dvec3& b1, const Circle& c, double tolerance) {
  // lo never intersects (unless the pair already touched at the start), hi always does
  double lo = 0.0, hi = 1.0;
  if (EdgeHitsCircle(a0, b0, c)) {
    hi = 0.0;
  } else {
    while (hi - lo > tolerance) {
      const double mid = 0.5 * (lo + hi);
      if (EdgeHitsCircle(Lerp(a0, a1, mid), Lerp(b0, b1, mid), c)) {
        hi = mid;
      } else {
        lo = mid;
      }
    }
  }
  // the contact point: the edge point closest to the centre at the contact time
  const glm::dvec3 p = Lerp(a0, a1, hi), q = Lerp(b0, b1, hi);
  const double wx = q.x - p.x, wy = q.y - p.y;
  const double ww = wx * wx + wy * wy;
  double u = 0.0;
  if (ww > 0.0) u = -((p.x - c.centre.x) * wx + (p.y - c.centre.y) * wy) / ww;
  return {hi, std::clamp(u, 0.0, 1.0)};
}

glm::dvec3 Reflect(const glm::dvec3& v, const glm::dvec3& n, double restitution) {
  const double vn = v.x * n.x + v.y * n.y + v.z * n.z;
  if (!(vn < 0.0)) return v;
  return v - (1.0 + restitution) * vn * n;
}

}  // namespace choreo::spring_mesh
