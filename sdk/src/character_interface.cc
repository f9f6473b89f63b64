// The probes, actions, initial state and drawing every character simulator shares.
#include "choreo/sdk/character_interface.h"

#include <cmath>
#include <string>

#include "choreo/sdk/bvh.h"
#include "choreo/sdk/host.h"
#include "choreo/sdk/kinematics.h"

namespace choreo::sdk {

namespace {

// replaces an entry of the same name (the kernel adds plain set_q / set_qdot first)
template <class T>
void Put(std::vector<T>& list, T item) {
  for (T& existing : list) {
    if (existing.name == item.name) {
      existing = std::move(item);
      return;
    }
  }
  list.push_back(std::move(item));
}

void Vec(const Eigen::Vector3d& x, ProbeValue& out) {
  out.data = {x.x(), x.y(), x.z()};
  out.shape = {3};
}

std::string LengthError(const char* what, size_t got, int want, const CharacterModel& model,
                        bool velocities) {
  std::string names;
  const std::vector<std::string> list = velocities ? model.VelocityNames() : model.CoordinateNames();
  for (size_t i = 0; i < list.size() && i < 12; ++i) names += (i ? ", " : "") + list[i];
  if (list.size() > 12) names += ", ...";
  return std::string(what) + " of character '" + model.name + "' needs " + std::to_string(want) +
         " values (" + names + "), got " + std::to_string(got);
}

}  // namespace

std::vector<CommandSlot> CharacterCommandSlots(const CharacterModel& model) {
  std::vector<CommandSlot> slots = {
      {"torque", model.nv, true, 0.0,
       "Joint torques (N·m, or N on prismatic joints), one per velocity; the root's are "
       "ignored."}};
  int32_t roots = 0;
  for (bool u : model.UnactuatedVelocities()) roots += u ? 1 : 0;
  if (roots > 0) {
    slots.push_back({"root_force", roots, true, 0.0,
                     "Generalised forces on the root's velocities (a free root: world force in "
                     "N, then body-frame torque in N·m): a hand of god for tracking, not a joint "
                     "torque."});
  }
  return slots;
}

void AddCharacterInterface(const CharacterModel& model, Interface& out) {
  const CharacterModel* m = &model;
  Put(out.probes, Probe{"linear_momentum", "Linear momentum (3, kg·m/s).",
                        [m](ConstStateView s, ProbeValue& v) {
                          Vec(ComputeMomentum(*m, s.q.data(), s.v.data()).linear, v);
                        },
                        true});
  Put(out.probes, Probe{"angular_momentum", "Angular momentum about the centre of mass (3, kg·m²/s).",
                        [m](ConstStateView s, ProbeValue& v) {
                          Vec(ComputeMomentum(*m, s.q.data(), s.v.data()).angular, v);
                        },
                        true});
  Put(out.probes, Probe{"body_positions", "World position of every body frame (bodies × 3, m).",
                        [m](ConstStateView s, ProbeValue& v) {
                          Kinematics<double> kin;
                          ForwardKinematics(*m, s.q.data(), kin);
                          v.data.clear();
                          for (const Pose<double>& p : kin.body) {
                            v.data.insert(v.data.end(), {p.p.x(), p.p.y(), p.p.z()});
                          }
                          v.shape = {static_cast<int64_t>(kin.body.size()), 3};
                        },
                        false});
  Put(out.probes, Probe{"contact_heights",
                        "Height of the lowest point of each contact sphere above z = 0 (m; "
                        "negative = penetration).",
                        [m](ConstStateView s, ProbeValue& v) {
                          Kinematics<double> kin;
                          ForwardKinematics(*m, s.q.data(), kin);
                          v.data.clear();
                          for (const ContactPoint& c : m->contacts) {
                            v.data.push_back(PointPosition(kin, c.body, c.position).z() - c.radius);
                          }
                          v.shape = {static_cast<int64_t>(m->contacts.size())};
                        },
                        false});
  Put(out.actions, Action{"set_q", "Sets all nq coordinates (quaternions are renormalised).",
                          [m](StateView s, std::span<const double> a) {
                            if (a.size() != s.q.size()) {
                              return Status::Error(LengthError("set_q", a.size(), m->nq, *m, false));
                            }
                            for (double x : a) {
                              if (!std::isfinite(x)) return Status::Error("set_q: a value is not finite");
                            }
                            std::copy(a.begin(), a.end(), s.q.begin());
                            m->NormalizeQuaternions(s.q.data());
                            return Status::Ok();
                          }});
  Put(out.actions, Action{"set_qdot", "Sets all nv velocities.",
                          [m](StateView s, std::span<const double> a) {
                            if (a.size() != s.v.size()) {
                              return Status::Error(LengthError("set_qdot", a.size(), m->nv, *m, true));
                            }
                            for (double x : a) {
                              if (!std::isfinite(x)) return Status::Error("set_qdot: a value is not finite");
                            }
                            std::copy(a.begin(), a.end(), s.v.begin());
                            return Status::Ok();
                          }});
}

FieldList<CharacterSettings> CharacterSettings::Fields() {
  using S = CharacterSettings;
  return sdk::Fields<S>(
      Field("model", &S::model,
            "A built-in character (human, rig_hinge, rig_arm2, rig_torso_arm), a .bvh file or an "
            "MJCF .xml file."),
      Field("position", &S::position, "m", kAnyReal,
            "Added to the root's neutral position (free and free_euler roots)."),
      Field("yaw", &S::yaw, "rad", {-10.0, 10.0}, "Turns a free root about +z before the start."),
      Field("q0", &S::q0, "1", kAnyReal,
            "Initial coordinates (nq values; [] = the neutral pose, moved by position and yaw)."),
      Field("qdot0", &S::qdot0, "1", kAnyReal, "Initial velocities (nv values; [] = at rest)."),
      Field("ground_contact", &S::ground_contact,
            "The contact points touch the ground plane z = 0."));
}

Result<CharacterModel> LoadCharacterFromSettings(Host& host, const CharacterSettings& settings) {
  auto model = LoadCharacter(host, settings.model);
  if (!model.ok()) return Status::Error("parameter 'model': " + model.status().message());
  PlaceFixedRoots(model.value(), settings);
  return model;
}

void PlaceFixedRoots(CharacterModel& model, const CharacterSettings& settings) {
  const glm::dvec3 shift = settings.position;
  const Eigen::Quaterniond turn(Eigen::AngleAxisd(settings.yaw, Eigen::Vector3d::UnitZ()));
  for (Body& body : model.bodies) {
    if (body.parent != -1 || body.joint.type == JointType::kFree ||
        body.joint.type == JointType::kFreeEuler) {
      continue;
    }
    body.offset = turn * body.offset + Eigen::Vector3d(shift.x, shift.y, shift.z);
    body.orientation = turn * body.orientation;
  }
}

Status InitialCharacterState(const CharacterModel& model, const CharacterSettings& settings,
                             std::vector<double>& q0, std::vector<double>& v0) {
  const std::vector<double>& q = settings.q0;
  const std::vector<double>& v = settings.qdot0;
  if (!q.empty() && q.size() != static_cast<size_t>(model.nq)) {
    return Status::Error("parameter 'q0': " + LengthError("q0", q.size(), model.nq, model, false) +
                         "; [] gives the neutral pose");
  }
  if (!v.empty() && v.size() != static_cast<size_t>(model.nv)) {
    return Status::Error("parameter 'qdot0': " + LengthError("qdot0", v.size(), model.nv, model, true) +
                         "; [] starts at rest");
  }
  if (q.empty()) {
    const Eigen::VectorXd n = model.NeutralQ();
    q0.assign(n.data(), n.data() + n.size());
    const glm::dvec3 shift = settings.position;
    const double yaw = settings.yaw;
    const Eigen::Quaterniond turn(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
    for (size_t b = 0; b < model.bodies.size(); ++b) {
      const Body& body = model.bodies[b];
      if (body.parent != -1) continue;
      double* qb = q0.data() + model.q_index[b];
      if (body.joint.type == JointType::kFree) {
        Eigen::Vector3d p(qb[0], qb[1], qb[2]);
        p = turn * p + Eigen::Vector3d(shift.x, shift.y, shift.z);
        Eigen::Quaterniond r(qb[3], qb[4], qb[5], qb[6]);
        r = turn * r;
        qb[0] = p.x(), qb[1] = p.y(), qb[2] = p.z();
        qb[3] = r.w(), qb[4] = r.x(), qb[5] = r.y(), qb[6] = r.z();
      } else if (body.joint.type == JointType::kFreeEuler) {
        // translations run along the root's joint-frame axes: express the world shift there
        const Eigen::Vector3d local = body.orientation.conjugate() *
                                      Eigen::Vector3d(shift.x, shift.y, shift.z);
        for (int k = 0; k < 3; ++k) qb[k] += local[k];
      }
    }
  } else {
    q0 = q;
    model.NormalizeQuaternions(q0.data());
  }
  if (v.empty()) {
    v0.assign(static_cast<size_t>(model.nv), 0.0);
  } else {
    v0 = v;
  }
  return Status::Ok();
}

void DrawCharacter(const CharacterModel& model, const double* q, const Color& color, DrawList& out) {
  Kinematics<double> kin;
  ForwardKinematics(model, q, kin);
  auto world = [&](size_t b, const Eigen::Vector3d& local) {
    const Eigen::Vector3d x = kin.body[b].p + kin.body[b].R * local;
    return glm::dvec3(x.x(), x.y(), x.z());
  };
  for (size_t b = 0; b < model.bodies.size(); ++b) {
    const Body& body = model.bodies[b];
    for (const BodyShape& s : body.shapes) {
      switch (s.kind) {
        case BodyShape::Kind::kSphere: out.Sphere(world(b, s.from), s.radius, color); break;
        case BodyShape::Kind::kCapsule:
          out.Capsule(world(b, s.from), world(b, s.to), s.radius, color);
          break;
        case BodyShape::Kind::kBox: {
          const Eigen::Quaterniond r(kin.body[b].R);
          out.Box(world(b, s.from), glm::dvec3(s.half_extents.x(), s.half_extents.y(), s.half_extents.z()),
                  glm::dquat(r.w(), r.x(), r.y(), r.z()), color);
          break;
        }
      }
    }
    if (body.shapes.empty() && body.mass > 0.0) {
      // no shapes: a sphere at the centre of mass and a link to the parent
      const double r = std::max(0.02, 0.3 * std::cbrt(body.mass / 1000.0));
      out.Sphere(world(b, body.com), r, color);
      if (body.parent >= 0) {
        out.Capsule(world(static_cast<size_t>(body.parent), Eigen::Vector3d::Zero()),
                    world(b, Eigen::Vector3d::Zero()), 0.5 * r, color);
      }
    }
  }
}

const CharacterModel& TargetCharacter(Host& host, const ObjectRef& target,
                                      std::string_view what) {
  Object* object = host.Lookup(target);
  CharacterAbility* character = object ? object->As<CharacterAbility>() : nullptr;
  if (!character) {
    throw Error("parameter 'target' = '" + target.name +
                "' is not a character simulator added before " + std::string(what) +
                " (allowed: choreo.articulated.character or choreo.mujoco.character)");
  }
  return character->Model();
}

std::vector<std::string> SplitNames(std::string_view text) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : text) {
    if (c == ' ' || c == ',' || c == '\t' || c == '\n') {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

}  // namespace choreo::sdk
