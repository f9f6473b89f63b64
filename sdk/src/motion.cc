// sdk::Motion and its operations (motion.h).
#include "choreo/sdk/motion.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "choreo/sdk/assert.h"
#include "choreo/sdk/bvh.h"
#include "choreo/sdk/kinematics.h"
#include "number_text.h"

namespace choreo::sdk {

namespace {

std::string Num(double v) { return detail::Num(v, 10); }

std::string Who(const Motion& m) {
  return m.source.empty() ? "motion" : "motion '" + m.source + "'";
}

// Annotations of frames [first, first + count), shifted to start at 0; those outside are dropped.
std::vector<MotionAnnotation> ClipAnnotations(const std::vector<MotionAnnotation>& in, long first,
                                              long count) {
  std::vector<MotionAnnotation> out;
  for (MotionAnnotation a : in) {
    const long lo = std::max<long>(a.first, first), hi = std::min<long>(a.last, first + count - 1);
    if (lo > hi) continue;
    a.first = static_cast<int>(lo - first);
    a.last = static_cast<int>(hi - first);
    out.push_back(std::move(a));
  }
  return out;
}

// The same coordinates: what Concatenate and Blend need of two motions.
Status SameCoordinates(const Motion& a, const Motion& b, const char* what) {
  if (!a.model || !b.model) return Status::Error(std::string(what) + ": a motion has no model");
  if (a.model == b.model) return Status::Ok();
  if (a.model->nq != b.model->nq || a.model->CoordinateNames() != b.model->CoordinateNames()) {
    return Status::Error(std::string(what) + ": " + Who(a) + " (character '" + a.model->name +
                         "', " + std::to_string(a.model->nq) + " coordinates) and " + Who(b) +
                         " (character '" + b.model->name + "', " + std::to_string(b.model->nq) +
                         " coordinates) are not motions of the same character");
  }
  return Status::Ok();
}

template <class Fn>
void ForEachFramePose(const Motion& motion, Fn&& fn) {
  Kinematics<double> kin;
  for (size_t f = 0; f < motion.frame_count(); ++f) {
    ForwardKinematics(*motion.model, motion.frame(f), kin);
    fn(f, kin);
  }
}

std::vector<int> AllBodies(const Motion& motion, const std::vector<int>& bodies) {
  if (!bodies.empty()) return bodies;
  std::vector<int> all(motion.model ? motion.model->bodies.size() : 0);
  for (size_t b = 0; b < all.size(); ++b) all[b] = static_cast<int>(b);
  return all;
}

}  // namespace

Motion::Motion(std::shared_ptr<const CharacterModel> model_in, double fps_in, size_t frames)
    : model(std::move(model_in)), fps(fps_in) {
  if (model && frames > 0) {
    const Eigen::VectorXd neutral = model->NeutralQ();
    q.resize(frames * static_cast<size_t>(model->nq));
    for (size_t f = 0; f < frames; ++f)
      std::copy(neutral.data(), neutral.data() + model->nq, frame(f));
  }
}

std::string Motion::Describe() const {
  return source.empty() ? "a motion of " + std::to_string(frame_count()) + " frames" : source;
}

double Motion::duration() const {
  const size_t n = frame_count();
  return n < 2 ? 0.0 : static_cast<double>(n - 1) / fps;
}

Eigen::VectorXd Motion::FrameVector(size_t i) const {
  return Eigen::Map<const Eigen::VectorXd>(frame(i), nq());
}

void Motion::Sample(double t, double* out) const {
  const size_t n = frame_count();
  CHOREO_ASSERT(n > 0, "Motion::Sample on an empty motion");
  const double x = std::clamp(t * fps, 0.0, static_cast<double>(n - 1));
  const size_t i = std::min(static_cast<size_t>(x), n - 1);
  const double s = x - static_cast<double>(i);
  if (i + 1 >= n || s == 0.0) {
    std::copy(frame(i), frame(i) + nq(), out);
    return;
  }
  InterpolateConfiguration(*model, frame(i), frame(i + 1), s, out);
}

Status Motion::Check() const {
  const std::string who = Who(*this);
  if (!model) return Status::Error(who + " has no character model");
  if (!(fps > 0.0) || !std::isfinite(fps)) {
    return Status::Error(who + ": fps " + Num(fps) + " is not allowed; it must be > 0 and finite");
  }
  const size_t n = static_cast<size_t>(model->nq);
  if (n == 0) return Status::Error(who + ": character '" + model->name + "' has no coordinates");
  if (q.size() % n != 0) {
    return Status::Error(who + ": " + std::to_string(q.size()) +
                         " values are not a whole number of " + std::to_string(n) +
                         "-coordinate frames of character '" + model->name + "'");
  }
  const std::vector<std::string> names = model->CoordinateNames();
  for (size_t i = 0; i < q.size(); ++i) {
    if (!std::isfinite(q[i])) {
      return Status::Error(who + ": frame " + std::to_string(i / n) + ", coordinate '" +
                           names[i % n] + "' is " + Num(q[i]) + "; coordinates must be finite");
    }
  }
  const long frames = static_cast<long>(frame_count());
  for (size_t k = 0; k < annotations.size(); ++k) {
    const MotionAnnotation& a = annotations[k];
    const std::string what =
        who + ": annotation " + std::to_string(k) + " ('" + a.kind + "' of '" + a.effector + "')";
    if (a.kind.empty()) return Status::Error(what + " has no kind (e.g. \"plant\", \"mark\")");
    if (a.first < 0 || a.last < a.first || a.last >= frames) {
      return Status::Error(what + " covers frames " + std::to_string(a.first) + "–" +
                           std::to_string(a.last) + "; it must lie within 0–" +
                           std::to_string(frames - 1) + " with first ≤ last");
    }
  }
  return Status::Ok();
}

// ---- operations ----

Result<Motion> Slice(const Motion& motion, size_t first, size_t count) {
  const size_t n = motion.frame_count();
  if (first > n || count > n - first) {
    return Status::Error("slice of " + Who(motion) + ": frames " + std::to_string(first) + " to " +
                         std::to_string(first + count) + " (exclusive) lie outside its " +
                         std::to_string(n) + " frames");
  }
  Motion out(motion.model, motion.fps);
  out.source = motion.source;
  out.q.assign(motion.frame(first), motion.frame(first) + count * static_cast<size_t>(motion.nq()));
  out.annotations =
      ClipAnnotations(motion.annotations, static_cast<long>(first), static_cast<long>(count));
  return out;
}

Result<Motion> Concatenate(const Motion& a, const Motion& b) {
  if (Status s = SameCoordinates(a, b, "concatenate"); !s.ok()) return s;
  if (a.fps != b.fps) {
    return Status::Error("concatenate: " + Who(a) + " runs at " + Num(a.fps) + " fps and " +
                         Who(b) + " at " + Num(b.fps) + " fps; resample one first");
  }
  Motion out = a;
  out.q.insert(out.q.end(), b.q.begin(), b.q.end());
  const int shift = static_cast<int>(a.frame_count());
  for (MotionAnnotation x : b.annotations) {
    x.first += shift;
    x.last += shift;
    out.annotations.push_back(std::move(x));
  }
  return out;
}

void InterpolateConfiguration(const CharacterModel& model, const double* q0, const double* q1,
                              double s, double* out) {
  // q0 ⊕ s (q1 ⊖ q0): slerp for quaternions (the geodesic), linear for everything else
  Eigen::VectorXd v(model.nv);
  model.Difference(q0, q1, 1.0, v.data());
  std::copy(q0, q0 + model.nq, out);
  model.Integrate(out, v.data(), s);
}

Result<Motion> Resample(const Motion& motion, double fps) {
  if (Status s = motion.Check(); !s.ok()) return s;
  if (!(fps > 0.0) || !std::isfinite(fps)) {
    return Status::Error("resample of " + Who(motion) + ": fps " + Num(fps) +
                         " is not allowed; it must be > 0 and finite");
  }
  const size_t n = motion.frame_count();
  // frames at k / fps up to the duration; a tiny tolerance keeps the last frame of an exact ratio
  const size_t m = n == 0 ? 0 : static_cast<size_t>(std::floor(motion.duration() * fps + 1e-9)) + 1;
  Motion out(motion.model, fps);
  out.source = motion.source;
  out.q.resize(m * static_cast<size_t>(motion.nq()));
  for (size_t k = 0; k < m; ++k) motion.Sample(static_cast<double>(k) / fps, out.frame(k));
  for (MotionAnnotation a : motion.annotations) {
    auto map = [&](int f) {
      const long r = std::lround(static_cast<double>(f) * fps / motion.fps);
      return static_cast<int>(std::clamp<long>(r, 0, static_cast<long>(m) - 1));
    };
    a.first = map(a.first);
    a.last = map(a.last);
    out.annotations.push_back(std::move(a));
  }
  return out;
}

Result<Motion> Blend(const Motion& a, const Motion& b, size_t window) {
  if (Status s = SameCoordinates(a, b, "blend"); !s.ok()) return s;
  if (a.fps != b.fps) {
    return Status::Error("blend: " + Who(a) + " runs at " + Num(a.fps) + " fps and " + Who(b) +
                         " at " + Num(b.fps) + " fps; resample one first");
  }
  const size_t na = a.frame_count(), nb = b.frame_count();
  if (window > na || window > nb) {
    return Status::Error("blend: window " + std::to_string(window) + " frames is longer than " +
                         (window > na ? Who(a) : Who(b)) + " (" +
                         std::to_string(window > na ? na : nb) + " frames)");
  }
  const size_t nq = static_cast<size_t>(a.nq());
  Motion out(a.model, a.fps);
  out.source = a.source;
  out.q.resize((na + nb - window) * nq);
  std::copy(a.q.begin(), a.q.begin() + static_cast<long>((na - window) * nq), out.q.begin());
  for (size_t k = 0; k < window; ++k) {
    // weights run strictly inside (0, 1) so neither end frame is dropped outright
    const double t = (static_cast<double>(k) + 1.0) / (static_cast<double>(window) + 1.0);
    const double s = t * t * (3.0 - 2.0 * t);
    InterpolateConfiguration(*a.model, a.frame(na - window + k), b.frame(k), s,
                             out.frame(na - window + k));
  }
  std::copy(b.q.begin() + static_cast<long>(window * nq), b.q.end(),
            out.q.begin() + static_cast<long>(na * nq));
  out.annotations = a.annotations;
  const int shift = static_cast<int>(na - window);
  for (MotionAnnotation x : b.annotations) {
    x.first += shift;
    x.last += shift;
    out.annotations.push_back(std::move(x));
  }
  return out;
}

std::vector<double> Velocities(const Motion& motion) {
  const size_t n = motion.frame_count();
  const size_t nv = motion.model ? static_cast<size_t>(motion.model->nv) : 0;
  std::vector<double> v(n * nv, 0.0);
  if (n < 2) return v;
  for (size_t f = 0; f < n; ++f) {
    const size_t lo = f == 0 ? 0 : f - 1, hi = f + 1 == n ? f : f + 1;
    motion.model->Difference(motion.frame(lo), motion.frame(hi),
                             static_cast<double>(hi - lo) / motion.fps, v.data() + f * nv);
  }
  return v;
}

std::vector<Eigen::Vector3d> BodyPositions(const Motion& motion, const std::vector<int>& bodies) {
  const std::vector<int> which = AllBodies(motion, bodies);
  std::vector<Eigen::Vector3d> out;
  out.reserve(motion.frame_count() * which.size());
  ForEachFramePose(motion, [&](size_t, const Kinematics<double>& kin) {
    for (int b : which) out.push_back(kin.body[static_cast<size_t>(b)].p);
  });
  return out;
}

std::vector<Eigen::Quaterniond> BodyOrientations(const Motion& motion,
                                                 const std::vector<int>& bodies) {
  const std::vector<int> which = AllBodies(motion, bodies);
  std::vector<Eigen::Quaterniond> out;
  out.reserve(motion.frame_count() * which.size());
  ForEachFramePose(motion, [&](size_t, const Kinematics<double>& kin) {
    for (int b : which) out.emplace_back(kin.body[static_cast<size_t>(b)].R);
  });
  return out;
}

std::vector<Eigen::Vector3d> PointPositions(const Motion& motion, const std::vector<int>& body,
                                            const std::vector<Eigen::Vector3d>& local) {
  CHOREO_ASSERT(body.size() == local.size(), "PointPositions: one local point per body");
  std::vector<Eigen::Vector3d> out;
  out.reserve(motion.frame_count() * body.size());
  ForEachFramePose(motion, [&](size_t, const Kinematics<double>& kin) {
    for (size_t k = 0; k < body.size(); ++k) out.push_back(PointPosition(kin, body[k], local[k]));
  });
  return out;
}

double StandingHeight(const CharacterModel& model) {
  if (model.bodies.empty()) return 0.0;
  Kinematics<double> kin;
  const Eigen::VectorXd q = model.NeutralQ();
  ForwardKinematics(model, q.data(), kin);
  double lo = kin.body[0].p.z(), hi = lo;
  for (const Pose<double>& pose : kin.body) {
    lo = std::min(lo, pose.p.z());
    hi = std::max(hi, pose.p.z());
  }
  return hi - lo;
}

namespace {

// The centre of mass and the momenta need a model with mass.
Status NeedsMass(const Motion& motion, const char* what) {
  if (!motion.model) return Status::Error(Who(motion) + " has no character model");
  if (!(motion.model->TotalMass() > 0.0)) {
    return Status::Error(std::string(what) + " of " + Who(motion) + ": character '" +
                         motion.model->name +
                         "' has no mass (a BVH skeleton needs bodies: read it with "
                         "body=\"de_leva\")");
  }
  return Status::Ok();
}

}  // namespace

Result<std::vector<Eigen::Vector3d>> CenterOfMassTrajectory(const Motion& motion) {
  if (Status s = NeedsMass(motion, "centre of mass"); !s.ok()) return s;
  std::vector<Eigen::Vector3d> out;
  out.reserve(motion.frame_count());
  ForEachFramePose(motion, [&](size_t, const Kinematics<double>& kin) {
    out.push_back(CenterOfMass(*motion.model, kin));
  });
  return out;
}

Result<MomentumTrajectory> MomentumOf(const Motion& motion) {
  if (Status s = NeedsMass(motion, "momentum"); !s.ok()) return s;
  const std::vector<double> v = Velocities(motion);
  const size_t nv = static_cast<size_t>(motion.model->nv);
  MomentumTrajectory out;
  std::vector<BodyVelocity<double>> vel;
  ForEachFramePose(motion, [&](size_t f, const Kinematics<double>& kin) {
    BodyVelocities(*motion.model, kin, v.data() + f * nv, vel);
    out.linear.push_back(LinearMomentum(*motion.model, kin, vel));
    out.angular.push_back(AngularMomentum(*motion.model, kin, vel));
  });
  return out;
}

namespace {

// "coordinate 7 is 'a' in the motion and 'b' in the character", or "" when they agree
std::string FirstMismatch(const CharacterModel& motion, const CharacterModel& character) {
  const std::vector<std::string> a = motion.CoordinateNames(), b = character.CoordinateNames();
  const std::string counts = a.size() == b.size() ? ""
                                                  : " (the motion has " + std::to_string(a.size()) +
                                                        " coordinates, the character " +
                                                        std::to_string(b.size()) + ")";
  const size_t n = std::min(a.size(), b.size());
  for (size_t i = 0; i < n; ++i) {
    if (a[i] != b[i]) {
      return "coordinate " + std::to_string(i) + " is '" + a[i] + "' in the motion and '" + b[i] +
             "' in the character" + counts;
    }
  }
  if (a.size() == b.size()) return "";
  return "coordinate " + std::to_string(n) + " ('" + (a.size() > n ? a[n] : b[n]) +
         "') is only in " + (a.size() > n ? "the motion" : "the character") + counts;
}

// The same bodies, each joint the same or its Euler ↔ quaternion counterpart.
bool SameBodies(const CharacterModel& a, const CharacterModel& b) {
  if (a.bodies.size() != b.bodies.size()) return false;
  auto kind = [](JointType t) {
    if (t == JointType::kEuler3) return JointType::kBall;
    if (t == JointType::kFreeEuler) return JointType::kFree;
    return t;
  };
  for (size_t i = 0; i < a.bodies.size(); ++i) {
    if (a.bodies[i].name != b.bodies[i].name) return false;
    if (kind(a.bodies[i].joint.type) != kind(b.bodies[i].joint.type)) return false;
  }
  return true;
}

}  // namespace

Result<Motion> MotionOnModel(const Motion& motion, std::shared_ptr<const CharacterModel> model) {
  if (!motion.model || !model) return Status::Error("a motion and a model are needed");
  std::string mismatch = FirstMismatch(*motion.model, *model);
  if (mismatch.empty()) {
    Motion out = motion;
    out.model = std::move(model);
    return out;
  }
  if (!SameBodies(*motion.model, *model)) return Status::Error(mismatch);
  // quaternions first (every joint of the motion on the manifold), then Euler where the
  // character has it
  Motion converted = ToEulerJoints(ToQuaternionJoints(motion), model);
  converted.model = std::move(model);
  return converted;
}

// ---- files ----

std::string AnnotationPath(std::string_view motion_path) {
  return std::filesystem::path(motion_path).replace_extension(".annotations.json").string();
}

Status WriteAnnotations(const Motion& motion, const std::string& path) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) {
    return Status::Error("cannot create annotation file '" + path + "': " + std::strerror(errno));
  }
  // one annotation a line: easy to diff and to edit by hand
  out << "{\"version\": 1, \"fps\": " << nlohmann::json(motion.fps).dump()
      << ", \"annotations\": [";
  for (size_t k = 0; k < motion.annotations.size(); ++k) {
    const MotionAnnotation& a = motion.annotations[k];
    const nlohmann::ordered_json j = {{"effector", a.effector},
                                      {"kind", a.kind},
                                      {"first", a.first},
                                      {"last", a.last},
                                      {"note", a.note}};
    out << (k == 0 ? "\n  " : ",\n  ") << j.dump();
  }
  out << (motion.annotations.empty() ? "]}\n" : "\n]}\n");
  out.close();
  if (!out)
    return Status::Error("cannot write annotation file '" + path + "': " + std::strerror(errno));
  return Status::Ok();
}

Result<std::vector<MotionAnnotation>> ReadAnnotations(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return Status::Error("cannot open annotation file '" + path + "': " + std::strerror(errno));
  }
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    // e.byte is the offset; the message names the line through it
    return Status::Error("annotation file '" + path + "': not valid JSON: " + e.what());
  }
  if (!doc.is_object() || !doc.contains("annotations") || !doc["annotations"].is_array()) {
    return Status::Error("annotation file '" + path +
                         "': expected an object with an \"annotations\" list");
  }
  std::vector<MotionAnnotation> out;
  const nlohmann::json& list = doc["annotations"];
  for (size_t k = 0; k < list.size(); ++k) {
    const nlohmann::json& e = list[k];
    const std::string who = "annotation file '" + path + "', entry " + std::to_string(k);
    if (!e.is_object()) return Status::Error(who + ": expected an object, found " + e.dump());
    MotionAnnotation a;
    for (const char* key : {"kind", "first", "last"}) {
      if (!e.contains(key)) return Status::Error(who + ": the field \"" + key + "\" is missing");
    }
    if (!e["kind"].is_string() || e["kind"].get<std::string>().empty()) {
      return Status::Error(who + ": \"kind\" is " + e["kind"].dump() +
                           "; it must be a word such as \"plant\" or \"mark\"");
    }
    for (const char* key : {"first", "last"}) {
      if (!e[key].is_number_integer() || e[key].get<long>() < 0) {
        return Status::Error(who + ": \"" + key + "\" is " + e[key].dump() +
                             "; it must be a frame number ≥ 0");
      }
    }
    a.kind = e["kind"].get<std::string>();
    a.first = e["first"].get<int>();
    a.last = e["last"].get<int>();
    if (a.last < a.first) {
      return Status::Error(who + ": \"last\" " + std::to_string(a.last) +
                           " comes before \"first\" " + std::to_string(a.first));
    }
    if (e.contains("effector")) {
      if (!e["effector"].is_string()) {
        return Status::Error(who + ": \"effector\" is " + e["effector"].dump() +
                             "; it must be a name");
      }
      a.effector = e["effector"].get<std::string>();
    }
    if (e.contains("note") && e["note"].is_string()) a.note = e["note"].get<std::string>();
    out.push_back(std::move(a));
  }
  return out;
}

Result<Motion> ReadMotion(const std::string& path, const MotionReadOptions& options) {
  Result<BvhFile> file = ReadBvh(path);
  if (!file.ok()) return file.status();
  BvhImportOptions import;
  import.scale = options.scale;
  import.y_up = options.y_up;
  Result<Motion> motion = BvhToCharacter(file.value(), import);
  if (!motion.ok()) return Status::Error("'" + path + "': " + motion.status().message());
  Motion out = options.quaternions ? ToQuaternionJoints(motion.value()) : std::move(motion.value());
  out.source = path;
  {
    // the model's name is the file's stem, its source the file
    auto model = std::make_shared<CharacterModel>(*out.model);
    model->name = std::filesystem::path(path).stem().string();
    model->source = path;
    out.model = std::move(model);
  }
  const std::string side = AnnotationPath(path);
  if (std::ifstream(side).good()) {
    Result<std::vector<MotionAnnotation>> notes = ReadAnnotations(side);
    if (!notes.ok()) return notes.status();
    out.annotations = std::move(notes.value());
    if (Status s = out.Check(); !s.ok())
      return Status::Error(s.message() + " (from '" + side + "')");
  }
  return out;
}

Status WriteMotion(const Motion& motion, const std::string& path, double scale) {
  if (Status s = motion.Check(); !s.ok()) return s;
  BvhImportOptions options;
  options.scale = scale;
  Result<BvhFile> file = MotionToBvh(motion, options);
  if (!file.ok()) return Status::Error("writing '" + path + "': " + file.status().message());
  if (Status s = WriteBvh(file.value(), path); !s.ok()) return s;
  const std::string side = AnnotationPath(path);
  if (!motion.annotations.empty()) return WriteAnnotations(motion, side);
  std::remove(side.c_str());  // a stale file beside it would attach old marks on the next read
  return Status::Ok();
}

}  // namespace choreo::sdk
