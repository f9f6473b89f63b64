// MJCF text from an sdk::CharacterModel, compiled by MuJoCo from a virtual file (mjcf_writer.h
// lists the mapping decisions).
#include "mjcf_writer.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string_view>

namespace choreo::mujoco {

namespace {

// shortest text that reads back as the same double
std::string Num(double x) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.17g", x);
  return buf;
}

std::string Vec(const Eigen::Vector3d& v) {
  return Num(v.x()) + " " + Num(v.y()) + " " + Num(v.z());
}

std::string Quat(const Eigen::Quaterniond& q) {
  return Num(q.w()) + " " + Num(q.x()) + " " + Num(q.y()) + " " + Num(q.z());
}

std::string Escape(std::string_view s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// a rigid transform: outer = R·inner + p
struct Frame {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Frame operator*(const Frame& o) const { return {R * o.R, R * o.p + p}; }
  Frame Inverse() const { return {R.transpose(), -(R.transpose() * p)}; }
};

Frame NeutralFrame(const sdk::Body& b) {
  return {b.orientation.normalized().toRotationMatrix(), b.offset};
}

bool FoldableJoint(sdk::JointType t) {
  return t == sdk::JointType::kFixed || t == sdk::JointType::kRevolute ||
         t == sdk::JointType::kPrismatic || t == sdk::JointType::kEuler3 ||
         t == sdk::JointType::kFreeEuler;
}

class Writer {
 public:
  Writer(const sdk::CharacterModel& model, const MjcfOptions& options)
      : model_(model), options_(options) {}

  Mjcf Write() {
    const size_t n = model_.bodies.size();
    children_.assign(n, {});
    for (size_t b = 0; b < n; ++b) {
      const int p = model_.bodies[b].parent;
      if (p >= 0) children_[static_cast<size_t>(p)].push_back(static_cast<int>(b));
    }
    std::vector<int> contacts(n, 0);
    for (const sdk::ContactPoint& c : model_.contacts) ++contacts[static_cast<size_t>(c.body)];
    // decide which massless links fold into their only child
    // (parents first; MuJoCo allows at most 6 dofs on one body, so a fold must leave the child's
    // MuJoCo body with 6 or fewer)
    folded_.assign(n, false);
    std::vector<int> chain_dofs(n, 0);  // dofs of b's MuJoCo body if b were not folded
    for (size_t b = 0; b < n; ++b) {
      const sdk::Body& body = model_.bodies[b];
      chain_dofs[b] = sdk::JointNv(body.joint.type) +
                      (body.parent >= 0 && folded_[static_cast<size_t>(body.parent)]
                           ? chain_dofs[static_cast<size_t>(body.parent)]
                           : 0);
      folded_[b] =
          body.mass == 0.0 && children_[b].size() == 1 && contacts[b] == 0 &&
          FoldableJoint(body.joint.type) &&
          chain_dofs[b] +
                  sdk::JointNv(model_.bodies[static_cast<size_t>(children_[b][0])].joint.type) <=
              6;
      if (folded_[b]) out_.folded.push_back(static_cast<int>(b));
    }
    out_.body_names.assign(n, "");

    // header: units, integration, contact, sizes
    const size_t ncontact = model_.contacts.size();
    const int nconmax = static_cast<int>(std::max<size_t>(50, 4 * ncontact + 10));
    const int njmax = 6 * nconmax + 2 * model_.nv + 50;
    xml_ += "<mujoco model=\"" + Escape(model_.name.empty() ? "character" : model_.name) + "\">\n";
    xml_ += "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n";
    xml_ += "  <size njmax=\"" + std::to_string(njmax) + "\" nconmax=\"" + std::to_string(nconmax) +
            "\"/>\n";
    xml_ += "  <option timestep=\"" + Num(options_.timestep) + "\" gravity=\"" +
            Vec(options_.gravity) + "\" integrator=\"" + options_.integrator + "\"";
    if (options_.ground_contact) {
      xml_ += "/>\n";
    } else {
      xml_ += ">\n    <flag contact=\"disable\"/>\n  </option>\n";
    }
    xml_ += "  <worldbody>\n";
    if (options_.ground_contact) {
      xml_ +=
          "    <geom name=\"ground\" type=\"plane\" size=\"0 0 1\" contype=\"0\" conaffinity=\"1\" "
          "condim=\"3\" friction=\"" +
          Friction() + "\"/>\n";
    }
    for (size_t b = 0; b < n; ++b) {
      if (!folded_[b] && MujocoParent(static_cast<int>(b)) == -1) WriteBody(static_cast<int>(b), 2);
    }
    xml_ += "  </worldbody>\n</mujoco>\n";
    out_.xml = std::move(xml_);
    return std::move(out_);
  }

 private:
  std::string Friction() const { return Num(options_.friction) + " 0.005 0.0001"; }

  // the nearest ancestor that is not folded (the MuJoCo parent), or -1 for the world
  int MujocoParent(int b) const {
    int a = model_.bodies[static_cast<size_t>(b)].parent;
    while (a >= 0 && folded_[static_cast<size_t>(a)])
      a = model_.bodies[static_cast<size_t>(a)].parent;
    return a;
  }

  void WriteBody(int x, int depth) {
    const std::string pad(static_cast<size_t>(2 * depth), ' ');
    const sdk::Body& body = model_.bodies[static_cast<size_t>(x)];
    // the folded links above x, top first, and their neutral frames relative to the MuJoCo parent
    std::vector<int> chain;
    for (int a = body.parent; a >= 0 && folded_[static_cast<size_t>(a)];
         a = model_.bodies[static_cast<size_t>(a)].parent) {
      chain.insert(chain.begin(), a);
    }
    chain.push_back(x);
    std::vector<Frame> frames;
    Frame acc;
    for (int c : chain) {
      acc = acc * NeutralFrame(model_.bodies[static_cast<size_t>(c)]);
      frames.push_back(acc);
    }
    const Frame to_body = frames.back().Inverse();
    // an unfolded body keeps its own quaternion (no round trip through a matrix)
    const Eigen::Quaterniond quat =
        chain.size() == 1 ? body.orientation : Eigen::Quaterniond(frames.back().R);
    out_.body_names[static_cast<size_t>(x)] = body.name;
    xml_ += pad + "<body name=\"" + Escape(body.name) + "\" pos=\"" + Vec(frames.back().p) +
            "\" quat=\"" + Quat(quat) + "\">\n";

    // joints: the folded links' first, in order, anchored and aimed in x's neutral frame
    int joints = 0;
    for (size_t i = 0; i < chain.size(); ++i) {
      // x's own joint sits at its frame exactly
      const Frame f = i + 1 == chain.size() ? Frame() : to_body * frames[i];
      joints += WriteJoints(chain[i], f, pad + "  ");
    }

    // mass properties
    if (body.mass > 0.0) {
      // principal axes computed here: MuJoCo's own diagonalisation of fullinertia (mju_eig3) is
      // only good to about 1e-8 relative, which shows in the angular momentum
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(
          0.5 * (body.inertia + body.inertia.transpose()));
      Eigen::Matrix3d axes = eig.eigenvectors();
      if (axes.determinant() < 0.0) axes.col(2) = -axes.col(2);
      const Eigen::Quaterniond iquat(axes);
      const Eigen::Vector3d moments = eig.eigenvalues();
      xml_ += pad + "  <inertial pos=\"" + Vec(body.com) + "\" quat=\"" + Quat(iquat) +
              "\" mass=\"" + Num(body.mass) + "\" diaginertia=\"" + Vec(moments) + "\"/>\n";
    } else if (joints > 0) {
      out_.tiny_mass.push_back(x);
      xml_ += pad + "  <inertial pos=\"0 0 0\" mass=\"" + Num(kTinyMass) + "\" diaginertia=\"" +
              Num(kTinyInertia) + " " + Num(kTinyInertia) + " " + Num(kTinyInertia) + "\"/>\n";
    }

    // contact spheres: they touch the ground plane and nothing else
    for (const sdk::ContactPoint& c : model_.contacts) {
      if (c.body != x) continue;
      xml_ += pad + "  <geom type=\"sphere\" size=\"" + Num(std::max(c.radius, kMinContactRadius)) +
              "\" pos=\"" + Vec(c.position) +
              "\" contype=\"1\" conaffinity=\"0\" condim=\"3\" "
              "friction=\"" +
              Friction() + "\"/>\n";
    }
    // drawing shapes: group 1, no collisions, no mass
    for (const sdk::BodyShape& s : body.shapes) {
      const std::string common = "\" contype=\"0\" conaffinity=\"0\" group=\"1\"/>\n";
      const double r = std::max(s.radius, 1e-6);
      switch (s.kind) {
        case sdk::BodyShape::Kind::kSphere:
          xml_ +=
              pad + "  <geom type=\"sphere\" size=\"" + Num(r) + "\" pos=\"" + Vec(s.from) + common;
          break;
        case sdk::BodyShape::Kind::kCapsule:
          if ((s.to - s.from).norm() < 1e-9) {
            xml_ += pad + "  <geom type=\"sphere\" size=\"" + Num(r) + "\" pos=\"" + Vec(s.from) +
                    common;
          } else {
            xml_ += pad + "  <geom type=\"capsule\" size=\"" + Num(r) + "\" fromto=\"" +
                    Vec(s.from) + " " + Vec(s.to) + common;
          }
          break;
        case sdk::BodyShape::Kind::kBox:
          xml_ += pad + "  <geom type=\"box\" size=\"" + Vec(s.half_extents.cwiseMax(1e-6)) +
                  "\" pos=\"" + Vec(s.from) + common;
          break;
      }
    }

    // children: every unfolded body whose MuJoCo parent is x
    for (size_t c = static_cast<size_t>(x) + 1; c < model_.bodies.size(); ++c) {
      if (!folded_[c] && MujocoParent(static_cast<int>(c)) == x)
        WriteBody(static_cast<int>(c), depth + 1);
    }
    xml_ += pad + "</body>\n";
  }

  // the joint(s) of body b, whose joint frame is `f` in the MuJoCo body's frame; returns how many
  int WriteJoints(int b, const Frame& f, const std::string& pad) {
    const sdk::Body& body = model_.bodies[static_cast<size_t>(b)];
    const sdk::Joint& j = body.joint;
    const int q0 = model_.q_index[static_cast<size_t>(b)];
    const int v0 = model_.v_index[static_cast<size_t>(b)];
    auto extras = [&](int limit) {
      std::string s;
      if (j.damping > 0.0) s += " damping=\"" + Num(j.damping) + "\"";
      if (j.armature > 0.0) s += " armature=\"" + Num(j.armature) + "\"";
      if (limit >= 0 && options_.joint_limits && !j.lower.empty()) {
        const double big = 1e10;
        double lo = std::clamp(j.lower[static_cast<size_t>(limit)], -big, big);
        double hi = std::clamp(j.upper[static_cast<size_t>(limit)], -big, big);
        if (!(hi > lo)) hi = lo + 1e-12 * std::max(1.0, std::fabs(lo));
        s += " limited=\"true\" range=\"" + Num(lo) + " " + Num(hi) + "\"";
      }
      return s;
    };
    auto one = [&](const char* type, const std::string& suffix, const Eigen::Vector3d* axis, int k,
                   int nq, int nv, int limit) {
      const std::string name = j.name + suffix;
      xml_ += pad + "<joint name=\"" + Escape(name) + "\" type=\"" + type + "\" pos=\"" + Vec(f.p) +
              "\"";
      if (axis) xml_ += " axis=\"" + Vec(f.R * *axis) + "\"";
      xml_ += extras(limit) + "/>\n";
      out_.joints.push_back({name, b, q0 + (nq == 1 ? k : 0), v0 + (nv == 1 ? k : 0), nq, nv});
    };
    switch (j.type) {
      case sdk::JointType::kFixed:
        return 0;
      case sdk::JointType::kRevolute:
        one("hinge", "", &j.axis, 0, 1, 1, 0);
        return 1;
      case sdk::JointType::kPrismatic:
        one("slide", "", &j.axis, 0, 1, 1, 0);
        return 1;
      case sdk::JointType::kBall:
        one("ball", "", nullptr, 0, 4, 3, -1);
        return 1;
      case sdk::JointType::kFree:
        one("free", "", nullptr, 0, 7, 6, -1);
        return 1;
      case sdk::JointType::kEuler3:
        for (int k = 0; k < 3; ++k) {
          one("hinge", ":" + std::to_string(k), &j.axes[static_cast<size_t>(k)], k, 1, 1, k);
        }
        return 3;
      case sdk::JointType::kFreeEuler: {
        static const char* kXyz[3] = {":x", ":y", ":z"};
        const Eigen::Vector3d unit[3] = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                                         Eigen::Vector3d::UnitZ()};
        for (int k = 0; k < 3; ++k) one("slide", kXyz[k], &unit[k], k, 1, 1, -1);
        for (int k = 0; k < 3; ++k) {
          one("hinge", ":" + std::to_string(k), &j.axes[static_cast<size_t>(k)], 3 + k, 1, 1, -1);
        }
        return 6;
      }
    }
    return 0;
  }

  const sdk::CharacterModel& model_;
  const MjcfOptions& options_;
  std::vector<std::vector<int>> children_;
  std::vector<bool> folded_;
  std::string xml_;
  Mjcf out_;
};

}  // namespace

Mjcf WriteMjcf(const sdk::CharacterModel& model, const MjcfOptions& options) {
  return Writer(model, options).Write();
}

sdk::Result<ModelPtr> CompileMjcf(const std::string& xml, const std::string& what) {
  // mjVFS holds 2000 names of 1000 bytes: too big for the stack
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* file = "choreo_character.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), file, static_cast<int>(xml.size())) != 0) {
    return sdk::Status::Error(what + ": cannot make MuJoCo's virtual file");
  }
  const int index = mj_findFileVFS(vfs.get(), file);
  std::memcpy(vfs->filedata[index], xml.data(), xml.size());
  char error[1024] = "";
  mjModel* m = mj_loadXML(file, vfs.get(), error, sizeof(error));
  mj_deleteVFS(vfs.get());
  if (!m) {
    std::string message = error;
    while (!message.empty() && (message.back() == '\n' || message.back() == ' '))
      message.pop_back();
    return sdk::Status::Error(what + ": MuJoCo refused the model: " + message);
  }
  return ModelPtr(m);
}

sdk::Result<MujocoModel> BuildMujocoModel(const sdk::CharacterModel& model,
                                          const MjcfOptions& options) {
  const std::string what =
      "character '" + model.name + "'" + (model.source.empty() ? "" : " (" + model.source + ")");
  MujocoModel out;
  out.mjcf = WriteMjcf(model, options);
  auto compiled = CompileMjcf(out.mjcf.xml, what);
  if (!compiled.ok()) return compiled.status();
  out.model = std::move(compiled.value());
  const mjModel* m = out.model.get();
  if (m->nq != model.nq || m->nv != model.nv) {
    return sdk::Status::Error(what + ": internal error: MuJoCo's model has nq = " +
                              std::to_string(m->nq) + ", nv = " + std::to_string(m->nv) +
                              " but the character has nq = " + std::to_string(model.nq) +
                              ", nv = " + std::to_string(model.nv));
  }
  // the coordinate map, joint by joint
  out.qpos_of_q.assign(static_cast<size_t>(model.nq), -1);
  out.dof_of_v.assign(static_cast<size_t>(model.nv), -1);
  for (const MjcfJoint& j : out.mjcf.joints) {
    const int id = mj_name2id(m, mjOBJ_JOINT, j.name.c_str());
    if (id < 0) {
      return sdk::Status::Error(what + ": internal error: MuJoCo lost joint '" + j.name + "'");
    }
    for (int k = 0; k < j.nq; ++k)
      out.qpos_of_q[static_cast<size_t>(j.q + k)] = m->jnt_qposadr[id] + k;
    for (int k = 0; k < j.nv; ++k)
      out.dof_of_v[static_cast<size_t>(j.v + k)] = m->jnt_dofadr[id] + k;
  }
  for (int i : out.qpos_of_q) {
    if (i < 0)
      return sdk::Status::Error(what + ": internal error: a coordinate has no MuJoCo joint");
  }
  for (int i : out.dof_of_v) {
    if (i < 0) return sdk::Status::Error(what + ": internal error: a velocity has no MuJoCo dof");
  }
  out.body_id.assign(model.bodies.size(), -1);
  for (size_t b = 0; b < model.bodies.size(); ++b) {
    const std::string& name = out.mjcf.body_names[b];
    if (!name.empty()) out.body_id[b] = mj_name2id(m, mjOBJ_BODY, name.c_str());
  }
  // contact spheres: the writer emits a body's spheres in the order of its contact points, and
  // MuJoCo keeps a body's geoms in document order; drawing shapes never collide (contype 0)
  out.contact_geom.assign(model.contacts.size(), -1);
  std::vector<int> next(static_cast<size_t>(m->nbody), 0);  // per MuJoCo body: spheres taken
  for (size_t c = 0; c < model.contacts.size(); ++c) {
    const int body = out.body_id[static_cast<size_t>(model.contacts[c].body)];
    int seen = 0;
    for (int g = 0; body >= 0 && g < m->ngeom; ++g) {
      if (m->geom_bodyid[g] != body || m->geom_contype[g] == 0) continue;
      if (seen++ == next[static_cast<size_t>(body)]) {
        out.contact_geom[c] = g;
        ++next[static_cast<size_t>(body)];
        break;
      }
    }
    if (out.contact_geom[c] < 0) {
      return sdk::Status::Error(what + ": internal error: contact point " + std::to_string(c) +
                                " has no MuJoCo sphere");
    }
  }
  return out;
}

}  // namespace choreo::mujoco
