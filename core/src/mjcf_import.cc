// The kernel's MJCF import (DESIGN.md §3 "Characters"): MuJoCo parses and compiles the file, so
// defaults, classes, includes, fromto, degrees/radians and inertia-from-geoms mean exactly what
// they mean in MuJoCo; this file only converts the compiled mjModel's kinematic tree.
//
// What maps and why:
// - One CharacterModel body per MuJoCo body (the world body 0 and its geoms are the environment,
//   not the character), in MuJoCo's order, which is already parents-first.
// - MuJoCo lets a body carry several joints; a CharacterModel body carries one. No joint → fixed;
//   one hinge/slide/ball/free → revolute/prismatic/ball/free; three hinges on one anchor → euler3
//   (MuJoCo applies a body's joints one after the other in the rotated frame, which is euler3's
//   intrinsic order). Any other combination becomes a chain of massless bodies "<body>/<joint>",
//   one joint each, the last keeping the body's name and mass. Joints stay in MuJoCo's order, so
//   the coordinates are MuJoCo's qpos and the velocities its qvel, index for index.
// - A MuJoCo body frame B sits at body_pos/body_quat in its parent's B frame, and a joint's anchor
//   at jnt_pos in B. Our frame sits at the joint anchor with B's orientation, so every quantity
//   expressed in B (children, centre of mass, geoms) is shifted by the anchor of the body's last
//   joint. A free joint's anchor is the body origin in MuJoCo (mj_kinematics ignores jnt_pos).
// - A ball's velocity is about the body's final frame in MuJoCo (mj_comPos) and about the ball's
//   own link here; the two agree because MuJoCo refuses a rotation after a ball on one body.
// - Hinge and slide positions count from qpos0 (the joint's `ref`) in MuJoCo; the ref is folded
//   into the neutral orientation or offset so that q = qpos still holds. An euler3 joint can fold
//   only its first axis' ref, so three hinges with a later non-zero ref become a chain instead.
//
// What is lost (documented, not an error):
// - Ball and free joint limits (MuJoCo's cone limit has no CharacterModel counterpart).
// - Per-dof damping and armature: a CharacterModel joint has one value; the first dof's is taken
//   and a differing value on a later dof of the same joint is logged.
// - Equality constraints, tendons, actuators, sensors, sites, cameras and lights: they carry no
//   rigid-body data. Mocap bodies are imported as fixed bodies at their model pose.
// - Geom shapes beyond sphere, capsule and box are approximated: a cylinder or ellipsoid by the
//   capsule along its longest axis, a mesh by its bounding sphere (geom_rbound); planes and height
//   fields on moving bodies are skipped. A box rotated relative to its body becomes the
//   axis-aligned box that contains it (contact corners stay exact).
#include "mjcf_import.h"

#include <string>

#ifdef CHOREO_HAVE_MUJOCO

#include <mujoco/mujoco.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <set>
#include <system_error>
#include <vector>

#include "choreo/core/log.h"

#endif

namespace choreo::core {

#ifndef CHOREO_HAVE_MUJOCO

sdk::Status ImportMjcf(std::string_view path, sdk::CharacterModel& out) {
  (void)out;
  return sdk::Status::Error("cannot import MJCF '" + std::string(path) +
                            "': this build of Choreo has no MuJoCo (configure with "
                            "-DCHOREO_WITH_MUJOCO=ON and Debian's libmujoco-dev installed)");
}

#else

namespace {

using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;

Vector3d Vec(const mjtNum* v) { return Vector3d(v[0], v[1], v[2]); }
Quaterniond Quat(const mjtNum* q) { return Quaterniond(q[0], q[1], q[2], q[3]).normalized(); }

std::string Name(const mjModel* m, int type, int id, const char* fallback) {
  const char* n = mj_id2name(m, type, id);
  if (n != nullptr && n[0] != '\0') return n;
  return std::string(fallback) + std::to_string(id);
}

// How one MuJoCo body becomes CharacterModel bodies.
struct Mapped {
  int last = -1;                      // our index of the body that carries the mass
  Vector3d shift = Vector3d::Zero();  // its frame origin in MuJoCo's B frame
};

bool SameAnchor(const mjModel* m, int j0, int j1) {
  return (Vec(m->jnt_pos + 3 * j0) - Vec(m->jnt_pos + 3 * j1)).norm() <= 1e-12;
}

// The common prefix of the three hinge names of an euler3 joint, without a trailing separator
// ("right_hip_x", "right_hip_z", "right_hip_y" → "right_hip"); empty when there is none.
std::string CommonStem(const std::array<std::string, 3>& names) {
  size_t n = 0;
  while (n < names[0].size() && n < names[1].size() && n < names[2].size() &&
         names[0][n] == names[1][n] && names[0][n] == names[2][n]) {
    ++n;
  }
  std::string stem = names[0].substr(0, n);
  while (!stem.empty() && std::string_view("_:.-/ ").find(stem.back()) != std::string_view::npos) {
    stem.pop_back();
  }
  return stem;
}

// Damping and armature of joint j: the first dof's; a differing value on a later dof is logged,
// since a CharacterModel joint carries only one.
void TakeDofParameters(const mjModel* m, int first_joint, int joint_count, const std::string& who,
                       sdk::Joint& out) {
  const int d0 = m->jnt_dofadr[first_joint];
  out.damping = m->dof_damping[d0];
  out.armature = m->dof_armature[d0];
  int dofs = 0;
  for (int j = first_joint; j < first_joint + joint_count; ++j) {
    dofs += (m->jnt_type[j] == mjJNT_FREE) ? 6 : (m->jnt_type[j] == mjJNT_BALL) ? 3 : 1;
  }
  for (int d = d0 + 1; d < d0 + dofs; ++d) {
    if (m->dof_damping[d] != out.damping || m->dof_armature[d] != out.armature) {
      char text[256];
      std::snprintf(text, sizeof text,
                    "%s: dof %d has damping %g and armature %g, the joint keeps the first dof's "
                    "%g and %g (a CharacterModel joint has one value of each)",
                    who.c_str(), d - d0, m->dof_damping[d], m->dof_armature[d], out.damping,
                    out.armature);
      Log(sdk::LogLevel::kInfo, text);
      break;
    }
  }
}

// Geoms of MuJoCo body `mb` as shapes and contact points of our body `ours`, whose frame sits at
// `shift` in the MuJoCo body frame.
void ConvertGeoms(const mjModel* m, int mb, int ours, const Vector3d& shift, const std::string& who,
                  sdk::Body& body, std::vector<sdk::ContactPoint>& contacts) {
  for (int g = m->body_geomadr[mb]; g >= 0 && g < m->body_geomadr[mb] + m->body_geomnum[mb]; ++g) {
    const Vector3d pos = Vec(m->geom_pos + 3 * g) - shift;
    const Matrix3d R = Quat(m->geom_quat + 4 * g).toRotationMatrix();
    const mjtNum* size = m->geom_size + 3 * g;
    const bool collides = (m->geom_contype[g] | m->geom_conaffinity[g]) != 0;
    sdk::BodyShape shape;
    auto add_contact = [&](const Vector3d& p, double radius) {
      if (collides) contacts.push_back(sdk::ContactPoint{ours, p, radius});
    };
    auto capsule = [&](const Vector3d& axis, double half_length, double radius) {
      if (half_length <= 0.0) {
        shape.kind = sdk::BodyShape::Kind::kSphere;
        shape.from = pos;
        shape.radius = radius;
        add_contact(pos, radius);
        return;
      }
      shape.kind = sdk::BodyShape::Kind::kCapsule;
      shape.from = pos - axis * half_length;
      shape.to = pos + axis * half_length;
      shape.radius = radius;
      add_contact(shape.from, radius);
      add_contact(shape.to, radius);
    };
    switch (m->geom_type[g]) {
      case mjGEOM_SPHERE:
        capsule(Vector3d::UnitZ(), 0.0, size[0]);
        break;
      case mjGEOM_CAPSULE:
        capsule(R.col(2), size[1], size[0]);
        break;
      case mjGEOM_CYLINDER:
        // the capsule of the same radius and overall length
        capsule(R.col(2), std::max(0.0, size[1] - size[0]), size[0]);
        break;
      case mjGEOM_ELLIPSOID: {
        // the capsule along the longest semi-axis, as thick as the larger of the other two
        int k = 0;
        for (int i = 1; i < 3; ++i)
          if (size[i] > size[k]) k = i;
        const double radius = std::max(size[(k + 1) % 3], size[(k + 2) % 3]);
        capsule(R.col(k), std::max(0.0, size[k] - radius), radius);
        break;
      }
      case mjGEOM_BOX: {
        const Vector3d half(size[0], size[1], size[2]);
        shape.kind = sdk::BodyShape::Kind::kBox;
        shape.from = pos;
        // BodyShape boxes are axis-aligned in the body frame: a rotated box becomes the box that
        // contains it (exact for quarter turns)
        shape.half_extents = R.cwiseAbs() * half;
        shape.radius = 0.0;
        if (!((R.cwiseAbs().array() > 1e-12).cast<int>().rowwise().sum() == 1).all()) {
          Log(sdk::LogLevel::kInfo, who + ": box geom " + std::to_string(g) +
                                        " is rotated in its body; drawn as the axis-aligned box "
                                        "that contains it (contact corners stay exact)");
        }
        for (int c = 0; c < 8; ++c) {
          const Vector3d corner((c & 1) ? half.x() : -half.x(), (c & 2) ? half.y() : -half.y(),
                                (c & 4) ? half.z() : -half.z());
          add_contact(pos + R * corner, 0.0);
        }
        break;
      }
      case mjGEOM_MESH:
        // the bounding sphere MuJoCo computed; a mesh has no BodyShape counterpart
        capsule(Vector3d::UnitZ(), 0.0, m->geom_rbound[g]);
        break;
      default:
        // planes and height fields describe terrain, not a body part
        Log(sdk::LogLevel::kInfo, who + ": geom " + std::to_string(g) + " of type " +
                                      std::to_string(m->geom_type[g]) +
                                      " (plane or height field) is not imported");
        continue;
    }
    body.shapes.push_back(shape);
  }
}

}  // namespace

sdk::Status ImportMjcf(std::string_view path, sdk::CharacterModel& out) {
  const std::string file(path);
  out = sdk::CharacterModel{};
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    return sdk::Status::Error("cannot import MJCF '" + file +
                              "': the file does not exist or is not a regular file; give the path "
                              "of an MJCF .xml file");
  }
  char err[1024] = "";
  std::unique_ptr<mjModel, void (*)(mjModel*)> model(
      mj_loadXML(file.c_str(), nullptr, err, sizeof err), mj_deleteModel);
  if (!model) {
    std::string says(err);
    while (!says.empty() && (says.back() == '\n' || says.back() == ' ')) says.pop_back();
    return sdk::Status::Error("cannot import MJCF '" + file + "': MuJoCo says: " +
                              (says.empty() ? std::string("(no message)") : says));
  }
  const mjModel* m = model.get();

  out.name = (m->nnames > 0 && m->names[0] != '\0') ? std::string(m->names)
                                                    : std::filesystem::path(file).stem().string();
  out.source = file;

  // every MuJoCo joint name, so an euler3 joint's generated name cannot take one of them
  std::set<std::string> joint_names;
  for (int j = 0; j < m->njnt; ++j) joint_names.insert(Name(m, mjOBJ_JOINT, j, "joint"));

  std::vector<Mapped> mapped(static_cast<size_t>(m->nbody));
  for (int mb = 1; mb < m->nbody; ++mb) {
    const std::string body_name = Name(m, mjOBJ_BODY, mb, "body");
    const std::string who = "MJCF '" + file + "', body '" + body_name + "'";
    const int mparent = m->body_parentid[mb];
    const int parent = mparent == 0 ? -1 : mapped[static_cast<size_t>(mparent)].last;
    const Vector3d parent_shift = mapped[static_cast<size_t>(mparent)].shift;
    const Vector3d body_pos = Vec(m->body_pos + 3 * mb);
    const Quaterniond body_quat = Quat(m->body_quat + 4 * mb);
    const int jn = m->body_jntnum[mb];
    const int j0 = m->body_jntadr[mb];

    auto new_body = [&](const std::string& name, int par) -> sdk::Body& {
      out.bodies.emplace_back();
      sdk::Body& b = out.bodies.back();
      b.name = name;
      b.parent = par;
      return b;
    };
    // our single-joint version of MuJoCo joint j, ref folded into the neutral frame
    auto set_joint = [&](sdk::Body& b, int j) {
      sdk::Joint& joint = b.joint;
      joint.name = Name(m, mjOBJ_JOINT, j, "joint");
      const Vector3d axis = Vec(m->jnt_axis + 3 * j).normalized();
      const double ref = m->qpos0[m->jnt_qposadr[j]];
      switch (m->jnt_type[j]) {
        case mjJNT_HINGE:
          joint.type = sdk::JointType::kRevolute;
          joint.axis = axis;
          b.orientation = (b.orientation * Quaterniond(Eigen::AngleAxisd(-ref, axis))).normalized();
          break;
        case mjJNT_SLIDE:
          joint.type = sdk::JointType::kPrismatic;
          joint.axis = axis;
          b.offset -= b.orientation * axis * ref;
          break;
        case mjJNT_BALL:
          joint.type = sdk::JointType::kBall;  // the cone limit is dropped
          break;
        default:
          joint.type = sdk::JointType::kFree;  // MuJoCo only accepts a free joint alone
          break;
      }
      if (m->jnt_limited[j] &&
          (joint.type == sdk::JointType::kRevolute || joint.type == sdk::JointType::kPrismatic)) {
        joint.lower = {m->jnt_range[2 * j]};
        joint.upper = {m->jnt_range[2 * j + 1]};
      }
      TakeDofParameters(m, j, 1, who + ", joint '" + joint.name + "'", joint);
    };

    Mapped& here = mapped[static_cast<size_t>(mb)];
    const bool euler3 = jn == 3 && m->jnt_type[j0] == mjJNT_HINGE &&
                        m->jnt_type[j0 + 1] == mjJNT_HINGE && m->jnt_type[j0 + 2] == mjJNT_HINGE &&
                        SameAnchor(m, j0, j0 + 1) && SameAnchor(m, j0, j0 + 2) &&
                        m->qpos0[m->jnt_qposadr[j0 + 1]] == 0.0 &&
                        m->qpos0[m->jnt_qposadr[j0 + 2]] == 0.0;
    if (jn == 0) {
      sdk::Body& b = new_body(body_name, parent);
      b.offset = body_pos - parent_shift;
      b.orientation = body_quat;
      here.shift = Vector3d::Zero();
    } else if (jn == 1 && m->jnt_type[j0] == mjJNT_FREE) {
      // the free joint's q is the body pose itself; offset/orientation give the neutral pose
      sdk::Body& b = new_body(body_name, parent);
      b.offset = body_pos - parent_shift;
      b.orientation = body_quat;
      set_joint(b, j0);
      here.shift = Vector3d::Zero();
    } else if (euler3) {
      sdk::Body& b = new_body(body_name, parent);
      const Vector3d anchor = Vec(m->jnt_pos + 3 * j0);
      b.offset = body_pos + body_quat * anchor - parent_shift;
      sdk::Joint& joint = b.joint;
      joint.type = sdk::JointType::kEuler3;
      std::array<std::string, 3> names;
      bool any_limited = false;
      for (int k = 0; k < 3; ++k) {
        names[static_cast<size_t>(k)] = Name(m, mjOBJ_JOINT, j0 + k, "joint");
        joint.axes[static_cast<size_t>(k)] = Vec(m->jnt_axis + 3 * (j0 + k)).normalized();
        any_limited = any_limited || m->jnt_limited[j0 + k];
      }
      const double ref0 = m->qpos0[m->jnt_qposadr[j0]];
      b.orientation =
          (body_quat * Quaterniond(Eigen::AngleAxisd(-ref0, joint.axes[0]))).normalized();
      if (any_limited) {
        // one pair per axis; an unlimited hinge among limited ones is unbounded
        constexpr double kInf = std::numeric_limits<double>::infinity();
        for (int k = 0; k < 3; ++k) {
          const bool lim = m->jnt_limited[j0 + k] != 0;
          joint.lower.push_back(lim ? m->jnt_range[2 * (j0 + k)] : -kInf);
          joint.upper.push_back(lim ? m->jnt_range[2 * (j0 + k) + 1] : kInf);
        }
      }
      std::string stem = CommonStem(names);
      if (stem.empty() || joint_names.count(stem) != 0) stem = body_name;
      joint.name = stem;
      joint_names.insert(stem);
      TakeDofParameters(m, j0, 3, who + ", euler3 joint '" + stem + "'", joint);
      here.shift = anchor;
    } else {
      // one body per joint; all but the last are massless links at their joint's anchor
      int par = parent;
      for (int k = 0; k < jn; ++k) {
        const int j = j0 + k;
        const bool last = k + 1 == jn;
        const std::string name =
            last ? body_name : body_name + "/" + Name(m, mjOBJ_JOINT, j, "joint");
        sdk::Body& b = new_body(name, par);
        const Vector3d anchor = Vec(m->jnt_pos + 3 * j);
        if (k == 0) {
          b.offset = body_pos + body_quat * anchor - parent_shift;
          b.orientation = body_quat;
        } else {
          b.offset = anchor - Vec(m->jnt_pos + 3 * (j - 1));
        }
        set_joint(b, j);
        par = static_cast<int>(out.bodies.size()) - 1;
      }
      here.shift = Vec(m->jnt_pos + 3 * (j0 + jn - 1));
    }

    here.last = static_cast<int>(out.bodies.size()) - 1;
    sdk::Body& b = out.bodies.back();
    b.mass = m->body_mass[mb];
    b.com = Vec(m->body_ipos + 3 * mb) - here.shift;
    const Matrix3d Ri = Quat(m->body_iquat + 4 * mb).toRotationMatrix();
    b.inertia = Ri * Vec(m->body_inertia + 3 * mb).asDiagonal() * Ri.transpose();
    b.inertia = 0.5 * (b.inertia + b.inertia.transpose());  // exactly symmetric
    if (b.mass == 0.0) b.inertia.setZero();
    ConvertGeoms(m, mb, here.last, here.shift, who, b, out.contacts);
  }

  return out.Validate();
}

#endif  // CHOREO_HAVE_MUJOCO

}  // namespace choreo::core
