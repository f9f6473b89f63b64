// de Leva (1996) bodies for skeletons (see anthropometry.h).
#include "choreo/sdk/anthropometry.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include "choreo/sdk/kinematics.h"
#include "number_text.h"

namespace choreo::sdk {
namespace {

using detail::Num;

// ---- de Leva (1996) Table 4 ----
//
// Percentages: mass of the body mass; CM of the row's length from its first landmark; radii of
// gyration about the sagittal (front–back), transverse (left–right) and long axes, of the length.
// Mean lengths in mm (male sample 1741 mm, female 1735 mm) serve only where a skeleton lacks a
// landmark. Rows: the main (top-half) rows, except where the bottom half's landmarks are the
// ones a skeleton has: the head and upper trunk from the cervicale (C7) and the whole trunk
// CERV–MIDH (a skeleton's neck joint sits on the spine, not at the sternum), the shank to the
// ankle joint centre and the hand to the fingertip (DAC3), which BVH End Sites mark.
struct Row {
  const char* segment;  // without side
  const char* landmarks;
  double mass, cm, r_sag, r_trans, r_long, length;
};
constexpr Row kMale[] = {
    {"head", "VERT → CERV", 6.94, 50.02, 30.3, 31.5, 26.1, 242.9},
    {"trunk", "CERV → MIDH", 43.46, 51.38, 32.8, 30.6, 16.9, 603.3},
    {"upper_trunk", "CERV → XYPH", 15.96, 50.66, 50.5, 32.0, 46.5, 242.1},
    {"mid_trunk", "XYPH → OMPH", 16.33, 45.02, 48.2, 38.3, 46.8, 215.5},
    {"lower_trunk", "OMPH → MIDH", 11.17, 61.15, 61.5, 55.1, 58.7, 145.7},
    {"upper_arm", "SJC → EJC", 2.71, 57.72, 28.5, 26.9, 15.8, 281.7},
    {"forearm", "EJC → WJC", 1.62, 45.74, 27.6, 26.5, 12.1, 268.9},
    {"hand", "WJC → DAC3", 0.61, 36.24, 28.8, 23.5, 18.4, 187.9},
    {"thigh", "HJC → KJC", 14.16, 40.95, 32.9, 32.9, 14.9, 422.2},
    {"shank", "KJC → AJC", 4.33, 43.95, 25.1, 24.6, 10.2, 440.3},
    {"foot", "HEEL → TTIP", 1.37, 44.15, 25.7, 24.5, 12.4, 258.1},
};
constexpr Row kFemale[] = {
    {"head", "VERT → CERV", 6.68, 48.41, 27.1, 29.5, 26.1, 243.7},
    {"trunk", "CERV → MIDH", 42.57, 49.64, 30.7, 29.2, 14.7, 614.8},
    {"upper_trunk", "CERV → XYPH", 15.45, 50.50, 46.6, 31.4, 44.9, 228.0},
    {"mid_trunk", "XYPH → OMPH", 14.65, 45.12, 43.3, 35.4, 41.5, 205.3},
    {"lower_trunk", "OMPH → MIDH", 12.47, 49.20, 43.3, 40.2, 44.4, 181.5},
    {"upper_arm", "SJC → EJC", 2.55, 57.54, 27.8, 26.0, 14.8, 275.1},
    {"forearm", "EJC → WJC", 1.38, 45.59, 26.1, 25.7, 9.4, 264.3},
    {"hand", "WJC → DAC3", 0.56, 34.27, 24.4, 20.8, 15.4, 170.1},
    {"thigh", "HJC → KJC", 14.78, 36.12, 36.9, 36.4, 16.2, 368.5},
    {"shank", "KJC → AJC", 4.81, 43.52, 26.7, 26.3, 9.2, 438.6},
    {"foot", "HEEL → TTIP", 1.29, 40.14, 29.9, 27.9, 13.9, 228.3},
};

const Row& FindRow(DeLevaSex sex, const std::string& segment) {
  const std::string base =
      segment.size() > 2 && (segment.ends_with("_l") || segment.ends_with("_r"))
          ? segment.substr(0, segment.size() - 2)
          : segment;
  const Row* rows = sex == DeLevaSex::kMale ? kMale : kFemale;
  for (size_t i = 0; i < std::size(kMale); ++i) {
    if (base == rows[i].segment) return rows[i];
  }
  CHOREO_ASSERT(false, "no de Leva row for a checked segment name");
  return rows[0];
}

// the built-in mappings: segment → bodies, the carrier first
using Mapping = std::vector<std::pair<std::string, std::vector<std::string>>>;

Mapping Sided(const Mapping& central,
              const std::vector<std::pair<std::string, std::vector<std::string>>>& left,
              const std::string& l, const std::string& r) {
  // `left` names use `l` where the right side uses `r` (a prefix such as "Left" / "Right")
  Mapping out = central;
  for (const bool right : {false, true}) {
    for (const auto& [segment, bodies] : left) {
      std::vector<std::string> named;
      for (const std::string& b : bodies) {
        std::string n = b;
        if (right) {
          const size_t at = n.find(l);
          if (at != std::string::npos) n.replace(at, l.size(), r);
        }
        named.push_back(n);
      }
      out.emplace_back(segment + (right ? "_r" : "_l"), named);
    }
  }
  return out;
}

Mapping CmuMapping() {
  // the CMU conversion (B. Hahne's) as in cmu_131_02.bvh: lowerneck, LeftCollar, lhand,
  // LThumb and LHipJoint sit at their parent's joint (zero offset) and fold into its segment
  Mapping m = Sided({{"head", {"Head", "Neck"}},
                     {"upper_trunk", {"Chest2", "Chest", "lowerneck", "LeftCollar", "RightCollar"}},
                     {"mid_trunk", {"lowerback"}},
                     {"lower_trunk", {"Hips", "LHipJoint", "RHipJoint"}}},
                    {{"upper_arm", {"LeftShoulder"}},
                     {"forearm", {"LeftElbow"}},
                     {"thigh", {"LeftHip"}},
                     {"shank", {"LeftKnee"}},
                     {"foot", {"LeftAnkle", "LeftToe"}}},
                    "Left", "Right");
  m.push_back({"hand_l", {"LeftWrist", "lhand", "LFingers", "LThumb"}});
  m.push_back({"hand_r", {"RightWrist", "rhand", "RFingers", "RThumb"}});
  return m;
}

Mapping HumanMapping() {
  Mapping m = Sided({{"head", {"head", "neck"}},
                     {"upper_trunk",
                      {"thorax", "clavicle_l_link", "clavicle_l", "clavicle_r_link", "clavicle_r"}},
                     {"mid_trunk", {"abdomen"}},
                     {"lower_trunk", {"pelvis"}}},
                    {{"upper_arm", {"upper_arm_l"}},
                     {"forearm", {"forearm_l", "elbow_l_link"}},
                     {"hand", {"hand_l", "wrist_l_link"}},
                     {"thigh", {"thigh_l"}},
                     {"shank", {"shank_l"}},
                     {"foot", {"foot_l", "ankle_l_link"}}},
                    "_l", "_r");
  return m;
}

Mapping Digest003Mapping() {
  return Sided({{"head", {"Head", "Neck"}},
                {"upper_trunk", {"Chest", "LeftShoulder", "RightShoulder"}},
                {"mid_trunk", {"Spine"}},
                {"lower_trunk", {"Hips"}}},
               {{"upper_arm", {"LeftArm"}},
                {"forearm", {"LeftForeArm"}},
                {"hand", {"LeftHand"}},
                {"thigh", {"LeftUpLeg"}},
                {"shank", {"LeftLeg"}},
                {"foot", {"LeftFoot", "LeftToeBase"}}},
               "Left", "Right");
}

Eigen::Matrix3d Steiner(double m, const Eigen::Vector3d& r) {
  return m * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
}

// an orthonormal frame for a segment: its long axis, then the sagittal (front–back) and the
// transverse (left–right) axes, taken from whichever of forward and left is further from the
// long axis (an arm held out sideways has its transverse axis vertical)
void SegmentAxes(const Eigen::Vector3d& along, const Eigen::Vector3d& forward,
                 const Eigen::Vector3d& left, Eigen::Vector3d& sag, Eigen::Vector3d& trans) {
  const Eigen::Vector3d s = forward - forward.dot(along) * along;
  const Eigen::Vector3d t = left - left.dot(along) * along;
  if (s.norm() >= t.norm()) {
    sag = s.normalized();
    trans = along.cross(sag);
  } else {
    trans = t.normalized();
    sag = trans.cross(along);
  }
}

}  // namespace

std::vector<std::string> DeLevaSegmentNames() {
  std::vector<std::string> out = {"head", "trunk", "upper_trunk", "mid_trunk", "lower_trunk"};
  for (const char* side : {"_l", "_r"}) {
    for (const char* s : {"upper_arm", "forearm", "hand", "thigh", "shank", "foot"}) {
      out.push_back(std::string(s) + side);
    }
  }
  return out;
}

std::vector<std::pair<std::string, std::vector<std::string>>> DeLevaMapping(
    const std::string& name) {
  if (name == "cmu") return CmuMapping();
  if (name == "human") return HumanMapping();
  if (name == "digest003") return Digest003Mapping();
  return {};
}

Result<DeLevaReport> ApplyDeLevaBodies(CharacterModel& model, const DeLevaOptions& options) {
  const std::string who = "de Leva bodies for character '" + model.name + "'" +
                          (model.source.empty() ? "" : " (" + model.source + ")");
  if (!(options.total_mass > 0.0) || !std::isfinite(options.total_mass)) {
    return Status::Error(who + ": total mass " + Num(options.total_mass) +
                         " kg must be > 0 and finite");
  }
  if (!(options.folded_share > 0.0) || !(options.folded_share < 0.5)) {
    return Status::Error(who + ": folded_share " + Num(options.folded_share) +
                         " must lie in (0, 0.5)");
  }
  if (model.nq == 0 && !model.bodies.empty()) model.Finalize();
  const size_t nb = model.bodies.size();

  // ---- the mapping: explicit, or the built-in one that covers the model best ----
  DeLevaReport report;
  Mapping mapping = options.mapping;
  if (mapping.empty()) {
    size_t best = 0;
    for (const char* name : {"cmu", "human", "digest003"}) {
      const Mapping candidate = DeLevaMapping(name);
      size_t found = 0;
      for (const auto& [segment, bodies] : candidate) {
        for (const std::string& b : bodies) found += model.FindBody(b) >= 0;
      }
      if (found > best) {
        best = found;
        mapping = candidate;
        report.mapping = name;
      }
    }
    if (mapping.empty()) mapping = CmuMapping(), report.mapping = "cmu";
  } else {
    report.mapping = "explicit";
  }

  std::vector<std::string> problems;
  const std::vector<std::string> valid = DeLevaSegmentNames();
  std::vector<int> segment_of(nb, -1);
  std::set<std::string> named_segments;
  std::vector<std::string> left_empty;
  for (size_t s = 0; s < mapping.size(); ++s) {
    const auto& [segment, bodies] = mapping[s];
    if (std::find(valid.begin(), valid.end(), segment) == valid.end()) {
      std::string list;
      for (const std::string& v : valid) list += (list.empty() ? "" : ", ") + v;
      problems.push_back("segment '" + segment +
                         "' is not a de Leva segment; the segments are: " + list);
      continue;
    }
    if (!named_segments.insert(segment).second) {
      problems.push_back("segment '" + segment + "' is mapped twice");
    }
    DeLevaSegment seg;
    seg.name = segment;
    for (const std::string& b : bodies) {
      const int i = model.FindBody(b);
      if (i < 0) {
        if (report.mapping == "explicit") {
          problems.push_back("segment '" + segment + "': body '" + b + "' does not exist");
        }
        continue;
      }
      if (segment_of[static_cast<size_t>(i)] >= 0) {
        problems.push_back(
            "body '" + b + "' is in two segments: '" +
            report.segments[static_cast<size_t>(segment_of[static_cast<size_t>(i)])].name +
            "' and '" + segment + "'");
        continue;
      }
      segment_of[static_cast<size_t>(i)] = static_cast<int>(report.segments.size());
      seg.bodies.push_back(i);
    }
    if (seg.bodies.empty()) left_empty.push_back(segment);
    report.segments.push_back(seg);
  }
  const bool whole_trunk = named_segments.count("trunk") > 0;
  for (const char* part : {"upper_trunk", "mid_trunk", "lower_trunk"}) {
    if (whole_trunk && named_segments.count(part)) {
      problems.push_back("both 'trunk' and '" + std::string(part) +
                         "' are mapped; give the whole trunk or its three parts");
    }
  }
  for (const std::string& v : valid) {
    const bool trunk_part = v == "upper_trunk" || v == "mid_trunk" || v == "lower_trunk";
    if (v == "trunk" ? !whole_trunk : (trunk_part && whole_trunk)) continue;
    if (!named_segments.count(v)) left_empty.push_back(v);
  }
  std::vector<std::string> unmapped;
  for (size_t b = 0; b < nb; ++b) {
    if (segment_of[b] < 0) unmapped.push_back(model.bodies[b].name);
  }
  if (!unmapped.empty() || !left_empty.empty()) {
    std::string msg;
    if (!unmapped.empty()) {
      msg = std::to_string(unmapped.size()) + " bod" + (unmapped.size() == 1 ? "y is" : "ies are") +
            " in no segment: ";
      for (size_t i = 0; i < unmapped.size(); ++i) msg += (i ? ", " : "") + unmapped[i];
    }
    if (!left_empty.empty()) {
      msg += std::string(msg.empty() ? "" : "; ") + "segments left without a body: ";
      for (size_t i = 0; i < left_empty.size(); ++i) msg += (i ? ", " : "") + left_empty[i];
    }
    msg += " (mapping '" + report.mapping +
           "'); give a mapping from each segment to its bodies, the carrier first";
    problems.push_back(msg);
  }
  if (!problems.empty()) {
    std::string msg = who + ":";
    for (const std::string& p : problems) msg += "\n  " + p;
    return Status::Error(msg);
  }

  // ---- landmarks in the neutral pose ----
  Kinematics<double> kin;
  const Eigen::VectorXd q0 = model.NeutralQ();
  ForwardKinematics(model, q0.data(), kin);
  auto segment_index = [&](const std::string& name) {
    for (size_t s = 0; s < report.segments.size(); ++s) {
      if (report.segments[s].name == name) return static_cast<int>(s);
    }
    return -1;
  };
  // the segment's root-most body: the one whose parent lies outside it
  auto root_of = [&](int s) {
    for (const int b : report.segments[static_cast<size_t>(s)].bodies) {
      const int parent = model.bodies[static_cast<size_t>(b)].parent;
      if (parent < 0 || segment_of[static_cast<size_t>(parent)] != s) return b;
    }
    return report.segments[static_cast<size_t>(s)].bodies.front();
  };
  auto origin = [&](int body) { return kin.body[static_cast<size_t>(body)].p; };
  auto origin_of = [&](const std::string& name) { return origin(root_of(segment_index(name))); };
  // every point a segment's bodies mark: origins, contact points, shape ends
  auto extent = [&](int s, std::vector<Eigen::Vector3d>& out) {
    out.clear();
    for (const int b : report.segments[static_cast<size_t>(s)].bodies) {
      out.push_back(origin(b));
      for (const ContactPoint& c : model.contacts) {
        if (c.body == b) out.push_back(PointPosition(kin, b, c.position));
      }
      for (const BodyShape& sh : model.bodies[static_cast<size_t>(b)].shapes) {
        out.push_back(PointPosition(kin, b, sh.from));
        if (sh.kind == BodyShape::Kind::kCapsule) out.push_back(PointPosition(kin, b, sh.to));
      }
    }
  };
  auto farthest = [&](int s, const Eigen::Vector3d& from) {
    std::vector<Eigen::Vector3d> pts;
    extent(s, pts);
    Eigen::Vector3d best = from;
    for (const Eigen::Vector3d& p : pts) {
      if ((p - from).norm() > (best - from).norm()) best = p;
    }
    return best;
  };

  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d hip_l = origin_of("thigh_l"), hip_r = origin_of("thigh_r");
  Eigen::Vector3d left = hip_l - hip_r;
  left -= left.dot(up) * up;
  left = left.norm() > 1e-9 ? left.normalized() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d forward = left.cross(up);
  const Eigen::Vector3d midh = 0.5 * (hip_l + hip_r);
  const Eigen::Vector3d cerv = origin_of("head");
  const Row* rows = options.sex == DeLevaSex::kMale ? kMale : kFemale;
  const double trunk_mm = rows[2].length + rows[3].length + rows[4].length;  // CERV row: = trunk
  const Eigen::Vector3d omph = midh + (rows[4].length / trunk_mm) * (cerv - midh);
  const Eigen::Vector3d xyph =
      midh + ((rows[4].length + rows[3].length) / trunk_mm) * (cerv - midh);

  // the percentages of the segments in use add up to 100 % (99.99 % for the female half, which
  // is spread in proportion so that the total mass is exact)
  double pct_sum = 0.0;
  for (const DeLevaSegment& seg : report.segments) pct_sum += FindRow(options.sex, seg.name).mass;

  std::vector<std::string> bad;
  struct Applied {
    double mass;
    Eigen::Vector3d com;
    Eigen::Matrix3d inertia;  // world, about com
  };
  std::vector<Applied> applied(nb);
  for (size_t s = 0; s < report.segments.size(); ++s) {
    DeLevaSegment& seg = report.segments[s];
    const Row& row = FindRow(options.sex, seg.name);
    seg.row = row.landmarks;
    const std::string base = row.segment;
    const std::string side = seg.name.size() > 2 ? seg.name.substr(seg.name.size() - 2) : "";
    const Eigen::Vector3d o = origin(root_of(static_cast<int>(s)));
    // the row's first and second landmark
    Eigen::Vector3d from = o, to = o;
    if (base == "thigh") {
      to = origin_of("shank" + side);
    } else if (base == "shank") {
      to = origin_of("foot" + side);
    } else if (base == "upper_arm") {
      to = origin_of("forearm" + side);
    } else if (base == "forearm") {
      to = origin_of("hand" + side);
    } else if (base == "hand") {
      to = farthest(static_cast<int>(s), o);
      if ((to - o).norm() < 0.01) {
        // no fingertip: along the forearm, at de Leva's hand/forearm length ratio
        const Eigen::Vector3d elbow = origin_of("forearm" + side);
        to = o + (o - elbow) * (row.length / FindRow(options.sex, "forearm").length);
      }
    } else if (base == "foot") {
      const Eigen::Vector3d ankle = o;
      const Eigen::Vector3d tip = farthest(static_cast<int>(s), ankle);
      std::vector<Eigen::Vector3d> pts;
      extent(static_cast<int>(s), pts);
      Eigen::Vector3d ahead = tip - ankle;
      ahead -= ahead.dot(up) * up;
      ahead = ahead.norm() > 1e-9 ? ahead.normalized() : forward;
      double sole = tip.z(), behind = 0.0;
      for (const Eigen::Vector3d& p : pts) {
        sole = std::min(sole, p.z());
        behind = std::max(behind, -(p - ankle).dot(ahead));
      }
      // no heel point behind the ankle: digest 003 §8's virtual heel lies 5 cm behind the ankle
      // of a 19 cm forefoot (ankle to toe tip), so 0.263 of the forefoot
      if (behind < 0.01) behind = 0.05 / 0.19 * (tip - ankle).dot(ahead);
      from = ankle - behind * ahead + (sole - ankle.z()) * up;
      to = tip;
    } else if (base == "head") {
      from = farthest(static_cast<int>(s), cerv);  // VERT
      if ((from - cerv).norm() < 0.01) from = cerv + (cerv - midh) * (row.length / trunk_mm);
      to = cerv;
    } else if (base == "trunk") {
      from = cerv, to = midh;
    } else if (base == "upper_trunk") {
      from = cerv, to = xyph;
    } else if (base == "mid_trunk") {
      from = xyph, to = omph;
    } else if (base == "lower_trunk") {
      from = omph, to = midh;
    }
    const double L = (to - from).norm();
    seg.length = L;
    if (!(L > 1e-6)) {
      bad.push_back("segment '" + seg.name + "' (" + row.landmarks + ") has length " + Num(L) +
                    " m on this skeleton; its landmarks coincide");
      continue;
    }
    const Eigen::Vector3d along = (to - from) / L;
    Eigen::Vector3d sag, trans;
    SegmentAxes(along, forward, left, sag, trans);
    const double m = options.total_mass * row.mass / pct_sum;
    const Eigen::Vector3d c = from + row.cm / 100.0 * (to - from);
    auto moment = [&](double r_pct) { return m * std::pow(r_pct / 100.0 * L, 2); };
    const Eigen::Matrix3d I = moment(row.r_long) * along * along.transpose() +
                              moment(row.r_sag) * sag * sag.transpose() +
                              moment(row.r_trans) * trans * trans.transpose();
    seg.mass = m;
    seg.com = c;

    // folded bodies: a small sphere at the middle of each one's bone; where taking those out
    // would leave the carrier an unphysical inertia (a short hand with three folded finger
    // joints), each folded body is instead a scaled copy of the segment at its centre of mass,
    // which leaves the carrier (m_carrier / m)·I, physical whatever the shares
    const int carrier = seg.bodies.front();
    double m_carrier = m;
    Eigen::Vector3d cc = c;
    Eigen::Matrix3d I_carrier = I;
    Eigen::Vector3d e = Eigen::Vector3d::Ones();
    for (const bool scaled_copies : {false, true}) {
      m_carrier = m;
      Eigen::Vector3d first_moment = m * c;
      I_carrier = I;
      for (size_t k = 1; k < seg.bodies.size(); ++k) {
        const int b = seg.bodies[k];
        // the bone's tip: the farthest child joint or contact point
        Eigen::Vector3d tip = origin(b);
        for (size_t child = 0; child < nb; ++child) {
          const Eigen::Vector3d p = origin(static_cast<int>(child));
          if (model.bodies[child].parent == b &&
              (p - origin(b)).norm() > (tip - origin(b)).norm()) {
            tip = p;
          }
        }
        for (const ContactPoint& cp : model.contacts) {
          const Eigen::Vector3d p = PointPosition(kin, b, cp.position);
          if (cp.body == b && (p - origin(b)).norm() > (tip - origin(b)).norm()) tip = p;
        }
        const double mf = options.folded_share * m;
        const double radius = std::max(0.5 * (tip - origin(b)).norm(), 0.02);
        const Eigen::Vector3d cf = scaled_copies ? c : Eigen::Vector3d(0.5 * (origin(b) + tip));
        const Eigen::Matrix3d If =
            scaled_copies
                ? Eigen::Matrix3d(mf / m * I)
                : Eigen::Matrix3d(0.4 * mf * radius * radius * Eigen::Matrix3d::Identity());
        applied[static_cast<size_t>(b)] = {mf, cf, If};
        m_carrier -= mf;
        first_moment -= mf * cf;
        I_carrier -= If + Steiner(mf, cf - c);
      }
      if (!(m_carrier >= 0.5 * m)) break;
      cc = first_moment / m_carrier;
      I_carrier -= Steiner(m_carrier, cc - c);
      I_carrier = (0.5 * (I_carrier + I_carrier.transpose())).eval();
      e = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I_carrier).eigenvalues();
      if (e[0] > 0.0 && e[0] + e[1] >= e[2] * (1.0 + 1e-9)) break;
    }
    if (!(m_carrier >= 0.5 * m)) {
      bad.push_back("segment '" + seg.name + "': its " + std::to_string(seg.bodies.size() - 1) +
                    " folded bodies take " + Num(100.0 * (1.0 - m_carrier / m)) +
                    " % of its mass (at most 50 %); lower folded_share");
      continue;
    }
    if (!(e[0] > 0.0) || e[0] + e[1] < e[2] * (1.0 - 1e-9)) {
      bad.push_back("segment '" + seg.name + "': with its folded bodies taken out, the carrier '" +
                    model.bodies[static_cast<size_t>(carrier)].name +
                    "' is left an inertia that is not physical (principal moments " + Num(e[0]) +
                    ", " + Num(e[1]) + ", " + Num(e[2]) + " kg·m²); lower folded_share");
      continue;
    }
    applied[static_cast<size_t>(carrier)] = {m_carrier, cc, I_carrier};
  }
  if (!bad.empty()) {
    std::string msg = who + ":";
    for (const std::string& p : bad) msg += "\n  " + p;
    return Status::Error(msg);
  }

  // ---- into the body frames ----
  CharacterModel out = model;
  for (size_t b = 0; b < nb; ++b) {
    const Pose<double>& pose = kin.body[b];
    Body& body = out.bodies[b];
    body.mass = applied[b].mass;
    body.com = pose.R.transpose() * (applied[b].com - pose.p);
    const Eigen::Matrix3d I = pose.R.transpose() * applied[b].inertia * pose.R;
    body.inertia = 0.5 * (I + I.transpose());
  }
  Status valid_status = out.Validate();
  if (!valid_status.ok()) return Status::Error(who + ": " + valid_status.message());
  model = std::move(out);
  return report;
}

Result<Motion> WithDeLevaBodies(const Motion& motion, const DeLevaOptions& options,
                                DeLevaReport* report) {
  if (!motion.model) {
    return Status::Error("de Leva bodies for motion '" + motion.source + "': it has no model");
  }
  CharacterModel model = *motion.model;
  if (model.source.empty()) model.source = motion.source;
  Result<DeLevaReport> applied = ApplyDeLevaBodies(model, options);
  if (!applied.ok()) return applied.status();
  if (report) *report = std::move(applied).value();
  Motion out = motion;
  out.model = std::make_shared<const CharacterModel>(std::move(model));
  return out;
}

}  // namespace choreo::sdk
