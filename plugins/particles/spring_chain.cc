// Damped spring chain (see spring_chain.h).
#include "spring_chain.h"

#include <cmath>
#include <string>

#include <glm/geometric.hpp>

namespace choreo::particles {

namespace {

glm::dvec3 At(std::span<const double> x, int i) { return {x[3 * i], x[3 * i + 1], x[3 * i + 2]}; }

}  // namespace

sdk::FieldList<SpringChainSettings> SpringChainSettings::Fields() {
  using S = SpringChainSettings;
  return sdk::Fields<S>(
      sdk::Field("masses", &S::masses, {2, 10000000}, "Number of point masses."),
      sdk::Field("mass", &S::mass, "kg", {1e-9, 1e9}, "Mass of each point."),
      sdk::Field("spacing", &S::spacing, "m", {1e-9, 1e6},
                 "Initial distance and rest length between neighbours."),
      sdk::Field("stiffness", &S::stiffness, "N/m", {1e-9, 1e12},
                 "Spring constant of every spring.", CHOREO_PARAM_LIVE),
      sdk::Field("damping", &S::damping, "N*s/m", {0.0, 1e9}, "Damping along every spring.",
                 CHOREO_PARAM_LIVE),
      sdk::Field("start", &S::start, "m", sdk::kAnyReal, "Position of the first mass."),
      sdk::Field("direction", &S::direction, "1", sdk::kAnyReal,
                 "Direction in which the chain is laid out (normalised; must be non-zero)."),
      sdk::Field("pinned", &S::pinned, "1", {0, 1e7}, "Indices of masses held fixed in space."),
      sdk::Field("ground_contact", &S::ground_contact,
                 "Collide the masses with the planes of the geometry service (the ground)."));
}

SpringChain::SpringChain(const SpringChainSettings& settings, sdk::Host* host)
    : s_(settings), host_(host) {
  // indices must name masses: a rule across two fields, so the schema cannot say it
  for (double x : s_.pinned) {
    if (x != std::floor(x) || x < 0 || x >= s_.masses) {
      throw sdk::Error("parameter 'pinned' = " + sdk::FormatValue(s_.pinned) + ": entry " +
                       sdk::FormatValue(x) + " is not a mass index in [0, " +
                       std::to_string(s_.masses - 1) + "]");
    }
  }
  const double len = glm::length(s_.direction);
  if (!(len > 0.0)) {
    throw sdk::Error("parameter 'direction' = " + sdk::FormatValue(s_.direction) +
                     " must be a non-zero vector");
  }
  s_.direction /= len;
  is_pinned_.assign(s_.masses, 0);
  for (double x : s_.pinned) is_pinned_[static_cast<int>(x)] = 1;
}

sdk::StateLayout SpringChain::Layout() const { return {3 * s_.masses, 3 * s_.masses, 0}; }

void SpringChain::InitState(sdk::StateView state) const {
  for (int i = 0; i < s_.masses; ++i) {
    glm::dvec3 p = s_.start + s_.direction * (s_.spacing * i);
    for (int c = 0; c < 3; ++c) {
      state.q[3 * i + c] = p[c];
      state.v[3 * i + c] = 0.0;
    }
  }
}

std::vector<sdk::CommandSlot> SpringChain::CommandSlots() const {
  return {{"external_force", 3 * s_.masses, true, 0.0,
           "Force on each mass (N, x y z per mass), summed over writers each step."}};
}

void SpringChain::Accelerations(const sdk::StepContext& ctx, sdk::ConstStateView state,
                                std::span<const double> commands, std::span<double> out_a) {
  const int n = s_.masses;
  const double inv_m = 1.0 / s_.mass;
  // gravity and external forces
  for (int i = 0; i < n; ++i) {
    for (int c = 0; c < 3; ++c) out_a[3 * i + c] = ctx.gravity[c] + commands[3 * i + c] * inv_m;
  }
  // damped spring forces along each edge
  for (int i = 0; i + 1 < n; ++i) {
    const glm::dvec3 d = At(state.q, i + 1) - At(state.q, i);
    const double len = glm::length(d);
    if (len == 0.0) continue;
    const glm::dvec3 u = d / len;
    const double rate = glm::dot(u, At(state.v, i + 1) - At(state.v, i));
    const glm::dvec3 f = (s_.stiffness * (len - s_.spacing) + s_.damping * rate) * u;
    for (int c = 0; c < 3; ++c) {
      out_a[3 * i + c] += f[c] * inv_m;
      out_a[3 * (i + 1) + c] -= f[c] * inv_m;
    }
  }
  for (int i : s_.pinned) {
    for (int c = 0; c < 3; ++c) out_a[3 * i + c] = 0.0;
  }
}

bool SpringChain::Jacobian(const sdk::StepContext& ctx, sdk::ConstStateView state,
                           std::span<const double> commands, sdk::SparseTriplets& dadq,
                           sdk::SparseTriplets& dadv) {
  const int n = s_.masses;
  dadq.Clear(3 * n, 3 * n);
  dadv.Clear(3 * n, 3 * n);
  const double inv_m = 1.0 / s_.mass;
  for (int i = 0; i + 1 < n; ++i) {
    const glm::dvec3 d = At(state.q, i + 1) - At(state.q, i);
    const double len = glm::length(d);
    if (len == 0.0) continue;
    const glm::dvec3 u = d / len;
    const glm::dvec3 dv = At(state.v, i + 1) - At(state.v, i);
    const double rate = glm::dot(u, dv);
    // ∂f/∂d for f = (k(|d|−L) + c·(u·Δv))·u, and ∂f/∂Δv = c·u uᵀ
    double kq[3][3], kv[3][3];
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) {
        const double uu = u[a] * u[b];
        const double proj = (a == b ? 1.0 : 0.0) - uu;
        double pdv = 0.0;  // (Δvᵀ P)_b
        for (int c = 0; c < 3; ++c) pdv += dv[c] * ((c == b ? 1.0 : 0.0) - u[c] * u[b]);
        kq[a][b] = s_.stiffness * (uu + (1.0 - s_.spacing / len) * proj) +
                   s_.damping / len * (rate * proj + u[a] * pdv);
        kv[a][b] = s_.damping * uu;
      }
    }
    // f acts on i with +, on i+1 with −; d = x_{i+1} − x_i
    const int nodes[2] = {i, i + 1};
    const double sign_node[2] = {1.0, -1.0};
    const double sign_wrt[2] = {-1.0, 1.0};
    for (int p = 0; p < 2; ++p) {
      if (is_pinned_[nodes[p]]) continue;
      for (int w = 0; w < 2; ++w) {
        const double s = sign_node[p] * sign_wrt[w] * inv_m;
        for (int a = 0; a < 3; ++a) {
          for (int b = 0; b < 3; ++b) {
            dadq.Add(3 * nodes[p] + a, 3 * nodes[w] + b, s * kq[a][b]);
            dadv.Add(3 * nodes[p] + a, 3 * nodes[w] + b, s * kv[a][b]);
          }
        }
      }
    }
  }
  (void)ctx, (void)commands;
  return true;
}

void SpringChain::RefreshPlanes() {
  if (!host_) return;
  const sdk::GeometryService& geo = host_->Geometry();
  if (geo.Version() == planes_version_) return;
  planes_.clear();
  geo.ForEach([&](sdk::ShapeId, const sdk::Shape& shape) {
    if (shape.type == sdk::ShapeType::kPlane) {
      planes_.push_back({shape.position, shape.axis, shape.friction, shape.restitution});
    }
  });
  planes_version_ = geo.Version();
}

void SpringChain::Project(const sdk::StepContext& ctx, sdk::ConstStateView before,
                          sdk::StateView after) {
  (void)ctx, (void)before;
  if (!s_.ground_contact) return;
  RefreshPlanes();
  for (const Plane& plane : planes_) {
    for (int i = 0; i < s_.masses; ++i) {
      double* x = &after.q[3 * i];
      double* v = &after.v[3 * i];
      const glm::dvec3 p(x[0], x[1], x[2]);
      const double depth = glm::dot(p - plane.point, plane.normal);
      if (depth >= 0.0) continue;
      // push out of the plane, remove (or reflect) the approaching normal velocity
      glm::dvec3 vel(v[0], v[1], v[2]);
      const double vn = glm::dot(vel, plane.normal);
      glm::dvec3 vt = vel - vn * plane.normal;
      double dvn = 0.0;
      if (vn < 0.0) dvn = -(1.0 + plane.restitution) * vn;
      // Coulomb friction: the tangential impulse is at most μ times the normal impulse
      const double vt_len = glm::length(vt);
      if (vt_len > 0.0) {
        const double reduce = std::min(vt_len, plane.friction * dvn);
        vt *= (vt_len - reduce) / vt_len;
      }
      vel = vt + (vn + dvn) * plane.normal;
      const glm::dvec3 q = p - depth * plane.normal;
      for (int c = 0; c < 3; ++c) {
        x[c] = q[c];
        v[c] = vel[c];
      }
    }
  }
}

void SpringChain::Positions(sdk::ConstStateView state, std::vector<glm::dvec3>& out) const {
  out.resize(s_.masses);
  for (int i = 0; i < s_.masses; ++i) out[i] = At(state.q, i);
}

glm::dvec3 SpringChain::CenterOfMass(sdk::ConstStateView state) const {
  glm::dvec3 sum(0.0);
  for (int i = 0; i < s_.masses; ++i) sum += At(state.q, i);
  return sum / static_cast<double>(s_.masses);
}

double SpringChain::Energy(sdk::ConstStateView state, const glm::dvec3& gravity) const {
  double e = 0.0;
  for (int i = 0; i < s_.masses; ++i) {
    const glm::dvec3 v = At(state.v, i);
    e += 0.5 * s_.mass * glm::dot(v, v) - s_.mass * glm::dot(gravity, At(state.q, i));
  }
  for (int i = 0; i + 1 < s_.masses; ++i) {
    const double stretch = glm::length(At(state.q, i + 1) - At(state.q, i)) - s_.spacing;
    e += 0.5 * s_.stiffness * stretch * stretch;
  }
  return e;
}

void SpringChain::DescribeInterface(sdk::Interface& out) {
  out.probes.push_back({"energy", "Kinetic + spring + gravitational energy (J).",
                        [this](sdk::ConstStateView s, sdk::ProbeValue& v) {
                          v.data = {Energy(s, host_ ? host_->Gravity() : glm::dvec3(0.0))};
                          v.shape = {};
                        },
                        true});
}

sdk::Status SpringChain::SetLiveParam(std::string_view name, const sdk::Value& value) {
  return sdk::SetLiveField(s_, name, value);
}

void SpringChain::Draw(sdk::ConstStateView state, sdk::DrawList& out) const {
  const double r = 0.25 * s_.spacing;
  for (int i = 0; i < s_.masses; ++i) {
    out.Sphere(At(state.q, i), r, is_pinned_[i] ? sdk::Color(0.85, 0.2, 0.2, 1) : sdk::Color(0.2, 0.45, 0.85, 1));
  }
  for (int i = 0; i + 1 < s_.masses; ++i) {
    out.Capsule(At(state.q, i), At(state.q, i + 1), 0.35 * r, sdk::Color(0.75, 0.75, 0.8, 1));
  }
}

}  // namespace choreo::particles
