// MotionToBvh: any character's motion as a BVH file. CharacterToBvh writes only what BVH holds
// directly (fixed joints, hinges about +x/+y/+z in unrotated frames, euler3, a free_euler root);
// this converts everything else first: ball joints and other hinges become euler3 joints (axes
// Z, X, Y, the usual motion-capture order) whose angles give the same rotation, a free root
// becomes a free_euler root turned for a Y-up file.
#include <cmath>

#include "choreo/sdk/bvh.h"

namespace choreo::sdk {

namespace {

const std::array<Eigen::Vector3d, 3> kZxy{Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX(),
                                          Eigen::Vector3d::UnitY()};

bool PlainChannel(const Body& body) {
  const Eigen::Vector3d& a = body.joint.axis;
  const bool unit = (a - Eigen::Vector3d::UnitX()).norm() == 0.0 ||
                    (a - Eigen::Vector3d::UnitY()).norm() == 0.0 ||
                    (a - Eigen::Vector3d::UnitZ()).norm() == 0.0;
  return unit && body.orientation.angularDistance(Eigen::Quaterniond::Identity()) == 0.0;
}

}  // namespace

Result<BvhFile> MotionToBvh(const CharacterModel& model_in, const CharacterMotion& motion,
                            const BvhImportOptions& options) {
  CharacterModel model = model_in;
  model.Finalize();
  if (model.nq == 0 || motion.frames.size() % static_cast<size_t>(model.nq) != 0) {
    return Status::Error("BVH export of '" + model.name + "': the motion holds " +
                         std::to_string(motion.frames.size()) + " values, not a whole number of " +
                         std::to_string(model.nq) + "-coordinate frames");
  }
  // 1. quaternion joints → Euler joints (the template says which order)
  CharacterModel euler = model;
  const Eigen::Quaterniond up =
      options.y_up ? Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()))
                   : Eigen::Quaterniond::Identity();
  for (Body& b : euler.bodies) {
    if (b.joint.type == JointType::kBall) {
      b.joint.type = JointType::kEuler3;
      b.joint.axes = kZxy;
    } else if (b.joint.type == JointType::kFree) {
      b.joint.type = JointType::kFreeEuler;
      b.joint.axes = kZxy;
      b.offset = Eigen::Vector3d::Zero();
      b.orientation = up;  // BVH positions run along the file's axes
    }
  }
  euler.Finalize();
  CharacterMotion m = ToEulerJoints(model, motion, euler);
  // 2. hinges BVH cannot write as one channel → euler3 with the same rotation
  CharacterModel out = euler;
  std::vector<size_t> hinge_bodies;
  for (size_t b = 0; b < out.bodies.size(); ++b) {
    Body& body = out.bodies[b];
    if (body.joint.type == JointType::kRevolute && !PlainChannel(body)) {
      body.joint.type = JointType::kEuler3;
      body.joint.axes = kZxy;
      body.joint.lower.clear();
      body.joint.upper.clear();
      hinge_bodies.push_back(b);
    }
  }
  if (!hinge_bodies.empty()) {
    out.Finalize();
    const size_t frames = m.frame_count(euler);
    CharacterMotion wide;
    wide.fps = m.fps;
    wide.frames.resize(frames * static_cast<size_t>(out.nq));
    std::vector<Eigen::Vector3d> hint(out.bodies.size(), Eigen::Vector3d::Zero());
    for (size_t f = 0; f < frames; ++f) {
      const double* src = m.frame(euler, f);
      double* dst = wide.frames.data() + f * static_cast<size_t>(out.nq);
      for (size_t b = 0; b < out.bodies.size(); ++b) {
        const JointType from = euler.bodies[b].joint.type, to = out.bodies[b].joint.type;
        const double* s = src + euler.q_index[b];
        double* d = dst + out.q_index[b];
        if (from == JointType::kRevolute && to == JointType::kEuler3) {
          const Eigen::Quaterniond r(Eigen::AngleAxisd(s[0], euler.bodies[b].joint.axis));
          const Eigen::Vector3d a = QuaternionToEuler(kZxy, r, hint[b]);
          hint[b] = a;
          for (int k = 0; k < 3; ++k) d[k] = a[k];
        } else {
          for (int k = 0; k < JointNq(from); ++k) d[k] = s[k];
        }
      }
    }
    m = std::move(wide);
  }
  return CharacterToBvh(out, m, options);
}

}  // namespace choreo::sdk
