// CharacterModel: validation, the coordinate layout, and integration on the joint manifold.
#include "choreo/sdk/character.h"

#include <cmath>
#include <set>
#include <sstream>

#include <Eigen/Eigenvalues>

#include "choreo/sdk/host.h"
#include "choreo/sdk/manifold.h"

#include "number_text.h"

namespace choreo::sdk {

std::string_view JointTypeName(JointType type) {
  switch (type) {
    case JointType::kFixed: return "fixed";
    case JointType::kRevolute: return "revolute";
    case JointType::kPrismatic: return "prismatic";
    case JointType::kBall: return "ball";
    case JointType::kEuler3: return "euler3";
    case JointType::kFree: return "free";
    case JointType::kFreeEuler: return "free_euler";
  }
  return "?";
}

int JointNq(JointType type) {
  switch (type) {
    case JointType::kFixed: return 0;
    case JointType::kRevolute:
    case JointType::kPrismatic: return 1;
    case JointType::kBall: return 4;
    case JointType::kEuler3: return 3;
    case JointType::kFree: return 7;
    case JointType::kFreeEuler: return 6;
  }
  return 0;
}

int JointNv(JointType type) {
  switch (type) {
    case JointType::kFixed: return 0;
    case JointType::kRevolute:
    case JointType::kPrismatic: return 1;
    case JointType::kBall:
    case JointType::kEuler3: return 3;
    case JointType::kFree:
    case JointType::kFreeEuler: return 6;
  }
  return 0;
}

namespace {

using detail::Num;

bool HasQuaternion(JointType t) { return t == JointType::kBall || t == JointType::kFree; }

// offset of the quaternion inside a joint's coordinates
int QuaternionOffset(JointType t) { return t == JointType::kFree ? 3 : 0; }

}  // namespace

void CharacterModel::Finalize() {
  nq = nv = 0;
  q_index.assign(bodies.size(), 0);
  v_index.assign(bodies.size(), 0);
  for (size_t b = 0; b < bodies.size(); ++b) {
    q_index[b] = nq;
    v_index[b] = nv;
    nq += JointNq(bodies[b].joint.type);
    nv += JointNv(bodies[b].joint.type);
  }
}

Status CharacterModel::Validate() {
  std::vector<std::string> problems;
  const std::string who = "character '" + name + "'" + (source.empty() ? "" : " (" + source + ")");
  if (bodies.empty()) problems.push_back("it has no bodies; at least one is needed");
  std::set<std::string> body_names, joint_names;
  for (size_t b = 0; b < bodies.size(); ++b) {
    const Body& body = bodies[b];
    const std::string at = "body " + std::to_string(b) + " '" + body.name + "'";
    if (body.name.empty()) problems.push_back("body " + std::to_string(b) + " has no name");
    if (!body_names.insert(body.name).second) {
      problems.push_back(at + ": the name is used by an earlier body; body names must be unique");
    }
    if (body.parent < -1 || body.parent >= static_cast<int>(b)) {
      problems.push_back(at + ": parent " + std::to_string(body.parent) +
                         " does not exist before it; allowed: -1 (the world) or 0.." +
                         std::to_string(static_cast<int>(b) - 1));
    }
    const Joint& j = body.joint;
    const std::string jat = at + ", joint '" + j.name + "' (" + std::string(JointTypeName(j.type)) + ")";
    if (j.type != JointType::kFixed) {
      if (j.name.empty()) problems.push_back(at + ": its " + std::string(JointTypeName(j.type)) + " joint has no name");
      if (!j.name.empty() && !joint_names.insert(j.name).second) {
        problems.push_back(jat + ": the joint name is used by an earlier joint; names must be unique");
      }
    }
    if ((j.type == JointType::kFree || j.type == JointType::kFreeEuler) && body.parent != -1) {
      // allowed by the maths, but MuJoCo refuses it and nothing needs it
      problems.push_back(jat + ": a " + std::string(JointTypeName(j.type)) +
                         " joint must connect to the world (parent -1), not to body " +
                         std::to_string(body.parent));
    }
    if (j.type == JointType::kRevolute || j.type == JointType::kPrismatic) {
      if (!(std::fabs(j.axis.norm() - 1.0) < 1e-9)) {
        problems.push_back(jat + ": axis (" + Num(j.axis.x()) + ", " + Num(j.axis.y()) + ", " +
                           Num(j.axis.z()) + ") is not a unit vector");
      }
    }
    if (j.type == JointType::kEuler3 || j.type == JointType::kFreeEuler) {
      for (size_t k = 0; k < 3; ++k) {
        if (!(std::fabs(j.axes[k].norm() - 1.0) < 1e-9)) {
          problems.push_back(jat + ": axes[" + std::to_string(k) + "] is not a unit vector");
        }
      }
    }
    const bool limitable = j.type == JointType::kRevolute || j.type == JointType::kPrismatic ||
                           j.type == JointType::kEuler3;
    const size_t nvj = static_cast<size_t>(JointNv(j.type));
    if (!j.lower.empty() || !j.upper.empty()) {
      if (!limitable) {
        problems.push_back(jat + ": takes no limits (only revolute, prismatic and euler3 joints do)");
      } else if (j.lower.size() != nvj || j.upper.size() != nvj) {
        problems.push_back(jat + ": limits need " + std::to_string(nvj) + " lower and upper values, got " +
                           std::to_string(j.lower.size()) + " and " + std::to_string(j.upper.size()));
      } else {
        for (size_t k = 0; k < nvj; ++k) {
          if (!(j.lower[k] <= j.upper[k])) {
            problems.push_back(jat + ": limit " + std::to_string(k) + " has lower " + Num(j.lower[k]) +
                               " above upper " + Num(j.upper[k]));
          }
        }
      }
    }
    if (!(j.damping >= 0.0) || !(j.armature >= 0.0)) {
      problems.push_back(jat + ": damping " + Num(j.damping) + " and armature " + Num(j.armature) +
                         " must be ≥ 0");
    }
    // mass properties: a body with mass needs a physical inertia; a massless link needs none
    if (!(body.mass >= 0.0) || !std::isfinite(body.mass)) {
      problems.push_back(at + ": mass " + Num(body.mass) + " kg is not allowed; must be > 0 (or 0 for a massless link)");
    } else if (body.mass == 0.0) {
      if (body.inertia.norm() != 0.0) {
        problems.push_back(at + ": mass is 0 but the inertia is not; a massless link has zero inertia");
      }
      // a massless moving leaf has no inertia to accelerate (a singular mass matrix); a welded
      // one (a marker) is harmless
      const bool leaf = [&] {
        for (size_t c = b + 1; c < bodies.size(); ++c) if (bodies[c].parent == static_cast<int>(b)) return false;
        return true;
      }();
      if (leaf && j.type != JointType::kFixed) {
        problems.push_back(at + ": mass 0 kg on a moving body without children; only intermediate links and welded markers may be massless (mass must be > 0)");
      }
    } else {
      const Eigen::Matrix3d& I = body.inertia;
      const double asym = (I - I.transpose()).norm();
      if (!I.allFinite() || asym > 1e-9 * std::max(1.0, I.norm())) {
        problems.push_back(at + ": inertia is not symmetric");
      } else {
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(I);
        const Eigen::Vector3d e = eig.eigenvalues();
        const double tol = 1e-12 * std::max(1e-12, e.maxCoeff());
        if (!(e.minCoeff() > 0.0)) {
          problems.push_back(at + ": inertia is not positive definite (principal moments " + Num(e[0]) +
                             ", " + Num(e[1]) + ", " + Num(e[2]) + " kg·m²; all must be > 0)");
        } else if (e[0] + e[1] < e[2] - tol) {
          problems.push_back(at + ": inertia breaks the triangle inequality (principal moments " +
                             Num(e[0]) + ", " + Num(e[1]) + ", " + Num(e[2]) +
                             " kg·m²; each must be at most the sum of the other two)");
        }
      }
      if (!body.com.allFinite()) problems.push_back(at + ": centre of mass is not finite");
    }
    if (!body.offset.allFinite()) problems.push_back(at + ": offset is not finite");
    if (!(std::fabs(body.orientation.norm() - 1.0) < 1e-9)) {
      problems.push_back(at + ": orientation is not a unit quaternion (norm " + Num(body.orientation.norm()) + ")");
    }
  }
  for (size_t c = 0; c < contacts.size(); ++c) {
    const ContactPoint& p = contacts[c];
    if (p.body < 0 || p.body >= static_cast<int>(bodies.size())) {
      problems.push_back("contact point " + std::to_string(c) + ": body " + std::to_string(p.body) +
                         " does not exist; allowed 0.." + std::to_string(static_cast<int>(bodies.size()) - 1));
    }
    if (!(p.radius >= 0.0)) {
      problems.push_back("contact point " + std::to_string(c) + ": radius " + Num(p.radius) + " m must be ≥ 0");
    }
  }
  if (!problems.empty()) {
    std::string msg = who + " is not valid:";
    for (const std::string& p : problems) msg += "\n  " + p;
    return Status::Error(msg);
  }
  Finalize();
  return Status::Ok();
}

int CharacterModel::FindBody(std::string_view n) const {
  for (size_t b = 0; b < bodies.size(); ++b) {
    if (bodies[b].name == n) return static_cast<int>(b);
  }
  return -1;
}

int CharacterModel::FindJoint(std::string_view n) const {
  for (size_t b = 0; b < bodies.size(); ++b) {
    if (bodies[b].joint.type != JointType::kFixed && bodies[b].joint.name == n) return static_cast<int>(b);
  }
  return -1;
}

double CharacterModel::TotalMass() const {
  double m = 0.0;
  for (const Body& b : bodies) m += b.mass;
  return m;
}

namespace {

// the suffix of each coordinate (or velocity) of a joint type; one-coordinate joints have none
std::vector<std::string> Suffixes(JointType type, bool velocities) {
  switch (type) {
    case JointType::kFixed: return {};
    case JointType::kRevolute:
    case JointType::kPrismatic: return {""};
    case JointType::kBall:
      return velocities ? std::vector<std::string>{":wx", ":wy", ":wz"}
                        : std::vector<std::string>{":qw", ":qx", ":qy", ":qz"};
    case JointType::kEuler3: return {":0", ":1", ":2"};
    case JointType::kFree:
      return velocities ? std::vector<std::string>{":vx", ":vy", ":vz", ":wx", ":wy", ":wz"}
                        : std::vector<std::string>{":x", ":y", ":z", ":qw", ":qx", ":qy", ":qz"};
    case JointType::kFreeEuler:
      return velocities ? std::vector<std::string>{":vx", ":vy", ":vz", ":0", ":1", ":2"}
                        : std::vector<std::string>{":x", ":y", ":z", ":0", ":1", ":2"};
  }
  return {};
}

std::vector<std::string> Names(const std::vector<Body>& bodies, bool velocities) {
  std::vector<std::string> out;
  for (const Body& b : bodies) {
    for (const std::string& suffix : Suffixes(b.joint.type, velocities)) out.push_back(b.joint.name + suffix);
  }
  return out;
}

}  // namespace

std::vector<std::string> CharacterModel::CoordinateNames() const { return Names(bodies, false); }

std::vector<std::string> CharacterModel::VelocityNames() const { return Names(bodies, true); }

Eigen::VectorXd CharacterModel::NeutralQ() const {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(nq);
  for (size_t b = 0; b < bodies.size(); ++b) {
    const Body& body = bodies[b];
    const int i = q_index[b];
    if (body.joint.type == JointType::kBall) {
      q[i] = 1.0;
    } else if (body.joint.type == JointType::kFree) {
      // the free joint holds the pose itself: neutral = offset and orientation
      q.segment<3>(i) = body.offset;
      q[i + 3] = body.orientation.w();
      q[i + 4] = body.orientation.x();
      q[i + 5] = body.orientation.y();
      q[i + 6] = body.orientation.z();
    }
  }
  return q;
}

// the double instantiations of manifold.h
template void Integrate<double>(const CharacterModel&, double*, const double*, double);
template void Difference<double>(const CharacterModel&, const double*, const double*, double,
                                 double*);

void CharacterModel::Integrate(double* q, const double* v, double dt) const {
  sdk::Integrate(*this, q, v, dt);
}

void CharacterModel::Difference(const double* q0, const double* q1, double dt, double* v) const {
  sdk::Difference(*this, q0, q1, dt, v);
}

void CharacterModel::NormalizeQuaternions(double* q) const {
  for (size_t b = 0; b < bodies.size(); ++b) {
    const JointType t = bodies[b].joint.type;
    if (!HasQuaternion(t)) continue;
    double* x = q + q_index[b] + QuaternionOffset(t);
    const double n = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3]);
    if (n > 0.0) {
      for (int k = 0; k < 4; ++k) x[k] /= n;
    } else {
      x[0] = 1.0;
    }
  }
}

std::vector<bool> CharacterModel::UnactuatedVelocities() const {
  std::vector<bool> out(static_cast<size_t>(nv), false);
  for (size_t b = 0; b < bodies.size(); ++b) {
    const JointType t = bodies[b].joint.type;
    if (bodies[b].parent == -1 && (t == JointType::kFree || t == JointType::kFreeEuler)) {
      for (int k = 0; k < JointNv(t); ++k) out[static_cast<size_t>(v_index[b] + k)] = true;
    }
  }
  return out;
}

Status Host::ImportCharacter(std::string_view path, CharacterModel& out) {
  (void)out;
  return Status::Error("cannot import '" + std::string(path) +
                       "': this host has no character import service (built without MuJoCo)");
}

}  // namespace choreo::sdk
