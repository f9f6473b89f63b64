// The characters built in to the SDK: the three reference rigs of digest 002 §8 and a de Leva (1996)
// human (docs/techniques/characters_builtin.md lists every number used here).
//
// World: Z up, gravity −Z, x forward, y left. Every body frame is aligned with the world at the
// neutral configuration, so a body's inertia is written in world axes for the neutral pose.
// Hinges of the vertical-plane rigs turn about −y: seen from −y (the usual side view, x to the
// right, z up) a positive angle is counter-clockwise.
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "choreo/sdk/character.h"

namespace choreo::sdk {
namespace {

constexpr double kPi = 3.14159265358979323846;
double Deg(double degrees) { return degrees * kPi / 180.0; }

Eigen::Matrix3d Diag(double xx, double yy, double zz) {
  return Eigen::Vector3d(xx, yy, zz).asDiagonal();
}

// Inertia of a slender body whose long axis is `along` (unit): `along_moment` about that axis,
// `across_moment` about every axis perpendicular to it.
Eigen::Matrix3d AxialInertia(const Eigen::Vector3d& along, double along_moment, double across_moment) {
  const Eigen::Matrix3d dd = along * along.transpose();
  return across_moment * (Eigen::Matrix3d::Identity() - dd) + along_moment * dd;
}

Joint Revolute(std::string name, const Eigen::Vector3d& axis, double lower, double upper) {
  Joint j;
  j.name = std::move(name);
  j.type = JointType::kRevolute;
  j.axis = axis;
  j.lower = {lower};
  j.upper = {upper};
  return j;
}

Joint Revolute(std::string name, const Eigen::Vector3d& axis) {
  Joint j;
  j.name = std::move(name);
  j.type = JointType::kRevolute;
  j.axis = axis;
  return j;
}

Joint Ball(std::string name) {
  Joint j;
  j.name = std::move(name);
  j.type = JointType::kBall;
  return j;
}

BodyShape Capsule(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double radius) {
  BodyShape s;
  s.kind = BodyShape::Kind::kCapsule;
  s.from = from;
  s.to = to;
  s.radius = radius;
  return s;
}

BodyShape Sphere(const Eigen::Vector3d& centre, double radius) {
  BodyShape s;
  s.kind = BodyShape::Kind::kSphere;
  s.from = centre;
  s.radius = radius;
  return s;
}

BodyShape Box(const Eigen::Vector3d& centre, const Eigen::Vector3d& half_extents) {
  BodyShape s;
  s.kind = BodyShape::Kind::kBox;
  s.from = centre;
  s.half_extents = half_extents;
  return s;
}

int AddBody(CharacterModel& m, Body body) {
  m.bodies.push_back(std::move(body));
  return static_cast<int>(m.bodies.size()) - 1;
}

Result<CharacterModel> Finish(CharacterModel m) {
  m.source = "built-in";
  Status s = m.Validate();
  if (!s.ok()) return s;  // a bug in this file; Validate names the body
  return m;
}

// ---- Rig P: the paper's single hinge (digest 002 §8) ---------------------------------------------
// A uniform rod, m = 5 kg, L = 0.6 m, hanging along −z from a pivot 1.0 m above the ground at φ = 0.
// The hinge turns about −y, so φ > 0 swings the rod towards +x (counter-clockwise seen from −y) and
// gravity gives E(φ) = −m g r sin φ = −14.715 sin φ N·m. I_pivot = mL²/3 = 0.6 exactly: the moment
// about the hinge is the slender-rod mL²/12 = 0.15. The other two moments are those of a solid
// cylinder of radius 2 cm (long axis m r²/2; transverse mL²/12 + m r²/4), only so that the tensor
// is physical; they play no part in the planar motion.
Result<CharacterModel> RigHinge() {
  constexpr double m = 5.0, L = 0.6, r = 0.02;
  CharacterModel model;
  model.name = "rig_hinge";
  Body rod;
  rod.name = "rod";
  rod.offset = {0.0, 0.0, 1.0};
  rod.joint = Revolute("hinge", -Eigen::Vector3d::UnitY(), -3.4, 3.4);
  rod.mass = m;
  rod.com = {0.0, 0.0, -L / 2.0};
  rod.inertia = Diag(m * L * L / 12.0 + m * r * r / 4.0, m * L * L / 12.0, m * r * r / 2.0);
  rod.shapes.push_back(Capsule({0, 0, 0}, {0, 0, -L}, r));
  AddBody(model, std::move(rod));
  return Finish(std::move(model));
}

// ---- Rig C: two-link vertical arm (digest 002 §8) ------------------------------------------------
// Base fixed 1.0 m above the ground; both hinges turn about −y, so the arm moves in the x–z plane.
// q1 is link 1's angle from horizontal (+x at q1 = 0, positive raises the arm), q2 is link 2's angle
// relative to link 1. I_com = m l²/12 about the hinge axis; the other two moments are those of a
// 2 cm radius cylinder so the tensor is physical. No joint limits: the digest's set points reach
// ±3.5 rad and nothing there needs a stop.
Result<CharacterModel> RigArm2() {
  constexpr double r = 0.02;
  struct Link { const char* body; const char* joint; double m, l, c; };
  constexpr Link kLinks[] = {{"link1", "q1", 2.0, 0.30, 0.15}, {"link2", "q2", 1.5, 0.35, 0.175}};
  CharacterModel model;
  model.name = "rig_arm2";
  int parent = -1;
  Eigen::Vector3d offset(0.0, 0.0, 1.0);
  for (const Link& k : kLinks) {
    Body b;
    b.name = k.body;
    b.parent = parent;
    b.offset = offset;
    b.joint = Revolute(k.joint, -Eigen::Vector3d::UnitY());
    b.mass = k.m;
    b.com = {k.c, 0.0, 0.0};
    const double across = k.m * k.l * k.l / 12.0;
    b.inertia = Diag(k.m * r * r / 2.0, across, across + k.m * r * r / 4.0);
    b.shapes.push_back(Capsule({0, 0, 0}, {k.l, 0, 0}, r));
    parent = AddBody(model, std::move(b));
    offset = {k.l, 0.0, 0.0};
  }
  return Finish(std::move(model));
}

// ---- Rig T: torso and arm in a horizontal plane (digest 002 §8) ----------------------------------
// Both hinges turn about +z, so gravity does no work. The shoulder sits 0.2 m from the torso axis
// along +x and the arm points radially outwards (+x) at q = 0: this is the geometry that reproduces
// the digest's CT-13 reference numbers (peak arm deviation 22.4° at K2 = 20, 0.178° at K2 = 2000);
// an arm at right angles to the offset gives 15.6° and 0.132° instead. The x and y moments of the
// torso are those of a solid cylinder of height 0.5 m with I_zz = 1.2 (radius 0.283 m); the arm's
// are those of a 3 cm radius cylinder. Both only make the tensors physical.
Result<CharacterModel> RigTorsoArm() {
  CharacterModel model;
  model.name = "rig_torso_arm";
  Body torso;
  torso.name = "torso";
  torso.offset = {0.0, 0.0, 1.0};
  torso.joint = Revolute("torso", Eigen::Vector3d::UnitZ());
  torso.mass = 30.0;
  {
    const double R2 = 2.0 * 1.2 / 30.0, h = 0.5;  // I_zz = m R²/2 = 1.2
    const double across = 30.0 * (3.0 * R2 + h * h) / 12.0;
    torso.inertia = Diag(across, across, 1.2);
  }
  torso.shapes.push_back(Capsule({0, 0, -0.25}, {0, 0, 0.25}, 0.15));
  const int t = AddBody(model, std::move(torso));
  Body arm;
  arm.name = "arm";
  arm.parent = t;
  arm.offset = {0.2, 0.0, 0.0};
  arm.joint = Revolute("shoulder", Eigen::Vector3d::UnitZ());
  arm.mass = 3.5;
  arm.com = {0.3, 0.0, 0.0};
  arm.inertia = Diag(3.5 * 0.03 * 0.03 / 2.0, 0.105 + 3.5 * 0.03 * 0.03 / 4.0, 0.105);
  arm.shapes.push_back(Capsule({0, 0, 0}, {0.6, 0, 0}, 0.03));
  AddBody(model, std::move(arm));
  return Finish(std::move(model));
}

// ---- The human ------------------------------------------------------------------------------------
//
// de Leva (1996) Table 4, male, scaled to 75 kg and 1.75 m (/work/shared/data/anthropometry.md):
// L = mean length × 1750/1741, m = mass % × 75 kg, COM = CM % × L from the origin landmark, and
// principal moments I = m (r L)² about the COM.
//
// DOF layout (digest 002, gap G11): free root at the pelvis (6 velocities, 7 coordinates); lumbar,
// thoracic and neck balls (3 each) and a head nod (1); per arm a 2-DOF clavicle, a shoulder ball,
// elbow, forearm twist and a 2-DOF wrist (9); per leg a hip ball, knee and 2-DOF ankle (6).
//   nv = 6 + 10 + 2·9 + 2·6 = 46 (the paper's "47" may count the root's 7 quaternion coordinates;
//   G11 leaves it unverified); 7 ball joints besides the root, so nq = 46 + 1 + 7 = 54.
//   27 bodies: 19 with mass (pelvis, abdomen, thorax, neck, head, and per side clavicle, upper
//   arm, forearm, hand, thigh, shank, foot) and 8 massless links that only carry the first
//   revolute of a two-joint group (per side clavicle, elbow, wrist and ankle). Every massless link
//   is a revolute with one child and no contact points, the kind the MuJoCo writer folds into its
//   child exactly; a massless ball link it could not fold, hence a neck with mass.
//
// The neutral pose stands upright: every segment's long axis vertical, arms hanging at the sides
// with the palms facing the thighs (forearm mid-way between pronation and supination), feet flat.
// Heights from the floor: ankle joint 0.07 m (chosen, about 4 % of stature), then the shank
// (KJC→AJC 440.3 mm row, since the joint is the ankle centre; mass and moments of the main
// KJC→LMAL row, which put the COM at the same place), the thigh, the three trunk parts stacked
// MIDH→OMPH→XYPH→SUPR, a neck gap, and the head VERT→MIDG with the vertex at exactly 1.75 m. The
// neck gap (SUPR to MIDG) is whatever is left: 0.074 m.
//
// Positive joint angles, the same anatomical motion on both sides (right-side axes are the left
// ones mirrored: (x, y, z) → (−x, y, −z)):
//   head_nod +: chin down (flexion);        clavicle_*_z +: protraction (shoulder forward);
//   clavicle_*_x +: elevation;              elbow_* +: flexion (hand forward), 0 = straight;
//   forearm_* +: pronation (thumb turns in); wrist_*_x +: flexion (palm side, medially);
//   wrist_*_y +: radial deviation (forward); knee_* +: flexion (foot backward), 0 = straight;
//   ankle_*_y +: dorsiflexion (toes up);     ankle_*_x +: inversion (sole turns in).
//
// de Leva's head row includes the neck; the model splits it into a neck (0.5 kg, chosen: a
// solid cylinder of radius 5 cm from suprasternale to the skull base, most of the anatomical neck
// lies below the row's gonion–cervicale boundary) and the head (the remaining 4.705 kg), with the
// head's COM and moments chosen so that the two together have exactly de Leva's mass, COM and
// inertia tensor in the neutral pose.
//
// de Leva has no clavicle row: each clavicle is a light rod of 0.15 kg taken from the upper trunk
// (UPT 11.970 → 11.670 kg, its moments scaled with the mass, its COM kept), so the total stays
// 75.00 kg. Inertia axes: sagittal moment about x, transverse about y, longitudinal about the
// segment's long axis (z for the vertical segments, x for the foot, whose transverse moment is
// taken about y and sagittal about z). The forearm and hand are turned 90° from the anatomical
// position (palms in), so their sagittal and transverse moments swap places (about y and x).

// One main row of Table 4 (male): length mm, mass %, CM % from the origin, radii of gyration %.
struct DeLevaRow {
  double length_mm, mass_pct, cm_pct, r_sag, r_trans, r_long;
};
constexpr DeLevaRow kHead{203.3, 6.94, 59.76, 36.2, 37.6, 31.2};        // VERT → MIDG
constexpr DeLevaRow kUpperTrunk{170.7, 15.96, 29.99, 71.6, 45.4, 65.9};  // SUPR → XYPH
constexpr DeLevaRow kMidTrunk{215.5, 16.33, 45.02, 48.2, 38.3, 46.8};    // XYPH → OMPH
constexpr DeLevaRow kLowerTrunk{145.7, 11.17, 61.15, 61.5, 55.1, 58.7};  // OMPH → MIDH
constexpr DeLevaRow kUpperArm{281.7, 2.71, 57.72, 28.5, 26.9, 15.8};     // SJC → EJC
constexpr DeLevaRow kForearm{268.9, 1.62, 45.74, 27.6, 26.5, 12.1};      // EJC → WJC
constexpr DeLevaRow kHand{86.2, 0.61, 79.00, 62.8, 51.3, 40.1};          // WJC → MET3
constexpr DeLevaRow kThigh{422.2, 14.16, 40.95, 32.9, 32.9, 14.9};       // HJC → KJC
constexpr DeLevaRow kShank{434.0, 4.33, 44.59, 25.5, 24.9, 10.3};        // KJC → LMAL
constexpr DeLevaRow kFoot{258.1, 1.37, 44.15, 25.7, 24.5, 12.4};         // HEEL → TTIP
constexpr double kShankAjcMm = 440.3;  // KJC → AJC: the joint-to-joint length
constexpr double kHandDac3Mm = 187.9;  // WJC → DAC3: wrist to fingertip, for the shape

constexpr double kMass = 75.0, kStature = 1.75;
constexpr double kScale = 1750.0 / 1741.0;  // de Leva's male sample stood 1741 mm
constexpr double kClavicleMass = 0.15;
constexpr double kNeckMass = 0.5;

struct Segment {
  double L, m, cm;                 // length, mass, COM distance from the origin landmark
  double I_sag, I_trans, I_long;   // about the COM
};

Segment Scale(const DeLevaRow& row, double mass_taken = 0.0) {
  Segment s;
  s.L = row.length_mm / 1000.0 * kScale;
  s.m = row.mass_pct / 100.0 * kMass - mass_taken;
  s.cm = row.cm_pct / 100.0 * s.L;
  auto I = [&](double r_pct) { const double k = r_pct / 100.0 * s.L; return s.m * k * k; };
  s.I_sag = I(row.r_sag);
  s.I_trans = I(row.r_trans);
  s.I_long = I(row.r_long);
  return s;
}

// The left-side vector or axis mirrored to the right: positions flip y; rotation axes (pseudo-
// vectors) flip x and z, so a positive angle means the same anatomical motion on both sides.
Eigen::Vector3d MirrorPoint(const Eigen::Vector3d& p, bool right) {
  return right ? Eigen::Vector3d(p.x(), -p.y(), p.z()) : p;
}
Eigen::Vector3d MirrorAxis(const Eigen::Vector3d& a, bool right) {
  return right ? Eigen::Vector3d(-a.x(), a.y(), -a.z()) : a;
}

// m (|d|² 1 − d dᵀ): the parallel-axis term of a mass m whose COM is at d from the reference point.
Eigen::Matrix3d Steiner(double mass, const Eigen::Vector3d& d) {
  return mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
}

Body Massless(std::string name, int parent, const Eigen::Vector3d& offset, Joint joint) {
  Body b;
  b.name = std::move(name);
  b.parent = parent;
  b.offset = offset;
  b.joint = std::move(joint);
  return b;
}

Result<CharacterModel> Human() {
  const Segment head = Scale(kHead), upt = Scale(kUpperTrunk, 2.0 * kClavicleMass),
                mpt = Scale(kMidTrunk), lpt = Scale(kLowerTrunk), upper_arm = Scale(kUpperArm),
                forearm = Scale(kForearm), hand = Scale(kHand), thigh = Scale(kThigh),
                shank = Scale(kShank), foot = Scale(kFoot);
  const double shank_L = kShankAjcMm / 1000.0 * kScale;
  const double hand_reach = kHandDac3Mm / 1000.0 * kScale;

  // heights of the joints and landmarks in the neutral pose (floor at 0)
  const double ankle_h = 0.07;
  const double hip_z = ankle_h + shank_L + thigh.L;       // MIDH: the root, pelvis height
  const double supr_z = hip_z + lpt.L + mpt.L + upt.L;    // suprasternale: the neck joint
  const double midg_z = kStature - head.L;                // mid-gonion
  const double nod_z = midg_z + 0.03;                     // the skull base (atlanto-occipital)
  // chosen placements (not in de Leva): hip centres ±0.09 m, shoulder centres ±0.19 m and 5 cm
  // below suprasternale, sternoclavicular joints ±0.02 m and 1 cm below it; heel 5 cm behind the
  // ankle, foot centre of mass 3 cm above the sole.
  const double hip_y = 0.09, shoulder_y = 0.19, shoulder_drop = 0.05, sc_y = 0.02, sc_drop = 0.01;
  const double heel_x = -0.05, foot_com_z = -ankle_h + 0.03;

  CharacterModel m;
  m.name = "human";
  const Eigen::Vector3d X = Eigen::Vector3d::UnitX(), Y = Eigen::Vector3d::UnitY(),
                        Z = Eigen::Vector3d::UnitZ();

  // trunk: pelvis (root, frame at mid-hip) → abdomen (lumbar, at OMPH) → thorax (thoracic, at XYPH)
  Body pelvis;
  pelvis.name = "pelvis";
  pelvis.offset = {0.0, 0.0, hip_z};
  pelvis.joint.name = "root";
  pelvis.joint.type = JointType::kFree;
  pelvis.mass = lpt.m;
  pelvis.com = {0.0, 0.0, lpt.L - lpt.cm};  // CM % is measured down from OMPH, the cranial end
  pelvis.inertia = Diag(lpt.I_sag, lpt.I_trans, lpt.I_long);
  pelvis.shapes.push_back(Capsule({0, -0.06, 0.05}, {0, 0.06, 0.05}, 0.095));
  const int pelvis_i = AddBody(m, std::move(pelvis));

  Body abdomen;
  abdomen.name = "abdomen";
  abdomen.parent = pelvis_i;
  abdomen.offset = {0.0, 0.0, lpt.L};
  abdomen.joint = Ball("lumbar");
  abdomen.mass = mpt.m;
  abdomen.com = {0.0, 0.0, mpt.L - mpt.cm};
  abdomen.inertia = Diag(mpt.I_sag, mpt.I_trans, mpt.I_long);
  abdomen.shapes.push_back(Capsule({0, -0.04, 0.5 * mpt.L}, {0, 0.04, 0.5 * mpt.L}, 0.11));
  const int abdomen_i = AddBody(m, std::move(abdomen));

  Body thorax;
  thorax.name = "thorax";
  thorax.parent = abdomen_i;
  thorax.offset = {0.0, 0.0, mpt.L};
  thorax.joint = Ball("thoracic");
  thorax.mass = upt.m;
  thorax.com = {0.0, 0.0, upt.L - upt.cm};
  thorax.inertia = Diag(upt.I_sag, upt.I_trans, upt.I_long);
  thorax.shapes.push_back(Capsule({0, -0.04, 0.55 * upt.L}, {0, 0.04, 0.55 * upt.L}, 0.105));
  const int thorax_i = AddBody(m, std::move(thorax));

  // neck (ball at suprasternale) → head (nod at the skull base), splitting de Leva's head row
  const double neck_L = nod_z - supr_z, neck_r = 0.05;
  const Eigen::Vector3d row_com(0.0, 0.0, kStature - head.cm);  // CM % is measured down from the vertex
  const Eigen::Vector3d neck_com(0.0, 0.0, supr_z + 0.5 * neck_L);
  const double head_m = head.m - kNeckMass;
  const Eigen::Vector3d head_com = (head.m * row_com - kNeckMass * neck_com) / head_m;
  const Eigen::Matrix3d neck_I =
      Diag(1.0, 1.0, 0.0) * kNeckMass * (3.0 * neck_r * neck_r + neck_L * neck_L) / 12.0 +
      Diag(0.0, 0.0, 1.0) * kNeckMass * neck_r * neck_r / 2.0;
  Body neck;
  neck.name = "neck";
  neck.parent = thorax_i;
  neck.offset = {0.0, 0.0, upt.L};
  neck.joint = Ball("neck");
  neck.mass = kNeckMass;
  neck.com = {0.0, 0.0, 0.5 * neck_L};
  neck.inertia = neck_I;
  neck.shapes.push_back(Capsule({0, 0, 0}, {0, 0, neck_L}, neck_r));
  const int neck_i = AddBody(m, std::move(neck));
  Body head_b;
  head_b.name = "head";
  head_b.parent = neck_i;
  head_b.offset = {0.0, 0.0, neck_L};
  head_b.joint = Revolute("head_nod", Y, Deg(-30), Deg(25));
  head_b.mass = head_m;
  head_b.com = head_com - Eigen::Vector3d(0.0, 0.0, nod_z);
  // de Leva's tensor about the row's COM, less what the neck and the head's offset contribute
  head_b.inertia = Diag(head.I_sag, head.I_trans, head.I_long) - neck_I -
                   Steiner(kNeckMass, neck_com - row_com) - Steiner(head_m, head_com - row_com);
  const double head_r = 0.095;
  head_b.shapes.push_back(Sphere({0, 0, kStature - head_r - nod_z}, head_r));
  const int head_i = AddBody(m, std::move(head_b));

  // contact points: soles first, then spheres where a falling body lands (pelvis, back and chest,
  // head, shoulders, elbows, hands, knees)
  auto contact = [&](int body, const Eigen::Vector3d& p, double radius) {
    m.contacts.push_back(ContactPoint{body, p, radius});
  };
  const double crown_r = 0.06;
  contact(head_i, {0.0, 0.0, kStature - crown_r - nod_z}, crown_r);  // the top at exactly 1.75 m
  contact(head_i, {-0.04, 0.0, kStature - head.cm - nod_z}, 0.06);    // back of the head
  contact(head_i, {0.05, 0.0, kStature - head.cm - nod_z + 0.02}, 0.05);  // forehead
  contact(pelvis_i, {-0.05, 0.0, 0.03}, 0.05);                       // sacrum / buttocks
  contact(thorax_i, {-0.055, 0.0, 0.55 * upt.L}, 0.05);              // upper back
  contact(thorax_i, {0.055, 0.0, 0.55 * upt.L}, 0.05);               // chest

  for (const bool right : {false, true}) {
    const std::string s = right ? "_r" : "_l";
    auto P = [&](double x, double y, double z) { return MirrorPoint({x, y, z}, right); };
    auto A = [&](const Eigen::Vector3d& a) { return MirrorAxis(a, right); };

    // clavicle: protraction on a massless link, elevation on the clavicle body, both at the
    // sternoclavicular joint; the rod runs to the shoulder joint centre
    const Eigen::Vector3d sc = P(0.0, sc_y, upt.L - sc_drop);
    const Eigen::Vector3d sjc = P(0.0, shoulder_y, upt.L - shoulder_drop) - sc;  // in the clavicle frame
    const int clav_link = AddBody(m, Massless("clavicle" + s + "_link", thorax_i, sc,
                                              Revolute("clavicle" + s + "_z", A(-Z), Deg(-30), Deg(20))));
    Body clav;
    clav.name = "clavicle" + s;
    clav.parent = clav_link;
    clav.joint = Revolute("clavicle" + s + "_x", A(X), Deg(-10), Deg(45));
    clav.mass = kClavicleMass;
    clav.com = 0.5 * sjc;
    {
      const double L = sjc.norm(), r = 0.012;  // a thin rod
      clav.inertia = AxialInertia(sjc / L, kClavicleMass * r * r / 2.0,
                                  kClavicleMass * (L * L / 12.0 + r * r / 4.0));
    }
    clav.shapes.push_back(Capsule({0, 0, 0}, sjc, 0.015));
    const int clav_i = AddBody(m, std::move(clav));

    Body ua;
    ua.name = "upper_arm" + s;
    ua.parent = clav_i;
    ua.offset = sjc;
    ua.joint = Ball("shoulder" + s);
    ua.mass = upper_arm.m;
    ua.com = {0.0, 0.0, -upper_arm.cm};
    ua.inertia = Diag(upper_arm.I_sag, upper_arm.I_trans, upper_arm.I_long);
    ua.shapes.push_back(Capsule({0, 0, 0}, {0, 0, -upper_arm.L}, 0.045));
    const int ua_i = AddBody(m, std::move(ua));
    contact(ua_i, {0.0, 0.0, 0.0}, 0.05);            // shoulder
    contact(ua_i, {0.0, 0.0, -upper_arm.L}, 0.04);   // elbow

    // elbow flexion on a massless link, then the forearm twisting about its own long axis
    const int elbow_link = AddBody(m, Massless("elbow" + s + "_link", ua_i, {0.0, 0.0, -upper_arm.L},
                                               Revolute("elbow" + s, -Y, 0.0, Deg(150))));
    Body fa;
    fa.name = "forearm" + s;
    fa.parent = elbow_link;
    fa.joint = Revolute("forearm" + s, A(-Z), Deg(-85), Deg(80));
    fa.mass = forearm.m;
    fa.com = {0.0, 0.0, -forearm.cm};
    fa.inertia = Diag(forearm.I_trans, forearm.I_sag, forearm.I_long);  // palms in: see above
    fa.shapes.push_back(Capsule({0, 0, 0}, {0, 0, -forearm.L}, 0.035));
    const int fa_i = AddBody(m, std::move(fa));

    // wrist: flexion on a massless link, radial/ulnar deviation on the hand
    const int wrist_link = AddBody(m, Massless("wrist" + s + "_link", fa_i, {0.0, 0.0, -forearm.L},
                                               Revolute("wrist" + s + "_x", A(-X), Deg(-70), Deg(80))));
    Body hd;
    hd.name = "hand" + s;
    hd.parent = wrist_link;
    hd.joint = Revolute("wrist" + s + "_y", -Y, Deg(-35), Deg(20));
    hd.mass = hand.m;
    hd.com = {0.0, 0.0, -hand.cm};
    hd.inertia = Diag(hand.I_trans, hand.I_sag, hand.I_long);  // palms in: see above
    hd.shapes.push_back(Capsule({0, 0, -0.03}, {0, 0, -(hand_reach - 0.03)}, 0.03));
    const int hand_i = AddBody(m, std::move(hd));
    contact(hand_i, {0.0, 0.0, -0.09}, 0.04);

    // leg
    Body th;
    th.name = "thigh" + s;
    th.parent = pelvis_i;
    th.offset = P(0.0, hip_y, 0.0);
    th.joint = Ball("hip" + s);
    th.mass = thigh.m;
    th.com = {0.0, 0.0, -thigh.cm};
    th.inertia = Diag(thigh.I_sag, thigh.I_trans, thigh.I_long);
    th.shapes.push_back(Capsule({0, 0, 0}, {0, 0, -thigh.L}, 0.065));
    const int thigh_i = AddBody(m, std::move(th));
    contact(pelvis_i, P(0.0, hip_y + 0.04, 0.0), 0.05);  // greater trochanter, side falls

    Body sh;
    sh.name = "shank" + s;
    sh.parent = thigh_i;
    sh.offset = {0.0, 0.0, -thigh.L};
    sh.joint = Revolute("knee" + s, Y, 0.0, Deg(150));
    sh.mass = shank.m;
    sh.com = {0.0, 0.0, -shank.cm};
    sh.inertia = Diag(shank.I_sag, shank.I_trans, shank.I_long);
    sh.shapes.push_back(Capsule({0, 0, 0}, {0, 0, -shank_L}, 0.05));
    const int shank_i = AddBody(m, std::move(sh));
    contact(shank_i, {0.0, 0.0, 0.0}, 0.05);  // knee

    // ankle: dorsi/plantar flexion on a massless link, inversion/eversion on the foot
    const int ankle_link = AddBody(m, Massless("ankle" + s + "_link", shank_i, {0.0, 0.0, -shank_L},
                                               Revolute("ankle" + s + "_y", -Y, Deg(-50), Deg(20))));
    Body ft;
    ft.name = "foot" + s;
    ft.parent = ankle_link;
    ft.joint = Revolute("ankle" + s + "_x", A(-X), Deg(-15), Deg(30));
    ft.mass = foot.m;
    ft.com = {heel_x + foot.cm, 0.0, foot_com_z};  // CM % is measured forward from the heel
    ft.inertia = Diag(foot.I_long, foot.I_trans, foot.I_sag);
    const double toe_x = heel_x + foot.L;
    ft.shapes.push_back(Box({0.5 * (heel_x + toe_x), 0.0, -0.5 * ankle_h}, {0.5 * foot.L, 0.045, 0.5 * ankle_h}));
    const int foot_i = AddBody(m, std::move(ft));
    // the sole: heel and toe corners, radius 0, exactly on the floor at the neutral pose
    for (const double y : {-0.03, 0.03}) contact(foot_i, {heel_x, y, -ankle_h}, 0.0);
    for (const double y : {-0.04, 0.04}) contact(foot_i, {toe_x, y, -ankle_h}, 0.0);
  }
  return Finish(std::move(m));
}

struct Builtin {
  const char* name;
  Result<CharacterModel> (*make)();
};
constexpr Builtin kBuiltins[] = {
    {"human", &Human},
    {"rig_hinge", &RigHinge},
    {"rig_arm2", &RigArm2},
    {"rig_torso_arm", &RigTorsoArm},
};

}  // namespace

std::vector<std::string> BuiltinCharacterNames() {
  std::vector<std::string> out;
  for (const Builtin& b : kBuiltins) out.emplace_back(b.name);
  return out;
}

Result<CharacterModel> BuiltinCharacter(std::string_view name) {
  for (const Builtin& b : kBuiltins) {
    if (name == b.name) {
      Result<CharacterModel> r = b.make();
      if (r.ok()) r->name = b.name;
      return r;
    }
  }
  std::string names;
  for (const Builtin& b : kBuiltins) names += std::string(names.empty() ? "" : ", ") + b.name;
  return Status::Error("unknown built-in character '" + std::string(name) +
                       "'; the built-in characters are: " + names);
}

}  // namespace choreo::sdk
