// choreo.antagonistic.actuator: per scalar DOF of a character, two linear springs with fixed set
// points past the joint limits whose gains are chosen so that the equilibrium of springs and the
// estimated external torque E sits exactly at the asked angle with the asked tension (Neff and
// Fiume 2002; digest 002 §2–§4, decisions G1–G16). Shape control: an animation of poses, each
// moving some DOFs to new angles and tensions along a transition function, with gains updated by
// prediction (E at the kinematic preview) or sampling (E at the current state), along a curved
// (per-update solve) or straight gain path. Writes the character's additive "torque" slot.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "choreo/sdk/character_interface.h"
#include "choreo/sdk/controller.h"
#include "choreo/sdk/dynamics.h"
#include "choreo/sdk/force_source.h"
#include "choreo/sdk/settings.h"
#include "dofs.h"
#include "gains.h"
#include "shape.h"

namespace choreo::antagonistic {

/// What the gains balance (G14).
enum class Compensation : int {
  kNone,     ///< E = 0: plain PD at the asked angle; the limb sags by about E/K (§2.5)
  kGravity,  ///< E = gravity's generalised force
  kAll,      ///< gravity plus every force the objects in `loads` report
};
/// How the damper follows the gains (G3).
enum class DampingMode : int {
  kPaper,     ///< k_d = 0.1 s · K, recomputed as the gains change
  kRatio,     ///< k_d = c · K with c = `damping` (s)
  kZeta,      ///< k_d = 2ζ√(K·I), ζ = `damping`, I = the DOF's mass-matrix diagonal
  kAbsolute,  ///< k_d = `damping` (N·m·s/rad)
};
/// k_d of `mode` at tension K (N·m/rad) on a DOF of mass-matrix diagonal `inertia`: 0.1 s·K,
/// `damping`·K, 2·`damping`·√(K·inertia), or `damping` itself (G3).
double DamperGain(DampingMode mode, double damping, double tension, double inertia);

/// Where E is evaluated (§4.3).
enum class UpdateMethod : int {
  kPredict,  ///< at the kinematic preview: the DOFs at their transition angles, at rest
  kSample,   ///< at the character's current state (the lower body on the ground)
};
/// How gains travel during a pose (§4.3–§4.4).
enum class GainPath : int {
  kCurved,    ///< solve at every update for θ_des(t) and K(t) (G6)
  kStraight,  ///< a line in gain space from the current gains to the end gains (App. 8.2)
};
/// What happens to a request below the minimum tension or below the stability bound (G9).
enum class StabilityPolicy : int {
  kRaise,  ///< raise K to max(K_min, 1.2·∂E/∂θ) and warn
  kWarn,   ///< keep K, warn (an infeasible gain is clamped at 0: the pose sags)
  kAllow,  ///< keep K silently: a deliberate collapse
};

/// The parameters of choreo.antagonistic.actuator (defaults are the initialisers).
struct ActuatorSettings {
  sdk::ObjectRef target;
  std::string joints;                  ///< "" = every actuated scalar DOF
  std::vector<double> angle;           ///< θ* per DOF, rad ([] = hold the start pose)
  std::vector<double> tension{100.0};  ///< K per DOF, N·m/rad (one value = every DOF)
  std::vector<double> low_set_point;   ///< θ_L per DOF ([] = θ_min − 0.5)
  std::vector<double> high_set_point;  ///< θ_H per DOF ([] = θ_max + 0.5)
  Compensation compensation = Compensation::kGravity;
  std::string loads;  ///< force sources for compensation = all
  DampingMode damping_mode = DampingMode::kPaper;
  double damping = 0.1;
  UpdateMethod update = UpdateMethod::kPredict;
  double sample_rate = 0.0;  ///< Hz; 0 = every step
  GainPath gain_path = GainPath::kCurved;
  StabilityPolicy stability = StabilityPolicy::kRaise;
  sdk::RecordList animation;

  static sdk::FieldList<ActuatorSettings> Fields();
};

/// One pose of the animation, checked and resolved against the actuator's DOFs.
struct Pose {
  double time = 0.0, duration = 0.0;
  std::vector<int> dofs;              ///< indices into the actuator's DofMap
  std::vector<double> angle;          ///< per listed DOF; empty = tension only (isoangle change)
  std::vector<double> tension;        ///< end tension per listed DOF; empty = keep
  std::vector<double> start_tension;  ///< per listed DOF; empty = the current tension
  Transition transition = Transition::kHermite;
  double m0 = 0.0, m1 = 0.0;
  TimeWarp warp = TimeWarp::kNone;
  double warp_rate = 0.0;
  bool tension_by_time = false;  ///< K(t) linear in time instead of following s(u) (G7)
  GainPath path = GainPath::kCurved;
};

class ActuatorController final : public sdk::Controller {
 public:
  using Settings = ActuatorSettings;
  ActuatorController(const ActuatorSettings& settings, sdk::Host& host);

  sdk::StateLayout Layout() const override;
  void InitState(sdk::StateView state) const override;
  sdk::Status Prepare(sdk::PrepareContext& scene) override;
  void Compute(const sdk::StepContext& ctx, sdk::StateView state,
               sdk::CommandView commands) override;
  void DescribeInterface(sdk::Interface& out) override;
  sdk::Status SetLiveParam(std::string_view name, const sdk::Value& value) override;

  const DofMap& dofs() const { return *dofs_; }
  /// "damping_mode=paper (k_d = 0.1 s·K)": every log line carries it.
  std::string DampingText() const;

 private:
  struct Load {
    const sdk::ForceSourceAbility* source = nullptr;
    uint32_t index = 0;
    bool has_state = false;
  };
  // per-DOF aux layout (see Layout)
  enum Slot : int {
    kLow,
    kHigh,
    kDamper,
    kCommanded,
    kExternal,
    kTorque,
    kOwner,
    kTheta0,
    kTheta1,
    kTension0,
    kTension1,
    kStartLow,
    kStartHigh,
    kEndLow,
    kEndHigh,
    kPerDof
  };
  enum Global : int { kStarted, kNextPose, kLastUpdate, kStable, kGlobals };

  std::vector<Pose> ReadAnimation(const sdk::RecordList& records) const;
  void CheckAngle(size_t dof, double angle, const std::string& where) const;
  /// E on the DOFs (θ space) at configuration q (and v when sampling), time t, counting `what`.
  void EstimateLoads(const sdk::StepContext& ctx, const double* q, const double* v, bool current,
                     Compensation what, double* out);
  /// E at the configuration where the DOFs sit at θ and the rest of the character at q_now.
  void LoadsAtAngles(const sdk::StepContext& ctx, const double* theta, double* out,
                     Compensation what);
  void StartPose(const sdk::StepContext& ctx, size_t pose, double* aux);
  void UpdateGains(const sdk::StepContext& ctx, double* aux);
  double DamperOf(double tension, size_t dof) const;
  /// The stability test of §3 at the DOF angles θ with tensions K; with the raise policy it
  /// raises K in place. Returns whether the request is stable (before any raise).
  bool CheckStability(const sdk::StepContext& ctx, const double* theta, double* tension,
                      const char* when);
  void Warn(const std::string& message, sdk::LogLevel level = sdk::LogLevel::kWarning) const;
  void CheckStep() const;

  ActuatorSettings settings_;
  sdk::Host* host_ = nullptr;
  const sdk::CharacterModel* model_ = nullptr;
  std::unique_ptr<DofMap> dofs_;
  std::vector<double> angle_, tension_;  // per DOF, as given (angle_ empty = hold)
  std::vector<Pose> poses_;              // sorted by start time
  std::vector<Load> loads_;
  uint32_t target_index_ = 0;
  sdk::CommandBinding binding_;
  Eigen::Vector3d gravity_{0.0, 0.0, -9.81};
  // scratch, sized once (Compute must not allocate)
  std::vector<double> q_, theta_, theta_dot_, load_, e_, tau_, torque_, k_;
  std::vector<double> theta_eval_, theta_end_, progress_, e_plus_, e_minus_, q_eval_;
  Eigen::MatrixXd jacobian_;   // ∂E/∂θ of the last stability test
  std::vector<char> warned_;   // per DOF: the infeasible-request warning was given
  std::vector<double> asked_;  // scratch of the stability raise
  std::vector<double>
      carried_;  // per DOF: 0.04·I/dt², the tension a step carries (omega_n·dt = 0.2)
  bool pending_tension_ = false, pending_angle_ = false, pending_animation_ = false;
  sdk::DynamicsWorkspace<double> ws_;
  sdk::MatrixXT<double> mass_;
  sdk::ForceReport report_;
  std::string who_;
};

}  // namespace choreo::antagonistic
