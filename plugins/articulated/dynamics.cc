// ABA, CRBA and RNEA over the expanded links (see dynamics.h).
#include "dynamics.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/LU>

namespace choreo::articulated {

namespace {

using sdk::JointType;

Eigen::Matrix3d Skew(const Eigen::Vector3d& x) {
  Eigen::Matrix3d m;
  m << 0.0, -x.z(), x.y(), x.z(), 0.0, -x.x(), -x.y(), x.x(), 0.0;
  return m;
}

// the Plücker transform from parent to link coordinates of a link whose axes are R and origin r
// in the parent frame
Matrix6 Plucker(const Eigen::Matrix3d& R, const Eigen::Vector3d& r) {
  Matrix6 X;
  const Eigen::Matrix3d Rt = R.transpose();
  X.topLeftCorner<3, 3>() = Rt;
  X.topRightCorner<3, 3>().setZero();
  X.bottomLeftCorner<3, 3>() = -Rt * Skew(r);
  X.bottomRightCorner<3, 3>() = Rt;
  return X;
}

// v ×m w (motion cross product)
Vector6 CrossMotion(const Vector6& v, const Vector6& w) {
  Vector6 out;
  const Eigen::Vector3d om = v.head<3>(), vo = v.tail<3>();
  out.head<3>() = om.cross(w.head<3>());
  out.tail<3>() = om.cross(w.tail<3>()) + vo.cross(w.head<3>());
  return out;
}

// v ×f f (force cross product)
Vector6 CrossForce(const Vector6& v, const Vector6& f) {
  Vector6 out;
  const Eigen::Vector3d om = v.head<3>(), vo = v.tail<3>();
  out.head<3>() = om.cross(f.head<3>()) + vo.cross(f.tail<3>());
  out.tail<3>() = om.cross(f.tail<3>());
  return out;
}

Matrix6 SpatialInertia(double m, const Eigen::Vector3d& c, const Eigen::Matrix3d& Ic) {
  Matrix6 I;
  const Eigen::Matrix3d C = Skew(c);
  I.topLeftCorner<3, 3>() = Ic + m * C * C.transpose();
  I.topRightCorner<3, 3>() = m * C;
  I.bottomLeftCorner<3, 3>() = m * C.transpose();
  I.bottomRightCorner<3, 3>() = m * Eigen::Matrix3d::Identity();
  return I;
}

// the motion subspace of a link kind, padded to three columns with zeros
Eigen::Matrix<double, 6, 3> Subspace(const Dynamics::Link& l) {
  Eigen::Matrix<double, 6, 3> S = Eigen::Matrix<double, 6, 3>::Zero();
  switch (l.kind) {
    case Dynamics::LinkKind::kFixed: break;
    case Dynamics::LinkKind::kRevolute: S.block<3, 1>(0, 0) = l.axis; break;
    case Dynamics::LinkKind::kPrismatic: S.block<3, 1>(3, 0) = l.axis; break;
    case Dynamics::LinkKind::kBall: S.topRows<3>().setIdentity(); break;
    case Dynamics::LinkKind::kTranslation3: S.bottomRows<3>().setIdentity(); break;
  }
  return S;
}

}  // namespace

Dynamics::Dynamics(const sdk::CharacterModel& model) : nv_(model.nv) {
  armature_.assign(static_cast<size_t>(model.nv), 0.0);
  body_link_.assign(model.bodies.size(), -1);
  for (size_t b = 0; b < model.bodies.size(); ++b) {
    const sdk::Body& body = model.bodies[b];
    const sdk::Joint& j = body.joint;
    const int parent = body.parent >= 0 ? body_link_[static_cast<size_t>(body.parent)] : -1;
    const int q0 = model.q_index[b], v0 = model.v_index[b];
    for (int k = 0; k < sdk::JointNv(j.type); ++k) armature_[static_cast<size_t>(v0 + k)] = j.armature;
    auto add = [&](LinkKind kind, int par, const Eigen::Matrix3d& R, const Eigen::Vector3d& r,
                   const Eigen::Vector3d& axis, int q, int v, int ndof) {
      Link l;
      l.kind = kind;
      l.parent = par;
      l.R_tree = R;
      l.r_tree = r;
      l.axis = axis;
      l.q = q;
      l.v = v;
      l.ndof = ndof;
      links_.push_back(l);
      return static_cast<int>(links_.size()) - 1;
    };
    const Eigen::Matrix3d R0 = body.orientation.toRotationMatrix();
    const Eigen::Matrix3d I3 = Eigen::Matrix3d::Identity();
    const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
    int last = -1;
    switch (j.type) {
      case JointType::kFixed: last = add(LinkKind::kFixed, parent, R0, body.offset, zero, q0, v0, 0); break;
      case JointType::kRevolute: last = add(LinkKind::kRevolute, parent, R0, body.offset, j.axis, q0, v0, 1); break;
      case JointType::kPrismatic: last = add(LinkKind::kPrismatic, parent, R0, body.offset, j.axis, q0, v0, 1); break;
      case JointType::kBall: last = add(LinkKind::kBall, parent, R0, body.offset, zero, q0, v0, 3); break;
      case JointType::kEuler3: {
        int l = add(LinkKind::kRevolute, parent, R0, body.offset, j.axes[0], q0, v0, 1);
        l = add(LinkKind::kRevolute, l, I3, zero, j.axes[1], q0 + 1, v0 + 1, 1);
        last = add(LinkKind::kRevolute, l, I3, zero, j.axes[2], q0 + 2, v0 + 2, 1);
        break;
      }
      case JointType::kFree: {
        // q holds the pose in the parent frame directly: no fixed part
        const int l = add(LinkKind::kTranslation3, parent, I3, zero, zero, q0, v0, 3);
        last = add(LinkKind::kBall, l, I3, zero, zero, q0 + 3, v0 + 3, 3);
        break;
      }
      case JointType::kFreeEuler: {
        int l = add(LinkKind::kTranslation3, parent, R0, body.offset, zero, q0, v0, 3);
        l = add(LinkKind::kRevolute, l, I3, zero, j.axes[0], q0 + 3, v0 + 3, 1);
        l = add(LinkKind::kRevolute, l, I3, zero, j.axes[1], q0 + 4, v0 + 4, 1);
        last = add(LinkKind::kRevolute, l, I3, zero, j.axes[2], q0 + 5, v0 + 5, 1);
        break;
      }
    }
    links_[static_cast<size_t>(last)].inertia = SpatialInertia(body.mass, body.com, body.inertia);
    links_[static_cast<size_t>(last)].body = static_cast<int>(b);
    body_link_[b] = last;
  }
}

void Dynamics::Resize(DynamicsWorkspace& ws) const {
  const size_t n = links_.size();
  if (ws.X.size() == n) return;
  ws.X.resize(n);
  ws.R.resize(n);
  ws.p.resize(n);
  ws.v.resize(n);
  ws.c.resize(n);
  ws.a.resize(n);
  ws.pA.resize(n);
  ws.u6.resize(n);
  ws.IA.resize(n);
  ws.U.resize(n);
  ws.Dinv.resize(n);
  ws.u.resize(n);
  ws.f_ext.assign(n, Vector6::Zero());
}

void Dynamics::JointTransform(const Link& l, const double* q, Eigen::Matrix3d& R,
                              Eigen::Vector3d& r) const {
  const double* x = q + l.q;
  switch (l.kind) {
    case LinkKind::kFixed:
      R.setIdentity();
      r.setZero();
      break;
    case LinkKind::kRevolute:
      R = Eigen::AngleAxisd(x[0], l.axis).toRotationMatrix();
      r.setZero();
      break;
    case LinkKind::kPrismatic:
      R.setIdentity();
      r = l.axis * x[0];
      break;
    case LinkKind::kBall:
      R = Eigen::Quaterniond(x[0], x[1], x[2], x[3]).normalized().toRotationMatrix();
      r.setZero();
      break;
    case LinkKind::kTranslation3:
      R.setIdentity();
      r = Eigen::Vector3d(x[0], x[1], x[2]);
      break;
  }
}

void Dynamics::Kinematics(const double* q, const double* v, DynamicsWorkspace& ws) const {
  Resize(ws);
  for (size_t i = 0; i < links_.size(); ++i) {
    const Link& l = links_[i];
    Eigen::Matrix3d RJ;
    Eigen::Vector3d rJ;
    JointTransform(l, q, RJ, rJ);
    const Eigen::Matrix3d R = l.R_tree * RJ;
    const Eigen::Vector3d r = l.r_tree + l.R_tree * rJ;
    ws.X[i] = Plucker(R, r);
    Vector6 vJ = Vector6::Zero();
    if (l.ndof > 0) {
      const Eigen::Matrix<double, 6, 3> S = Subspace(l);
      Eigen::Vector3d qd = Eigen::Vector3d::Zero();
      for (int k = 0; k < l.ndof; ++k) qd[k] = v[l.v + k];
      vJ = S * qd;
    }
    if (l.parent >= 0) {
      const size_t p = static_cast<size_t>(l.parent);
      ws.R[i] = ws.R[p] * R;
      ws.p[i] = ws.p[p] + ws.R[p] * r;
      ws.v[i] = ws.X[i] * ws.v[p] + vJ;
    } else {
      ws.R[i] = R;
      ws.p[i] = r;
      ws.v[i] = vJ;
    }
    ws.c[i] = CrossMotion(ws.v[i], vJ);
    ws.f_ext[i].setZero();
  }
}

void Dynamics::ForwardDynamics(const double* tau, const Eigen::Vector3d& gravity,
                               DynamicsWorkspace& ws, double* qdd) const {
  const size_t n = links_.size();
  for (size_t i = 0; i < n; ++i) {
    const Link& l = links_[i];
    ws.IA[i] = l.inertia;
    ws.pA[i] = CrossForce(ws.v[i], l.inertia * ws.v[i]) - ws.f_ext[i];
  }
  for (size_t ii = n; ii-- > 0;) {
    const Link& l = links_[ii];
    Matrix6 Ia = ws.IA[ii];
    Vector6 pa = ws.pA[ii];
    if (l.ndof > 0) {
      const Eigen::Matrix<double, 6, 3> S = Subspace(l);
      ws.U[ii] = ws.IA[ii] * S;
      Eigen::Matrix3d D = S.transpose() * ws.U[ii];
      Eigen::Vector3d u = -S.transpose() * ws.pA[ii];
      for (int k = 0; k < 3; ++k) {
        if (k < l.ndof) {
          D(k, k) += armature_[static_cast<size_t>(l.v + k)];
          u[k] += tau[l.v + k];
        } else {
          D(k, k) = 1.0;  // padding: an unused column of S contributes nothing
        }
      }
      ws.Dinv[ii] = D.inverse();
      ws.u[ii] = u;
      const Eigen::Matrix<double, 6, 3> UD = ws.U[ii] * ws.Dinv[ii];
      Ia.noalias() -= UD * ws.U[ii].transpose();
      pa += Ia * ws.c[ii] + UD * u;
    } else {
      pa += Ia * ws.c[ii];
    }
    if (l.parent >= 0) {
      const size_t p = static_cast<size_t>(l.parent);
      const Matrix6& X = ws.X[ii];
      ws.IA[p].noalias() += X.transpose() * Ia * X;
      ws.pA[p].noalias() += X.transpose() * pa;
    }
  }
  Vector6 a_base = Vector6::Zero();
  a_base.tail<3>() = -gravity;  // the base accelerates upwards instead of gravity acting
  for (size_t i = 0; i < n; ++i) {
    const Link& l = links_[i];
    const Vector6 a_parent = l.parent >= 0 ? ws.a[static_cast<size_t>(l.parent)] : a_base;
    Vector6 a = ws.X[i] * a_parent + ws.c[i];
    if (l.ndof > 0) {
      const Eigen::Matrix<double, 6, 3> S = Subspace(l);
      const Eigen::Vector3d x = ws.Dinv[i] * (ws.u[i] - ws.U[i].transpose() * a);
      for (int k = 0; k < l.ndof; ++k) qdd[l.v + k] = x[k];
      a += S * x;
    }
    ws.a[i] = a;
  }
}

void Dynamics::MassMatrix(const double* q, Eigen::MatrixXd& H) const {
  DynamicsWorkspace ws;
  std::vector<double> zero(static_cast<size_t>(nv_), 0.0);
  Kinematics(q, zero.data(), ws);
  const size_t n = links_.size();
  std::vector<Matrix6> Ic(n);
  for (size_t i = 0; i < n; ++i) Ic[i] = links_[i].inertia;
  for (size_t i = n; i-- > 0;) {
    if (links_[i].parent >= 0) {
      Ic[static_cast<size_t>(links_[i].parent)] += ws.X[i].transpose() * Ic[i] * ws.X[i];
    }
  }
  H.setZero(nv_, nv_);
  for (size_t i = 0; i < n; ++i) {
    const Link& li = links_[i];
    if (li.ndof == 0) continue;
    const Eigen::Matrix<double, 6, 3> Si = Subspace(li);
    Eigen::Matrix<double, 6, 3> F = Ic[i] * Si;
    H.block(li.v, li.v, li.ndof, li.ndof) = (Si.transpose() * F).topLeftCorner(li.ndof, li.ndof);
    for (int k = 0; k < li.ndof; ++k) H(li.v + k, li.v + k) += armature_[static_cast<size_t>(li.v + k)];
    size_t j = i;
    while (links_[j].parent >= 0) {
      F = ws.X[j].transpose() * F;
      j = static_cast<size_t>(links_[j].parent);
      const Link& lj = links_[j];
      if (lj.ndof == 0) continue;
      const Eigen::Matrix<double, 6, 3> Sj = Subspace(lj);
      const Eigen::Matrix3d block = F.transpose() * Sj;  // rows: i's dofs, columns: j's
      H.block(li.v, lj.v, li.ndof, lj.ndof) = block.topLeftCorner(li.ndof, lj.ndof);
      H.block(lj.v, li.v, lj.ndof, li.ndof) = block.topLeftCorner(li.ndof, lj.ndof).transpose();
    }
  }
}

void Dynamics::InverseDynamics(const double* q, const double* v, const double* qdd,
                               const Eigen::Vector3d& gravity, DynamicsWorkspace& ws,
                               double* tau) const {
  // keep the caller's external forces across the kinematics pass (which clears them)
  const std::vector<Vector6> f_ext = ws.f_ext.size() == links_.size() ? ws.f_ext
                                                                      : std::vector<Vector6>();
  Kinematics(q, v, ws);
  if (!f_ext.empty()) ws.f_ext = f_ext;
  const size_t n = links_.size();
  std::vector<Vector6> f(n);
  Vector6 a_base = Vector6::Zero();
  a_base.tail<3>() = -gravity;
  for (size_t i = 0; i < n; ++i) {
    const Link& l = links_[i];
    const Vector6 a_parent = l.parent >= 0 ? ws.a[static_cast<size_t>(l.parent)] : a_base;
    Vector6 a = ws.X[i] * a_parent + ws.c[i];
    if (l.ndof > 0) {
      Eigen::Vector3d x = Eigen::Vector3d::Zero();
      for (int k = 0; k < l.ndof; ++k) x[k] = qdd[l.v + k];
      a += Subspace(l) * x;
    }
    ws.a[i] = a;
    f[i] = l.inertia * a + CrossForce(ws.v[i], l.inertia * ws.v[i]) - ws.f_ext[i];
  }
  for (size_t i = n; i-- > 0;) {
    const Link& l = links_[i];
    if (l.ndof > 0) {
      const Eigen::Vector3d t = Subspace(l).transpose() * f[i];
      for (int k = 0; k < l.ndof; ++k) {
        tau[l.v + k] = t[k] + armature_[static_cast<size_t>(l.v + k)] * qdd[l.v + k];
      }
    }
    if (l.parent >= 0) f[static_cast<size_t>(l.parent)] += ws.X[i].transpose() * f[i];
  }
}

std::vector<double> Dynamics::EffectiveInertias(const double* q) const {
  Eigen::MatrixXd H;
  MassMatrix(q, H);
  const Eigen::MatrixXd Hinv = H.ldlt().solve(Eigen::MatrixXd::Identity(nv_, nv_));
  std::vector<double> out(static_cast<size_t>(nv_));
  for (int i = 0; i < nv_; ++i) out[static_cast<size_t>(i)] = 1.0 / Hinv(i, i);
  return out;
}

double Dynamics::EffectiveMass(const double* q, int body, const Eigen::Vector3d& local,
                               const Eigen::Vector3d& n) const {
  // J·H⁻¹·Jᵀ along n, with the point's Jacobian column by column from unit velocities
  Eigen::MatrixXd H;
  MassMatrix(q, H);
  DynamicsWorkspace ws;
  Eigen::VectorXd Jn(nv_);
  std::vector<double> e(static_cast<size_t>(nv_), 0.0);
  for (int i = 0; i < nv_; ++i) {
    e.assign(static_cast<size_t>(nv_), 0.0);
    e[static_cast<size_t>(i)] = 1.0;
    Kinematics(q, e.data(), ws);
    Jn[i] = n.dot(PointVelocity(ws, BodyLink(body), local));
  }
  const double mobility = Jn.dot(H.ldlt().solve(Jn));
  return mobility > 0.0 ? 1.0 / mobility : 0.0;
}

Eigen::Vector3d Dynamics::PointVelocity(const DynamicsWorkspace& ws, int link,
                                        const Eigen::Vector3d& local) const {
  const size_t i = static_cast<size_t>(link);
  const Vector6& v = ws.v[i];
  return ws.R[i] * (v.tail<3>() + v.head<3>().cross(local));
}

void Dynamics::AddWorldForce(DynamicsWorkspace& ws, int link, const Eigen::Vector3d& point,
                             const Eigen::Vector3d& force) const {
  const size_t i = static_cast<size_t>(link);
  const Eigen::Matrix3d Rt = ws.R[i].transpose();
  ws.f_ext[i].head<3>() += Rt * (point - ws.p[i]).cross(force);
  ws.f_ext[i].tail<3>() += Rt * force;
}

}  // namespace choreo::articulated
