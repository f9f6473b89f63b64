// Inverse kinematics: Levenberg–Marquardt damped least squares with joint limits as an active
// set, and the analytic two-bone limb solver (see ik.h).
#include "choreo/sdk/ik.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <sstream>
#include <string_view>

#include "choreo/sdk/bvh.h"
#include "choreo/sdk/manifold.h"
#include "number_text.h"

namespace choreo::sdk {
namespace {

using detail::Num;

constexpr double kPi = 3.14159265358979323846;

// ---- names ----

size_t EditDistance(std::string_view a, std::string_view b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                        std::tolower(static_cast<unsigned char>(b[j - 1]));
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (same ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

// "; did you mean 'a' or 'b'? the bodies are: x, y, z"
std::string BodyHint(const CharacterModel& model, std::string_view name) {
  std::vector<std::pair<size_t, std::string>> scored;
  for (const Body& b : model.bodies) scored.emplace_back(EditDistance(name, b.name), b.name);
  std::stable_sort(scored.begin(), scored.end(),
                   [](const auto& x, const auto& y) { return x.first < y.first; });
  const size_t close = std::max<size_t>(2, name.size() / 3);
  std::string out;
  std::vector<std::string> near;
  for (const auto& [d, n] : scored) {
    if (d <= close && near.size() < 3) near.push_back(n);
  }
  if (!near.empty()) {
    out += "; did you mean ";
    for (size_t i = 0; i < near.size(); ++i) {
      out += (i == 0 ? "'" : (i + 1 == near.size() ? "' or '" : "', '")) + near[i];
    }
    out += "'?";
  }
  out += " The bodies of character '" + model.name + "' are: ";
  for (size_t i = 0; i < model.bodies.size(); ++i) {
    out += (i ? ", " : "") + model.bodies[i].name;
  }
  return out;
}

// ---- rotations ----

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// the rotation vector φ with exp([φ]×) = R
Eigen::Vector3d RotationLog(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

// J_r⁻¹(φ): for E = exp([φ]×), dφ = J_r⁻¹(φ) · (E⁻¹ dE)ˇ (Solà et al., "A micro Lie theory")
Eigen::Matrix3d RightJacobianInverse(const Eigen::Vector3d& phi) {
  const double t2 = phi.squaredNorm();
  const Eigen::Matrix3d K = Skew(phi);
  double c;
  if (t2 < 1e-8) {
    c = 1.0 / 12.0 + t2 / 720.0;
  } else {
    const double t = std::sqrt(t2);
    const double s = std::sin(t);
    // near π the series has a pole; the first-order term alone still gives a descent direction
    c = std::fabs(s) < 1e-6 ? 0.0 : 1.0 / t2 - (1.0 + std::cos(t)) / (2.0 * t * s);
  }
  return Eigen::Matrix3d::Identity() + 0.5 * K + c * K * K;
}

bool IsRoot(const Body& body) {
  return body.parent == -1 &&
         (body.joint.type == JointType::kFree || body.joint.type == JointType::kFreeEuler);
}

// ---- the least-squares problem ----

struct Problem {
  const CharacterModel& model;
  const std::vector<IkTarget>& targets;
  const IkOptions& options;
  IkWorkspace& ws;
  int rows = 0;
  int cols = 0;
};

// residuals at q into `residual` (weighted) and the report (unweighted); with `jacobian`, the
// weighted Jacobian of the residual's decrease (A in A δ ≈ e) into ws.jacobian. Returns ½|e|².
double Evaluate(Problem& p, const double* q, bool jacobian, Eigen::VectorXd& residual) {
  IkWorkspace& ws = p.ws;
  ForwardKinematics(p.model, q, ws.kin);
  IkReport& rep = ws.report;
  rep.max_position_residual = rep.max_orientation_residual = 0.0;
  if (jacobian) ws.jacobian.setZero();
  int row = 0;
  const double s = p.options.orientation_scale;
  for (size_t t = 0; t < p.targets.size(); ++t) {
    const IkTarget& target = p.targets[t];
    const Pose<double>& pose = ws.kin.body[static_cast<size_t>(target.body)];
    const Eigen::Vector3d x = pose.p + pose.R * target.point;
    const Eigen::Vector3d dx = target.position - x;
    residual.segment<3>(row) = target.weight * dx;
    rep.position_residual[t] = dx.norm();
    rep.max_position_residual = std::max(rep.max_position_residual, rep.position_residual[t]);
    Eigen::Vector3d phi = Eigen::Vector3d::Zero();
    if (target.has_orientation) {
      phi = RotationLog(target.orientation.toRotationMatrix() * pose.R.transpose());
      residual.segment<3>(row + 3) = target.weight * s * phi;
      rep.orientation_residual[t] = phi.norm();
      rep.max_orientation_residual =
          std::max(rep.max_orientation_residual, rep.orientation_residual[t]);
    }
    if (jacobian) {
      const Eigen::Matrix3d Jri =
          target.has_orientation ? RightJacobianInverse(phi) : Eigen::Matrix3d::Identity();
      for (int j = 0; j < p.cols; ++j) {
        if (!ws.relevant[t * static_cast<size_t>(p.cols) + static_cast<size_t>(j)]) continue;
        const size_t i = static_cast<size_t>(ws.columns[static_cast<size_t>(j)]);
        const Eigen::Vector3d& a = ws.kin.axis[i];
        if (ws.kin.rotational[i]) {
          const Eigen::Vector3d& o = ws.kin.body[static_cast<size_t>(ws.kin.velocity_body[i])].p;
          ws.jacobian.block<3, 1>(row, j) = target.weight * a.cross(x - o);
          if (target.has_orientation) {
            ws.jacobian.block<3, 1>(row + 3, j) = (target.weight * s) * (Jri * a);
          }
        } else {
          ws.jacobian.block<3, 1>(row, j) = target.weight * a;
        }
      }
    }
    row += target.has_orientation ? 6 : 3;
  }
  return 0.5 * residual.squaredNorm();
}

bool Converged(const Problem& p) {
  const IkReport& rep = p.ws.report;
  return rep.max_position_residual <= p.options.tolerance &&
         rep.max_orientation_residual <= p.options.orientation_tolerance;
}

// one damped step with the limits as an active set: a column whose step would cross its limit is
// held on the limit and the others are solved again, until no step crosses one
void DampedStep(Problem& p, const double* q, double lambda) {
  IkWorkspace& ws = p.ws;
  const int n = p.cols, m = p.rows;
  std::fill(ws.fixed.begin(), ws.fixed.end(), 0);
  ws.step.setZero();
  for (int pass = 0; pass <= n; ++pass) {
    // free columns only; fixed ones contribute their known move to the right-hand side
    ws.jacobian_free = ws.jacobian;
    ws.rhs = ws.residual;
    for (int j = 0; j < n; ++j) {
      if (!ws.fixed[static_cast<size_t>(j)]) continue;
      ws.rhs.noalias() -= ws.jacobian.col(j) * ws.step[j];
      ws.jacobian_free.col(j).setZero();
    }
    if (m <= n) {
      ws.normal.noalias() = ws.jacobian_free * ws.jacobian_free.transpose();
      ws.normal.diagonal().array() += lambda;
      ws.llt.compute(ws.normal);
      ws.y = ws.llt.solve(ws.rhs);
      ws.delta.noalias() = ws.jacobian_free.transpose() * ws.y;
    } else {
      ws.normal.noalias() = ws.jacobian_free.transpose() * ws.jacobian_free;
      ws.normal.diagonal().array() += lambda;
      ws.llt.compute(ws.normal);
      ws.y.noalias() = ws.jacobian_free.transpose() * ws.rhs;
      ws.delta = ws.llt.solve(ws.y);
    }
    bool clamped = false;
    for (int j = 0; j < n; ++j) {
      const size_t jj = static_cast<size_t>(j);
      if (ws.fixed[jj]) continue;
      ws.step[j] = ws.delta[j];
      const int qi = ws.column_q[jj];
      if (qi < 0) continue;
      const double next = q[qi] + ws.step[j];
      if (next < ws.column_lower[jj] || next > ws.column_upper[jj]) {
        const double bound = next < ws.column_lower[jj] ? ws.column_lower[jj] : ws.column_upper[jj];
        ws.step[j] = bound - q[qi];
        ws.fixed[jj] = 1;
        clamped = true;
      }
    }
    if (!clamped) break;
  }
}

// q_try = q ⊕ step, then every limited coordinate exactly within its limits
void TryStep(Problem& p, const double* q) {
  IkWorkspace& ws = p.ws;
  const int nq = p.model.nq;
  ws.q_try = Eigen::Map<const Eigen::VectorXd>(q, nq);
  ws.full_step.setZero(p.model.nv);
  for (int j = 0; j < p.cols; ++j) ws.full_step[ws.columns[static_cast<size_t>(j)]] = ws.step[j];
  Integrate(p.model, ws.q_try.data(), ws.full_step.data(), 1.0);
  for (int j = 0; j < p.cols; ++j) {
    const size_t jj = static_cast<size_t>(j);
    const int qi = ws.column_q[jj];
    if (qi >= 0) ws.q_try[qi] = std::clamp(ws.q_try[qi], ws.column_lower[jj], ws.column_upper[jj]);
  }
}

// ---- two-bone helpers ----

// the poses of the chain's three bodies and of their joint frames, walking the path from the root
struct LimbPoses {
  Pose<double> upper, lower, end;
  Eigen::Matrix3d upper_R0, lower_R0;
};

void WalkLimb(const CharacterModel& model, const TwoBoneChain& chain, const double* q,
              LimbPoses& out) {
  Pose<double> parent, pose;
  Eigen::Matrix3d R0;
  for (const int b : chain.path) {
    const Body& body = model.bodies[static_cast<size_t>(b)];
    StepBodyPose(body, body.orientation.toRotationMatrix(),
                 q + model.q_index[static_cast<size_t>(b)], parent, pose, &R0);
    if (b == chain.upper) {
      out.upper = pose;
      out.upper_R0 = R0;
    } else if (b == chain.lower) {
      out.lower = pose;
      out.lower_R0 = R0;
    }
    parent = pose;
  }
  out.end = pose;
}

double WrapPi(double a) {
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a < 0.0) a += 2.0 * kPi;
  return a - kPi;
}

// writes a new local rotation into an euler3 or ball joint; euler angles nearest the current ones
// and clamped to the limits (returns true when a limit clamped)
bool SetJointRotation(const Body& body, const Eigen::Matrix3d& local, double* qb) {
  const Joint& j = body.joint;
  Eigen::Quaterniond quat(local);
  quat.normalize();
  if (j.type == JointType::kBall) {
    const Eigen::Vector4d old(qb[0], qb[1], qb[2], qb[3]);
    Eigen::Vector4d nq(quat.w(), quat.x(), quat.y(), quat.z());
    if (nq.dot(old) < 0.0) nq = -nq;  // the same rotation, on the hemisphere of the old one
    for (int k = 0; k < 4; ++k) qb[k] = nq[k];
    return false;
  }
  const Eigen::Vector3d hint(qb[0], qb[1], qb[2]);
  Eigen::Vector3d angles = QuaternionToEuler(j.axes, quat, hint);
  bool limited = false;
  for (int k = 0; k < 3; ++k) {
    if (!j.lower.empty()) {
      const double c =
          std::clamp(angles[k], j.lower[static_cast<size_t>(k)], j.upper[static_cast<size_t>(k)]);
      limited = limited || c != angles[k];
      angles[k] = c;
    }
    qb[k] = angles[k];
  }
  return limited;
}

}  // namespace

// ---- targets ----

Result<std::vector<IkTarget>> ResolveIkTargets(const CharacterModel& model,
                                               const std::vector<IkTargetSpec>& targets) {
  std::vector<std::string> problems;
  std::vector<IkTarget> out;
  out.reserve(targets.size());
  for (size_t i = 0; i < targets.size(); ++i) {
    const IkTargetSpec& spec = targets[i];
    const std::string at = "IK target " + std::to_string(i) + " (body '" + spec.body + "')";
    IkTarget t;
    t.body = model.FindBody(spec.body);
    if (t.body < 0) {
      problems.push_back("IK target " + std::to_string(i) + ": body '" + spec.body +
                         "' is not a body of character '" + model.name + "'" +
                         BodyHint(model, spec.body));
    }
    t.point = spec.point;
    t.position = spec.position;
    t.weight = spec.weight;
    t.has_orientation = spec.has_orientation;
    if (!spec.point.allFinite()) problems.push_back(at + ": point is not finite");
    if (!spec.position.allFinite()) problems.push_back(at + ": position is not finite");
    if (!(spec.weight > 0.0) || !std::isfinite(spec.weight)) {
      problems.push_back(at + ": weight " + Num(spec.weight) + " must be > 0 and finite");
    }
    if (spec.has_orientation) {
      const double norm = spec.orientation.coeffs().norm();
      if (!(norm > 1e-12) || !std::isfinite(norm)) {
        problems.push_back(at + ": orientation quaternion has norm " + Num(norm) +
                           "; give a rotation (w, x, y, z) with a non-zero norm");
      } else {
        t.orientation = spec.orientation.normalized();
      }
    }
    out.push_back(t);
  }
  if (!problems.empty()) {
    std::string msg = "inverse kinematics on character '" + model.name +
                      "': " + std::to_string(problems.size()) + " bad target" +
                      (problems.size() == 1 ? "" : "s") + ":";
    for (const std::string& p : problems) msg += "\n  " + p;
    return Status::Error(msg);
  }
  return out;
}

// ---- damped least squares ----

const IkReport& SolveIk(const CharacterModel& model, const std::vector<IkTarget>& targets,
                        const IkOptions& options, double* q, IkWorkspace& ws) {
  CHOREO_ASSERT(options.active.empty() || options.active.size() == static_cast<size_t>(model.nv),
                "IkOptions::active must have nv entries or none");
  IkReport& rep = ws.report;
  const size_t nt = targets.size();
  rep.position_residual.assign(nt, 0.0);
  rep.orientation_residual.assign(nt, 0.0);
  rep.iterations = 0;
  rep.converged = rep.reachable = rep.stalled = false;
  rep.coordinates_at_limit = 0;

  // the velocities being solved for: active ones that move at least one target
  ws.columns.clear();
  ws.column_q.clear();
  ws.column_lower.clear();
  ws.column_upper.clear();
  ws.column_body.clear();
  for (size_t b = 0; b < model.bodies.size(); ++b) {
    const Body& body = model.bodies[b];
    const int nvj = JointNv(body.joint.type);
    bool moves_target = false;
    for (const IkTarget& t : targets) {
      CHOREO_ASSERT(t.body >= 0 && t.body < static_cast<int>(model.bodies.size()),
                    "IkTarget::body out of range");
      moves_target = moves_target || IsAncestorOrSelf(model, static_cast<int>(b), t.body);
    }
    if (!moves_target) continue;
    for (int k = 0; k < nvj; ++k) {
      const int i = model.v_index[b] + k;
      const bool active = options.active.empty() ? (options.move_root || !IsRoot(body))
                                                 : options.active[static_cast<size_t>(i)] != 0;
      if (!active) continue;
      ws.columns.push_back(i);
      ws.column_body.push_back(static_cast<int>(b));
      const bool limited = !body.joint.lower.empty();
      ws.column_q.push_back(limited ? model.q_index[b] + k : -1);
      ws.column_lower.push_back(limited ? body.joint.lower[static_cast<size_t>(k)] : 0.0);
      ws.column_upper.push_back(limited ? body.joint.upper[static_cast<size_t>(k)] : 0.0);
    }
  }
  Problem p{model, targets, options, ws};
  p.cols = static_cast<int>(ws.columns.size());
  for (const IkTarget& t : targets) p.rows += t.has_orientation ? 6 : 3;
  ws.relevant.assign(nt * static_cast<size_t>(p.cols), 0);
  for (size_t t = 0; t < nt; ++t) {
    for (int j = 0; j < p.cols; ++j) {
      const int b = ws.column_body[static_cast<size_t>(j)];
      ws.relevant[t * static_cast<size_t>(p.cols) + static_cast<size_t>(j)] =
          IsAncestorOrSelf(model, b, targets[t].body) ? 1 : 0;
    }
  }
  ws.fixed.assign(static_cast<size_t>(p.cols), 0);
  ws.residual.resize(p.rows);
  ws.residual_try.resize(p.rows);
  ws.jacobian.resize(p.rows, p.cols);
  ws.step.resize(p.cols);

  // a start outside the limits is projected onto them
  for (int j = 0; j < p.cols; ++j) {
    const size_t jj = static_cast<size_t>(j);
    if (ws.column_q[jj] >= 0) {
      q[ws.column_q[jj]] = std::clamp(q[ws.column_q[jj]], ws.column_lower[jj], ws.column_upper[jj]);
    }
  }

  ws.q_start = Eigen::Map<const Eigen::VectorXd>(q, model.nq);
  double cost = Evaluate(p, q, true, ws.residual);
  double lambda = -1.0, scale = 1.0;
  bool restarted = false;
  double best_cost = std::numeric_limits<double>::infinity();
  ws.q_best = Eigen::Map<const Eigen::VectorXd>(q, model.nq);
  while (!Converged(p) && p.cols > 0 && rep.iterations < options.max_iterations) {
    if (lambda < 0.0) {
      scale = std::max(1e-12, ws.jacobian.colwise().squaredNorm().maxCoeff());
      lambda = options.initial_damping * scale;
    }
    // try steps until one lowers the cost, or the damping says no step can
    bool accepted = false;
    double improvement = 0.0;
    while (rep.iterations < options.max_iterations) {
      ++rep.iterations;
      DampedStep(p, q, lambda);
      TryStep(p, q);
      const double trial = Evaluate(p, ws.q_try.data(), false, ws.residual_try);
      if (trial < cost) {
        improvement = (cost - trial) / cost;
        for (int k = 0; k < model.nq; ++k) q[k] = ws.q_try[k];
        lambda = std::max(lambda * 0.1, 1e-20 * scale);
        accepted = true;
        break;
      }
      lambda *= 10.0;
      if (lambda > 1e12 * scale) break;
    }
    cost = Evaluate(p, q, true, ws.residual);
    if (accepted && improvement > 1e-14) continue;
    if (Converged(p) || rep.iterations >= options.max_iterations) break;
    // a minimum above the tolerance
    if (cost < best_cost) {
      best_cost = cost;
      ws.q_best = Eigen::Map<const Eigen::VectorXd>(q, model.nq);
    }
    // a limb stretched straight on a limit (a knee at 0) is a saddle that first-order steps
    // cannot leave: once, move every coordinate sitting on a limit a quarter of its range
    // inwards and go on
    bool moved = false;
    if (!restarted) {
      restarted = true;
      // from the start again (the first descent may have turned the limb where bending it no
      // longer helps), with its coordinates on limits moved inwards; else from here
      bool start_on_limit = false;
      for (int j = 0; j < p.cols; ++j) {
        const size_t jj = static_cast<size_t>(j);
        const int qi = ws.column_q[jj];
        if (qi >= 0 &&
            (ws.q_start[qi] <= ws.column_lower[jj] || ws.q_start[qi] >= ws.column_upper[jj])) {
          start_on_limit = true;
        }
      }
      if (start_on_limit) {
        for (int k = 0; k < model.nq; ++k) q[k] = ws.q_start[k];
      }
      for (int j = 0; j < p.cols; ++j) {
        const size_t jj = static_cast<size_t>(j);
        const int qi = ws.column_q[jj];
        if (qi < 0) continue;
        const double lo = ws.column_lower[jj], hi = ws.column_upper[jj];
        const double inward = 0.25 * (hi - lo);
        if (inward <= 0.0) continue;
        if (q[qi] <= lo) {
          q[qi] = lo + inward;
          moved = true;
        } else if (q[qi] >= hi) {
          q[qi] = hi - inward;
          moved = true;
        }
      }
    }
    if (!moved) {
      rep.stalled = true;
      break;
    }
    cost = Evaluate(p, q, true, ws.residual);
    lambda = -1.0;
  }
  if (!Converged(p) && best_cost < cost) {
    for (int k = 0; k < model.nq; ++k) q[k] = ws.q_best[k];
    cost = Evaluate(p, q, false, ws.residual);
  }
  rep.converged = rep.reachable = Converged(p);
  if (rep.converged) rep.stalled = false;
  for (int j = 0; j < p.cols; ++j) {
    const size_t jj = static_cast<size_t>(j);
    const int qi = ws.column_q[jj];
    if (qi >= 0 && (q[qi] == ws.column_lower[jj] || q[qi] == ws.column_upper[jj])) {
      ++rep.coordinates_at_limit;
    }
  }
  return rep;
}

Result<IkSolution> InverseKinematics(const CharacterModel& model, const Eigen::VectorXd& q0,
                                     const std::vector<IkTargetSpec>& targets,
                                     const IkOptions& options) {
  const std::string who = "inverse kinematics on character '" + model.name + "'";
  if (q0.size() != model.nq) {
    return Status::Error(who + ": q0 has " + std::to_string(q0.size()) +
                         " values; the model has nq = " + std::to_string(model.nq) +
                         " coordinates (see its coordinate names)");
  }
  for (int k = 0; k < model.nq; ++k) {
    if (!std::isfinite(q0[k])) {
      return Status::Error(who + ": q0[" + std::to_string(k) + "] ('" +
                           model.CoordinateNames()[static_cast<size_t>(k)] + "') = " + Num(q0[k]) +
                           " is not finite");
    }
  }
  if (!options.active.empty() && options.active.size() != static_cast<size_t>(model.nv)) {
    return Status::Error(who + ": 'active' has " + std::to_string(options.active.size()) +
                         " entries; it needs one per velocity (nv = " + std::to_string(model.nv) +
                         ") or none");
  }
  if (options.max_iterations < 1) {
    return Status::Error(who + ": max_iterations = " + std::to_string(options.max_iterations) +
                         " must be ≥ 1");
  }
  if (!(options.tolerance > 0.0) || !(options.orientation_tolerance > 0.0)) {
    return Status::Error(who + ": tolerance " + Num(options.tolerance) + " m and orientation " +
                         "tolerance " + Num(options.orientation_tolerance) + " rad must be > 0");
  }
  Result<std::vector<IkTarget>> resolved = ResolveIkTargets(model, targets);
  if (!resolved.ok()) return resolved.status();
  IkSolution out;
  out.q = q0;
  IkWorkspace ws;
  out.report = SolveIk(model, resolved.value(), options, out.q.data(), ws);
  return out;
}

// ---- two-bone ----

Result<TwoBoneChain> ResolveTwoBoneChain(const CharacterModel& model, const std::string& upper,
                                         const std::string& lower, const std::string& end,
                                         const Eigen::Vector3d& end_point) {
  const std::string who = "two-bone chain " + upper + " → " + lower + " → " + end +
                          " on character '" + model.name + "'";
  TwoBoneChain chain;
  chain.upper = model.FindBody(upper);
  chain.lower = model.FindBody(lower);
  chain.end = model.FindBody(end);
  chain.end_point = end_point;
  const std::pair<int, const std::string*> named[] = {
      {chain.upper, &upper}, {chain.lower, &lower}, {chain.end, &end}};
  for (const auto& [index, name] : named) {
    if (index < 0) {
      return Status::Error(who + ": body '" + *name + "' does not exist" + BodyHint(model, *name));
    }
  }
  if (chain.upper == chain.lower || !IsAncestorOrSelf(model, chain.upper, chain.lower)) {
    return Status::Error(who + ": '" + lower + "' is not below '" + upper +
                         "'; the lower body must be a descendant of the upper one");
  }
  if (chain.lower == chain.end || !IsAncestorOrSelf(model, chain.lower, chain.end)) {
    return Status::Error(who + ": '" + end + "' is not below '" + lower +
                         "'; the end body must be a descendant of the lower one");
  }
  const JointType ut = model.bodies[static_cast<size_t>(chain.upper)].joint.type;
  const JointType lt = model.bodies[static_cast<size_t>(chain.lower)].joint.type;
  if (ut != JointType::kBall && ut != JointType::kEuler3) {
    return Status::Error(who + ": the upper joint of '" + upper + "' is " +
                         std::string(JointTypeName(ut)) + "; it must be ball or euler3");
  }
  if (lt != JointType::kRevolute && lt != JointType::kBall && lt != JointType::kEuler3) {
    return Status::Error(who + ": the lower joint of '" + lower + "' is " +
                         std::string(JointTypeName(lt)) + "; it must be revolute, ball or euler3");
  }
  for (int b = chain.end; b >= 0; b = model.bodies[static_cast<size_t>(b)].parent) {
    chain.path.push_back(b);
  }
  std::reverse(chain.path.begin(), chain.path.end());
  return chain;
}

TwoBoneReport SolveTwoBone(const CharacterModel& model, const TwoBoneChain& chain,
                           const Eigen::Vector3d& target, const Eigen::Vector3d& pole, double* q) {
  CHOREO_ASSERT(!chain.path.empty(), "SolveTwoBone: resolve the chain first (ResolveTwoBoneChain)");
  TwoBoneReport rep;
  rep.reachable = true;
  LimbPoses lp;
  WalkLimb(model, chain, q, lp);
  const Eigen::Vector3d A = lp.upper.p, B = lp.lower.p;
  const Eigen::Vector3d C = lp.end.p + lp.end.R * chain.end_point;
  const double d = (target - A).norm();

  // ---- the lower joint: the angle that puts the end at distance d from the upper joint ----
  const Body& lower = model.bodies[static_cast<size_t>(chain.lower)];
  double* ql = q + model.q_index[static_cast<size_t>(chain.lower)];
  Eigen::Vector3d n;
  if (lower.joint.type == JointType::kRevolute) {
    n = lp.lower_R0 * lower.joint.axis;
  } else if (chain.lower_axis.squaredNorm() > 0.0) {
    n = lp.lower.R * chain.lower_axis.normalized();
  } else {
    n = (B - A).cross(C - B);
    if (n.norm() <= 1e-9 * (B - A).norm() * (C - B).norm()) n = (B - A).cross(pole - A);
    if (n.norm() <= 1e-12) n = (B - A).unitOrthogonal();
  }
  n.normalize();
  const Eigen::Vector3d u = C - B;
  const Eigen::Vector3d u_par = u.dot(n) * n, u_perp = u - u_par;
  const Eigen::Vector3d w = B - A + u_par;
  const double a = w.dot(u_perp), b = w.dot(n.cross(u_perp));
  const double r = std::hypot(a, b);
  const double k = 0.5 * (d * d - w.squaredNorm() - u_perp.squaredNorm());
  double delta = 0.0;
  if (r > 1e-15) {
    // a cos Δ + b sin Δ = r cos(Δ − φ) = k
    double c = k / r;
    if (c > 1.0 || c < -1.0) {
      rep.reachable = false;  // farther than the stretched limb, or nearer than the folded one
      c = std::clamp(c, -1.0, 1.0);
    }
    const double phi = std::atan2(b, a), alpha = std::acos(c);
    const double candidates[2] = {WrapPi(phi + alpha), WrapPi(phi - alpha)};
    if (lower.joint.type == JointType::kRevolute && !lower.joint.lower.empty()) {
      const double lo = lower.joint.lower[0], hi = lower.joint.upper[0];
      double best = std::numeric_limits<double>::infinity(), best_clamped = 0.0;
      bool inside = false;
      for (const double cand : candidates) {
        for (const double turn : {0.0, 2.0 * kPi, -2.0 * kPi}) {
          const double theta = ql[0] + cand + turn;
          const bool ok = theta >= lo && theta <= hi;
          const double cost = std::fabs(cand + turn);
          if (ok && (!inside || cost < best)) {
            inside = true;
            best = cost;
            delta = cand + turn;
          } else if (!inside) {
            // outside: remember the candidate the limit clamps least
            const double clamped = std::clamp(theta, lo, hi);
            const double miss = std::fabs(clamped - theta);
            if (miss < best) {
              best = miss;
              best_clamped = clamped;
            }
          }
        }
      }
      if (!inside) {
        delta = best_clamped - ql[0];
        rep.limited = true;
        rep.reachable = false;
      }
    } else {
      delta = std::fabs(candidates[0]) <= std::fabs(candidates[1]) ? candidates[0] : candidates[1];
    }
  } else if (std::fabs((C - A).norm() - d) > 1e-12 * (1.0 + d)) {
    rep.reachable = false;  // the lower joint does not change the reach at all
  }
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(delta, n).toRotationMatrix();
  bool rewalk = false;
  if (lower.joint.type == JointType::kRevolute) {
    ql[0] += delta;
  } else {
    const Eigen::Matrix3d local = lp.lower_R0.transpose() * turn * lp.lower.R;
    if (SetJointRotation(lower, local, ql)) {
      rep.limited = true;
      rep.reachable = false;
      rewalk = true;  // the clamped angles no longer make the turn
    }
  }
  // the end after the lower joint turned about n through B (walked again only after a clamp)
  Eigen::Vector3d C1 = B + turn * (C - B);
  if (rewalk) {
    WalkLimb(model, chain, q, lp);
    C1 = lp.end.p + lp.end.R * chain.end_point;
  }

  // ---- the upper joint: turn the limb onto the target, then swing the knee into the pole plane
  const Eigen::Vector3d B1 = B;
  const Eigen::Vector3d to_target = target - A, to_end = C1 - A;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  if (to_target.norm() > 1e-12 && to_end.norm() > 1e-12) {
    R = Eigen::Quaterniond::FromTwoVectors(to_end, to_target).toRotationMatrix();
    const Eigen::Vector3d e = to_target.normalized();
    const Eigen::Vector3d knee = R * (B1 - A), p = pole - A;
    const Eigen::Vector3d knee_perp = knee - knee.dot(e) * e, p_perp = p - p.dot(e) * e;
    if (knee_perp.norm() > 1e-12 && p_perp.norm() > 1e-12) {
      const double psi = std::atan2(e.dot(knee_perp.cross(p_perp)), knee_perp.dot(p_perp));
      R = Eigen::AngleAxisd(psi, e).toRotationMatrix() * R;
    }
  }
  const Body& upper = model.bodies[static_cast<size_t>(chain.upper)];
  const Eigen::Matrix3d local = lp.upper_R0.transpose() * R * lp.upper.R;
  if (SetJointRotation(upper, local, q + model.q_index[static_cast<size_t>(chain.upper)])) {
    rep.limited = true;
    rep.reachable = false;
    WalkLimb(model, chain, q, lp);
    rep.residual = (lp.end.p + lp.end.R * chain.end_point - target).norm();
  } else {
    rep.residual = (A + R * (C1 - A) - target).norm();
  }
  return rep;
}

}  // namespace choreo::sdk
