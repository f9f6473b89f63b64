// Procedural walks with exact foot plants (digest 003 §8, after the synthetic-data recipe of the
// path-warper digest for Gleicher, "Motion Path Editing", I3D 2001).
//
// Everything is computed in the digest's Y-up skeleton frame (facing +Z, +X = left), which is the
// BVH file's frame: the root's translation and every joint's Euler angles are the file's numbers.
// The walk is a function of a gait time τ: footprints first (each foot's stance k starts at
// τ = kT + side·T/2, lasts duty·T, and is placed under the pelvis's position at its midstance),
// then the swing feet, the pelvis, the legs by two-bone IK, the upper body. The stop-and-go walk
// warps τ(t) smoothly to a standstill, so it is the forward walk slowed to rest in double support.
#include "choreo/sdk/walk_generator.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <random>
#include <sstream>

#include "choreo/sdk/kinematics.h"

namespace choreo::sdk {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// the skeleton of digest 003 §8, metres, Y-up file frame
constexpr double kHipX = 0.09, kHipY = -0.06;
constexpr double kThigh = 0.45, kShank = 0.45;
constexpr double kAnkleHeight = 0.07;
const Eigen::Vector3d kToeOffset(0.0, -0.06, 0.13);  // ToeBase from the ankle
const Eigen::Vector3d kToeTip(0.0, 0.0, 0.06);       // the toe's End Site from ToeBase
const Eigen::Vector3d kHeel(0.0, -0.07, -0.05);      // the virtual heel from the ankle
constexpr double kMaxReach = 0.99 * (kThigh + kShank);

// the gait of digest 003 §8.3–8.5
constexpr double kPelvisHeight = 0.93, kPelvisBob = 0.02;
constexpr double kSpeedRipple = 0.03;
constexpr double kSway = 0.03;
constexpr double kPelvisYaw = 5.0 * kDeg, kPelvisRoll = 3.0 * kDeg, kPelvisPitch = 3.0 * kDeg;
constexpr double kChestYaw = 4.0 * kDeg;
constexpr double kArmSwing = 20.0 * kDeg;
constexpr double kSwingHeight = 0.06, kSwingPitch = 15.0 * kDeg;
// the digest leaves these open: the heel rise's final pitch, the arms' hang below the T-pose,
// the elbows' bend
constexpr double kHeelRisePitch = 15.0 * kDeg;
constexpr double kHeelRiseStart = 0.7;  // fraction of the stance
constexpr double kArmHang = 80.0 * kDeg;
constexpr double kElbow = 25.0 * kDeg, kElbowSwing = 10.0 * kDeg;

const std::array<Eigen::Vector3d, 3> kZxy{Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX(),
                                          Eigen::Vector3d::UnitY()};

using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;

Mat3 Rx(double a) { return Eigen::AngleAxisd(a, Vec3::UnitX()).toRotationMatrix(); }
Mat3 Ry(double a) { return Eigen::AngleAxisd(a, Vec3::UnitY()).toRotationMatrix(); }
Mat3 Rz(double a) { return Eigen::AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix(); }

// the quintic smooth step 10u³ − 15u⁴ + 6u⁵: C² with zero velocity and acceleration at both ends
double Smooth(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * u * (10.0 + u * (-15.0 + 6.0 * u));
}
// ∫₀ᵘ Smooth
double SmoothIntegral(double u) {
  u = std::clamp(u, 0.0, 1.0);
  const double u4 = u * u * u * u;
  return u4 * (2.5 + u * (-3.0 + u));
}

double WrapAngle(double a) { return std::remainder(a, 2.0 * kPi); }

// the horizontal left axis of a heading θ about +Y (θ = 0 faces +Z)
Vec3 LeftOf(double heading) { return Vec3(std::cos(heading), 0.0, -std::sin(heading)); }
Vec3 ForwardOf(double heading) { return Vec3(std::sin(heading), 0.0, std::cos(heading)); }

std::string Num(double x) {
  std::ostringstream s;
  s.precision(6);
  s << x;
  return s.str();
}

// ---- the centreline: a heading per arc length, integrated into a table ----

class Path {
 public:
  Path(std::function<double(double)> heading, double s_lo, double s_hi)
      : heading_(std::move(heading)), s_lo_(s_lo) {
    const int n = std::max(2, static_cast<int>(std::ceil((s_hi - s_lo) / kStep)) + 1);
    points_.resize(static_cast<size_t>(n));
    points_[0] = Vec3::Zero();
    // Simpson on each step: the table is exact to ~1e-13 m, far below anything that matters,
    // and the footprints are exact whatever the table's error, as they are stored, not re-read
    for (int i = 1; i < n; ++i) {
      const double s0 = s_lo + (i - 1) * kStep;
      const Vec3 f0 = ForwardOf(heading_(s0)), fm = ForwardOf(heading_(s0 + 0.5 * kStep)),
                 f1 = ForwardOf(heading_(s0 + kStep));
      points_[static_cast<size_t>(i)] =
          points_[static_cast<size_t>(i - 1)] + kStep / 6.0 * (f0 + 4.0 * fm + f1);
    }
    origin_ = Vec3::Zero();
    origin_ = Point(0.0);  // the path passes through the origin at s = 0
  }
  double Heading(double s) const { return heading_(s); }
  // cubic Hermite between table points, with the exact tangents: C¹ in s
  Vec3 Point(double s) const {
    const double x = (s - s_lo_) / kStep;
    const int n = static_cast<int>(points_.size());
    const int i = std::clamp(static_cast<int>(std::floor(x)), 0, n - 2);
    const double u = x - i;
    const double s0 = s_lo_ + i * kStep;
    const Vec3 m0 = ForwardOf(heading_(s0)) * kStep, m1 = ForwardOf(heading_(s0 + kStep)) * kStep;
    const double u2 = u * u, u3 = u2 * u;
    return (2 * u3 - 3 * u2 + 1) * points_[static_cast<size_t>(i)] + (u3 - 2 * u2 + u) * m0 +
           (-2 * u3 + 3 * u2) * points_[static_cast<size_t>(i + 1)] + (u3 - u2) * m1 - origin_;
  }

 private:
  static constexpr double kStep = 0.002;  // m
  std::function<double(double)> heading_;
  double s_lo_;
  std::vector<Vec3> points_;
  Vec3 origin_ = Vec3::Zero();
};

// ---- per-variant parameters ----

struct Gait {
  double stride = 1.2;  // m each foot advances per cycle
  double cycle = 1.0;   // s
  double duty = 0.6;
  double half_width = 0.09;  // m, footprint offset from the centreline, along the facing's left
  double facing = 0.0;       // rad, facing minus path heading
  double speed() const { return stride / cycle; }
};

// the gait time τ(t) of the stop-and-go walk: full speed, a smooth stop so that the walker comes
// to rest in mid double support, 1 s standing, a smooth start, full speed
struct TimeWarp {
  bool active = false;
  double t_a = 0.0, ramp = 0.0, stand = 1.0, tau_stop = 0.0;
  double operator()(double t) const {
    if (!active || t <= t_a) return t;
    if (t <= t_a + ramp)
      return t_a + ramp * (((t - t_a) / ramp) - SmoothIntegral((t - t_a) / ramp));
    const double t_go = t_a + ramp + stand;
    if (t <= t_go) return tau_stop;
    if (t <= t_go + ramp) return tau_stop + ramp * SmoothIntegral((t - t_go) / ramp);
    return tau_stop + 0.5 * ramp + (t - t_go - ramp);
  }
};

// ---- the pose of one frame ----

struct FootState {
  Vec3 ankle;  // file frame
  double yaw = 0.0;
  double pitch = 0.0;  // toe down > 0
  double toe_bend = 0.0;
  bool planted = false;
  bool heel_planted = false;
  int stance = 0;  // the stance index k when planted, else the next one
};

struct FootprintPose {
  Vec3 ankle;  // flat, file frame
  double yaw = 0.0;
};

class Walker {
 public:
  Walker(const Gait& gait, const Path& path, bool heel_rise)
      : gait_(gait), path_(path), heel_rise_(heel_rise) {}

  double StanceStart(int side, int k) const { return k * gait_.cycle + side * 0.5 * gait_.cycle; }
  double StanceLength() const { return gait_.duty * gait_.cycle; }

  FootprintPose Footprint(int side, int k) const {
    const double tau_mid = StanceStart(side, k) + 0.5 * StanceLength();
    const double s = gait_.speed() * tau_mid;
    const double heading = path_.Heading(s) + gait_.facing;
    const double sigma = side == 0 ? 1.0 : -1.0;
    FootprintPose fp;
    fp.ankle = path_.Point(s) + sigma * gait_.half_width * LeftOf(heading);
    fp.ankle.y() = kAnkleHeight;
    fp.yaw = heading;
    return fp;
  }

  // the foot planted on footprint k, `w` of the way through its stance
  FootState Stance(int side, int k, double w) const {
    const FootprintPose fp = Footprint(side, k);
    FootState f;
    f.yaw = fp.yaw;
    f.planted = true;
    f.heel_planted = true;
    f.stance = k;
    f.ankle = fp.ankle;
    if (heel_rise_ && w > kHeelRiseStart) {
      // the foot pivots about the toe joint; the toe segment stays flat
      const double p = kHeelRisePitch * Smooth((w - kHeelRiseStart) / (1.0 - kHeelRiseStart));
      const Mat3 yaw = Ry(fp.yaw);
      const Vec3 toe = fp.ankle + yaw * kToeOffset;
      f.pitch = p;
      f.toe_bend = -p;
      f.ankle = toe - yaw * Rx(p) * kToeOffset;
      f.heel_planted = p == 0.0;
    }
    return f;
  }

  FootState Foot(int side, double tau) const {
    const double T = gait_.cycle;
    const double rel = tau - side * 0.5 * T;
    int k = static_cast<int>(std::floor(rel / T));
    double local = rel - k * T;
    const double stance = StanceLength();
    // a frame on the boundary of two cycles belongs to the stance that starts there
    if (local > T - 1e-12) {
      ++k;
      local = 0.0;
    }
    if (local <= stance + 1e-12) return Stance(side, k, std::min(1.0, local / stance));
    // swing from footprint k to k + 1
    const double u = (local - stance) / (T - stance);
    const FootState a = Stance(side, k, 1.0);
    const FootprintPose b = Footprint(side, k + 1);
    const double s = Smooth(u);
    FootState f;
    f.stance = k + 1;
    f.yaw = a.yaw + s * WrapAngle(b.yaw - a.yaw);
    // toe down early in the swing, toe up before the landing, ±15° at the peaks, flat at both
    // ends and with zero angular velocity there: sin(2πu)(1 − cos 2πu) peaks at 3√3/4
    const double shape =
        std::sin(2 * kPi * u) * (1.0 - std::cos(2 * kPi * u)) / (0.75 * std::sqrt(3.0));
    f.pitch = a.pitch * (1.0 - s) + kSwingPitch * shape;
    f.toe_bend = a.toe_bend * (1.0 - s);
    f.ankle = a.ankle + s * (b.ankle - a.ankle);
    const double bump = std::sin(kPi * u);
    f.ankle.y() = kAnkleHeight + kSwingHeight * bump * bump + Clearance(f.pitch, f.toe_bend);
    return f;
  }

  // how far the ankle must rise so that no foot point drops below its flat-foot height
  static double Clearance(double pitch, double toe_bend) {
    const Mat3 R = Rx(pitch);
    const Vec3 heel = R * kHeel, toe = R * kToeOffset, tip = toe + R * Rx(toe_bend) * kToeTip;
    return std::max(
        {0.0, -(heel.y() - kHeel.y()), -(toe.y() - kToeOffset.y()), -(tip.y() - kToeOffset.y())});
  }

  struct Pelvis {
    Vec3 p;
    Mat3 R;
    double heading = 0.0;  // the facing
  };
  Pelvis PelvisAt(double tau) const {
    const double T = gait_.cycle;
    const double f_step = 2.0 / T;
    const double tau_mid = 0.5 * StanceLength();  // the left foot's first midstance
    const double step_phase = 2 * kPi * f_step * (tau - tau_mid);
    // speed slowest at each midstance: v (1 − 0.03 cos), integrated
    const double s = gait_.speed() * tau -
                     gait_.speed() * kSpeedRipple / (2 * kPi * f_step) * std::sin(step_phase);
    Pelvis out;
    out.heading = path_.Heading(s) + gait_.facing;
    const double stride_phase = 2 * kPi * (tau - tau_mid) / T;
    out.p = path_.Point(s) + kSway * std::cos(stride_phase) * LeftOf(out.heading);
    out.p.y() = kPelvisHeight + kPelvisBob * std::cos(step_phase);
    // the pelvis turns with the swinging leg (left hip forward at the left heel strike, τ = 0)
    // and drops on the swing side
    const double yaw = -kPelvisYaw * std::cos(2 * kPi * tau / T);
    const double roll = kPelvisRoll * std::cos(stride_phase);
    out.R = Ry(out.heading + yaw) * Rx(kPelvisPitch) * Rz(roll);
    return out;
  }

 private:
  Gait gait_;
  const Path& path_;
  bool heel_rise_;
};

// thigh and shank frames (columns x, y, z) that put the knee in the plane of the hip-ankle line
// and the foot's forward direction, bent forward; both bones along their body −y
struct Leg {
  Mat3 thigh, shank;
  double reach = 0.0;
};
Leg SolveLeg(const Vec3& hip, const Vec3& ankle, const Vec3& forward) {
  Leg leg;
  const Vec3 d = ankle - hip;
  leg.reach = d.norm();
  const Vec3 dn = d / leg.reach;
  Vec3 n = forward - forward.dot(dn) * dn;
  n.normalize();
  // equal bones: the knee sits over the midpoint
  const double a = 0.5 * leg.reach;
  const double h = std::sqrt(std::max(0.0, kThigh * kThigh - a * a));
  const Vec3 knee = hip + a * dn + h * n;
  const Vec3 x = n.cross(dn).normalized();
  const Vec3 y1 = (hip - knee) / kThigh, y2 = (knee - ankle) / kShank;
  leg.thigh.col(0) = x;
  leg.thigh.col(1) = y1;
  leg.thigh.col(2) = x.cross(y1);
  leg.shank.col(0) = x;
  leg.shank.col(1) = y2;
  leg.shank.col(2) = x.cross(y2);
  return leg;
}

struct VariantDefaults {
  double step = 0.6, cycle = 1.0, duration = 6.0;
};
VariantDefaults DefaultsOf(WalkVariant v) {
  switch (v) {
    case WalkVariant::kSidestep:
      return {0.35, 1.2, 8.4};
    case WalkVariant::kBackward:
      return {0.45, 1.1, 6.6};
    case WalkVariant::kStopAndGo:
      return {0.6, 1.0, 5.0};
    case WalkVariant::kWeave:
      // at 0.6 m the outer leg of the tightest turn (radius 0.47 m) would need 0.899 m of the
      // 0.891 allowed; at 0.55 m it needs 0.890
      return {0.55, 1.0, 6.0};
    default:
      return {};
  }
}

// ---- the skeleton ----

int AddJoint(BvhFile& f, std::string name, int parent, const Vec3& offset, bool root = false) {
  BvhJoint j;
  j.name = std::move(name);
  j.parent = parent;
  j.offset = offset;
  if (root) {
    j.channels = {BvhChannel::kXposition, BvhChannel::kYposition, BvhChannel::kZposition};
  }
  j.channels.insert(j.channels.end(),
                    {BvhChannel::kZrotation, BvhChannel::kXrotation, BvhChannel::kYrotation});
  f.joints.push_back(std::move(j));
  return static_cast<int>(f.joints.size()) - 1;
}
void AddEndSite(BvhFile& f, int parent, const Vec3& offset) {
  BvhJoint j;
  j.name = f.joints[static_cast<size_t>(parent)].name + "_end";
  j.parent = parent;
  j.end_site = true;
  j.offset = offset;
  f.joints.push_back(std::move(j));
}

const char* kSides[2] = {"Left", "Right"};
const char* kSuffix[2] = {"_l", "_r"};

}  // namespace

std::string_view WalkVariantName(WalkVariant variant) {
  switch (variant) {
    case WalkVariant::kForward:
      return "forward";
    case WalkVariant::kSidestep:
      return "sidestep";
    case WalkVariant::kBackward:
      return "backward";
    case WalkVariant::kStopAndGo:
      return "stop_and_go";
    case WalkVariant::kWeave:
      return "weave";
    case WalkVariant::kCircle:
      return "circle";
    case WalkVariant::kCyclic:
      return "cyclic";
  }
  return "?";
}

std::vector<WalkVariant> WalkVariants() {
  return {WalkVariant::kForward,   WalkVariant::kSidestep, WalkVariant::kBackward,
          WalkVariant::kStopAndGo, WalkVariant::kWeave,    WalkVariant::kCircle,
          WalkVariant::kCyclic};
}

Result<WalkVariant> ParseWalkVariant(std::string_view name) {
  std::string list;
  for (WalkVariant v : WalkVariants()) {
    if (WalkVariantName(v) == name) return v;
    list += (list.empty() ? "" : ", ") + std::string(WalkVariantName(v));
  }
  return Status::Error("walk generator: variant '" + std::string(name) +
                       "' is not known; allowed: " + list);
}

BvhFile WalkSkeletonBvh() {
  BvhFile f;
  f.frame_time = 1.0 / 30.0;
  const int hips = AddJoint(f, "Hips", -1, Vec3::Zero(), true);
  for (int side = 0; side < 2; ++side) {
    const double sx = side == 0 ? 1.0 : -1.0;
    const std::string s = kSides[side];
    const int up = AddJoint(f, s + "UpLeg", hips, Vec3(sx * kHipX, kHipY, 0.0));
    const int leg = AddJoint(f, s + "Leg", up, Vec3(0.0, -kThigh, 0.0));
    const int foot = AddJoint(f, s + "Foot", leg, Vec3(0.0, -kShank, 0.0));
    const int toe = AddJoint(f, s + "ToeBase", foot, kToeOffset);
    AddEndSite(f, toe, kToeTip);
  }
  const int spine = AddJoint(f, "Spine", hips, Vec3(0.0, 0.10, 0.0));
  const int chest = AddJoint(f, "Chest", spine, Vec3(0.0, 0.15, 0.0));
  const int neck = AddJoint(f, "Neck", chest, Vec3(0.0, 0.20, 0.0));
  const int head = AddJoint(f, "Head", neck, Vec3(0.0, 0.10, 0.0));
  AddEndSite(f, head, Vec3(0.0, 0.15, 0.0));
  for (int side = 0; side < 2; ++side) {
    const double sx = side == 0 ? 1.0 : -1.0;
    const std::string s = kSides[side];
    const int sh = AddJoint(f, s + "Shoulder", chest, Vec3(sx * 0.04, 0.17, 0.0));
    const int arm = AddJoint(f, s + "Arm", sh, Vec3(sx * 0.14, 0.0, 0.0));
    const int fore = AddJoint(f, s + "ForeArm", arm, Vec3(sx * 0.28, 0.0, 0.0));
    const int hand = AddJoint(f, s + "Hand", fore, Vec3(sx * 0.25, 0.0, 0.0));
    AddEndSite(f, hand, Vec3(sx * 0.08, 0.0, 0.0));
  }
  return f;
}

CharacterModel WalkSkeleton() {
  BvhImportOptions options;
  options.scale = 1.0;
  Result<Motion> m = BvhToCharacter(WalkSkeletonBvh(), options);
  CHOREO_ASSERT(m.ok(), "the walk skeleton must import");
  CharacterModel model = *m.value().model;
  model.name = "walk_skeleton";
  model.source = "walk generator (digest 003 §8)";
  return model;
}

Eigen::Vector3d WalkHeelOffset() { return kHeel; }

Result<Walk> GenerateWalk(WalkVariant variant, const WalkOptions& options) {
  const std::string who = "walk generator ('" + std::string(WalkVariantName(variant)) + "')";
  auto positive = [&](double v, const char* name) -> Status {
    if (!(v >= 0.0) || !std::isfinite(v)) {
      return Status::Error(who + ": " + name + " = " + Num(v) +
                           " is not allowed; it must be > 0 (or 0 for the variant's default)");
    }
    return Status::Ok();
  };
  if (!(options.fps > 0.0) || !std::isfinite(options.fps)) {
    return Status::Error(who + ": fps = " + Num(options.fps) + " is not allowed; it must be > 0");
  }
  const std::initializer_list<std::pair<double, const char*>> lengths = {
      {options.duration, "duration"},
      {options.step_length, "step_length"},
      {options.cycle, "cycle"},
      {options.radius, "radius"}};
  for (const auto& [v, n] : lengths) {
    if (Status s = positive(v, n); !s.ok()) return s;
  }
  if (!(options.duty > 0.5 && options.duty < 1.0)) {
    return Status::Error(who + ": duty = " + Num(options.duty) +
                         " is not allowed; it must lie in (0.5, 1) so that both feet are down "
                         "at each transition (the digest's 0.6)");
  }
  if (!(options.noise >= 0.0) || !std::isfinite(options.noise)) {
    return Status::Error(who + ": noise = " + Num(options.noise) +
                         " m is not allowed; it must be ≥ 0 (0.001 = the digest's 1 mm)");
  }

  // ---- the gait and the centreline ----
  const VariantDefaults def = DefaultsOf(variant);
  Gait gait;
  gait.cycle = options.cycle > 0.0 ? options.cycle : def.cycle;
  gait.duty = options.duty;
  const double step = options.step_length > 0.0 ? options.step_length : def.step;
  gait.stride = variant == WalkVariant::kSidestep ? step : 2.0 * step;
  const double R = options.radius > 0.0 ? options.radius : 3.0;
  double duration = options.duration > 0.0 ? options.duration : def.duration;
  std::function<double(double)> heading = [](double) { return 0.0; };
  switch (variant) {
    case WalkVariant::kSidestep:
      // travel +X facing +Z; the stance widths alternate 0.20 and 0.55 m for the default step:
      // 2w ∓ stride/2 with w the half width
      heading = [](double) { return 0.5 * kPi; };
      gait.facing = -0.5 * kPi;
      gait.half_width = 0.10 + 0.25 * gait.stride;
      break;
    case WalkVariant::kBackward:
      heading = [](double) { return kPi; };
      gait.facing = kPi;
      break;
    case WalkVariant::kWeave: {
      // heading θm cos(2πs/P), P = 2 strides: the centreline's lateral excursion is ±0.3 m when
      // θm is chosen by bisection on ∫₀^{P/4} sin(θm cos(2πs/P)) ds = 0.3
      const double P = 2.0 * gait.stride;
      auto excursion = [P](double tm) {
        const int n = 2000;
        double sum = 0.0;
        for (int i = 0; i <= n; ++i) {
          const double s = 0.25 * P * i / n;
          const double w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
          sum += w * std::sin(tm * std::cos(2 * kPi * s / P));
        }
        return sum * 0.25 * P / n / 3.0;
      };
      double lo = 0.0, hi = 0.5 * kPi;
      if (excursion(hi) < 0.3) {
        return Status::Error(who + ": step_length = " + Num(step) +
                             " m is too short for the weave's ±0.3 m over a 2-stride period");
      }
      for (int it = 0; it < 80; ++it) {
        const double mid = 0.5 * (lo + hi);
        (excursion(mid) < 0.3 ? lo : hi) = mid;
      }
      const double tm = 0.5 * (lo + hi);
      heading = [tm, P](double s) { return tm * std::cos(2 * kPi * s / P); };
      break;
    }
    case WalkVariant::kCircle:
      // turning left: the heading grows by s / R; the footprints lie on circles R ∓ 0.09
      heading = [R](double s) { return s / R; };
      if (options.duration <= 0.0) duration = 2 * kPi * R / gait.speed();
      break;
    case WalkVariant::kCyclic:
      duration = 2.0 * gait.cycle;
      break;
    default:
      break;
  }

  // the stop-and-go warp: rest in mid double support (φ = 1.5 + (duty − 0.5)/2 cycles) from
  // t = 2 s for 1 s
  TimeWarp warp;
  if (variant == WalkVariant::kStopAndGo) {
    warp.active = true;
    warp.stand = 1.0;
    warp.tau_stop = (1.5 + 0.5 * (gait.duty - 0.5)) * gait.cycle;
    const double t_stop = 2.0;
    warp.ramp = 2.0 * (t_stop - warp.tau_stop);
    warp.t_a = t_stop - warp.ramp;
    if (!(warp.ramp > 0.2 && warp.t_a >= 0.0)) {
      return Status::Error(who + ": cycle = " + Num(gait.cycle) +
                           " s leaves no time to slow down before the stand at 2 s; allowed: "
                           "a cycle that brings mid double support between 1.1 and 1.9 s");
    }
  }

  size_t frames = 0;
  if (variant == WalkVariant::kCyclic) {
    const double n = duration * options.fps;
    if (std::abs(n - std::round(n)) > 1e-9) {
      return Status::Error(who + ": 2 strides of cycle " + Num(gait.cycle) + " s at fps " +
                           Num(options.fps) + " are " + Num(n) +
                           " frames; allowed: a whole number (the cyclic clip's last frame "
                           "repeats its first)");
    }
    frames = static_cast<size_t>(std::llround(n)) + 1;
  } else {
    frames = static_cast<size_t>(std::max(1LL, std::llround(duration * options.fps)));
  }
  const double tau_end = warp((static_cast<double>(frames) - 1.0) / options.fps);
  const double margin = 2.0 * gait.stride + 1.0;
  const Path path(heading, -margin, gait.speed() * tau_end + margin);
  const Walker walker(gait, path, options.heel_rise);

  // ---- the model ----
  auto euler = std::make_shared<CharacterModel>(WalkSkeleton());
  const CharacterModel& model = *euler;
  auto body = [&](const std::string& name) {
    const int b = model.FindBody(name);
    CHOREO_ASSERT(b >= 0, "walk skeleton body missing");
    return b;
  };
  const int hips = body("Hips"), spine = body("Spine"), chest = body("Chest"), neck = body("Neck"),
            head = body("Head");
  int up[2], leg[2], foot[2], toe[2], shoulder[2], arm[2], fore[2], hand[2];
  for (int side = 0; side < 2; ++side) {
    const std::string s = kSides[side];
    up[side] = body(s + "UpLeg");
    leg[side] = body(s + "Leg");
    foot[side] = body(s + "Foot");
    toe[side] = body(s + "ToeBase");
    shoulder[side] = body(s + "Shoulder");
    arm[side] = body(s + "Arm");
    fore[side] = body(s + "ForeArm");
    hand[side] = body(s + "Hand");
  }

  Motion motion(euler, options.fps, frames);
  motion.source = "walk generator: " + std::string(WalkVariantName(variant));
  std::vector<Vec3> hint(model.bodies.size(), Vec3::Zero());
  std::vector<bool> hinted(model.bodies.size(), false);
  Walk out;
  std::mt19937_64 rng(options.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  // per frame, per side: the stance index when planted (toe), kNone otherwise; and the heel's
  constexpr int kNone = std::numeric_limits<int>::min();
  std::vector<std::array<int, 2>> planted(frames), heel(frames);

  for (size_t i = 0; i < frames; ++i) {
    const double tau = warp(static_cast<double>(i) / options.fps);
    double* q = motion.frame(i);
    auto set_rotation = [&](int b, const Mat3& R) {
      const Eigen::Quaterniond r(R);
      const size_t bi = static_cast<size_t>(b);
      const Vec3 a =
          hinted[bi] ? QuaternionToEuler(kZxy, r, hint[bi]) : QuaternionToEulerPrincipal(kZxy, r);
      hint[bi] = a;
      hinted[bi] = true;
      const int k0 =
          model.q_index[bi] + (model.bodies[bi].joint.type == JointType::kFreeEuler ? 3 : 0);
      for (int k = 0; k < 3; ++k) q[k0 + k] = a[k];
    };

    const Walker::Pelvis pelvis = walker.PelvisAt(tau);
    for (int k = 0; k < 3; ++k) q[model.q_index[static_cast<size_t>(hips)] + k] = pelvis.p[k];
    set_rotation(hips, pelvis.R);

    // legs
    for (int side = 0; side < 2; ++side) {
      const double sx = side == 0 ? 1.0 : -1.0;
      const FootState f = walker.Foot(side, tau);
      planted[i][side] = f.planted ? f.stance : kNone;
      heel[i][side] = f.heel_planted ? f.stance : kNone;
      const Vec3 hip = pelvis.p + pelvis.R * Vec3(sx * kHipX, kHipY, 0.0);
      const Leg l = SolveLeg(hip, f.ankle, ForwardOf(f.yaw));
      if (l.reach > kMaxReach + 1e-12) {
        return Status::Error(who + ": frame " + std::to_string(i) + ": the " +
                             (side == 0 ? "left" : "right") + " leg must reach " + Num(l.reach) +
                             " m, more than 0.99 × 0.90 m; allowed: a shorter step_length or a "
                             "longer cycle");
      }
      out.max_reach = std::max(out.max_reach, l.reach);
      const Mat3 R_foot = Ry(f.yaw) * Rx(f.pitch);
      set_rotation(up[side], pelvis.R.transpose() * l.thigh);
      set_rotation(leg[side], l.thigh.transpose() * l.shank);
      set_rotation(foot[side], l.shank.transpose() * R_foot);
      set_rotation(toe[side], Rx(f.toe_bend));
    }

    // trunk: the chest counter-rotates against the pelvis; the head looks along the facing
    const double tp = 2 * kPi * tau / gait.cycle;
    const Mat3 R_chest = Ry(pelvis.heading + kChestYaw * std::cos(tp)) * Rx(kPelvisPitch);
    set_rotation(spine, Mat3::Identity());
    set_rotation(chest, pelvis.R.transpose() * R_chest);
    set_rotation(neck, R_chest.transpose() * Ry(pelvis.heading));
    set_rotation(head, Mat3::Identity());
    // arms hang 80° below the T-pose and swing against the legs: the left arm is forward at the
    // right heel strike (τ = T/2)
    const double swing_l = kArmSwing * std::cos(tp - kPi);
    for (int side = 0; side < 2; ++side) {
      const double sx = side == 0 ? 1.0 : -1.0;
      const double swing = side == 0 ? swing_l : -swing_l;
      set_rotation(shoulder[side], Mat3::Identity());
      set_rotation(arm[side], Rx(-swing) * Rz(-sx * kArmHang));
      set_rotation(fore[side], Ry(-sx * (kElbow + kElbowSwing * swing / kArmSwing)));
      set_rotation(hand[side], Mat3::Identity());
    }
  }

  // ---- ground truth: per foot point, the frames it is planted, and the footprints ----
  Kinematics<double> kin;
  for (int side = 0; side < 2; ++side) {
    for (int point = 0; point < 2; ++point) {  // 0 = heel, 1 = toe
      const auto& mask = point == 0 ? heel : planted;
      size_t i = 0;
      while (i < frames) {
        if (mask[i][side] == kNone) {
          ++i;
          continue;
        }
        const int k = mask[i][side];
        size_t j = i;
        while (j + 1 < frames && mask[j + 1][side] == k) ++j;
        MotionAnnotation a;
        a.effector = std::string(point == 0 ? "heel" : "toe") + kSuffix[side];
        a.kind = "plant";
        a.first = static_cast<int>(i);
        a.last = static_cast<int>(j);
        a.note = "ground truth";
        motion.annotations.push_back(a);
        if (point == 1) {
          // the footprint, and FK of every planted frame against it
          const FootprintPose fp = walker.Footprint(side, k);
          const Mat3 yaw = Ry(fp.yaw);
          const Eigen::Quaterniond up = Eigen::Quaterniond(
              Eigen::AngleAxisd(0.5 * kPi, Vec3::UnitX()));  // the file → world turn
          Footprint print;
          print.side = side;
          print.first = a.first;
          print.last = a.last;
          print.heel_last = a.first - 1;
          print.heel = up * (fp.ankle + yaw * kHeel);
          print.toe = up * (fp.ankle + yaw * kToeOffset);
          print.yaw = fp.yaw;
          for (size_t f = i; f <= j; ++f) {
            ForwardKinematics(model, motion.frame(f), kin);
            const Vec3 t = kin.body[static_cast<size_t>(toe[side])].p;
            out.max_footprint_error = std::max(out.max_footprint_error, (t - print.toe).norm());
            if (heel[f][side] == k) {
              print.heel_last = static_cast<int>(f);
              const Vec3 h = PointPosition(kin, foot[side], kHeel);
              out.max_footprint_error = std::max(out.max_footprint_error, (h - print.heel).norm());
            }
          }
          out.footprints.push_back(print);
        }
        i = j + 1;
      }
    }
  }
  std::stable_sort(out.footprints.begin(), out.footprints.end(),
                   [](const Footprint& a, const Footprint& b) {
                     // the stances cut by the clip's start landed in the order they end
                     return a.first != b.first ? a.first < b.first : a.last < b.last;
                   });
  std::stable_sort(motion.annotations.begin(), motion.annotations.end(),
                   [](const MotionAnnotation& a, const MotionAnnotation& b) {
                     return a.first != b.first ? a.first < b.first : a.effector < b.effector;
                   });
  if (out.max_footprint_error > 1e-9) {
    return Status::Error(who + ": forward kinematics misses a footprint by " +
                         Num(out.max_footprint_error) + " m (allowed: 1e-9 m)");
  }

  // the root's noise, after the legs: the planted feet move with it
  if (options.noise > 0.0) {
    const size_t r0 = static_cast<size_t>(model.q_index[static_cast<size_t>(hips)]);
    for (size_t i = 0; i < frames; ++i) {
      for (size_t k = 0; k < 3; ++k) motion.frame(i)[r0 + k] += options.noise * normal(rng);
    }
  }
  out.motion = options.quaternions ? ToQuaternionJoints(motion) : std::move(motion);
  return out;
}

}  // namespace choreo::sdk
