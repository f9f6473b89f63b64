// The actuated DOFs of a character (dofs.h).
#include "dofs.h"

#include <Eigen/Geometry>
#include <cmath>
#include <set>
#include <sstream>

#include "choreo/sdk/character_interface.h"
#include "choreo/sdk/object.h"
#include "choreo/sdk/status.h"

namespace choreo::antagonistic {
namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::Matrix3d Hat(const Eigen::Vector3d& w) {
  Eigen::Matrix3d m;
  m << 0.0, -w.z(), w.y(), w.z(), 0.0, -w.x(), -w.y(), w.x(), 0.0;
  return m;
}

// the rotation vector of a unit quaternion (w, x, y, z), angle in [0, π]
Eigen::Vector3d LogOf(const double* wxyz) {
  Eigen::Quaterniond q(wxyz[0], wxyz[1], wxyz[2], wxyz[3]);
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const Eigen::Vector3d xyz = q.vec();
  const double s = xyz.norm();
  if (s < 1e-12) return 2.0 * xyz;  // first order: φ = 2·(x, y, z)
  return xyz * (2.0 * std::atan2(s, q.w()) / s);
}

std::string Num(double x) {
  std::ostringstream s;
  s.precision(6);
  s << x;
  return s.str();
}

std::string JointList(const sdk::CharacterModel& model) {
  std::string names;
  for (const sdk::Body& b : model.bodies) {
    const sdk::JointType t = b.joint.type;
    if (t == sdk::JointType::kFixed || t == sdk::JointType::kFree ||
        t == sdk::JointType::kFreeEuler) {
      continue;
    }
    names += (names.empty() ? "" : ", ") + b.joint.name;
  }
  return names;
}

}  // namespace

std::vector<double> PerDof(const std::vector<double>& values, size_t n, const std::string& who,
                           const char* name, double fallback) {
  if (values.empty()) return std::vector<double>(n, fallback);
  if (values.size() == 1) return std::vector<double>(n, values[0]);
  if (values.size() != n) {
    throw sdk::Error(who + ": parameter '" + name + "' has " + std::to_string(values.size()) +
                     " values; it drives " + std::to_string(n) + " DOFs (one value = every DOF)");
  }
  return values;
}

void ApplySetPoints(DofMap& map, const std::vector<double>& low, const std::vector<double>& high,
                    const std::string& who) {
  const size_t n = map.size();
  const std::vector<double> lows = PerDof(low, n, who, "low_set_point", NAN);
  const std::vector<double> highs = PerDof(high, n, who, "high_set_point", NAN);
  for (size_t d = 0; d < n; ++d) {
    const Dof& dof = map.dofs()[d];
    map.SetSetPoints(d, {std::isnan(lows[d]) ? dof.set_points.low : lows[d],
                         std::isnan(highs[d]) ? dof.set_points.high : highs[d]});
    if (!(dof.set_points.low < dof.lower) || !(dof.set_points.high > dof.upper)) {
      throw sdk::Error(who + ": DOF '" + dof.name + "': set points (" + Num(dof.set_points.low) +
                       ", " + Num(dof.set_points.high) +
                       ") rad must lie outside its joint range [" + Num(dof.lower) + ", " +
                       Num(dof.upper) + "] rad (low < lower limit, high > upper limit)");
    }
  }
}

std::function<void(sdk::ConstStateView, sdk::ProbeValue&)> AuxColumn(size_t n, size_t stride,
                                                                     size_t slot) {
  return [n, stride, slot](sdk::ConstStateView s, sdk::ProbeValue& v) {
    v.data.resize(n);
    for (size_t d = 0; d < n; ++d) v.data[d] = s.aux[stride * d + slot];
    v.shape = {static_cast<int64_t>(n)};
  };
}

Eigen::Matrix3d RightJacobian(const Eigen::Vector3d& phi) {
  const double a = phi.norm();
  const Eigen::Matrix3d K = Hat(phi);
  if (a < 1e-6) return Eigen::Matrix3d::Identity() - 0.5 * K + K * K / 6.0;
  return Eigen::Matrix3d::Identity() - (1.0 - std::cos(a)) / (a * a) * K +
         (a - std::sin(a)) / (a * a * a) * K * K;
}

Eigen::Matrix3d RightJacobianInverse(const Eigen::Vector3d& phi) {
  const double a = phi.norm();
  const Eigen::Matrix3d K = Hat(phi);
  if (a < 1e-6) return Eigen::Matrix3d::Identity() + 0.5 * K + K * K / 12.0;
  return Eigen::Matrix3d::Identity() + 0.5 * K +
         (1.0 / (a * a) - (1.0 + std::cos(a)) / (2.0 * a * std::sin(a))) * K * K;
}

void DofMap::AddJoint(const sdk::CharacterModel& model, int body, int component) {
  const sdk::Body& b = model.bodies[static_cast<size_t>(body)];
  const sdk::Joint& j = b.joint;
  const int q0 = model.q_index[static_cast<size_t>(body)];
  const int v0 = model.v_index[static_cast<size_t>(body)];
  auto add = [&](int k, const std::string& suffix, int ball_component) {
    Dof d;
    d.name = j.name + suffix;
    d.body = body;
    d.component = ball_component;
    d.q = ball_component >= 0 ? q0 : q0 + k;
    d.v = v0 + k;
    if (!j.lower.empty()) {
      d.lower = j.lower[static_cast<size_t>(k)];
      d.upper = j.upper[static_cast<size_t>(k)];
    } else {
      d.lower = -kPi;
      d.upper = kPi;
    }
    // G2: set points half a radian past the limits
    d.set_points = {d.lower - 0.5, d.upper + 0.5};
    dofs_.push_back(d);
    if (ball_component >= 0) {
      Ball* ball = nullptr;
      for (Ball& x : balls_) {
        if (x.q == q0) ball = &x;
      }
      if (!ball) {
        balls_.push_back({q0, v0, {-1, -1, -1}});
        ball = &balls_.back();
      }
      ball->dof[ball_component] = static_cast<int>(dofs_.size()) - 1;
    }
  };
  switch (j.type) {
    case sdk::JointType::kRevolute:
    case sdk::JointType::kPrismatic:
      add(0, "", -1);
      break;
    case sdk::JointType::kEuler3:
      for (int k = 0; k < 3; ++k) {
        if (component < 0 || component == k) add(k, ":" + std::to_string(k), -1);
      }
      break;
    case sdk::JointType::kBall: {
      static const char* kAxes[3] = {":x", ":y", ":z"};
      for (int k = 0; k < 3; ++k) {
        if (component < 0 || component == k) add(k, kAxes[k], k);
      }
      break;
    }
    default:
      break;
  }
}

DofMap::DofMap(const sdk::CharacterModel& model, std::string_view joints, const std::string& who) {
  const std::vector<std::string> names = sdk::SplitNames(joints);
  if (names.empty()) {
    for (size_t b = 0; b < model.bodies.size(); ++b) {
      const sdk::JointType t = model.bodies[b].joint.type;
      if (t == sdk::JointType::kFree || t == sdk::JointType::kFreeEuler) continue;
      AddJoint(model, static_cast<int>(b), -1);
    }
  }
  std::set<std::string> seen;
  for (const std::string& name : names) {
    const size_t colon = name.find(':');
    const std::string joint = name.substr(0, colon);
    const int body = model.FindJoint(joint);
    const sdk::JointType type =
        body >= 0 ? model.bodies[static_cast<size_t>(body)].joint.type : sdk::JointType::kFixed;
    const bool root = type == sdk::JointType::kFree || type == sdk::JointType::kFreeEuler;
    if (body < 0 || root || type == sdk::JointType::kFixed) {
      throw sdk::Error(who + ": parameter 'joints': '" + name + "' " +
                       (root       ? "is the root, which carries no joint torque"
                        : body < 0 ? "is not a joint of character '" + model.name + "'"
                                   : "is a fixed joint") +
                       " (allowed: " + JointList(model) + ")");
    }
    int component = -1;
    if (colon != std::string::npos) {
      const std::string suffix = name.substr(colon + 1);
      if (type == sdk::JointType::kBall) {
        component = suffix == "x" ? 0 : suffix == "y" ? 1 : suffix == "z" ? 2 : -2;
      } else if (type == sdk::JointType::kEuler3) {
        component = suffix == "0" ? 0 : suffix == "1" ? 1 : suffix == "2" ? 2 : -2;
      } else {
        component = -2;
      }
      if (component == -2) {
        throw sdk::Error(who + ": parameter 'joints': '" + name + "': joint '" + joint + "' (" +
                         std::string(sdk::JointTypeName(type)) + ") has " +
                         (type == sdk::JointType::kBall     ? "components :x, :y, :z"
                          : type == sdk::JointType::kEuler3 ? "components :0, :1, :2"
                                                            : "one coordinate, named without ':'"));
      }
    }
    const size_t before = dofs_.size();
    AddJoint(model, body, component);
    for (size_t i = before; i < dofs_.size(); ++i) {
      if (!seen.insert(dofs_[i].name).second) {
        throw sdk::Error(who + ": parameter 'joints': '" + dofs_[i].name + "' is named twice");
      }
    }
  }
}

int DofMap::Find(std::string_view name) const {
  for (size_t i = 0; i < dofs_.size(); ++i) {
    if (dofs_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

void DofMap::Angles(const double* q, const double* v, double* theta, double* theta_dot) const {
  for (size_t i = 0; i < dofs_.size(); ++i) {
    const Dof& d = dofs_[i];
    if (d.component >= 0) continue;
    theta[i] = q[d.q];
    theta_dot[i] = v ? v[d.v] : 0.0;
  }
  for (const Ball& b : balls_) {
    const Eigen::Vector3d phi = LogOf(q + b.q);
    Eigen::Vector3d rate = Eigen::Vector3d::Zero();
    if (v) rate = RightJacobianInverse(phi) * Eigen::Vector3d(v[b.v], v[b.v + 1], v[b.v + 2]);
    for (int k = 0; k < 3; ++k) {
      if (b.dof[k] < 0) continue;
      theta[b.dof[k]] = phi[k];
      theta_dot[b.dof[k]] = rate[k];
    }
  }
}

void DofMap::SetAngles(const double* theta, double* q) const {
  for (size_t i = 0; i < dofs_.size(); ++i) {
    if (dofs_[i].component < 0) q[dofs_[i].q] = theta[i];
  }
  for (const Ball& b : balls_) {
    Eigen::Vector3d phi = LogOf(q + b.q);
    for (int k = 0; k < 3; ++k) {
      if (b.dof[k] >= 0) phi[k] = theta[b.dof[k]];
    }
    const double a = phi.norm();
    const Eigen::Quaterniond r = a < 1e-12 ? Eigen::Quaterniond::Identity()
                                           : Eigen::Quaterniond(Eigen::AngleAxisd(a, phi / a));
    q[b.q] = r.w(), q[b.q + 1] = r.x(), q[b.q + 2] = r.y(), q[b.q + 3] = r.z();
  }
}

void DofMap::AddTorques(const double* q, const double* torque, double* tau) const {
  for (size_t i = 0; i < dofs_.size(); ++i) {
    if (dofs_[i].component < 0) tau[dofs_[i].v] += torque[i];
  }
  for (const Ball& b : balls_) {
    Eigen::Vector3d t = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) {
      if (b.dof[k] >= 0) t[k] = torque[b.dof[k]];
    }
    // power: τ_θ·φ̇ = τ_θ·J_r⁻¹ω, so the torque on ω is J_r⁻ᵀ τ_θ
    const Eigen::Vector3d w = RightJacobianInverse(LogOf(q + b.q)).transpose() * t;
    for (int k = 0; k < 3; ++k) tau[b.v + k] += w[k];
  }
}

void DofMap::LoadsOnDofs(const double* q, const double* load, double* out) const {
  for (size_t i = 0; i < dofs_.size(); ++i) {
    if (dofs_[i].component < 0) out[i] = load[dofs_[i].v];
  }
  for (const Ball& b : balls_) {
    // E_θ·φ̇ = E_ω·ω = E_ω·J_r φ̇, so E_θ = J_rᵀ E_ω
    const Eigen::Vector3d e = RightJacobian(LogOf(q + b.q)).transpose() *
                              Eigen::Vector3d(load[b.v], load[b.v + 1], load[b.v + 2]);
    for (int k = 0; k < 3; ++k) {
      if (b.dof[k] >= 0) out[b.dof[k]] = e[k];
    }
  }
}

}  // namespace choreo::antagonistic
