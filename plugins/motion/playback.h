// choreo.motion.playback: a kinematic character. Each step its pose comes from a Motion (looped
// or held at the end, at a speed, moved by a world offset) or, when a controller writes it, from
// the `q_target` command slot; its velocity is the manifold difference of successive poses. It
// has no dynamics: nothing pushes it, and it pushes nothing. It exposes the character interface
// of the physical engines (probes, drawing, sdk::CharacterAbility), so recordings, `choreo run
// --render` and `choreo view` show it like any other character.
#pragma once

#include <string>
#include <vector>

#include "choreo/sdk/character.h"
#include "choreo/sdk/character_interface.h"
#include "choreo/sdk/kinematics.h"
#include "choreo/sdk/motion.h"
#include "choreo/sdk/settings.h"
#include "choreo/sdk/simulator.h"

namespace choreo::motion {

/// What happens past the motion's last frame.
enum class PlaybackEnd : int {
  kLoop,  ///< start again at the first frame (the seam is a jump unless the motion is cyclic)
  kHold,  ///< keep the last frame
};

/// The parameters of choreo.motion.playback (Fields() names, bounds and docs; defaults are the
/// initialisers).
struct PlaybackSettings {
  sdk::MotionPtr motion;  ///< the motion played (null = none: the model's neutral pose)
  std::string model;      ///< the character shown ("" = the motion's own skeleton, else "human")
  PlaybackEnd end = PlaybackEnd::kLoop;
  double speed = 1.0;            ///< motion seconds per world second
  double start = 0.0;            ///< s, the motion time shown at world time 0
  glm::dvec3 offset{0.0};        ///< m, world translation of everything shown
  std::string bodies;            ///< comma-separated body names of the probe 'selected_positions'
  double contact_height = 0.04;  ///< m above a contact sphere's radius that still counts
  double contact_speed = 0.2;    ///< m/s, the fastest a point in contact may move
  glm::dvec3 color{0.35, 0.55, 0.85};  ///< drawing colour, RGB in [0, 1]

  /// The field table of the `playback` factory.
  static sdk::FieldList<PlaybackSettings> Fields();
};

/// The Motion the settings name (the `motion` parameter: a choreo.Motion, or a BVH file the
/// kernel read). With `model` given, the motion is put on that model (sdk::MotionOnModel: Euler
/// joints for a BVH model, quaternions otherwise) and must have its bodies; the error names both
/// and the first coordinate that differs. Without a motion it is an empty motion of the model.
sdk::Result<sdk::Motion> LoadPlaybackMotion(const PlaybackSettings& settings, sdk::Host& host);

class Playback final : public sdk::Simulator, public sdk::CharacterAbility {
 public:
  using Settings = PlaybackSettings;
  Playback(const PlaybackSettings& settings, sdk::Host& host);
  /// For tests: a motion made in code, without a host. `dt` is the step InitState's velocity
  /// is taken over (the first step's difference).
  Playback(sdk::Motion motion, const PlaybackSettings& settings, double dt);

  sdk::StateLayout Layout() const override;
  void InitState(sdk::StateView state) const override;
  std::vector<sdk::CommandSlot> CommandSlots() const override;
  bool SelfIntegrating() const override { return true; }
  void Step(const sdk::StepContext& ctx, sdk::StateView state,
            std::span<const double> commands) override;
  /// A kinematic character has no accelerations of its own: zeros.
  void Accelerations(const sdk::StepContext& ctx, sdk::ConstStateView state,
                     std::span<const double> commands, std::span<double> out_a) override;
  void Integrate(std::span<double> q, std::span<const double> v, double dt) const override;
  bool NeedsStateBeforeStep() const override { return false; }
  void Positions(sdk::ConstStateView state, std::vector<glm::dvec3>& out) const override;
  glm::dvec3 CenterOfMass(sdk::ConstStateView state) const override;
  void DescribeInterface(sdk::Interface& out) override;
  void Draw(sdk::ConstStateView state, sdk::DrawList& out) const override;

  // sdk::CharacterAbility
  /// The character shown; fixed roots carry the offset, free roots get it in q.
  const sdk::CharacterModel& Model() const override { return *model_; }

  /// The motion played (in its own coordinates, without the offset).
  const sdk::Motion& motion() const { return motion_; }
  /// The motion time (s) shown at world time t, after speed, start and the end rule.
  double MotionTime(double t) const;
  /// The configuration shown at world time t from the motion alone (offset applied).
  void MotionPose(double t, double* out_q) const;
  /// Per contact point of the model: 1 when its sphere's lowest point is less than
  /// contact_height above z = 0 and it moves slower than contact_speed, else 0.
  void Contacts(sdk::ConstStateView state, std::vector<double>& out) const;

 protected:
  sdk::Ability* FindAbility(std::string_view id) override;

 private:
  void ApplyOffset(double* q) const;
  /// The motion's frame (fractional) shown at world time t; `out_cycle` gets the loop count.
  double FramePosition(double t, double* out_cycle) const;

  sdk::Motion motion_;
  std::shared_ptr<const sdk::CharacterModel>
      model_;  // the motion's, or a copy with fixed roots moved
  PlaybackSettings settings_;
  std::string description_;  // "playback of FILE" for messages
  double dt_ = 0.0;
  std::vector<int> selected_;  // bodies of 'selected_positions'
  // free roots: q index of the translation and the rotation that maps world to joint-frame axes
  struct RootShift {
    int q = 0;
    Eigen::Vector3d shift = Eigen::Vector3d::Zero();
  };
  std::vector<RootShift> root_shifts_;
  mutable std::vector<double>
      pose_;  // scratch (nq); a simulator is stepped by one thread at a time
};

}  // namespace choreo::motion
