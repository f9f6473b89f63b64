// Muscle actuation of the spring-mesh snake and worm: the travelling rest-length wave (eq. 15),
// rectilinear progression and lateral undulation gaits, and goal steering by amplitude reduction
// (eq. 33–38) of T. Stephas (1997) §3.2–3.4, digest seeds/000-snake-spring-mesh.md §3 and §5.
#pragma once

#include <vector>

#include "choreo/sdk/controller.h"
#include "spring_mesh.h"

namespace choreo::spring_mesh {

enum class Gait { kAuto, kUndulation, kRectilinear };

struct MuscleWaveSettings {
  Gait gait = Gait::kAuto;
  bool head_to_tail = true;
  double amplitude = 0.0;   ///< c; 0 takes the target's preset; negative mirrors the wave
  double wavelength = 0.0;  ///< λ in segments; 0 takes the target's preset
  double period = 20.0;     ///< T, model time per wave cycle
  bool steer = false;
  glm::dvec3 target_point{0.0};
  double epsilon = 0.2;     ///< dead band on cos α = n·t
  int window = 0;           ///< w segments averaged for s_fw; 0 = round(λ)
  sdk::ObjectRef target;    ///< the snake or worm driven (required parameter)

  /// The field table of the `muscle_wave` factory.
  static sdk::FieldList<MuscleWaveSettings> Fields();
};

/// Which way goal steering turns, and how strongly (digest §5).
struct SteerDecision {
  int side = 0;    ///< +1 turn right, −1 turn left, 0 no turn
  double a = 1.0;  ///< amplitude factor of the away-bending half wave, in [0, 1]
};

/// The turn decision for forward s_fw and target direction t (unit, ground plane).
SteerDecision DecideSteer(const glm::dvec3& s_fw, const glm::dvec3& t, double epsilon);

/// Left/right muscle rest lengths of one joint for right-side change d_R (d_L = −d_R), with the
/// amplitude reduction of eq. 37–38 applied to the half wave that bends away from the target.
void SteeredLengths(double l_nat, double d_right, const SteerDecision& steer, double& out_left,
                    double& out_right);

class MuscleWave final : public sdk::Controller {
 public:
  using Settings = MuscleWaveSettings;
  MuscleWave(const MuscleWaveSettings& settings, sdk::Host& host);
  /// For tests that drive a mesh without a world (see RestLengths).
  explicit MuscleWave(const MuscleWaveSettings& settings) : s_(settings) {}

  sdk::Status Prepare(sdk::PrepareContext& scene) override;
  void Compute(const sdk::StepContext& ctx, sdk::StateView state,
               sdk::CommandView commands) override;
  sdk::Status SetLiveParam(std::string_view name, const sdk::Value& value) override;
  void DescribeInterface(sdk::Interface& out) override;

  /// Writes every spring's rest length for time t and target-body positions q (tests call this).
  void RestLengths(const SpringMesh& mesh, double t, std::span<const double> q,
                   std::span<double> out);
  const MuscleWaveSettings& settings() const { return s_; }

 private:
  MuscleWaveSettings s_;
  sdk::ObjectRef target_;
  const SpringMesh* mesh_ = nullptr;
  sdk::CommandBinding binding_;
  uint32_t target_index_ = 0;
  std::vector<glm::dvec3> spines_;
  SteerDecision last_steer_;
};

}  // namespace choreo::spring_mesh
