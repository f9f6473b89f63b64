// sdk::Motion: the one motion type of the SDK (DESIGN.md §3 "Motions"). A character model
// (shared, read-only), a frame rate, one configuration q per frame in the model's nq layout
// (quaternions w, x, y, z for ball and free joints) and annotations: named frame intervals per
// effector (plants, constraints, user marks). Motion filters take and return it; the playback
// character plays it; Python sees it as choreo.Motion.
//
// World coordinates are Z-up (docs/conventions.md); a Y-up file is turned at the file boundary
// (ReadMotion, BvhToCharacter), so every Motion is in world coordinates.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "choreo/sdk/character.h"
#include "choreo/sdk/export.h"
#include "choreo/sdk/status.h"

namespace choreo::sdk {

/// A named interval of frames of one effector: a foot plant, a constraint, a user's mark.
struct MotionAnnotation {
  std::string effector;  ///< a body, an End Site or a virtual point ("LeftToe", "heel_l"); "" = all
  std::string kind;      ///< "plant", "constraint", "mark" or a word of the user's own
  int first = 0;         ///< first frame, inclusive
  int last = 0;          ///< last frame, inclusive (≥ first)
  std::string note;      ///< free text ("detected", "ground truth", ...)
  bool operator==(const MotionAnnotation& o) const {
    return effector == o.effector && kind == o.kind && first == o.first && last == o.last &&
           note == o.note;
  }
};

/// A sampled motion of one character.
struct CHOREO_SDK_API Motion {
  std::shared_ptr<const CharacterModel> model;  ///< the character; shared by copies and slices
  double fps = 30.0;                            ///< frames per second
  std::vector<double> q;                        ///< frame_count × model->nq, row-major
  std::vector<MotionAnnotation> annotations;    ///< in no particular order
  std::string source;                           ///< the file it came from, for messages ("" = made)

  Motion() = default;
  /// `frames` neutral frames of `model` (every coordinate at its neutral value).
  Motion(std::shared_ptr<const CharacterModel> model, double fps, size_t frames = 0);

  /// Coordinates per frame (0 without a model).
  int nq() const { return model ? model->nq : 0; }
  size_t frame_count() const { return nq() == 0 ? 0 : q.size() / static_cast<size_t>(nq()); }
  /// Seconds from the first frame to the last.
  double duration() const;
  const double* frame(size_t i) const { return q.data() + i * static_cast<size_t>(nq()); }
  double* frame(size_t i) { return q.data() + i * static_cast<size_t>(nq()); }
  /// How messages name it: its file, or "a motion of N frames" when it was made in memory.
  std::string Describe() const;
  /// Frame i as a vector (a copy).
  Eigen::VectorXd FrameVector(size_t i) const;
  /// The configuration at time t (s from the first frame), interpolated on the manifold between
  /// the two nearest frames; held at the ends.
  void Sample(double t, double* out) const;

  /// Checks what every user of a Motion relies on: a model, fps > 0 and finite, q a whole number
  /// of frames, finite coordinates, annotations inside the frames and naming no empty kind. The
  /// message names `source` (or "motion"), the frame and coordinate, the value and what is allowed.
  Status Check() const;
};

// ---- operations; each keeps the model and clips or shifts the annotations ----

/// Frames [first, first + count). An interval past either end is an error naming both.
CHOREO_SDK_API Result<Motion> Slice(const Motion& motion, size_t first, size_t count);
/// `a` then `b`. They must share the model's coordinates (same names, same nq) and fps.
CHOREO_SDK_API Result<Motion> Concatenate(const Motion& a, const Motion& b);
/// The same motion sampled at `fps` (frames at k / fps up to the duration): scalar coordinates
/// interpolated linearly, ball and free rotations by slerp (the geodesic), free positions
/// linearly. Annotation frames map to the nearest new frame.
CHOREO_SDK_API Result<Motion> Resample(const Motion& motion, double fps);
/// `a`'s last `window` frames cross-faded into `b`'s first `window` frames (weights a smooth step
/// 3s² − 2s³), then the rest of `b`: a.frames + b.frames − window frames. The blend is taken on
/// the manifold; `b`'s root is not moved (align it first when the roots are apart).
CHOREO_SDK_API Result<Motion> Blend(const Motion& a, const Motion& b, size_t window);
/// q0 ⊕ s·(q1 ⊖ q0): the manifold interpolation Resample and Blend use (s in [0, 1]).
CHOREO_SDK_API void InterpolateConfiguration(const CharacterModel& model, const double* q0,
                                             const double* q1, double s, double* out);

/// Manifold velocities, frame_count × nv row-major: central differences inside, one-sided at the
/// ends (zeros for a single frame).
CHOREO_SDK_API std::vector<double> Velocities(const Motion& motion);
/// World positions of the origins of `bodies` (indices; empty = every body) per frame:
/// frame_count × bodies.size() (or the model's body count) vectors, frame-major.
CHOREO_SDK_API std::vector<Eigen::Vector3d> BodyPositions(const Motion& motion,
                                                          const std::vector<int>& bodies = {});
/// World orientations of the same bodies, as quaternions, laid out like BodyPositions.
CHOREO_SDK_API std::vector<Eigen::Quaterniond> BodyOrientations(
    const Motion& motion, const std::vector<int>& bodies = {});
/// World positions of points fixed in bodies (`body[k]`, `local[k]`) per frame, frame-major.
CHOREO_SDK_API std::vector<Eigen::Vector3d> PointPositions(
    const Motion& motion, const std::vector<int>& body, const std::vector<Eigen::Vector3d>& local);
/// The centre of mass per frame (the model's masses; an error when the total mass is zero).
CHOREO_SDK_API Result<std::vector<Eigen::Vector3d>> CenterOfMassTrajectory(const Motion& motion);
/// The height of the model's neutral pose: its highest body origin above its lowest, m (what a
/// unit check of a skeleton read from a file compares with a person's 0.3–3 m).
CHOREO_SDK_API double StandingHeight(const CharacterModel& model);
/// Linear momentum (kg·m/s) and angular momentum about the centre of mass (kg·m²/s) per frame,
/// from Velocities(); an error when the total mass is zero.
struct MomentumTrajectory {
  std::vector<Eigen::Vector3d> linear;
  std::vector<Eigen::Vector3d> angular;
};
CHOREO_SDK_API Result<MomentumTrajectory> MomentumOf(const Motion& motion);

/// `motion` expressed on `model` (a character simulator's): when the coordinates are the same, the
/// same frames on `model`; when the bodies are the same but one has Euler joints where the other
/// has quaternions (euler3 ↔ ball, free_euler ↔ free), converted frame by frame; otherwise an
/// error naming the first coordinate that differs (and the counts), for the caller to prefix
/// with the objects involved.
CHOREO_SDK_API Result<Motion> MotionOnModel(const Motion& motion,
                                            std::shared_ptr<const CharacterModel> model);

// ---- files ----

/// The annotation file kept beside a motion file: "walk.bvh" → "walk.annotations.json".
CHOREO_SDK_API std::string AnnotationPath(std::string_view motion_path);
/// Writes the annotations as JSON ({"version": 1, "fps": …, "annotations": [{"effector", "kind",
/// "first", "last", "note"}, …]}), one annotation a line, so the file diffs well and is easy to
/// edit by hand.
CHOREO_SDK_API Status WriteAnnotations(const Motion& motion, const std::string& path);
/// Reads an annotation file. Errors name the file, the entry and the field (a missing field, a
/// negative frame, last < first).
CHOREO_SDK_API Result<std::vector<MotionAnnotation>> ReadAnnotations(const std::string& path);

/// How a motion file becomes a Motion.
struct MotionReadOptions {
  double scale = 0.01;      ///< file units to metres
  bool y_up = true;         ///< the file is Y-up (turned by Rx(+90°): docs/conventions.md)
  bool quaternions = true;  ///< euler3 joints become ball joints, the root a free joint
};
/// Reads a BVH file into a Motion (BvhToCharacter, then ToQuaternionJoints unless told not to)
/// and its annotation file when there is one beside it. Errors name the file and line.
CHOREO_SDK_API Result<Motion> ReadMotion(const std::string& path,
                                         const MotionReadOptions& options = {});
/// Writes a motion as BVH (MotionToBvh) and, when it has annotations, the annotation file beside
/// it. `scale` is metres per file unit.
CHOREO_SDK_API Status WriteMotion(const Motion& motion, const std::string& path,
                                  double scale = 0.01);

}  // namespace choreo::sdk
