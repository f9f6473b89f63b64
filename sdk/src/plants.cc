// Foot-plant detection after digest 003 §4.3 (the detector the path-warper digest recommends for
// Gleicher's constraint identification) and ground/flight stages after digest 001 §3.3.
//
// Positions come from forward kinematics along the effectors' chains only (the root down to each
// foot), which is what keeps a 1,247-frame capture well under a millisecond.
#include "choreo/sdk/plants.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <optional>
#include <sstream>

#include "choreo/sdk/kinematics.h"
#include "number_text.h"

namespace choreo::sdk {

namespace {

using detail::Num;

// the virtual heel of digest 003 §8: 0.07 m below the ankle and 0.05 m behind it
constexpr double kHeelDown = 0.07, kHeelBack = 0.05;

std::string Lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

bool EndsWith(const std::string& s, std::string_view suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}
bool StartsWith(const std::string& s, std::string_view prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

// 0 = left, 1 = right, -1 = neither: "LeftFoot", "LFoot", "foot_l", "l_foot", "Foot.L"
int SideOf(const std::string& name) {
  const std::string l = Lower(name);
  if (StartsWith(l, "left")) return 0;
  if (StartsWith(l, "right")) return 1;
  if (EndsWith(l, "_l") || EndsWith(l, ".l") || EndsWith(l, "_left")) return 0;
  if (EndsWith(l, "_r") || EndsWith(l, ".r") || EndsWith(l, "_right")) return 1;
  if (StartsWith(l, "l_")) return 0;
  if (StartsWith(l, "r_")) return 1;
  if (name.size() > 1 && std::isupper(static_cast<unsigned char>(name[1]))) {
    if (name[0] == 'L') return 0;
    if (name[0] == 'R') return 1;
  }
  return -1;
}

// World poses of the bodies on the chains from the root to `targets`: the conventions of
// ForwardKinematics (kinematics.h), composed as quaternions rather than matrices and without the
// velocity axes or the other bodies, which is what keeps the detection over a 1,247-frame capture
// under a millisecond. Positions agree with ForwardKinematics to rounding (1e-15 m).
class ChainKinematics {
 public:
  using Quat = Eigen::Quaterniond;
  ChainKinematics(const CharacterModel& model, const std::vector<int>& targets) : model_(model) {
    needed_.assign(model.bodies.size(), 0);
    for (int b : targets) {
      for (int a = b; a >= 0 && !needed_[static_cast<size_t>(a)];
           a = model.bodies[static_cast<size_t>(a)].parent) {
        needed_[static_cast<size_t>(a)] = 1;
      }
    }
    for (size_t b = 0; b < needed_.size(); ++b) {
      if (needed_[b]) order_.push_back(static_cast<int>(b));
    }
    p_.resize(model.bodies.size());
    r_.resize(model.bodies.size());
    turned_.resize(model.bodies.size());
    for (size_t b = 0; b < model.bodies.size(); ++b) {
      // most joint frames are not turned in their parent (every joint below a BVH root)
      turned_[b] = model.bodies[b].orientation.coeffs() != Quat::Identity().coeffs();
    }
  }

  void Compute(const double* q) {
    for (int bi : order_) {
      const size_t b = static_cast<size_t>(bi);
      const Body& body = model_.bodies[b];
      const Joint& joint = body.joint;
      const bool root = body.parent < 0;
      const Quat parent_r = root ? Quat::Identity() : r_[static_cast<size_t>(body.parent)];
      const Eigen::Vector3d parent_p =
          root ? Eigen::Vector3d::Zero() : p_[static_cast<size_t>(body.parent)];
      const double* qb = q + model_.q_index[b];
      const Quat r0 = turned_[b] ? parent_r * body.orientation : parent_r;
      const Eigen::Vector3d origin = parent_p + parent_r * body.offset;
      switch (joint.type) {
        case JointType::kFixed:
          r_[b] = r0;
          p_[b] = origin;
          break;
        case JointType::kRevolute:
          r_[b] = r0 * Quat(Eigen::AngleAxisd(qb[0], joint.axis));
          p_[b] = origin;
          break;
        case JointType::kPrismatic:
          r_[b] = r0;
          p_[b] = origin + r0 * (joint.axis * qb[0]);
          break;
        case JointType::kBall:
          r_[b] = r0 * Quat(qb[0], qb[1], qb[2], qb[3]).normalized();
          p_[b] = origin;
          break;
        case JointType::kEuler3:
        case JointType::kFreeEuler: {
          int k0 = 0;
          Eigen::Vector3d p = origin;
          if (joint.type == JointType::kFreeEuler) {
            p += r0 * Eigen::Vector3d(qb[0], qb[1], qb[2]);
            k0 = 3;
          }
          Quat r = r0;
          for (int k = 0; k < 3; ++k) {
            r = r * Quat(Eigen::AngleAxisd(qb[k0 + k], joint.axes[static_cast<size_t>(k)]));
          }
          r_[b] = r;
          p_[b] = p;
          break;
        }
        case JointType::kFree:
          p_[b] = parent_p + parent_r * Eigen::Vector3d(qb[0], qb[1], qb[2]);
          r_[b] = parent_r * Quat(qb[3], qb[4], qb[5], qb[6]).normalized();
          break;
      }
    }
  }

  Eigen::Vector3d Point(int body, const Eigen::Vector3d& local) const {
    return p_[static_cast<size_t>(body)] + r_[static_cast<size_t>(body)] * local;
  }
  const Eigen::Vector3d& Origin(int body) const { return p_[static_cast<size_t>(body)]; }
  Eigen::Matrix3d Rotation(int body) const {
    return r_[static_cast<size_t>(body)].toRotationMatrix();
  }

 private:
  const CharacterModel& model_;
  std::vector<char> needed_;
  std::vector<int> order_;
  std::vector<Eigen::Vector3d> p_;
  std::vector<Quat> r_;
  std::vector<char> turned_;
};

std::string BodyList(const CharacterModel& model) {
  std::string s;
  for (const Body& b : model.bodies) s += (s.empty() ? "" : ", ") + b.name;
  return s;
}

std::string Who(const CharacterModel& model) {
  return "character '" + model.name + "'" + (model.source.empty() ? "" : " (" + model.source + ")");
}

// The farthest contact point of a body from its origin: where BvhToCharacter put its End Site.
int EndSiteContact(const CharacterModel& model, int body) {
  int best = -1;
  for (size_t c = 0; c < model.contacts.size(); ++c) {
    const ContactPoint& cp = model.contacts[c];
    if (cp.body != body || cp.position.norm() == 0.0) continue;
    if (best < 0 || cp.position.norm() > model.contacts[static_cast<size_t>(best)].position.norm())
      best = static_cast<int>(c);
  }
  return best;
}

// Intervals of true frames.
std::vector<PlantInterval> Runs(const std::vector<char>& on) {
  std::vector<PlantInterval> out;
  const int n = static_cast<int>(on.size());
  for (int i = 0; i < n;) {
    if (!on[static_cast<size_t>(i)]) {
      ++i;
      continue;
    }
    int j = i;
    while (j + 1 < n && on[static_cast<size_t>(j + 1)]) ++j;
    out.emplace_back(i, j);
    i = j + 1;
  }
  return out;
}

// Sorted intervals merged where they overlap or are separated by at most `gap` frames.
std::vector<PlantInterval> Close(std::vector<PlantInterval> in, int gap) {
  std::sort(in.begin(), in.end());
  std::vector<PlantInterval> out;
  for (const PlantInterval& r : in) {
    if (!out.empty() && r.first - out.back().second - 1 <= gap) {
      out.back().second = std::max(out.back().second, r.second);
    } else {
      out.push_back(r);
    }
  }
  return out;
}

std::vector<PlantInterval> DropShort(std::vector<PlantInterval> in, int min_frames) {
  in.erase(
      std::remove_if(in.begin(), in.end(),
                     [&](const PlantInterval& r) { return r.second - r.first + 1 < min_frames; }),
      in.end());
  return in;
}

}  // namespace

Result<std::vector<PlantEffector>> DefaultFeet(const CharacterModel& model_in) {
  CharacterModel model = model_in;
  model.Finalize();
  const size_t nb = model.bodies.size();
  // the ankle body of each side: "foot" preferred to "ankle"; the first (closest to the root)
  int foot[2] = {-1, -1};
  for (int pass = 0; pass < 2; ++pass) {
    const char* word = pass == 0 ? "foot" : "ankle";
    for (size_t b = 0; b < nb; ++b) {
      const std::string l = Lower(model.bodies[b].name);
      if (l.find(word) == std::string::npos || l.find("toe") != std::string::npos) continue;
      const int side = SideOf(model.bodies[b].name);
      if (side >= 0 && foot[side] < 0) foot[side] = static_cast<int>(b);
    }
  }
  for (int side = 0; side < 2; ++side) {
    if (foot[side] < 0) {
      return Status::Error("plant detection: " + Who(model) + " has no " +
                           (side == 0 ? "left" : "right") +
                           " foot: no body is named like LeftFoot, LeftAnkle, LFoot or foot_l "
                           "(the bodies are " +
                           BodyList(model) + "); name the effectors explicitly");
    }
  }
  const Eigen::VectorXd neutral = model.NeutralQ();
  std::vector<int> all(nb);
  for (size_t b = 0; b < nb; ++b) all[b] = static_cast<int>(b);
  ChainKinematics kin(model, all);
  kin.Compute(neutral.data());

  std::vector<PlantEffector> out;
  for (int side = 0; side < 2; ++side) {
    const std::string suffix = side == 0 ? "_l" : "_r";
    const int f = foot[side];
    const Eigen::Vector3d ankle_p = kin.Origin(f);
    const Eigen::Matrix3d ankle_R = kin.Rotation(f);
    PlantEffector e;
    e.name = model.bodies[static_cast<size_t>(f)].name;
    // the toe: a child body (named "toe" preferred), else the foot's contacts ahead of the ankle
    int toe = -1;
    for (size_t b = 0; b < nb; ++b) {
      if (model.bodies[b].parent != f) continue;
      const bool named = Lower(model.bodies[b].name).find("toe") != std::string::npos;
      if (toe < 0 || named) toe = static_cast<int>(b);
      if (named) break;
    }
    std::vector<int> own;  // the foot's own contact points
    for (size_t c = 0; c < model.contacts.size(); ++c) {
      if (model.contacts[c].body == f) own.push_back(static_cast<int>(c));
    }
    Eigen::Vector3d toe_world;
    if (toe >= 0) {
      toe_world = kin.Origin(toe);
    } else if (!own.empty()) {
      toe_world = Eigen::Vector3d::Zero();
      for (int c : own) toe_world += kin.Point(f, model.contacts[static_cast<size_t>(c)].position);
      toe_world /= static_cast<double>(own.size());
    } else {
      return Status::Error("plant detection: " + Who(model) + ": foot '" + e.name +
                           "' has no toe body and no contact points to stand on; name the "
                           "effectors explicitly");
    }
    Eigen::Vector3d forward = toe_world - ankle_p;
    forward.z() = 0.0;
    if (forward.norm() < 1e-9) {
      return Status::Error("plant detection: " + Who(model) + ": foot '" + e.name +
                           "' has its toe straight below the ankle at the neutral pose, so "
                           "there is no forward direction for its heel; name the effectors "
                           "explicitly");
    }
    forward.normalize();
    // the foot's contacts split into those behind and ahead of the ankle
    Eigen::Vector3d heel_local = Eigen::Vector3d::Zero(), ahead_local = Eigen::Vector3d::Zero();
    int behind = 0, ahead = 0;
    for (int c : own) {
      const Eigen::Vector3d& local = model.contacts[static_cast<size_t>(c)].position;
      if ((kin.Point(f, local) - ankle_p).dot(forward) < 0.0) {
        heel_local += local;
        ++behind;
      } else {
        ahead_local += local;
        ++ahead;
      }
    }
    PlantPoint heel{"heel" + suffix, f, Eigen::Vector3d::Zero()};
    if (behind > 0) {
      heel.local = heel_local / behind;
    } else {
      const Eigen::Vector3d world =
          ankle_p - kHeelBack * forward - kHeelDown * Eigen::Vector3d::UnitZ();
      heel.local = ankle_R.transpose() * (world - ankle_p);
    }
    e.points.push_back(heel);
    if (toe >= 0) {
      e.points.push_back({"toe" + suffix, toe, Eigen::Vector3d::Zero()});
      const int tip = EndSiteContact(model, toe);
      if (tip >= 0) {
        e.points.push_back(
            {"toe_tip" + suffix, toe, model.contacts[static_cast<size_t>(tip)].position});
      }
    } else if (ahead > 0) {
      e.points.push_back({"toe" + suffix, f, ahead_local / ahead});
    }
    out.push_back(std::move(e));
  }
  return out;
}

Result<std::vector<PlantEffector>> PlantEffectors(const CharacterModel& model,
                                                  const std::vector<std::string>& names) {
  if (names.empty()) return DefaultFeet(model);
  std::vector<PlantEffector> out;
  std::optional<Result<std::vector<PlantEffector>>> feet;
  for (const std::string& name : names) {
    if (!feet) feet = DefaultFeet(model);
    bool found = false;
    if (feet->ok()) {
      for (const PlantEffector& f : feet->value()) {
        if (f.name == name) {
          out.push_back(f);
          found = true;
          break;
        }
        for (const PlantPoint& p : f.points) {
          if (p.name == name) {
            out.push_back({name, {p}});
            found = true;
            break;
          }
        }
        if (found) break;
      }
    }
    if (found) continue;
    if (const int b = model.FindBody(name); b >= 0) {
      out.push_back({name, {{name, b, Eigen::Vector3d::Zero()}}});
      continue;
    }
    if (EndsWith(name, "_end")) {
      const int b = model.FindBody(name.substr(0, name.size() - 4));
      const int c = b >= 0 ? EndSiteContact(model, b) : -1;
      if (c >= 0) {
        out.push_back({name, {{name, b, model.contacts[static_cast<size_t>(c)].position}}});
        continue;
      }
    }
    if (StartsWith(name, "contact")) {
      const std::string digits = name.substr(7);
      if (!digits.empty() && digits.size() < 9 &&
          std::all_of(digits.begin(), digits.end(), [](char ch) { return std::isdigit(ch); })) {
        const size_t c = static_cast<size_t>(std::stoul(digits));
        if (c < model.contacts.size()) {
          out.push_back({name, {{name, model.contacts[c].body, model.contacts[c].position}}});
          continue;
        }
      }
    }
    std::string feet_names;
    if (feet->ok()) {
      for (const PlantEffector& f : feet->value()) {
        feet_names += f.name + " (";
        for (size_t k = 0; k < f.points.size(); ++k)
          feet_names += (k ? ", " : "") + f.points[k].name;
        feet_names += "), ";
      }
    }
    return Status::Error("plant detection: effector '" + name + "' is not a foot, foot point, " +
                         "body, End Site or contact point of " + Who(model) +
                         "; allowed: " + feet_names + "a body (" + BodyList(model) +
                         "), a body's End Site as <body>_end, or contact0 to contact" +
                         std::to_string(model.contacts.empty() ? 0 : model.contacts.size() - 1));
  }
  return out;
}

Result<Plants> DetectPlants(const Motion& motion, const std::vector<PlantEffector>& effectors_in,
                            const PlantOptions& options) {
  const std::string who = "plant detection";
  // what the detector relies on; a coordinate that is not finite only makes its frames unplanted,
  // so the full Motion::Check (a tenth of the detection's time on the CMU capture) is left out
  if (!motion.model || motion.model->nq == 0 ||
      motion.q.size() % static_cast<size_t>(motion.model->nq) != 0 || !(motion.fps > 0.0) ||
      !std::isfinite(motion.fps)) {
    if (Status s = motion.Check(); !s.ok()) return Status::Error(who + ": " + s.message());
    return Status::Error(who + ": the motion has no frames of a character");
  }
  if (!(options.height > 0.0) || !std::isfinite(options.height)) {
    return Status::Error(who + ": height = " + Num(options.height) +
                         " m is not allowed; it must be > 0 (digest 003: 0.04)");
  }
  if (!(options.speed > 0.0) || !std::isfinite(options.speed)) {
    return Status::Error(who + ": speed = " + Num(options.speed) +
                         " m/s is not allowed; it must be > 0 (digest 003: 0.2)");
  }
  if (!(options.speed_window >= 0.0) || !std::isfinite(options.speed_window)) {
    return Status::Error(who + ": speed_window = " + Num(options.speed_window) +
                         " s is not allowed; it must be ≥ 0 (1/15 s: ±1 frame at 30 Hz)");
  }
  if (!(options.min_duration >= 0.0) || !std::isfinite(options.min_duration)) {
    return Status::Error(who + ": min_duration = " + Num(options.min_duration) +
                         " s is not allowed; it must be ≥ 0 (digest 003: 0.1)");
  }
  if (options.hysteresis < 0) {
    return Status::Error(who + ": hysteresis = " + std::to_string(options.hysteresis) +
                         " frames is not allowed; it must be ≥ 0 (digest 003: 1)");
  }
  if (!std::isfinite(options.ground_height)) {
    return Status::Error(who + ": ground_height is not finite");
  }
  const CharacterModel& model = *motion.model;
  std::vector<PlantEffector> effectors = effectors_in;
  if (effectors.empty()) {
    Result<std::vector<PlantEffector>> feet = DefaultFeet(model);
    if (!feet.ok()) return feet.status();
    effectors = std::move(feet.value());
  }
  std::vector<int> targets;
  for (const PlantEffector& e : effectors) {
    for (const PlantPoint& p : e.points) {
      if (p.body < 0 || p.body >= static_cast<int>(model.bodies.size())) {
        return Status::Error(who + ": point '" + p.name + "' of effector '" + e.name +
                             "' names body " + std::to_string(p.body) + "; " + Who(model) +
                             " has bodies 0 to " + std::to_string(model.bodies.size() - 1));
      }
      targets.push_back(p.body);
    }
  }

  // positions of every point, frame-major
  const size_t frames = motion.frame_count();
  size_t np = 0;
  for (const PlantEffector& e : effectors) np += e.points.size();
  std::vector<Eigen::Vector3d> x(frames * np);
  ChainKinematics kin(model, targets);
  for (size_t f = 0; f < frames; ++f) {
    kin.Compute(motion.frame(f));
    size_t k = 0;
    for (const PlantEffector& e : effectors) {
      for (const PlantPoint& p : e.points) x[f * np + k++] = kin.Point(p.body, p.local);
    }
  }

  const double fps = motion.fps;
  const int min_frames =
      std::max(1, static_cast<int>(std::ceil(options.min_duration * fps - 1e-9)));
  // the speed is taken over frames i ± half: ±1 at 30 Hz, the same span of time at other rates
  const size_t half =
      static_cast<size_t>(std::max(1.0, std::round(0.5 * options.speed_window * fps)));
  Plants out;
  out.frame_count = frames;
  std::vector<char> on(frames);
  size_t k = 0;
  for (const PlantEffector& e : effectors) {
    std::vector<PlantInterval> merged;
    for (const PlantPoint& p : e.points) {
      for (size_t f = 0; f < frames; ++f) {
        const Eigen::Vector3d& xf = x[f * np + k];
        double v = 0.0;
        if (frames > 1) {
          const size_t a = f >= half ? f - half : 0, b = std::min(frames - 1, f + half);
          v = (x[b * np + k] - x[a * np + k]).norm() * fps / static_cast<double>(b - a);
        }
        on[f] = xf.z() - options.ground_height < options.height && v < options.speed;
      }
      std::vector<PlantInterval> runs = DropShort(Close(Runs(on), options.hysteresis), min_frames);
      merged.insert(merged.end(), runs.begin(), runs.end());
      out.points[p.name] = std::move(runs);
      ++k;
    }
    out.effectors[e.name] = Close(std::move(merged), options.hysteresis);
  }
  return out;
}

Result<Plants> DetectPlants(const Motion& motion, const std::vector<std::string>& effectors,
                            const PlantOptions& options) {
  if (!motion.model) return Status::Error("plant detection: the motion has no character model");
  Result<std::vector<PlantEffector>> e = PlantEffectors(*motion.model, effectors);
  if (!e.ok()) return e.status();
  return DetectPlants(motion, e.value(), options);
}

std::vector<MotionAnnotation> PlantAnnotations(const Plants& plants, bool with_points,
                                               const std::string& note) {
  std::vector<MotionAnnotation> out;
  auto add = [&](const std::map<std::string, std::vector<PlantInterval>>& m) {
    for (const auto& [name, runs] : m) {
      for (const PlantInterval& r : runs) out.push_back({name, "plant", r.first, r.second, note});
    }
  };
  add(plants.effectors);
  if (with_points) add(plants.points);
  return out;
}

Stages DetectStages(const Plants& plants, int min_flight) {
  Stages out;
  const int n = static_cast<int>(plants.frame_count);
  out.support.assign(static_cast<size_t>(n), 0);
  for (const auto& [name, runs] : plants.effectors) {
    for (const PlantInterval& r : runs) {
      for (int f = std::max(0, r.first); f <= std::min(n - 1, r.second); ++f)
        ++out.support[static_cast<size_t>(f)];
    }
  }
  std::vector<char> ground(static_cast<size_t>(n));
  for (int f = 0; f < n; ++f)
    ground[static_cast<size_t>(f)] = out.support[static_cast<size_t>(f)] > 0;
  // short flights between two ground runs become ground
  for (const PlantInterval& r : Runs([&] {
         std::vector<char> flight(ground.size());
         for (size_t f = 0; f < ground.size(); ++f) flight[f] = !ground[f];
         return flight;
       }())) {
    if (r.first > 0 && r.second < n - 1 && r.second - r.first + 1 < min_flight) {
      for (int f = r.first; f <= r.second; ++f) ground[static_cast<size_t>(f)] = 1;
    }
  }
  for (int i = 0; i < n;) {
    int j = i;
    while (j + 1 < n && ground[static_cast<size_t>(j + 1)] == ground[static_cast<size_t>(i)]) ++j;
    out.runs.push_back({ground[static_cast<size_t>(i)] != 0, i, j});
    i = j + 1;
  }
  std::vector<char> single(static_cast<size_t>(n)), dbl(static_cast<size_t>(n));
  for (size_t f = 0; f < static_cast<size_t>(n); ++f) {
    single[f] = out.support[f] == 1;
    dbl[f] = out.support[f] >= 2;
  }
  for (const PlantInterval& r : Runs(single)) out.single.push_back({true, r.first, r.second});
  for (const PlantInterval& r : Runs(dbl)) out.double_support.push_back({true, r.first, r.second});
  return out;
}

}  // namespace choreo::sdk
