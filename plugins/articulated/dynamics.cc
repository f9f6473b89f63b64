// ABA over the expanded links (see dynamics.h).
#include "dynamics.h"

#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/LU>

#include "choreo/sdk/dynamics.h"
#include "choreo/sdk/kinematics.h"

namespace choreo::articulated {

namespace {

using sdk::JointType;

// Spatial transforms between a parent frame and a link whose axes are R and origin r in the
// parent frame, written with 3×3 blocks (the 6×6 Plücker matrix X = [Rᵀ 0; −Rᵀ[r]× Rᵀ] costs
// several times more). Motion vectors go parent → link, forces and inertias link → parent.

// Rᵀ·x, R·x and R·X·Rᵀ; an elementary rotation about axis K touches two rows and columns only,
// with the indices fixed at compile time so the code stays straight-line
template <int K>
Eigen::Vector3d RotateToLinkK(double c, double s, const Eigen::Vector3d& x) {
  constexpr int i = (K + 1) % 3, j = (K + 2) % 3;
  Eigen::Vector3d out;
  out[K] = x[K];
  out[i] = c * x[i] + s * x[j];
  out[j] = -s * x[i] + c * x[j];
  return out;
}
Eigen::Vector3d RotateToLink(const LinkTransform& T, const Eigen::Vector3d& x) {
  switch (T.axis) {
    case 0: return RotateToLinkK<0>(T.c, T.s, x);
    case 1: return RotateToLinkK<1>(T.c, T.s, x);
    case 2: return RotateToLinkK<2>(T.c, T.s, x);
    default: return T.R.transpose() * x;
  }
}
Eigen::Vector3d RotateToParent(const LinkTransform& T, const Eigen::Vector3d& x) {
  switch (T.axis) {
    case 0: return RotateToLinkK<0>(T.c, -T.s, x);
    case 1: return RotateToLinkK<1>(T.c, -T.s, x);
    case 2: return RotateToLinkK<2>(T.c, -T.s, x);
    default: return T.R * x;
  }
}
template <int K>
Eigen::Matrix3d ConjugateK(double c, double s, const Eigen::Matrix3d& X) {
  constexpr int i = (K + 1) % 3, j = (K + 2) % 3;
  Eigen::Matrix3d Y;  // R·X: rows i and j mix
  for (int col = 0; col < 3; ++col) {
    Y(K, col) = X(K, col);
    Y(i, col) = c * X(i, col) - s * X(j, col);
    Y(j, col) = s * X(i, col) + c * X(j, col);
  }
  Eigen::Matrix3d Z;  // (R·X)·Rᵀ: columns i and j mix
  for (int row = 0; row < 3; ++row) {
    Z(row, K) = Y(row, K);
    Z(row, i) = c * Y(row, i) - s * Y(row, j);
    Z(row, j) = s * Y(row, i) + c * Y(row, j);
  }
  return Z;
}
Eigen::Matrix3d Conjugate(const LinkTransform& T, const Eigen::Matrix3d& X) {
  switch (T.axis) {
    case 0: return ConjugateK<0>(T.c, T.s, X);
    case 1: return ConjugateK<1>(T.c, T.s, X);
    case 2: return ConjugateK<2>(T.c, T.s, X);
    default: {
      Eigen::Matrix3d out;
      out.noalias() = T.R * X * T.R.transpose();
      return out;
    }
  }
}

Vector6 MotionToLink(const LinkTransform& T, const Vector6& m) {
  Vector6 out;
  const Eigen::Vector3d w = m.head<3>();
  out.head<3>() = RotateToLink(T, w);
  out.tail<3>() = RotateToLink(T, m.tail<3>() - T.r.cross(w));
  return out;
}

Vector6 ForceToParent(const LinkTransform& T, const Vector6& f) {
  Vector6 out;
  const Eigen::Vector3d force = RotateToParent(T, f.tail<3>());
  out.head<3>() = RotateToParent(T, f.head<3>()) + T.r.cross(force);
  out.tail<3>() = force;
  return out;
}

// [r]× X, column by column
Eigen::Matrix3d CrossColumns(const Eigen::Vector3d& r, const Eigen::Matrix3d& X) {
  Eigen::Matrix3d out;
  for (int j = 0; j < 3; ++j) out.col(j) = r.cross(X.col(j));
  return out;
}

// Xᵀ I X for a symmetric spatial inertia I = [A B; Bᵀ M] in link coordinates: rotate the blocks,
// then shift by r: A' = A − B[r] + [r]Bᵀ − [r]M[r], B' = B + [r]M, M' = M
void AddInertiaToParent(const LinkTransform& T, const Matrix6& I, Matrix6& out) {
  const Eigen::Matrix3d A = Conjugate(T, I.topLeftCorner<3, 3>());
  const Eigen::Matrix3d B = Conjugate(T, I.topRightCorner<3, 3>());
  const Eigen::Matrix3d M = Conjugate(T, I.bottomRightCorner<3, 3>());
  const Eigen::Matrix3d Bp = B + CrossColumns(T.r, M);
  // A − Bp·[r] + [r]·Bᵀ, with X·[r] = −([r]·Xᵀ)ᵀ
  const Eigen::Matrix3d Ap = A + CrossColumns(T.r, Bp.transpose()).transpose() + CrossColumns(T.r, B.transpose());
  out.topLeftCorner<3, 3>() += Ap;
  out.topRightCorner<3, 3>() += Bp;
  out.bottomLeftCorner<3, 3>() += Bp.transpose();
  out.bottomRightCorner<3, 3>() += M;
}

// the motion subspace of a link kind, padded to three columns with zeros
Eigen::Matrix<double, 6, 3> MakeSubspace(const Dynamics::Link& l) {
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
      l.S = MakeSubspace(l);
      if (kind == LinkKind::kRevolute && R == Eigen::Matrix3d::Identity()) {
        for (int k = 0; k < 3; ++k) {
          if (std::abs(axis[k]) == 1.0 && axis.squaredNorm() == 1.0) {
            l.elementary_axis = k;
            l.elementary_sign = axis[k];
          }
        }
      }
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
    links_[static_cast<size_t>(last)].inertia =
        sdk::SpatialInertia(body.mass, body.com, body.inertia);
    links_[static_cast<size_t>(last)].body = static_cast<int>(b);
    body_link_[b] = last;
  }
}

void Dynamics::Resize(DynamicsWorkspace& ws) const {
  const size_t n = links_.size();
  if (ws.T.size() == n) return;
  ws.T.resize(n);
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

[[gnu::flatten]] void Dynamics::Kinematics(const double* q, const double* v, DynamicsWorkspace& ws,
                          bool world_poses) const {
  Resize(ws);
  for (size_t i = 0; i < links_.size(); ++i) {
    const Link& l = links_[i];
    LinkTransform& T = ws.T[i];
    if (l.elementary_axis >= 0) {
      const double angle = l.elementary_sign * q[l.q];
      T.axis = l.elementary_axis;
      T.c = std::cos(angle);
      T.s = std::sin(angle);
      const int a = T.axis, b = (a + 1) % 3, d = (a + 2) % 3;
      T.R.setZero();
      T.R(a, a) = 1.0;
      T.R(b, b) = T.c, T.R(b, d) = -T.s, T.R(d, b) = T.s, T.R(d, d) = T.c;
      T.r = l.r_tree;
    } else {
      // JointTransform writes both; initialised only because GCC 12 cannot see that
      Eigen::Matrix3d RJ = Eigen::Matrix3d::Identity();
      Eigen::Vector3d rJ = Eigen::Vector3d::Zero();
      JointTransform(l, q, RJ, rJ);
      T.axis = -1;
      T.R.noalias() = l.R_tree * RJ;
      T.r = l.r_tree;
      T.r.noalias() += l.R_tree * rJ;
    }
    const Eigen::Matrix3d& R = T.R;
    const Eigen::Vector3d& r = T.r;
    Vector6 vJ = Vector6::Zero();
    const double* qd = v + l.v;
    switch (l.ndof) {
      case 0: break;
      case 1: vJ = l.S.col(0) * qd[0]; break;
      default: vJ.noalias() = l.S * Eigen::Vector3d(qd[0], qd[1], qd[2]); break;
    }
    if (l.parent >= 0) {
      const size_t p = static_cast<size_t>(l.parent);
      if (world_poses) {
        ws.R[i].noalias() = ws.R[p] * R;
        ws.p[i] = ws.p[p];
        ws.p[i].noalias() += ws.R[p] * r;
      }
      ws.v[i] = MotionToLink(T, ws.v[p]) + vJ;
    } else {
      ws.R[i] = R;
      ws.p[i] = r;
      ws.v[i] = vJ;
    }
    ws.c[i] = sdk::MotionCross(ws.v[i], vJ);
    ws.f_ext[i].setZero();
  }
}

[[gnu::flatten]] void Dynamics::ForwardDynamics(const double* tau, const Eigen::Vector3d& gravity,
                               DynamicsWorkspace& ws, double* qdd) const {
  const size_t n = links_.size();
  for (size_t i = 0; i < n; ++i) {
    const Link& l = links_[i];
    ws.IA[i] = l.inertia;
    ws.pA[i] = sdk::ForceCross(ws.v[i], l.inertia * ws.v[i]) - ws.f_ext[i];
  }
  for (size_t ii = n; ii-- > 0;) {
    const Link& l = links_[ii];
    Matrix6& IA = ws.IA[ii];
    Vector6 pa = ws.pA[ii];
    if (l.ndof == 1) {
      // one column: U and D are a vector and a scalar
      auto U = ws.U[ii].col(0);
      double D, u;
      if (l.elementary_axis >= 0) {
        // S = ±e_k: IA·S is a column of IA
        const int k = l.elementary_axis;
        U = l.elementary_sign * IA.col(k);
        D = IA(k, k) + armature_[static_cast<size_t>(l.v)];
        u = tau[l.v] - l.elementary_sign * ws.pA[ii][k];
      } else {
        if (l.kind == LinkKind::kRevolute) {
          U.noalias() = IA.leftCols<3>() * l.axis;  // S = [axis; 0]
        } else {
          U.noalias() = IA.rightCols<3>() * l.axis;  // S = [0; axis]
        }
        D = l.S.col(0).dot(U) + armature_[static_cast<size_t>(l.v)];
        u = tau[l.v] - l.S.col(0).dot(ws.pA[ii]);
      }
      ws.Dinv[ii](0, 0) = 1.0 / D;
      ws.u[ii][0] = u;
      const Vector6 Ud = U / D;
      IA.noalias() -= Ud * U.transpose();
      pa.noalias() += IA * ws.c[ii];
      pa += Ud * u;
    } else if (l.ndof == 3) {
      auto& U = ws.U[ii];
      // ball: S = [1; 0], translation: S = [0; 1], so IA·S is a block of IA
      if (l.kind == LinkKind::kBall) {
        U = IA.leftCols<3>();
      } else {
        U = IA.rightCols<3>();
      }
      Eigen::Matrix3d D = l.kind == LinkKind::kBall ? Eigen::Matrix3d(U.topRows<3>())
                                                    : Eigen::Matrix3d(U.bottomRows<3>());
      Eigen::Vector3d u = l.kind == LinkKind::kBall ? Eigen::Vector3d(-ws.pA[ii].head<3>())
                                                    : Eigen::Vector3d(-ws.pA[ii].tail<3>());
      for (int k = 0; k < 3; ++k) {
        D(k, k) += armature_[static_cast<size_t>(l.v + k)];
        u[k] += tau[l.v + k];
      }
      ws.Dinv[ii] = D.inverse();
      ws.u[ii] = u;
      const Eigen::Matrix<double, 6, 3> UD = U * ws.Dinv[ii];
      IA.noalias() -= UD * U.transpose();
      pa.noalias() += IA * ws.c[ii];
      pa.noalias() += UD * u;
    } else {
      pa.noalias() += IA * ws.c[ii];
    }
    if (l.parent >= 0) {
      const size_t p = static_cast<size_t>(l.parent);
      AddInertiaToParent(ws.T[ii], IA, ws.IA[p]);
      ws.pA[p] += ForceToParent(ws.T[ii], pa);
    }
  }
  Vector6 a_base = Vector6::Zero();
  a_base.tail<3>() = -gravity;  // the base accelerates upwards instead of gravity acting
  for (size_t i = 0; i < n; ++i) {
    const Link& l = links_[i];
    const Vector6& a_parent = l.parent >= 0 ? ws.a[static_cast<size_t>(l.parent)] : a_base;
    Vector6 a = MotionToLink(ws.T[i], a_parent) + ws.c[i];
    if (l.ndof == 1) {
      const double x = ws.Dinv[i](0, 0) * (ws.u[i][0] - ws.U[i].col(0).dot(a));
      qdd[l.v] = x;
      a += l.S.col(0) * x;
    } else if (l.ndof == 3) {
      const Eigen::Vector3d x = ws.Dinv[i] * (ws.u[i] - ws.U[i].transpose() * a);
      for (int k = 0; k < 3; ++k) qdd[l.v + k] = x[k];
      a.noalias() += l.S * x;
    }
    ws.a[i] = a;
  }
}

std::vector<double> Dynamics::EffectiveMasses(const sdk::CharacterModel& model, const double* q,
                                              const Eigen::Vector3d& n) const {
  sdk::DynamicsWorkspace<double> ws;
  Eigen::MatrixXd H;
  sdk::MassMatrix(model, q, ws, H);
  const Eigen::LDLT<Eigen::MatrixXd> ldlt = H.ldlt();
  const sdk::Kinematics<double>& kin = ws.kin;  // at q, from MassMatrix
  std::vector<double> out;
  Eigen::Matrix<double, 3, Eigen::Dynamic> J;
  for (const sdk::ContactPoint& c : model.contacts) {
    sdk::PointJacobian(model, kin, c.body, c.position, J);
    const Eigen::VectorXd Jn = J.transpose() * n;
    const double mobility = Jn.dot(ldlt.solve(Jn));
    out.push_back(mobility > 0.0 ? 1.0 / mobility : 0.0);
  }
  return out;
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
