// choreo.balance.static (see static_balance.h).
#include "static_balance.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "choreo/sdk/kinematics.h"
#include "choreo/sdk/plants.h"

namespace choreo::balance {
namespace {

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

// distance from p to the segment a–b
double SegmentDistance(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& p,
                       Eigen::Vector2d* nearest = nullptr) {
  const Eigen::Vector2d d = b - a;
  const double len2 = d.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
  const Eigen::Vector2d x = a + t * d;
  if (nearest) *nearest = x;
  return (p - x).norm();
}

// the area centroid of a counter-clockwise polygon (the vertex mean for fewer than 3 vertices or
// no area)
Eigen::Vector2d Centroid(const std::vector<Eigen::Vector2d>& hull) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const Eigen::Vector2d& v : hull) mean += v;
  mean /= static_cast<double>(std::max<size_t>(hull.size(), 1));
  if (hull.size() < 3) return mean;
  double area = 0.0;
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (size_t i = 0; i < hull.size(); ++i) {
    // triangles fanned from the mean: exact for a convex polygon, better conditioned than origin
    const Eigen::Vector2d a = hull[i] - mean, b = hull[(i + 1) % hull.size()] - mean;
    const double w = Cross(a, b);
    area += w;
    sum += w * (a + b) / 3.0;
  }
  return area > 1e-14 ? Eigen::Vector2d(mean + sum / area) : mean;
}

std::string BodyNames(const sdk::CharacterModel& model) {
  std::string out;
  for (const sdk::Body& b : model.bodies) out += (out.empty() ? "" : ", ") + b.name;
  return out;
}

Eigen::Vector2d Xy(const Eigen::Vector3d& v) { return {v.x(), v.y()}; }

}  // namespace

// ---- support polygon geometry ----

void ConvexHull(std::vector<Eigen::Vector2d>& points, std::vector<Eigen::Vector2d>& out) {
  out.clear();
  std::sort(points.begin(), points.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  const size_t n = points.size();
  if (n < 3) {
    for (size_t i = 0; i < n; ++i) {
      if (out.empty() || (points[i] - out.back()).squaredNorm() > 0.0) out.push_back(points[i]);
    }
    return;
  }
  // lower hull then upper hull; a non-left turn (collinear or clockwise) is popped
  out.resize(2 * n);
  size_t k = 0;
  for (size_t i = 0; i < n; ++i) {
    while (k >= 2 && Cross(out[k - 1] - out[k - 2], points[i] - out[k - 2]) <= 1e-15) --k;
    out[k++] = points[i];
  }
  for (size_t i = n - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && Cross(out[k - 1] - out[k - 2], points[i] - out[k - 2]) <= 1e-15) --k;
    out[k++] = points[i];
  }
  out.resize(k > 1 ? k - 1 : k);
}

double SignedDistance(const std::vector<Eigen::Vector2d>& hull, const Eigen::Vector2d& p) {
  const size_t n = hull.size();
  if (n == 0) return -std::numeric_limits<double>::infinity();
  if (n == 1) return -(p - hull[0]).norm();
  if (n == 2) return -SegmentDistance(hull[0], hull[1], p);
  // inside: the distance to the nearest edge line; outside: to the nearest boundary point
  double inside = std::numeric_limits<double>::infinity();
  bool is_inside = true;
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d a = hull[i], b = hull[(i + 1) % n];
    const double len = (b - a).norm();
    const double d = Cross(b - a, p - a) / len;  // > 0 on the left, the inside of a ccw polygon
    if (d < 0.0) is_inside = false;
    inside = std::min(inside, d);
  }
  if (is_inside) return inside;
  double outside = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < n; ++i)
    outside = std::min(outside, SegmentDistance(hull[i], hull[(i + 1) % n], p));
  return -outside;
}

Eigen::Vector2d ClampToPolygon(const std::vector<Eigen::Vector2d>& hull, const Eigen::Vector2d& p,
                               double margin) {
  const size_t n = hull.size();
  if (n == 0) return p;
  if (n < 3) {
    // a point or a segment: its nearest point (a margin cannot shrink what has no inside)
    Eigen::Vector2d x = hull[0];
    if (n == 2) SegmentDistance(hull[0], hull[1], p, &x);
    return x;
  }
  // the polygon shrunk by the margin: the hull clipped by each edge's inward-shifted half-plane
  // (Sutherland-Hodgman; a convex polygon stays convex, edges shorter than the margin vanish)
  thread_local std::vector<Eigen::Vector2d> poly, next;
  poly.assign(hull.begin(), hull.end());
  for (size_t i = 0; i < n && !poly.empty(); ++i) {
    const Eigen::Vector2d a = hull[i], b = hull[(i + 1) % n];
    const Eigen::Vector2d e = (b - a).normalized();
    const Eigen::Vector2d inward(-e.y(), e.x());
    auto side = [&](const Eigen::Vector2d& x) { return inward.dot(x - a) - margin; };
    next.clear();
    for (size_t j = 0; j < poly.size(); ++j) {
      const Eigen::Vector2d& s = poly[j];
      const Eigen::Vector2d& t = poly[(j + 1) % poly.size()];
      const double ds = side(s), dt = side(t);
      if (ds >= 0.0) next.push_back(s);
      if ((ds >= 0.0) != (dt >= 0.0)) next.push_back(s + (ds / (ds - dt)) * (t - s));
    }
    poly.swap(next);
  }
  if (poly.empty()) return Centroid(hull);
  if (poly.size() >= 3 && SignedDistance(poly, p) >= 0.0) return p;
  Eigen::Vector2d best = poly[0];
  double best_d = std::numeric_limits<double>::infinity();
  for (size_t j = 0; j < poly.size(); ++j) {
    Eigen::Vector2d x;
    const double d = SegmentDistance(poly[j], poly[(j + 1) % poly.size()], p, &x);
    if (d < best_d) {
      best_d = d;
      best = x;
    }
  }
  return best;
}

// ---- settings ----

sdk::FieldList<StaticBalanceSettings> StaticBalanceSettings::Fields() {
  using S = StaticBalanceSettings;
  return sdk::Fields<S>(
      sdk::Field("target", &S::target, "simulator",
                 "The character simulator it balances (added earlier): a free root and contact "
                 "points on its feet, either engine."),
      sdk::Field("feet", &S::feet,
                 "Names of the foot bodies, separated by spaces or commas (\"\" = the feet "
                 "sdk::DefaultFeet finds: foot_l foot_r on the built-in human)."),
      sdk::Field("reference", &S::reference, "m", {-1.0, 1.0},
                 "Where the centre of mass's ground projection is wanted, relative to the support "
                 "polygon's centroid (world x, y).",
                 CHOREO_PARAM_LIVE),
      sdk::Field("stiffness", &S::stiffness, "1/s^2", {0.0, 1e4},
                 "omega_n^2 of the wanted return of the centre of mass to the reference: the CoP "
                 "moves stiffness/omega_0^2 metres per metre of CoM error.",
                 CHOREO_PARAM_LIVE),
      sdk::Field("damping", &S::damping, "1/s", {0.0, 1e4},
                 "2 zeta omega_n of the wanted return: the CoP moves damping/omega_0^2 metres per "
                 "m/s of CoM velocity.",
                 CHOREO_PARAM_LIVE),
      sdk::Field("cop_margin", &S::cop_margin, "m", {0.0, 0.5},
                 "How far inside the support polygon's edge the planned CoP stays."),
      sdk::Field("contact_height", &S::contact_height, "m", {1e-6, 1.0},
                 "A foot contact point less than this above the ground (z = 0) is part of the "
                 "support polygon."),
      sdk::EnumField("strategy", &S::strategy, "ankle|ankle_hip",
                     "ankle: the CoP alone moves, clamped at the polygon; ankle_hip: past the "
                     "edge, a horizontal ground force about the CoM asks the hips for the rest."),
      sdk::Field("feedforward", &S::feedforward,
                 "Also add the plan's static joint torques g(q) - J^T f at the current state to "
                 "the target's 'torque' slot (a stand-in with a PD, where no actuator reads the "
                 "force source)."));
}

// ---- the controller ----

StaticBalance::StaticBalance(const StaticBalanceSettings& settings, sdk::Host& host)
    : settings_(settings), target_(settings.target), name_(host.Name()) {
  model_ = &sdk::TargetCharacter(host, target_, "this controller");
  const sdk::CharacterModel& m = *model_;
  const sdk::JointType root = m.bodies.empty() ? sdk::JointType::kFixed : m.bodies[0].joint.type;
  if (m.bodies.empty() || (root != sdk::JointType::kFree && root != sdk::JointType::kFreeEuler)) {
    throw sdk::Error("parameter 'target' = '" + target_.name + "': model '" + m.name +
                     "' has no free root (its root joint " +
                     (m.bodies.empty() ? std::string("is missing")
                                       : "'" + m.bodies[0].joint.name + "' is " +
                                             std::string(sdk::JointTypeName(root))) +
                     "); a static balance plans the ground reactions of a character that stands "
                     "on its feet\nhint: use a model with a free root, such as model='human'");
  }
  const glm::dvec3 g = host.Gravity();
  if (g.x != 0.0 || g.y != 0.0 || g.z >= 0.0) {
    throw sdk::Error("static balance '" + name_ +
                     "' needs gravity along -z (the ground is the plane z = 0); the world's is (" +
                     std::to_string(g.x) + ", " + std::to_string(g.y) + ", " + std::to_string(g.z) +
                     ")");
  }
  gravity_ = -g.z;
  mass_ = m.TotalMass();

  // the feet: given names, or the default feet
  std::vector<std::string> names = sdk::SplitNames(settings.feet);
  if (names.empty()) {
    auto found = sdk::DefaultFeet(m);
    if (!found.ok()) {
      throw sdk::Error("parameter 'feet' = '': " + found.status().message() +
                       "\nhint: name the foot bodies, e.g. feet='LeftFoot RightFoot'");
    }
    for (const sdk::PlantEffector& e : found.value()) names.push_back(e.name);
  }
  for (const std::string& name : names) {
    const int b = m.FindBody(name);
    if (b < 0) {
      throw sdk::Error("parameter 'feet' = '" + settings.feet + "': model '" + m.name +
                       "' has no body '" + name + "' (its bodies are " + BodyNames(m) + ")");
    }
    bool any = false;
    for (size_t c = 0; c < m.contacts.size(); ++c) {
      if (m.contacts[c].body == b) {
        contacts_.push_back(static_cast<int>(c));
        any = true;
      }
    }
    if (!any) {
      throw sdk::Error("parameter 'feet' = '" + settings.feet + "': body '" + name +
                       "' of model '" + m.name +
                       "' has no contact points, so it cannot carry the character's weight");
    }
    if (std::find(feet_.begin(), feet_.end(), b) == feet_.end()) feet_.push_back(b);
  }

  // scratch, sized once so that Compute does not allocate
  const Eigen::VectorXd q0 = m.NeutralQ();
  sdk::ForwardKinematics(m, q0.data(), kin_);
  vel_.resize(m.bodies.size());
  points_.reserve(contacts_.size());
  hull_.reserve(2 * contacts_.size() + 2);
  forces_.reserve(feet_.size());
  tau_.assign(2 * static_cast<size_t>(m.nv), 0.0);
  std::vector<double> scratch(static_cast<size_t>(m.nv));
  sdk::GeneralizedGravity<double>(m, q0.data(), Eigen::Vector3d(0.0, 0.0, -gravity_), ws_,
                                  scratch.data());
}

sdk::Ability* StaticBalance::FindAbility(std::string_view id) {
  if (id == sdk::ForceSourceAbility::kAbilityId) return static_cast<sdk::ForceSourceAbility*>(this);
  return nullptr;
}

sdk::StateLayout StaticBalance::Layout() const {
  return {0, 0, BalanceAux::kHull + 3 * static_cast<int32_t>(contacts_.size())};
}

void StaticBalance::InitState(sdk::StateView state) const {
  std::fill(state.aux.begin(), state.aux.end(), 0.0);
}

sdk::Status StaticBalance::Prepare(sdk::PrepareContext& scene) {
  auto index = scene.IndexOf(target_);
  if (!index.ok()) return index.status();
  target_index_ = index.value();
  if (settings_.feedforward) {
    auto binding = scene.BindCommand(target_, "torque");
    if (!binding.ok()) {
      return sdk::Status::Error("parameter 'feedforward' = true needs the 'torque' slot of '" +
                                target_.name + "': " + binding.status().message());
    }
    torque_ = binding.value();
  }
  return sdk::Status::Ok();
}

bool StaticBalance::InSupport(const sdk::Kinematics<double>& kin, size_t k,
                              const double* flags) const {
  if (flags) return flags[k] > 0.5;
  const sdk::ContactPoint& cp = model_->contacts[static_cast<size_t>(contacts_[k])];
  return sdk::PointPosition(kin, cp.body, cp.position).z() - cp.radius < settings_.contact_height;
}

void StaticBalance::SupportPolygon(const sdk::Kinematics<double>& kin, const double* flags,
                                   std::vector<Eigen::Vector2d>& out) const {
  thread_local std::vector<Eigen::Vector2d> points;
  points.clear();
  for (size_t k = 0; k < contacts_.size(); ++k) {
    if (!InSupport(kin, k, flags)) continue;
    const sdk::ContactPoint& cp = model_->contacts[static_cast<size_t>(contacts_[k])];
    points.push_back(Xy(sdk::PointPosition(kin, cp.body, cp.position)));
  }
  ConvexHull(points, out);
}

void StaticBalance::PlanForces(const sdk::Kinematics<double>& kin, const double* flags,
                               const Eigen::Vector3d& com, const std::vector<Eigen::Vector2d>& hull,
                               const Eigen::Vector2d& cop_offset, const Eigen::Vector2d& cmp_offset,
                               std::vector<sdk::ExternalForce<double>>& out) const {
  if (hull.empty()) return;
  const Eigen::Vector2d c = Xy(com);
  const Eigen::Vector2d cop = ClampToPolygon(hull, c + cop_offset, settings_.cop_margin);
  // the force's line runs from the pivot on the ground through the CoM: vertical part m g, so
  // the CoM is held up, horizontal part m g (c − pivot)/h, the linear inverted pendulum's push
  const Eigen::Vector2d pivot =
      settings_.strategy == Strategy::kAnkleHip ? Eigen::Vector2d(c + cmp_offset) : cop;
  const double h = std::max(com.z(), 1e-3);
  const Eigen::Vector2d horizontal = mass_ * gravity_ * (c - pivot) / h;
  const Eigen::Vector3d total(horizontal.x(), horizontal.y(), mass_ * gravity_);

  // each supporting foot's centre: the mean of its contact points in support at q
  thread_local std::vector<Eigen::Vector2d> centre;
  thread_local std::vector<int> count;
  centre.assign(feet_.size(), Eigen::Vector2d::Zero());
  count.assign(feet_.size(), 0);
  for (size_t k = 0; k < contacts_.size(); ++k) {
    if (!InSupport(kin, k, flags)) continue;
    const sdk::ContactPoint& cp = model_->contacts[static_cast<size_t>(contacts_[k])];
    const Eigen::Vector3d x = sdk::PointPosition(kin, cp.body, cp.position);
    const size_t f =
        static_cast<size_t>(std::find(feet_.begin(), feet_.end(), cp.body) - feet_.begin());
    centre[f] += Xy(x);
    ++count[f];
  }
  thread_local std::vector<size_t> on;
  on.clear();
  for (size_t f = 0; f < feet_.size(); ++f) {
    if (count[f] > 0) {
      centre[f] /= count[f];
      on.push_back(f);
    }
  }
  if (on.empty()) return;
  // the weights: two feet share by where the CoP lies between their centres, more share evenly;
  // every foot's CoP is its centre plus one common shift, so the weighted CoPs meet at `cop`
  thread_local std::vector<double> w;
  w.assign(on.size(), 1.0 / static_cast<double>(on.size()));
  if (on.size() == 2) {
    const Eigen::Vector2d a = centre[on[0]], d = centre[on[1]] - a;
    const double s =
        d.squaredNorm() > 0.0 ? std::clamp((cop - a).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.5;
    w[0] = 1.0 - s;
    w[1] = s;
  }
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (size_t k = 0; k < on.size(); ++k) mean += w[k] * centre[on[k]];
  const Eigen::Vector2d shift = cop - mean;
  for (size_t k = 0; k < on.size(); ++k) {
    if (w[k] <= 0.0) continue;
    sdk::ExternalForce<double> f;
    f.body = feet_[on[k]];
    const Eigen::Vector2d p = centre[on[k]] + shift;
    f.point = Eigen::Vector3d(p.x(), p.y(), 0.0);
    f.force = w[k] * total;
    out.push_back(f);
  }
}

void StaticBalance::ForcesAt(const sdk::ForceQuery& query, sdk::ForceReport& out) const {
  if (!query.q) return;
  thread_local sdk::Kinematics<double> kin;
  thread_local std::vector<Eigen::Vector2d> hull;
  sdk::ForwardKinematics(*model_, query.q, kin);
  const Eigen::Vector3d com = sdk::CenterOfMass(*model_, kin);
  Eigen::Vector2d cop_offset = Eigen::Vector2d::Zero(), cmp_offset = Eigen::Vector2d::Zero();
  const double* flags = nullptr;
  const std::span<const double> own = query.own.aux;
  if (own.size() == static_cast<size_t>(Layout().naux)) {
    cop_offset = {own[BalanceAux::kCopOffset], own[BalanceAux::kCopOffset + 1]};
    cmp_offset = {own[BalanceAux::kCmpOffset], own[BalanceAux::kCmpOffset + 1]};
    // the support of the last Compute; none yet (the initial state) = by height at q
    if (own[BalanceAux::kHullCount] > 0.0)
      flags = own.data() + BalanceAux::kHull + 2 * contacts_.size();
  }
  SupportPolygon(kin, flags, hull);
  PlanForces(kin, flags, com, hull, cop_offset, cmp_offset, out.forces);
}

void StaticBalance::Compute(const sdk::StepContext& ctx, sdk::StateView state,
                            sdk::CommandView commands) {
  const sdk::ConstStateView body = ctx.world->StateOf(target_index_);
  const sdk::CharacterModel& m = *model_;
  sdk::ForwardKinematics(m, body.q.data(), kin_);
  sdk::BodyVelocities(m, kin_, body.v.data(), vel_);
  const Eigen::Vector3d com = sdk::CenterOfMass(m, kin_);
  const Eigen::Vector3d com_vel = sdk::LinearMomentum(m, kin_, vel_) / mass_;
  // the support now: the foot contact points within contact_height of the ground
  std::span<double> aux = state.aux;
  double* flags = aux.data() + BalanceAux::kHull + 2 * contacts_.size();
  for (size_t k = 0; k < contacts_.size(); ++k) flags[k] = InSupport(kin_, k, nullptr) ? 1.0 : 0.0;
  SupportPolygon(kin_, flags, hull_);

  // the wanted CoM acceleration −k_p (c − c_ref) − k_d ċ, realised by the linear inverted
  // pendulum c̈ = ω0² (c − p): the pivot p = c + (k_p (c − c_ref) + k_d ċ)/ω0²
  const Eigen::Vector2d c = Xy(com);
  Eigen::Vector2d cop = c, pivot = c;
  double margin = 0.0;
  if (!hull_.empty()) {
    const double omega0_sq = gravity_ / std::max(com.z(), 1e-3);
    const Eigen::Vector2d error =
        c - Centroid(hull_) - Eigen::Vector2d(settings_.reference.x, settings_.reference.y);
    pivot = c + (settings_.stiffness * error + settings_.damping * Xy(com_vel)) / omega0_sq;
    cop = ClampToPolygon(hull_, pivot, settings_.cop_margin);
    margin = SignedDistance(hull_, c);
  }
  if (settings_.strategy == Strategy::kAnkle) pivot = cop;

  for (int k = 0; k < 3; ++k) {
    aux[BalanceAux::kCom + k] = com[k];
    aux[BalanceAux::kComVel + k] = com_vel[k];
  }
  aux[BalanceAux::kCop] = cop.x();
  aux[BalanceAux::kCop + 1] = cop.y();
  aux[BalanceAux::kCop + 2] = 0.0;
  aux[BalanceAux::kCopOffset] = cop.x() - c.x();
  aux[BalanceAux::kCopOffset + 1] = cop.y() - c.y();
  aux[BalanceAux::kCmpOffset] = pivot.x() - c.x();
  aux[BalanceAux::kCmpOffset + 1] = pivot.y() - c.y();
  aux[BalanceAux::kMargin] = margin;
  aux[BalanceAux::kHullCount] = static_cast<double>(hull_.size());
  for (size_t i = 0; i < contacts_.size(); ++i) {
    // padded with the last vertex, which leaves the polygon as it is
    const Eigen::Vector2d v = hull_.empty() ? c : hull_[std::min(i, hull_.size() - 1)];
    aux[BalanceAux::kHull + 2 * i] = v.x();
    aux[BalanceAux::kHull + 2 * i + 1] = v.y();
  }

  if (!torque_.bound()) return;
  // the plan's static torques τ = g(q) − Jᵀf at the current state
  forces_.clear();
  PlanForces(kin_, flags, com, hull_,
             {aux[BalanceAux::kCopOffset], aux[BalanceAux::kCopOffset + 1]},
             {aux[BalanceAux::kCmpOffset], aux[BalanceAux::kCmpOffset + 1]}, forces_);
  const size_t nv = static_cast<size_t>(m.nv);
  double* g = tau_.data();
  double* jf = tau_.data() + nv;
  sdk::GeneralizedGravity<double>(
      m, body.q.data(), Eigen::Vector3d(ctx.gravity.x, ctx.gravity.y, ctx.gravity.z), ws_, g);
  std::fill(jf, jf + nv, 0.0);
  sdk::AddGeneralizedForce(m, body.q.data(), forces_, ws_, jf);
  std::span<double> tau = commands[torque_];
  for (size_t i = 0; i < nv; ++i) tau[i] += g[i] - jf[i];
}

sdk::Status StaticBalance::SetLiveParam(std::string_view name, const sdk::Value& value) {
  if (name == "reference") {
    settings_.reference = std::get<glm::dvec2>(value);
  } else if (name == "stiffness") {
    settings_.stiffness = std::get<double>(value);
  } else if (name == "damping") {
    settings_.damping = std::get<double>(value);
  } else {
    return sdk::Status::Error("parameter '" + std::string(name) + "' cannot change while running");
  }
  return sdk::Status::Ok();
}

void StaticBalance::DescribeInterface(sdk::Interface& out) {
  auto vec3 = [](int at) {
    return [at](sdk::ConstStateView s, sdk::ProbeValue& v) {
      v.data.assign(s.aux.begin() + at, s.aux.begin() + at + 3);
      v.shape = {3};
    };
  };
  out.probes.push_back(
      {"com", "The character's centre of mass (3, world, m).", vec3(BalanceAux::kCom), true});
  out.probes.push_back({"com_velocity", "The centre of mass's velocity (3, world, m/s).",
                        vec3(BalanceAux::kComVel), false});
  out.probes.push_back({"cop", "The planned centre of pressure (3, world, m; on the ground z = 0).",
                        vec3(BalanceAux::kCop), true});
  const size_t n = contacts_.size();
  out.probes.push_back(
      {"support",
       "The support polygon (n × 3, world, m, n = the feet's contact points): its vertices "
       "counter-clockwise on the ground, padded by repeating the last; all at the CoM's "
       "projection while no foot touches.",
       [n](sdk::ConstStateView s, sdk::ProbeValue& v) {
         v.data.clear();
         for (size_t i = 0; i < n; ++i) {
           v.data.insert(v.data.end(), {s.aux[BalanceAux::kHull + 2 * i],
                                        s.aux[BalanceAux::kHull + 2 * i + 1], 0.0});
         }
         v.shape = {static_cast<int64_t>(n), 3};
       },
       true});
  out.probes.push_back({"margin",
                        "Signed distance of the CoM's ground projection to the support polygon's "
                        "edge (m): positive inside; 0 while no foot touches.",
                        [](sdk::ConstStateView s, sdk::ProbeValue& v) {
                          v.data = {s.aux[BalanceAux::kMargin]};
                          v.shape = {};
                        },
                        true});
}

void StaticBalance::Draw(sdk::ConstStateView state, sdk::DrawList& out) const {
  const std::span<const double> aux = state.aux;
  const size_t n = static_cast<size_t>(aux[BalanceAux::kHullCount]);
  const double z = 0.003;  // just above the ground, so the floor does not hide it
  const sdk::Color edge{0.15, 0.55, 0.95, 1.0}, cop{0.95, 0.3, 0.2, 1.0}, com{0.2, 0.8, 0.3, 1.0};
  for (size_t i = 0; i < n; ++i) {
    const size_t j = (i + 1) % n;
    // thin capsules, not lines: a line's width is in pixels for viewers but metres for tracers
    out.Capsule({aux[BalanceAux::kHull + 2 * i], aux[BalanceAux::kHull + 2 * i + 1], z},
                {aux[BalanceAux::kHull + 2 * j], aux[BalanceAux::kHull + 2 * j + 1], z}, 0.004,
                edge);
  }
  if (n == 0) return;
  out.Sphere({aux[BalanceAux::kCop], aux[BalanceAux::kCop + 1], z}, 0.012, cop);
  out.Sphere({aux[BalanceAux::kCom], aux[BalanceAux::kCom + 1], z}, 0.012, com);
}

}  // namespace choreo::balance
