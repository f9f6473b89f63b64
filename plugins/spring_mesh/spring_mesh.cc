// Spring-mesh snake and worm (see spring_mesh.h): the topologies of digest §2.2–2.3, the spring
// law of §2.1, the inelastic floor of §2.4, directional friction of §4 and the chronological
// obstacle resolution of §6.3.
#include "spring_mesh.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include <glm/geometric.hpp>

namespace choreo::spring_mesh {

namespace {

glm::dvec3 At(std::span<const double> x, int i) { return {x[3 * i], x[3 * i + 1], x[3 * i + 2]}; }

void Put(std::span<double> x, int i, const glm::dvec3& p) {
  x[3 * i] = p.x;
  x[3 * i + 1] = p.y;
  x[3 * i + 2] = p.z;
}

// unit vector of the horizontal part, or zero when it has none
glm::dvec3 FlatUnit(const glm::dvec3& d) {
  const glm::dvec3 f(d.x, d.y, 0.0);
  const double len = std::sqrt(f.x * f.x + f.y * f.y);
  return len > 0.0 ? f / len : glm::dvec3(0.0);
}

std::string Num(double x) {
  std::ostringstream out;
  out.precision(4);
  out << x;
  return out.str();
}

}  // namespace

sdk::FieldList<SpringMeshSettings> SpringMeshSettings::Fields() {
  using S = SpringMeshSettings;
  return sdk::Fields<S>(
      sdk::Field("segments", &S::segments, {2, 256}, "Number of body segments N."),
      sdk::Field("mass", &S::mass, "1", {1e-6, 1e6}, "Mass m of every node (model units)."),
      sdk::Field("stiffness", &S::stiffness, "1", {1e-9, 1e6},
                 "Spring constant k_s of every spring (model force per length; must be > 0)."),
      sdk::Field("damping", &S::damping, "1", {0.0, 1e6},
                 "Damping constant k_d of every spring, on the rate of length change."),
      sdk::Field("drag", &S::drag, "1", {0.0, 1e3},
                 "Ventral viscous drag coefficient mu: force -mu*v on each ventral node.",
                 CHOREO_PARAM_LIVE),
      sdk::Field("drag_all_nodes", &S::drag_all_nodes,
                 "Apply the viscous drag to dorsal nodes as well."),
      sdk::Field("segment_length", &S::segment_length, "1", {1e-3, 1e3},
                 "Segment length g (model length)."),
      sdk::Field("width", &S::width, "1", {1e-3, 1e3}, "Body width h (model length)."),
      sdk::Field("height", &S::height, "1", {1e-3, 1e3},
                 "Dorsal apex height z_d (snake) or cube height H (worm), model length."),
      sdk::Field("origin", &S::origin, "1", sdk::kAnyReal, "Nose position of the rest pose."),
      sdk::Field("yaw", &S::yaw, "rad", {-10.0, 10.0},
                 "Initial heading about +z (0 = nose to +x)."),
      sdk::Field("floor", &S::floor, "Inelastic floor at z = 0 with interpolated contact time."),
      sdk::Field("directional_friction", &S::directional_friction,
                 "Remove the backward velocity of ventral floor-contact nodes (belly scales).",
                 CHOREO_PARAM_LIVE),
      sdk::Field("ratchet", &S::ratchet, "1", {0.0, 1.0},
                 "Fraction rho of the backward velocity removed per step (1 = thesis).",
                 CHOREO_PARAM_LIVE),
      sdk::Field("obstacles", &S::obstacles,
                 "Collide the ventral outline with vertical cylinders of the geometry service."),
      sdk::Field("restitution", &S::restitution, "1", {0.0, 1.0},
                 "Obstacle restitution c (1 = elastic, frictionless, as the thesis).",
                 CHOREO_PARAM_LIVE),
      sdk::Field("node_contact_rule", &S::node_contact_rule,
                 "A contact exactly on a node gives 2/3 of the impulse to it and to each of its "
                 "two neighbours around the body (thesis 4.4)."),
      sdk::Field("amplitude", &S::amplitude, "1", {-0.9, 0.9},
                 "Preset muscle amplitude c (fraction of L_nat) used by muscle_wave by default."),
      sdk::Field("wavelength", &S::wavelength, "1", {1.0, 1000.0},
                 "Preset muscle wavelength lambda in segments, used by muscle_wave by default."),
      sdk::Field("force_dt", &S::force_dt,
                 "Run even when the world dt exceeds twice the estimated stability limit."));
}

SpringMeshSettings SnakePreset() { return SpringMeshSettings{}; }

SpringMeshSettings WormPreset() {
  SpringMeshSettings s;
  s.topology = Topology::kCube;
  s.stiffness = 0.5;
  s.damping = 3.5;
  s.height = 1.0;
  s.amplitude = 0.40;
  return s;
}

glm::dvec3 Ratchet(const glm::dvec3& v, const glm::dvec3& s, double rho) {
  const double vs = glm::dot(v, s);
  return vs < 0.0 ? v - rho * vs * s : v;
}

SpringMesh::SpringMesh(const SpringMeshSettings& settings, sdk::Host& host)
    : s_(settings), host_(&host) {
  Build();
  CheckTimeStep(host.TimeStep());
  const std::string collapse = CollapseWarning(host.Gravity());
  if (!collapse.empty()) host.Log(sdk::LogLevel::kWarning, collapse);
}

// the bounds (segments >= 2, stiffness > 0) are the schema's: the kernel checked them
SpringMesh::SpringMesh(const SpringMeshSettings& settings, sdk::Host* host, double dt)
    : s_(settings), host_(host) {
  Build();
  if (dt > 0.0) CheckTimeStep(dt);
}

// ---- topology ----

void SpringMesh::Build() {
  const int n = s_.segments;
  const double g = s_.segment_length, h = s_.width, z = s_.height;
  std::vector<glm::dvec3> local;
  springs_.clear();
  muscles_.clear();
  outline_.clear();
  footprints_.clear();
  skin_.clear();
  around_.clear();
  auto add = [&](int a, int b) {
    springs_.push_back({a, b, glm::length(local[b] - local[a])});
    return static_cast<int>(springs_.size()) - 1;
  };
  if (s_.topology == Topology::kPyramid) {
    // nodes: J_0..J_N, then L_i, R_i, D_i per segment (digest §2.3)
    const auto J = [](int k) { return k; };
    const auto L = [n](int i) { return n + 1 + i; };
    const auto R = [n](int i) { return 2 * n + 1 + i; };
    const auto D = [n](int i) { return 3 * n + 1 + i; };
    local.resize(4 * n + 1);
    ventral_.assign(4 * n + 1, 1);
    for (int k = 0; k <= n; ++k) local[J(k)] = {-k * g, 0.0, 0.0};
    for (int i = 0; i < n; ++i) {
      local[L(i)] = {-(i + 0.5) * g, 0.5 * h, 0.0};
      local[R(i)] = {-(i + 0.5) * g, -0.5 * h, 0.0};
      local[D(i)] = {-(i + 0.5) * g, 0.0, z};
      ventral_[D(i)] = 0;
      // the four slanted faces of the segment's pyramid, for drawing
      skin_.push_back({D(i), J(i), L(i)});
      skin_.push_back({D(i), L(i), J(i + 1)});
      skin_.push_back({D(i), J(i + 1), R(i)});
      skin_.push_back({D(i), R(i), J(i)});
    }
    // ten springs per segment: spine, rib, four base edges, four slant edges
    for (int i = 0; i < n; ++i) {
      add(J(i), J(i + 1));
      add(L(i), R(i));
      add(J(i), L(i));
      add(J(i), R(i));
      add(J(i + 1), L(i));
      add(J(i + 1), R(i));
      add(D(i), J(i));
      add(D(i), J(i + 1));
      add(D(i), L(i));
      add(D(i), R(i));
      footprints_.push_back({J(i), L(i), J(i + 1), R(i)});
    }
    // three muscles per joint: left, right, dorsal
    for (int i = 0; i + 1 < n; ++i) {
      MuscleGroup m;
      m.left.push_back(add(L(i), L(i + 1)));
      m.right.push_back(add(R(i), R(i + 1)));
      m.dorsal.push_back(add(D(i), D(i + 1)));
      muscles_.push_back(m);
    }
    // neighbours around the body: the rib triangle L, R, D; the nose and tail tips take the
    // lateral nodes of their segment
    around_.assign(4 * n + 1, {-1, -1});
    for (int i = 0; i < n; ++i) {
      around_[L(i)] = {R(i), D(i)};
      around_[R(i)] = {L(i), D(i)};
      around_[D(i)] = {L(i), R(i)};
    }
    around_[J(0)] = {L(0), R(0)};
    around_[J(n)] = {L(n - 1), R(n - 1)};
    // outline: the lateral chains through L and R from nose to tail
    for (int side = 0; side < 2; ++side) {
      const auto S = [&](int i) { return side == 0 ? L(i) : R(i); };
      outline_.push_back({J(0), S(0)});
      for (int i = 0; i + 1 < n; ++i) outline_.push_back({S(i), S(i + 1)});
      outline_.push_back({S(n - 1), J(n)});
    }
  } else {
    // rings k = 0..N of VL, VR, DR, DL (digest §2.2)
    enum { kVL = 0, kVR = 1, kDR = 2, kDL = 3 };
    const auto N = [](int k, int j) { return 4 * k + j; };
    local.resize(4 * (n + 1));
    ventral_.assign(4 * (n + 1), 0);
    for (int k = 0; k <= n; ++k) {
      local[N(k, kVL)] = {-k * g, 0.5 * h, 0.0};
      local[N(k, kVR)] = {-k * g, -0.5 * h, 0.0};
      local[N(k, kDR)] = {-k * g, -0.5 * h, z};
      local[N(k, kDL)] = {-k * g, 0.5 * h, z};
      ventral_[N(k, kVL)] = ventral_[N(k, kVR)] = 1;
      // neighbours around the ring: each ventral node's other ventral and its dorsal above
      if (around_.empty()) around_.assign(4 * (n + 1), {-1, -1});
      around_[N(k, kVL)] = {N(k, kVR), N(k, kDL)};
      around_[N(k, kVR)] = {N(k, kVL), N(k, kDR)};
      around_[N(k, kDL)] = {N(k, kDR), N(k, kVL)};
      around_[N(k, kDR)] = {N(k, kDL), N(k, kVR)};
      // four ring edges and the two ring-face diagonals
      add(N(k, kVL), N(k, kVR));
      add(N(k, kVR), N(k, kDR));
      add(N(k, kDR), N(k, kDL));
      add(N(k, kDL), N(k, kVL));
      add(N(k, kVL), N(k, kDR));
      add(N(k, kVR), N(k, kDL));
    }
    for (int i = 0; i < n; ++i) {
      MuscleGroup m;
      m.left = {add(N(i, kVL), N(i + 1, kVL)), add(N(i, kDL), N(i + 1, kDL))};
      m.right = {add(N(i, kVR), N(i + 1, kVR)), add(N(i, kDR), N(i + 1, kDR))};
      m.left_diag = {add(N(i, kVL), N(i + 1, kDL)), add(N(i, kDL), N(i + 1, kVL))};
      m.right_diag = {add(N(i, kVR), N(i + 1, kDR)), add(N(i, kDR), N(i + 1, kVR))};
      m.ventral_diag = {add(N(i, kVL), N(i + 1, kVR)), add(N(i, kVR), N(i + 1, kVL))};
      m.dorsal_diag = {add(N(i, kDL), N(i + 1, kDR)), add(N(i, kDR), N(i + 1, kDL))};
      muscles_.push_back(m);
      footprints_.push_back({N(i, kVL), N(i + 1, kVL), N(i + 1, kVR), N(i, kVR)});
    }
    // outline: the ventral longitudinal chains plus the nose and tail ring edges
    for (int i = 0; i < n; ++i) outline_.push_back({N(i, kVL), N(i + 1, kVL)});
    for (int i = 0; i < n; ++i) outline_.push_back({N(i, kVR), N(i + 1, kVR)});
    outline_.push_back({N(0, kVL), N(0, kVR)});
    outline_.push_back({N(n, kVL), N(n, kVR)});
  }
  // place the body: yaw about +z, then translate the nose to the origin
  const double c = std::cos(s_.yaw), sn = std::sin(s_.yaw);
  rest_pose_.resize(local.size());
  for (size_t i = 0; i < local.size(); ++i) {
    const glm::dvec3& p = local[i];
    rest_pose_[i] = s_.origin + glm::dvec3(c * p.x - sn * p.y, sn * p.x + c * p.y, p.z);
  }
  dt_estimate_ = EstimateStableDt();
}

// ---- stability ----

double SpringMesh::EstimateStableDt() const {
  // at rest K = k_s·G and C = k_d·G share G = M⁻¹ Σ e eᵀ (graph Laplacian); semi-implicit Euler
  // on a mode of eigenvalue λ is stable while 2 k_d λ dt + k_s λ dt² < 4
  const int n3 = 3 * node_count();
  std::vector<double> x(n3), y(n3);
  for (int i = 0; i < n3; ++i) x[i] = (i % 2 ? 1.0 : -1.0) * (1.0 + 0.1 * (i % 7));
  double lambda = 0.0;
  for (int it = 0; it < 300; ++it) {
    std::fill(y.begin(), y.end(), 0.0);
    for (const Spring& sp : springs_) {
      const glm::dvec3 e = glm::normalize(rest_pose_[sp.b] - rest_pose_[sp.a]);
      const glm::dvec3 d = At(x, sp.b) - At(x, sp.a);
      const glm::dvec3 f = glm::dot(d, e) * e / s_.mass;
      for (int c = 0; c < 3; ++c) {
        y[3 * sp.b + c] += f[c];
        y[3 * sp.a + c] -= f[c];
      }
    }
    double norm = 0.0;
    for (double v : y) norm += v * v;
    norm = std::sqrt(norm);
    if (!(norm > 0.0)) break;
    double xnorm = 0.0;
    for (double v : x) xnorm += v * v;
    lambda = norm / std::sqrt(xnorm);
    for (int i = 0; i < n3; ++i) x[i] = y[i] / norm;
  }
  const double drag = s_.drag / s_.mass;
  const double a = s_.stiffness * lambda;
  const double b = 2.0 * (s_.damping * lambda + drag);
  if (!(a > 0.0)) return b > 0.0 ? 4.0 / b : 1e300;
  return (-b + std::sqrt(b * b + 16.0 * a)) / (2.0 * a);
}

void SpringMesh::CheckTimeStep(double dt) {
  if (!(dt > dt_estimate_)) return;
  const std::string what = "time step dt = " + Num(dt) + " exceeds the estimated stability " +
                           "limit " + Num(dt_estimate_) + " of this mesh (mass " +
                           Num(s_.mass) + ", stiffness " + Num(s_.stiffness) + ", damping " +
                           Num(s_.damping) + ")";
  if (dt > 2.0 * dt_estimate_ && !s_.force_dt) {
    throw sdk::Error(what + ", more than twice over; hint: use dt <= " + Num(dt_estimate_) +
                     ", a larger 'mass' or a smaller 'damping', or set parameter 'force_dt' = "
                     "True to run anyway");
  }
  if (host_) host_->Log(sdk::LogLevel::kWarning, what + "; the run may blow up");
}

// ---- gravity ----

std::string SpringMesh::CollapseWarning(const glm::dvec3& gravity) const {
  // only a floor holds the cage up against gravity; in free space it falls undeformed
  const double down = -gravity.z;
  if (!s_.floor || !(down > 0.0)) return "";
  const double sag = s_.mass * down / (2.0 * s_.stiffness);
  constexpr double kMaxSagFraction = 0.15;
  if (!(sag > kMaxSagFraction * s_.height)) return "";
  // the world each preset was tuned in (digest [C]; the factories' example configurations)
  const bool snake = s_.topology == Topology::kPyramid;
  const char* body = snake ? "snake" : "worm";
  const char* tuned =
      snake ? "gravity (0, 0, -0.3) and dt 0.009: World(dt=0.009, gravity=(0, 0, -0.3))"
            : "gravity (0, 0, -0.05) and dt 0.03: World(dt=0.03, gravity=(0, 0, -0.05))";
  return "gravity (" + Num(gravity.x) + ", " + Num(gravity.y) + ", " + Num(gravity.z) +
         ") m/s² would flatten the " + body + " (static sag m*g/(2*k_s) = " + Num(sag) +
         " of height " + Num(s_.height) + ", " + Num(100.0 * sag / s_.height) +
         " %; it stays upright below " + Num(100.0 * kMaxSagFraction) +
         " %); the preset was tuned for " + tuned + ", or raise 'stiffness' (now " +
         Num(s_.stiffness) + ") to at least " +
         Num(s_.mass * down / (2.0 * kMaxSagFraction * s_.height));
}

// ---- state ----

sdk::StateLayout SpringMesh::Layout() const {
  // aux[0]: obstacles touched in the last step (a probe, kept in state so restores replay it)
  return {3 * node_count(), 3 * node_count(), 1};
}

void SpringMesh::InitState(sdk::StateView state) const {
  for (int i = 0; i < node_count(); ++i) {
    Put(state.q, i, rest_pose_[i]);
    Put(state.v, i, glm::dvec3(0.0));
  }
  if (!state.aux.empty()) state.aux[0] = 0.0;
}

std::vector<sdk::CommandSlot> SpringMesh::CommandSlots() const {
  return {{"rest_length", static_cast<int32_t>(springs_.size()), false, 0.0,
           "Rest length L of each spring (model length units, in spring order); a value <= 0 "
           "(the initial 0) means the spring's natural length."}};
}

// ---- dynamics ----

void SpringMesh::Accelerations(const sdk::StepContext& ctx, sdk::ConstStateView state,
                               std::span<const double> commands, std::span<double> out_a) {
  const int n = node_count();
  const double inv_m = 1.0 / s_.mass;
  // gravity and the viscous ventral drag −μv
  for (int i = 0; i < n; ++i) {
    const bool dragged = s_.drag_all_nodes || ventral_[i];
    for (int c = 0; c < 3; ++c) {
      out_a[3 * i + c] = ctx.gravity[c] - (dragged ? s_.drag * state.v[3 * i + c] * inv_m : 0.0);
    }
  }
  // damped springs, equal and opposite on their end nodes
  for (size_t k = 0; k < springs_.size(); ++k) {
    const Spring& sp = springs_[k];
    const glm::dvec3 f =
        SpringForce(At(state.q, sp.a), At(state.q, sp.b), At(state.v, sp.a), At(state.v, sp.b),
                    RestOf(commands, static_cast<int>(k)), s_.stiffness, s_.damping);
    for (int c = 0; c < 3; ++c) {
      out_a[3 * sp.b + c] += f[c] * inv_m;
      out_a[3 * sp.a + c] -= f[c] * inv_m;
    }
  }
}

bool SpringMesh::Jacobian(const sdk::StepContext& ctx, sdk::ConstStateView state,
                          std::span<const double> commands, sdk::SparseTriplets& dadq,
                          sdk::SparseTriplets& dadv) {
  (void)ctx;
  const int n3 = 3 * node_count();
  dadq.Clear(n3, n3);
  dadv.Clear(n3, n3);
  const double inv_m = 1.0 / s_.mass;
  for (int i = 0; i < node_count(); ++i) {
    if (!(s_.drag_all_nodes || ventral_[i])) continue;
    for (int c = 0; c < 3; ++c) dadv.Add(3 * i + c, 3 * i + c, -s_.drag * inv_m);
  }
  for (size_t k = 0; k < springs_.size(); ++k) {
    const Spring& sp = springs_[k];
    const glm::dvec3 d = At(state.q, sp.b) - At(state.q, sp.a);
    const double len = glm::length(d);
    if (!(len > 0.0)) continue;
    const double rest = RestOf(commands, static_cast<int>(k));
    const glm::dvec3 u = d / len;
    const glm::dvec3 dv = At(state.v, sp.b) - At(state.v, sp.a);
    const double rate = glm::dot(u, dv);
    // force on a: F = (k_s(l − L) + k_d (u·Δv)) u with d = p_b − p_a; ∂F/∂d and ∂F/∂Δv
    double kq[3][3], kv[3][3];
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) {
        const double uu = u[a] * u[b];
        const double proj = (a == b ? 1.0 : 0.0) - uu;
        double pdv = 0.0;
        for (int c = 0; c < 3; ++c) pdv += dv[c] * ((c == b ? 1.0 : 0.0) - u[c] * u[b]);
        kq[a][b] = s_.stiffness * (uu + (1.0 - rest / len) * proj) +
                   s_.damping / len * (rate * proj + u[a] * pdv);
        kv[a][b] = s_.damping * uu;
      }
    }
    const int nodes[2] = {sp.a, sp.b};
    const double sign_node[2] = {1.0, -1.0};
    const double sign_wrt[2] = {-1.0, 1.0};
    for (int p = 0; p < 2; ++p) {
      for (int w = 0; w < 2; ++w) {
        const double sg = sign_node[p] * sign_wrt[w] * inv_m;
        for (int a = 0; a < 3; ++a) {
          for (int b = 0; b < 3; ++b) {
            dadq.Add(3 * nodes[p] + a, 3 * nodes[w] + b, sg * kq[a][b]);
            dadv.Add(3 * nodes[p] + a, 3 * nodes[w] + b, sg * kv[a][b]);
          }
        }
      }
    }
  }
  return true;
}

void SpringMesh::SegmentSpines(std::span<const double> q, std::vector<glm::dvec3>& out) const {
  const int n = s_.segments;
  out.resize(n);
  for (int i = 0; i < n; ++i) {
    if (s_.topology == Topology::kPyramid) {
      out[i] = FlatUnit(At(q, i) - At(q, i + 1));
    } else {
      glm::dvec3 front(0.0), back(0.0);
      for (int j = 0; j < 4; ++j) {
        front += At(q, 4 * i + j);
        back += At(q, 4 * (i + 1) + j);
      }
      out[i] = FlatUnit(front - back);
    }
  }
}

void SpringMesh::NodeSpines(std::span<const double> q, std::vector<glm::dvec3>& out) {
  const int n = s_.segments;
  out.resize(node_count());
  if (s_.topology == Topology::kPyramid) {
    // junctions take the normalised mean of their adjacent segment spines (digest §10 item 10)
    SegmentSpines(q, seg_spine_);
    const std::vector<glm::dvec3>& s = seg_spine_;
    out[0] = s[0];
    out[n] = s[n - 1];
    for (int k = 1; k < n; ++k) {
      const glm::dvec3 m = FlatUnit(s[k - 1] + s[k]);
      out[k] = m == glm::dvec3(0.0) ? s[k] : m;
    }
    for (int i = 0; i < n; ++i) out[n + 1 + i] = out[2 * n + 1 + i] = out[3 * n + 1 + i] = s[i];
  } else {
    // virtual spine from neighbouring ring centres, one-sided at head and tail
    auto centre = [&](int k) {
      glm::dvec3 c(0.0);
      for (int j = 0; j < 4; ++j) c += At(q, 4 * k + j);
      return 0.25 * c;
    };
    for (int k = 0; k <= n; ++k) {
      const glm::dvec3 s = FlatUnit(centre(std::max(k - 1, 0)) - centre(std::min(k + 1, n)));
      for (int j = 0; j < 4; ++j) out[4 * k + j] = s;
    }
  }
}

glm::dvec3 SpringMesh::Head(std::span<const double> q) const {
  if (s_.topology == Topology::kPyramid) return At(q, 0);
  glm::dvec3 c(0.0);
  for (int j = 0; j < 4; ++j) c += At(q, j);
  return 0.25 * c;
}

void SpringMesh::FilterVelocity(const sdk::StepContext& ctx, std::span<const double> q,
                                std::span<double> v) {
  (void)ctx;
  if (!s_.directional_friction || s_.ratchet == 0.0) return;
  NodeSpines(q, node_spine_);
  // contact = ventral node within 1e-3 g of the floor at the start of the step (§10 item 9)
  const double contact_z = 1e-3 * s_.segment_length;
  for (int i = 0; i < node_count(); ++i) {
    if (!ventral_[i] || q[3 * i + 2] > contact_z) continue;
    Put(v, i, Ratchet(At(v, i), node_spine_[i], s_.ratchet));
  }
}

// ---- floor and obstacles ----

void SpringMesh::Project(const sdk::StepContext& ctx, sdk::ConstStateView before,
                         sdk::StateView after) {
  const bool have_before = before.q.size() == after.q.size();
  if (s_.floor) {
    // inelastic floor: contact time by linear interpolation, cancel v_z < 0, finish the step
    for (int i = 0; i < node_count(); ++i) {
      const double z1 = after.q[3 * i + 2];
      if (!(z1 < 0.0)) continue;
      const glm::dvec3 x1 = At(after.q, i);
      const glm::dvec3 x0 = have_before ? At(before.q, i) : glm::dvec3(x1.x, x1.y, 0.0);
      const double z0 = std::max(x0.z, 0.0);
      const double tau = z0 / (z0 - z1);
      glm::dvec3 v = At(after.v, i);
      if (v.z < 0.0) v.z = 0.0;
      glm::dvec3 xc = x0 + tau * (x1 - x0);
      xc.z = 0.0;
      glm::dvec3 x = xc + (1.0 - tau) * ctx.dt * v;
      x.z = std::max(x.z, 0.0);
      Put(after.q, i, x);
      Put(after.v, i, v);
    }
  }
  int touched = 0;
  if (s_.obstacles && have_before) {
    GatherObstacles(before, after);
    touched = ResolveObstacles(ctx, before, after);
  }
  if (!after.aux.empty()) after.aux[0] = touched;
}

// the cylinders near the body this step: one overlap query of the geometry service around the
// ground-plane box swept by the nodes, so the cost does not grow with the size of the field
void SpringMesh::GatherObstacles(sdk::ConstStateView before, sdk::ConstStateView after) {
  circles_ = s_.extra_obstacles;
  if (!host_) return;
  // a world without cylinders needs no query; recounted only when the shapes change
  const sdk::GeometryService& geometry = host_->Geometry();
  if (geometry.Version() != geometry_version_) {
    cylinder_count_ = 0;
    geometry.ForEach([&](sdk::ShapeId, const sdk::Shape& shape) {
      cylinder_count_ += shape.type == sdk::ShapeType::kCylinder;
    });
    geometry_version_ = geometry.Version();
  }
  if (cylinder_count_ == 0) return;
  glm::dvec2 lo(1e300), hi(-1e300);
  for (int i = 0; i < node_count(); ++i) {
    for (const auto* q : {&before.q, &after.q}) {
      const glm::dvec2 p((*q)[3 * i], (*q)[3 * i + 1]);
      lo = glm::min(lo, p);
      hi = glm::max(hi, p);
    }
  }
  const glm::dvec2 centre = 0.5 * (lo + hi);
  const double radius = 0.5 * glm::length(hi - lo) + 1e-6;
  geometry.OverlapSphere(glm::dvec3(centre, 0.0), radius, [&](sdk::ShapeId, const sdk::Shape& shape) {
    if (shape.type != sdk::ShapeType::kCylinder || std::fabs(shape.axis.z) < 0.999) return;
    circles_.push_back({shape.position, shape.radius});
  });
}

int SpringMesh::ResolveObstacles(const sdk::StepContext& ctx, sdk::ConstStateView before,
                                 sdk::StateView after) {
  if (circles_.empty()) return 0;
  const int n = node_count();
  x_end_.assign(after.q.begin(), after.q.end());
  // one scratch array: obstacles touched this step, then the per-node "resolved" flags
  std::vector<char>& touched = flagged_;
  touched.assign(circles_.size() + n, 0);
  // detect: every outline edge against every circle whose bounding square meets the edge's box
  records_.clear();
  for (size_t e = 0; e < outline_.size(); ++e) {
    const auto [a, b] = outline_[e];
    const glm::dvec3 pa = At(after.q, a), pb = At(after.q, b);
    for (size_t o = 0; o < circles_.size(); ++o) {
      const Circle& c = circles_[o];
      if (std::min(pa.x, pb.x) > c.centre.x + c.radius ||
          std::max(pa.x, pb.x) < c.centre.x - c.radius ||
          std::min(pa.y, pb.y) > c.centre.y + c.radius ||
          std::max(pa.y, pb.y) < c.centre.y - c.radius) {
        continue;
      }
      if (!EdgeHitsCircle(pa, pb, c)) continue;
      const ContactTime t = BisectContact(At(before.q, a), pa, At(before.q, b), pb, c);
      records_.push_back({t.tau, t.u, static_cast<int>(e), static_cast<int>(o)});
    }
  }
  // enclosed obstacles: a centre inside a segment's ground footprint with no edge crossing it
  int count = 0;
  for (const auto& f : footprints_) {
    for (size_t o = 0; o < circles_.size(); ++o) {
      if (PointInQuad(circles_[o].centre, At(after.q, f[0]), At(after.q, f[1]),
                      At(after.q, f[2]), At(after.q, f[3])) &&
          !touched[o]) {
        touched[o] = 1;
        ++count;
      }
    }
  }
  // resolve in chronological order; each node takes at most one velocity change per step
  std::stable_sort(records_.begin(), records_.end(),
                   [](const ContactRecord& l, const ContactRecord& r) { return l.tau < r.tau; });
  char* flag = touched.data() + circles_.size();
  for (const ContactRecord& r : records_) {
    const auto [a, b] = outline_[r.edge];
    const Circle& c = circles_[r.obstacle];
    if (flag[a] && flag[b]) continue;
    if (!EdgeHitsCircle(At(after.q, a), At(after.q, b), c)) continue;
    if (!touched[r.obstacle]) {
      touched[r.obstacle] = 1;
      ++count;
    }
    const double tau = r.tau, u = r.u;
    const glm::dvec3 xa = At(before.q, a) + tau * (At(x_end_, a) - At(before.q, a));
    const glm::dvec3 xb = At(before.q, b) + tau * (At(x_end_, b) - At(before.q, b));
    const glm::dvec3 normal = FlatUnit((1.0 - u) * xa + u * xb - c.centre);
    if (normal == glm::dvec3(0.0)) continue;
    const glm::dvec3 vb = (1.0 - u) * At(after.v, a) + u * At(after.v, b);
    const glm::dvec3 dv = Reflect(vb, normal, s_.restitution) - vb;
    if (dv == glm::dvec3(0.0)) continue;
    // the nodes that take the impulse finish the step from their contact-time position with
    // the new velocity
    auto give = [&](int i, const glm::dvec3& x_contact, const glm::dvec3& change) {
      if (i < 0 || flag[i]) return;
      const glm::dvec3 v = At(after.v, i) + change;
      const glm::dvec3 x = x_contact + (1.0 - tau) * ctx.dt * v;
      Put(after.v, i, v);
      after.q[3 * i] = x.x;
      after.q[3 * i + 1] = x.y;
      flag[i] = 1;
    };
    const bool on_node = s_.node_contact_rule && (u <= 1e-9 || u >= 1.0 - 1e-9);
    if (on_node) {
      // exactly on a node (§6.3 item 7): it and its two neighbours around the body each take
      // 2/3 of Δv, a deliberate slight over-push that stands for the incompressible body
      const int j = u < 0.5 ? a : b;
      const glm::dvec3 share = (2.0 / 3.0) * dv;
      for (int i : {j, around_[j][0], around_[j][1]}) {
        if (i < 0) continue;
        give(i, At(before.q, i) + tau * (At(x_end_, i) - At(before.q, i)), share);
      }
    } else {
      // the end nodes move as a rigid bar at impact
      give(a, xa, dv);
      give(b, xb, dv);
    }
  }
  return count;
}

// ---- queries ----

void SpringMesh::Positions(sdk::ConstStateView state, std::vector<glm::dvec3>& out) const {
  out.resize(node_count());
  for (int i = 0; i < node_count(); ++i) out[i] = At(state.q, i);
}

glm::dvec3 SpringMesh::CenterOfMass(sdk::ConstStateView state) const {
  // every node has the same mass, so the mass-weighted mean is the plain mean
  glm::dvec3 sum(0.0);
  for (int i = 0; i < node_count(); ++i) sum += At(state.q, i);
  return sum / static_cast<double>(node_count());
}

double SpringMesh::Energy(sdk::ConstStateView state, std::span<const double> rest,
                          const glm::dvec3& gravity) const {
  double e = 0.0;
  for (int i = 0; i < node_count(); ++i) {
    const glm::dvec3 v = At(state.v, i);
    e += 0.5 * s_.mass * glm::dot(v, v) - s_.mass * glm::dot(gravity, At(state.q, i));
  }
  for (size_t k = 0; k < springs_.size(); ++k) {
    const Spring& sp = springs_[k];
    const double stretch =
        glm::length(At(state.q, sp.b) - At(state.q, sp.a)) - RestOf(rest, static_cast<int>(k));
    e += 0.5 * s_.stiffness * stretch * stretch;
  }
  return e;
}

double SpringMesh::MaxStrain(std::span<const double> q, std::span<const double> rest) const {
  double worst = 0.0;
  for (size_t k = 0; k < springs_.size(); ++k) {
    const Spring& sp = springs_[k];
    const double l = glm::length(At(q, sp.b) - At(q, sp.a));
    worst = std::max(worst, std::fabs(l - RestOf(rest, static_cast<int>(k))) / sp.natural);
  }
  return worst;
}

void SpringMesh::DescribeInterface(sdk::Interface& out) {
  out.probes.push_back({"energy",
                        "Kinetic + spring (about the natural lengths) + gravitational energy.",
                        [this](sdk::ConstStateView s, sdk::ProbeValue& v) {
                          v.data = {Energy(s, {}, host_ ? host_->Gravity() : glm::dvec3(0.0))};
                          v.shape = {};
                        },
                        true});
  out.probes.push_back({"contacts", "Number of obstacles touched in the last step.",
                        [](sdk::ConstStateView s, sdk::ProbeValue& v) {
                          v.data = {s.aux.empty() ? 0.0 : s.aux[0]};
                          v.shape = {};
                        },
                        true});
  out.probes.push_back({"spine_heading",
                        "Heading (rad about +z) of the mean spine of the foremost λ segments.",
                        [this](sdk::ConstStateView s, sdk::ProbeValue& v) {
                          std::vector<glm::dvec3> spines;
                          SegmentSpines(s.q, spines);
                          const int w = std::min<int>(static_cast<int>(std::lround(
                                                          s_.wavelength)), s_.segments);
                          glm::dvec3 sum(0.0);
                          for (int i = 0; i < std::max(w, 1); ++i) sum += spines[i];
                          v.data = {std::atan2(sum.y, sum.x)};
                          v.shape = {};
                        },
                        true});
  out.probes.push_back({"head", "Nose point (J_0, or the head ring's centre).",
                        [this](sdk::ConstStateView s, sdk::ProbeValue& v) {
                          const glm::dvec3 h = Head(s.q);
                          v.data = {h.x, h.y, h.z};
                          v.shape = {3};
                        },
                        true});
  out.probes.push_back({"max_strain", "Largest |l − L_nat| / L_nat over the springs.",
                        [this](sdk::ConstStateView s, sdk::ProbeValue& v) {
                          v.data = {MaxStrain(s.q, {})};
                          v.shape = {};
                        },
                        false});
  out.probes.push_back({"outline", "Outline edges tested against obstacles, as node index pairs (E×2).",
                        [this](sdk::ConstStateView, sdk::ProbeValue& v) {
                          v.data.clear();
                          for (const auto& [a, b] : outline_) {
                            v.data.push_back(a);
                            v.data.push_back(b);
                          }
                          v.shape = {static_cast<int64_t>(outline_.size()), 2};
                        },
                        false});
  out.probes.push_back({"stable_dt", "Estimated stability limit of the time step.",
                        [this](sdk::ConstStateView, sdk::ProbeValue& v) {
                          v.data = {dt_estimate_};
                          v.shape = {};
                        },
                        false});
}

sdk::Status SpringMesh::SetLiveParam(std::string_view name, const sdk::Value& value) {
  return sdk::SetLiveField(s_, name, value);
}

void SpringMesh::Draw(sdk::ConstStateView state, sdk::DrawList& out) const {
  const double r = 0.08 * s_.width;
  if (!skin_.empty()) {
    std::vector<glm::dvec3> triangles;
    triangles.reserve(3 * skin_.size());
    for (const auto& t : skin_) {
      for (int k : t) triangles.push_back(At(state.q, k));
    }
    out.Mesh(std::move(triangles), sdk::Color(0.42, 0.62, 0.25, 1));
  }
  for (int i = 0; i < node_count(); ++i) {
    out.Sphere(At(state.q, i), r,
               ventral_[i] ? sdk::Color(0.35, 0.55, 0.2, 1) : sdk::Color(0.6, 0.75, 0.3, 1));
  }
  for (const Spring& sp : springs_) {
    out.Capsule(At(state.q, sp.a), At(state.q, sp.b), 0.35 * r, sdk::Color(0.45, 0.5, 0.35, 1));
  }
}

}  // namespace choreo::spring_mesh
