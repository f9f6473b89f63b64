// Exact narrow-phase geometry for planes, spheres, capsules, capped cylinders, oriented boxes
// and triangles, in double precision.
#include "shape_queries.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

namespace choreo::core::shapes {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

bool Finite(const glm::dvec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// any unit vector perpendicular to u
glm::dvec3 Perpendicular(const glm::dvec3& u) {
  glm::dvec3 a = std::fabs(u.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  return glm::normalize(glm::cross(u, a));
}

// roots of a t² + b t + c = 0 in ascending order; false when none is real
bool Quadratic(double a, double b, double c, double& t0, double& t1) {
  if (a == 0.0) return false;
  const double disc = b * b - 4 * a * c;
  if (disc < 0.0) return false;
  // the stable form avoids cancellation when b² ≫ 4ac
  const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
  t0 = q / a;
  t1 = q != 0.0 ? c / q : t0;
  if (t0 > t1) std::swap(t0, t1);
  return true;
}

// keeps the smallest candidate in (0, t_max]
struct Best {
  double t_max;
  std::optional<Hit> hit;
  void Offer(double t, const glm::dvec3& n) {
    if (t > 0.0 && t <= t_max && (!hit || t < hit->t)) hit = Hit{t, n};
  }
};

void RaySphere(const glm::dvec3& c, double r, const glm::dvec3& o, const glm::dvec3& d,
               Best& best, int cap_side, const glm::dvec3& axis, double h, const glm::dvec3& centre) {
  double t0, t1;
  const glm::dvec3 oc = o - c;
  if (!Quadratic(glm::dot(d, d), 2 * glm::dot(oc, d), glm::dot(oc, oc) - r * r, t0, t1)) return;
  for (double t : {t0, t1}) {
    const glm::dvec3 x = o + t * d;
    // for capsule caps, only the hemisphere beyond the segment end belongs to the surface
    if (cap_side != 0 && cap_side * glm::dot(x - centre, axis) < h) continue;
    best.Offer(t, (x - c) / r);
  }
}

glm::dvec3 TriangleVertex(const sdk::Shape& s, int tri, int k) { return s.vertices[3 * tri + k]; }

// closest point on triangle abc to p (Ericson, Real-Time Collision Detection §5.1.5)
glm::dvec3 ClosestOnTriangle(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b,
                             const glm::dvec3& c) {
  const glm::dvec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const glm::dvec3 bp = p - b;
  const double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  const glm::dvec3 cp = p - c;
  const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

}  // namespace

sdk::Status Normalize(sdk::Shape& s) {
  auto bad = [](const std::string& what) { return sdk::Status::Error("invalid shape: " + what); };
  if (!Finite(s.position)) return bad("position is not finite");
  auto positive = [](double x) { return x > 0.0 && std::isfinite(x); };
  switch (s.type) {
    case sdk::ShapeType::kPlane:
    case sdk::ShapeType::kCapsule:
    case sdk::ShapeType::kCylinder: {
      const double n = glm::length(s.axis);
      if (!(n > 0.0) || !std::isfinite(n)) return bad("axis must be a non-zero finite vector");
      s.axis /= n;
      break;
    }
    default:
      break;
  }
  switch (s.type) {
    case sdk::ShapeType::kPlane:
      return sdk::Status::Ok();
    case sdk::ShapeType::kSphere:
      return positive(s.radius) ? sdk::Status::Ok() : bad("sphere radius must be positive");
    case sdk::ShapeType::kCapsule:
    case sdk::ShapeType::kCylinder:
      if (!positive(s.radius)) return bad("radius must be positive");
      if (!(s.half_height >= 0.0) || !std::isfinite(s.half_height)) {
        return bad("half_height must be finite and not negative");
      }
      if (s.type == sdk::ShapeType::kCylinder && s.half_height == 0.0) {
        return bad("a cylinder needs a positive half_height");
      }
      return sdk::Status::Ok();
    case sdk::ShapeType::kBox: {
      for (int k = 0; k < 3; ++k) {
        if (!positive(s.half_extents[k])) return bad("box half extents must be positive");
      }
      const double qn = glm::length(s.rotation);
      if (!(qn > 0.0) || !std::isfinite(qn)) return bad("box rotation is not a valid quaternion");
      s.rotation = s.rotation / qn;
      return sdk::Status::Ok();
    }
    case sdk::ShapeType::kMesh:
      if (s.vertices.empty() || s.vertices.size() % 3 != 0) {
        return bad("a mesh needs 3 vertices per triangle, got " + std::to_string(s.vertices.size()));
      }
      for (const glm::dvec3& v : s.vertices) {
        if (!Finite(v)) return bad("mesh vertex is not finite");
      }
      return sdk::Status::Ok();
  }
  return bad("unknown shape type");
}

int PrimitiveCount(const sdk::Shape& s) {
  return s.type == sdk::ShapeType::kMesh ? static_cast<int>(s.vertices.size() / 3) : 1;
}

bool Bounds(const sdk::Shape& s, int prim, glm::dvec3& lo, glm::dvec3& hi) {
  switch (s.type) {
    case sdk::ShapeType::kPlane:
      return false;
    case sdk::ShapeType::kSphere:
      lo = s.position - glm::dvec3(s.radius);
      hi = s.position + glm::dvec3(s.radius);
      return true;
    case sdk::ShapeType::kCapsule: {
      const glm::dvec3 a = s.position - s.half_height * s.axis, b = s.position + s.half_height * s.axis;
      lo = glm::min(a, b) - glm::dvec3(s.radius);
      hi = glm::max(a, b) + glm::dvec3(s.radius);
      return true;
    }
    case sdk::ShapeType::kCylinder: {
      glm::dvec3 e;
      for (int k = 0; k < 3; ++k) {
        const double u = s.axis[k];
        e[k] = s.half_height * std::fabs(u) + s.radius * std::sqrt(std::max(0.0, 1.0 - u * u));
      }
      lo = s.position - e;
      hi = s.position + e;
      return true;
    }
    case sdk::ShapeType::kBox: {
      const glm::dmat3 r = glm::mat3_cast(s.rotation);
      glm::dvec3 e(0.0);
      for (int k = 0; k < 3; ++k) {
        for (int j = 0; j < 3; ++j) e[k] += std::fabs(r[j][k]) * s.half_extents[j];
      }
      lo = s.position - e;
      hi = s.position + e;
      return true;
    }
    case sdk::ShapeType::kMesh: {
      const glm::dvec3 a = TriangleVertex(s, prim, 0), b = TriangleVertex(s, prim, 1),
                       c = TriangleVertex(s, prim, 2);
      lo = glm::min(a, glm::min(b, c));
      hi = glm::max(a, glm::max(b, c));
      return true;
    }
  }
  return false;
}

std::optional<Hit> Ray(const sdk::Shape& s, int prim, const glm::dvec3& o, const glm::dvec3& d,
                       double t_max) {
  Best best{t_max, std::nullopt};
  switch (s.type) {
    case sdk::ShapeType::kPlane: {
      const double denom = glm::dot(d, s.axis);
      if (denom != 0.0) best.Offer(glm::dot(s.position - o, s.axis) / denom, s.axis);
      break;
    }
    case sdk::ShapeType::kSphere:
      RaySphere(s.position, s.radius, o, d, best, 0, s.axis, 0, s.position);
      break;
    case sdk::ShapeType::kCapsule:
    case sdk::ShapeType::kCylinder: {
      const glm::dvec3& u = s.axis;
      const glm::dvec3 oc = o - s.position;
      const glm::dvec3 dp = d - glm::dot(d, u) * u, op = oc - glm::dot(oc, u) * u;
      double t0, t1;
      // the side: an infinite cylinder, kept where the axial coordinate is within the core
      if (Quadratic(glm::dot(dp, dp), 2 * glm::dot(dp, op), glm::dot(op, op) - s.radius * s.radius, t0, t1)) {
        for (double t : {t0, t1}) {
          const glm::dvec3 x = oc + t * d;
          const double axial = glm::dot(x, u);
          if (std::fabs(axial) <= s.half_height) best.Offer(t, (x - axial * u) / s.radius);
        }
      }
      if (s.type == sdk::ShapeType::kCapsule) {
        RaySphere(s.position + s.half_height * u, s.radius, o, d, best, +1, u, s.half_height, s.position);
        RaySphere(s.position - s.half_height * u, s.radius, o, d, best, -1, u, s.half_height, s.position);
      } else {
        // flat caps: discs at ±half_height
        const double du = glm::dot(d, u);
        if (du != 0.0) {
          for (double side : {1.0, -1.0}) {
            const double t = (side * s.half_height - glm::dot(oc, u)) / du;
            const glm::dvec3 x = oc + t * d;
            const glm::dvec3 radial = x - glm::dot(x, u) * u;
            if (glm::dot(radial, radial) <= s.radius * s.radius) best.Offer(t, side * u);
          }
        }
      }
      break;
    }
    case sdk::ShapeType::kBox: {
      const glm::dquat inv = glm::conjugate(s.rotation);
      const glm::dvec3 lo = inv * (o - s.position), ld = inv * d;
      double t_enter = -kInf, t_exit = kInf;
      int enter_axis = -1, exit_axis = -1;
      double enter_sign = 0, exit_sign = 0;
      for (int k = 0; k < 3; ++k) {
        const double e = s.half_extents[k];
        if (ld[k] == 0.0) {
          if (std::fabs(lo[k]) > e) return std::nullopt;
          continue;
        }
        double ta = (-e - lo[k]) / ld[k], tb = (e - lo[k]) / ld[k];
        double sa = -1, sb = 1;
        if (ta > tb) {
          std::swap(ta, tb);
          std::swap(sa, sb);
        }
        if (ta > t_enter) {
          t_enter = ta;
          enter_axis = k;
          enter_sign = sa;
        }
        if (tb < t_exit) {
          t_exit = tb;
          exit_axis = k;
          exit_sign = sb;
        }
      }
      if (t_enter > t_exit) return std::nullopt;
      auto face_normal = [&](int axis, double sign) {
        glm::dvec3 n(0.0);
        n[axis] = sign;
        return s.rotation * n;
      };
      if (enter_axis >= 0 && t_enter > 0.0) {
        best.Offer(t_enter, face_normal(enter_axis, enter_sign));
      } else if (exit_axis >= 0) {
        best.Offer(t_exit, face_normal(exit_axis, exit_sign));
      }
      break;
    }
    case sdk::ShapeType::kMesh: {
      // Möller–Trumbore, both faces
      const glm::dvec3 a = TriangleVertex(s, prim, 0), b = TriangleVertex(s, prim, 1),
                       c = TriangleVertex(s, prim, 2);
      const glm::dvec3 e1 = b - a, e2 = c - a, pv = glm::cross(d, e2);
      const double det = glm::dot(e1, pv);
      if (det == 0.0) break;
      const double inv = 1.0 / det;
      const glm::dvec3 tv = o - a;
      const double u = glm::dot(tv, pv) * inv;
      if (u < 0.0 || u > 1.0) break;
      const glm::dvec3 qv = glm::cross(tv, e1);
      const double v = glm::dot(d, qv) * inv;
      if (v < 0.0 || u + v > 1.0) break;
      glm::dvec3 n = glm::normalize(glm::cross(e1, e2));
      if (glm::dot(n, d) > 0.0) n = -n;  // the face seen by the ray
      best.Offer(glm::dot(e2, qv) * inv, n);
      break;
    }
  }
  return best.hit;
}

sdk::ClosestPoint Closest(const sdk::Shape& s, int prim, const glm::dvec3& p) {
  sdk::ClosestPoint c;
  switch (s.type) {
    case sdk::ShapeType::kPlane: {
      const double d = glm::dot(p - s.position, s.axis);
      c.distance = d;
      c.normal = s.axis;
      c.point = p - d * s.axis;
      break;
    }
    case sdk::ShapeType::kSphere:
    case sdk::ShapeType::kCapsule: {
      glm::dvec3 core = s.position;
      if (s.type == sdk::ShapeType::kCapsule) {
        const double axial = std::clamp(glm::dot(p - s.position, s.axis), -s.half_height, s.half_height);
        core = s.position + axial * s.axis;
      }
      const glm::dvec3 r = p - core;
      const double len = glm::length(r);
      c.normal = len > 0.0 ? r / len : (s.type == sdk::ShapeType::kCapsule ? Perpendicular(s.axis)
                                                                            : glm::dvec3(0, 0, 1));
      c.distance = len - s.radius;
      c.point = core + s.radius * c.normal;
      break;
    }
    case sdk::ShapeType::kCylinder: {
      const glm::dvec3& u = s.axis;
      const glm::dvec3 rel = p - s.position;
      const double axial = glm::dot(rel, u);
      const glm::dvec3 w = rel - axial * u;
      const double rho = glm::length(w);
      const glm::dvec3 e = rho > 0.0 ? w / rho : Perpendicular(u);
      const double dr = rho - s.radius, da = std::fabs(axial) - s.half_height;
      const double side = axial >= 0.0 ? 1.0 : -1.0;
      if (dr > 0.0 && da > 0.0) {
        c.point = s.position + side * s.half_height * u + s.radius * e;
        c.distance = std::hypot(dr, da);
        c.normal = (p - c.point) / c.distance;
      } else if (dr > 0.0 || (dr <= 0.0 && da <= 0.0 && dr >= da)) {
        // outside the side, or inside and nearer the side than a cap
        c.point = s.position + axial * u + s.radius * e;
        c.distance = dr;
        c.normal = e;
      } else {
        c.point = s.position + side * s.half_height * u + w;
        c.distance = da;
        c.normal = side * u;
      }
      break;
    }
    case sdk::ShapeType::kBox: {
      const glm::dquat inv = glm::conjugate(s.rotation);
      const glm::dvec3 l = inv * (p - s.position);
      const glm::dvec3 q = glm::clamp(l, -s.half_extents, s.half_extents);
      const glm::dvec3 out = l - q;
      const double len = glm::length(out);
      if (len > 0.0) {
        c.distance = len;
        c.point = s.position + s.rotation * q;
        c.normal = s.rotation * (out / len);
      } else {
        // inside: the nearest face
        int axis = 0;
        double best = -kInf;
        for (int k = 0; k < 3; ++k) {
          const double d = std::fabs(l[k]) - s.half_extents[k];
          if (d > best) {
            best = d;
            axis = k;
          }
        }
        glm::dvec3 face = l, n(0.0);
        const double sign = l[axis] >= 0.0 ? 1.0 : -1.0;
        face[axis] = sign * s.half_extents[axis];
        n[axis] = sign;
        c.distance = best;
        c.point = s.position + s.rotation * face;
        c.normal = s.rotation * n;
      }
      break;
    }
    case sdk::ShapeType::kMesh: {
      const glm::dvec3 a = TriangleVertex(s, prim, 0), b = TriangleVertex(s, prim, 1),
                       cc = TriangleVertex(s, prim, 2);
      c.point = ClosestOnTriangle(p, a, b, cc);
      const glm::dvec3 r = p - c.point;
      c.distance = glm::length(r);
      c.normal = c.distance > 0.0 ? r / c.distance : glm::normalize(glm::cross(b - a, cc - a));
      c.triangle = prim;
      break;
    }
  }
  return c;
}

}  // namespace choreo::core::shapes
