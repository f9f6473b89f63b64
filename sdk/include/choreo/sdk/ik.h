// Inverse kinematics for characters (issue 11 item 7): a damped least-squares solver for any set
// of point and orientation targets, and an analytic two-bone solver for limbs.
//
// The least-squares solver is Levenberg–Marquardt over the SDK's own Jacobians (kinematics.h),
// stepping on the configuration manifold (CharacterModel::Integrate) so ball and free joints stay
// unit quaternions. Joint limits are box constraints on the velocity coordinates: a step that
// would cross a limit stops that coordinate on it and the step is solved again for the others
// (an active set inside each iteration), so every result lies within the limits exactly. It is
// its own solver rather than Ceres' because a two-foot problem has 6 residuals and about 12
// unknowns: the whole solve is a handful of 6 × 6 Cholesky factorisations, which Ceres' problem
// set-up alone would outweigh (the benchmark's 50 µs per frame), and the SDK does not link Ceres.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "choreo/sdk/character.h"
#include "choreo/sdk/export.h"
#include "choreo/sdk/kinematics.h"
#include "choreo/sdk/status.h"

namespace choreo::sdk {

// ---- damped least squares ----

/// One goal for the solver: the body-fixed `point` of `body` should sit at the world `position`
/// and, with `has_orientation`, the body frame should have the world `orientation`.
struct IkTarget {
  int body = 0;                                        ///< body index in the model
  Eigen::Vector3d point = Eigen::Vector3d::Zero();     ///< in the body frame, m
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< world, m
  bool has_orientation = false;
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  ///< world, unit
  double weight = 1.0;  ///< > 0; scales this target's residual in the least-squares sum
};

/// A target as a user writes it: the body by name (what Python's choreo.ik passes).
struct IkTargetSpec {
  std::string body;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();     ///< in the body frame, m
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< world, m
  bool has_orientation = false;
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  ///< world; normalised here
  double weight = 1.0;
};

/// Turns named targets into indexed ones. Every problem is reported at once, each naming the
/// target's index: an unknown body (with the nearest names and the list of bodies), a weight that
/// is not positive and finite, a non-finite point or position, a zero orientation quaternion.
CHOREO_SDK_API Result<std::vector<IkTarget>> ResolveIkTargets(
    const CharacterModel& model, const std::vector<IkTargetSpec>& targets);

/// Settings of SolveIk.
struct IkOptions {
  int max_iterations = 100;  ///< Levenberg–Marquardt iterations (rejected steps count)
  /// Converged when every target's position residual is at most this, m.
  double tolerance = 1e-10;
  /// ... and every orientation residual at most this, rad.
  double orientation_tolerance = 1e-10;
  /// How much a radian of orientation error weighs against a metre of position error in the
  /// least-squares sum (m/rad). Only matters when the targets cannot all be met.
  double orientation_scale = 0.1;
  /// Whether the root joint (a free or free_euler joint to the world) may move. Off by default:
  /// IK usually adjusts the limbs of a pose whose root the motion already fixes (foot plants,
  /// reaching), and with a free root a foot target would drag the whole body.
  bool move_root = false;
  /// Per velocity (nv): 1 = the solver may change it. Empty = every velocity, less the root's
  /// unless move_root. Overrides move_root when given.
  std::vector<char> active;
  /// Initial damping λ relative to the largest diagonal entry of JᵀJ (dimensionless).
  double initial_damping = 1e-6;
};

/// What SolveIk did. Residuals are measured by forward kinematics of the result, unweighted.
struct IkReport {
  int iterations = 0;      ///< iterations taken (accepted and rejected steps)
  bool converged = false;  ///< every residual within its tolerance
  /// Same as converged: every target was met. False with the residuals below when some target
  /// cannot be reached (too far for the chain, or blocked by joint limits).
  bool reachable = false;
  /// The solver stopped at a least-squares minimum above the tolerance (the targets, as given,
  /// are out of reach) rather than at max_iterations.
  bool stalled = false;
  double max_position_residual = 0.0;        ///< m
  double max_orientation_residual = 0.0;     ///< rad
  std::vector<double> position_residual;     ///< per target, m
  std::vector<double> orientation_residual;  ///< per target, rad (0 without orientation)
  int coordinates_at_limit = 0;              ///< limited coordinates that end exactly on a limit
};

/// Reusable buffers, so repeated solves (one per frame) allocate nothing once sized. One per
/// thread; the contents between calls are scratch.
struct CHOREO_SDK_API IkWorkspace {
  Kinematics<double> kin;
  std::vector<int> columns;      ///< the velocities being solved for
  std::vector<char> relevant;    ///< targets × columns: the column moves the target
  std::vector<char> fixed;       ///< per column: held on a limit in this step
  std::vector<int> column_body;  ///< per column: the body whose joint owns it
  std::vector<int> column_q;     ///< per column: its coordinate if limited, else -1
  std::vector<double> column_lower, column_upper;  ///< per column: its limits
  Eigen::MatrixXd jacobian, jacobian_free, normal;
  Eigen::VectorXd residual, residual_try, step, delta, full_step, rhs, q_try, q_best, q_start, y;
  Eigen::LLT<Eigen::MatrixXd> llt;
  IkReport report;
};

/// Moves q (nq, in place; the warm start) so the targets are met as well as they can be, within
/// the joint limits (a q0 outside its limits is first projected onto them). Returns
/// workspace.report. Bodies must be valid indices and weights positive (ResolveIkTargets checks
/// both); the model must be validated. Allocates nothing once the workspace has seen a problem
/// of the same size.
CHOREO_SDK_API const IkReport& SolveIk(const CharacterModel& model,
                                       const std::vector<IkTarget>& targets,
                                       const IkOptions& options, double* q, IkWorkspace& workspace);

/// The solution of InverseKinematics.
struct IkSolution {
  Eigen::VectorXd q;
  IkReport report;
};

/// The checked entry point Python's choreo.ik(model, q0, targets=[...]) uses: q0 must have nq
/// finite values and options.active nv entries (or none); targets are resolved by name. An
/// unreachable target is not an error: it is reported (reachable false, with the residuals).
CHOREO_SDK_API Result<IkSolution> InverseKinematics(const CharacterModel& model,
                                                    const Eigen::VectorXd& q0,
                                                    const std::vector<IkTargetSpec>& targets,
                                                    const IkOptions& options = {});

// ---- the analytic two-bone solver ----

/// A limb: `upper` (hip, shoulder: a ball or euler3 joint), `lower` (knee, elbow: revolute, ball
/// or euler3) below it, and `end` (ankle, wrist) below that, whose body-fixed `end_point` is
/// placed. Joints between the three bodies (a forearm twist) are held as they are.
struct TwoBoneChain {
  int upper = -1;
  int lower = -1;
  int end = -1;
  Eigen::Vector3d end_point = Eigen::Vector3d::Zero();  ///< in the end body's frame, m
  /// For a ball or euler3 lower joint: the bend axis in the lower body's frame (a BVH knee bends
  /// about x). Zero = the normal of the limb's current bend plane (of the pole plane if straight).
  /// A revolute lower joint always bends about its own axis.
  Eigen::Vector3d lower_axis = Eigen::Vector3d::Zero();
  std::vector<int> path;  ///< root → end body indices, filled by ResolveTwoBoneChain
};

/// Finds the bodies by name and checks the chain: lower below upper, end below lower, the joint
/// types above. Errors name the chain, the body and what is allowed.
CHOREO_SDK_API Result<TwoBoneChain> ResolveTwoBoneChain(
    const CharacterModel& model, const std::string& upper, const std::string& lower,
    const std::string& end, const Eigen::Vector3d& end_point = {0, 0, 0});

/// What SolveTwoBone did.
struct TwoBoneReport {
  /// The end reaches the target exactly. False when the target is farther than the stretched
  /// limb (the limb is straightened towards it), nearer than the folded one, or a joint limit
  /// holds the lower joint.
  bool reachable = false;
  bool limited = false;   ///< a joint limit clamped the lower or upper joint
  double residual = 0.0;  ///< distance from the end point to the target after solving, m
};

/// Sets the upper and lower joint coordinates of q (nq, in place) so that the chain's end point
/// reaches `target` (world) with the middle joint (knee, elbow) in the plane through the upper
/// joint, the target and `pole` (a world point; for a direction d pass the upper joint's
/// position + d), on the pole's side. The lower joint's angle is solved in closed form from the
/// distance to the target (of the two solutions, the one within limits nearest the current
/// angle); the upper joint then turns the limb onto the target and swings it about the
/// upper-joint→target line into the pole plane. Allocates nothing.
CHOREO_SDK_API TwoBoneReport SolveTwoBone(const CharacterModel& model, const TwoBoneChain& chain,
                                          const Eigen::Vector3d& target,
                                          const Eigen::Vector3d& pole, double* q);

}  // namespace choreo::sdk
