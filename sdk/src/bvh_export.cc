// MotionToBvh: any character's motion as a BVH file. CharacterToBvh writes only what BVH holds
// directly (fixed joints, hinges about +x/+y/+z in unrotated frames, euler3, a free_euler root);
// this converts everything else first: ball joints and other hinges become euler3 joints whose
// angles give the same rotation, a free root becomes a free_euler root turned for a Y-up file.
// A ball or free joint keeps the axis order its `axes` name when they are x, y and z in some order
// (ToQuaternionJoints leaves a BVH joint's channel order there, so a file read and written keeps
// its channels); otherwise, and for hinges, Z, X, Y, the usual motion-capture order.
#include <cmath>

#include "choreo/sdk/bvh.h"

namespace choreo::sdk {

namespace {

const std::array<Eigen::Vector3d, 3> kZxy{Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX(),
                                          Eigen::Vector3d::UnitY()};

// True when `axes` are +x, +y and +z in some order: a BVH channel order.
bool ChannelOrder(const std::array<Eigen::Vector3d, 3>& axes) {
  int seen = 0;
  for (const Eigen::Vector3d& a : axes) {
    for (int k = 0; k < 3; ++k) {
      if (a == Eigen::Vector3d::Unit(k)) seen |= 1 << k;
    }
  }
  return seen == 7;
}

bool PlainChannel(const Body& body) {
  const Eigen::Vector3d& a = body.joint.axis;
  const bool unit = (a - Eigen::Vector3d::UnitX()).norm() == 0.0 ||
                    (a - Eigen::Vector3d::UnitY()).norm() == 0.0 ||
                    (a - Eigen::Vector3d::UnitZ()).norm() == 0.0;
  return unit && body.orientation.angularDistance(Eigen::Quaterniond::Identity()) == 0.0;
}

}  // namespace

Result<BvhFile> MotionToBvh(const Motion& motion, const BvhImportOptions& options) {
  if (!motion.model) return Status::Error("BVH export: the motion has no character model");
  CharacterModel model = *motion.model;
  model.Finalize();
  if (model.nq == 0 || motion.q.size() % static_cast<size_t>(model.nq) != 0) {
    return Status::Error("BVH export of '" + model.name + "': the motion holds " +
                         std::to_string(motion.q.size()) + " values, not a whole number of " +
                         std::to_string(model.nq) + "-coordinate frames");
  }
  // 1. quaternion joints → Euler joints (the template says which order)
  auto euler_ptr = std::make_shared<CharacterModel>(model);
  CharacterModel& euler = *euler_ptr;
  const Eigen::Quaterniond up =
      options.y_up ? Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()))
                   : Eigen::Quaterniond::Identity();
  for (Body& b : euler.bodies) {
    if (b.joint.type == JointType::kBall) {
      b.joint.type = JointType::kEuler3;
      if (!ChannelOrder(b.joint.axes)) b.joint.axes = kZxy;
    } else if (b.joint.type == JointType::kFree) {
      b.joint.type = JointType::kFreeEuler;
      if (!ChannelOrder(b.joint.axes)) b.joint.axes = kZxy;
      b.offset = Eigen::Vector3d::Zero();
      b.orientation = up;  // BVH positions run along the file's axes
    }
  }
  euler.Finalize();
  Motion m = ToEulerJoints(motion, euler_ptr);
  // 2. hinges BVH cannot write as one channel → euler3 with the same rotation
  auto out_ptr = std::make_shared<CharacterModel>(euler);
  CharacterModel& out = *out_ptr;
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
    const size_t frames = m.frame_count();
    Motion wide(out_ptr, m.fps);
    wide.q.resize(frames * static_cast<size_t>(out.nq));
    std::vector<Eigen::Vector3d> hint(out.bodies.size(), Eigen::Vector3d::Zero());
    for (size_t f = 0; f < frames; ++f) {
      const double* src = m.frame(f);
      double* dst = wide.q.data() + f * static_cast<size_t>(out.nq);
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
  return CharacterToBvh(m, options);
}

}  // namespace choreo::sdk
