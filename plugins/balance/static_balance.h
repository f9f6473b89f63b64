// choreo.balance.static: a static balance controller for a standing character with a free root
// (issue 12 item 4; digest 002 §2.5 "Gravity compensation", §6 item 5 "Crouch", G14). It plans
// the ground reactions that hold the character up (the whole weight, their centre of pressure
// (CoP) inside the support polygon of the feet, split between the feet) and reports them as a
// force source (sdk::ForceSourceAbility), so an actuator that adds reported forces to gravity in
// its external-torque estimate carries exactly the static joint torques τ = g(q) − J_cᵀ f_c of the
// plan. Feedback moves the planned CoP against the centre of mass's (CoM) error and velocity
// (ankle strategy, after the linear inverted pendulum: Kajita et al. 2001); where the CoP saturates
// at the polygon's edge, the ankle_hip strategy asks for the rest as a horizontal ground force
// whose line misses the CoM, a centroidal moment pivot outside the feet (Popovic, Goswami and
// Herr 2005), so the torques it implies turn the trunk about the hips.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "choreo/sdk/character_interface.h"
#include "choreo/sdk/controller.h"
#include "choreo/sdk/dynamics.h"
#include "choreo/sdk/force_source.h"
#include "choreo/sdk/settings.h"

namespace choreo::balance {

/// How the planned CoP answers a CoM that strays.
enum class Strategy : int {
  kAnkle,     ///< CoP only: it moves within the polygon (clamped at its edge)
  kAnkleHip,  ///< CoP, and past the edge a horizontal force about the CoM (hip torques)
};

/// The parameters of choreo.balance.static (Fields() names, bounds and docs; defaults are the
/// initialisers).
struct StaticBalanceSettings {
  sdk::ObjectRef target;  ///< the character simulator (free root, contact points on its feet)
  std::string feet;       ///< foot body names, spaces or commas ("" = sdk::DefaultFeet)
  /// m, where the CoM's ground projection is wanted, relative to the support polygon's centroid
  /// (world x, y)
  glm::dvec2 reference{0.0, 0.0};
  double stiffness = 4.0;        ///< 1/s², ωn² of the CoM's wanted return to the reference
  double damping = 4.0;          ///< 1/s, 2ζωn of the CoM's wanted return
  double cop_margin = 0.02;      ///< m, how far inside the polygon edge the CoP stays
  double contact_height = 0.02;  ///< m, a foot contact point lower than this is in support
  Strategy strategy = Strategy::kAnkle;
  /// Also add the plan's static joint torques at the current state to the target's torque slot
  /// (a stand-in for an actuator that reads the force source: with a PD on the joints).
  bool feedforward = false;

  /// The field table of the `static` factory.
  static sdk::FieldList<StaticBalanceSettings> Fields();
};

/// The aux state of the controller (written by Compute; probes and ForcesAt read it). Indices
/// into the aux array; the support polygon's vertices follow kHull (2 per foot contact point),
/// then one flag per foot contact point (1 = in support at the last Compute).
struct BalanceAux {
  static constexpr int kCom = 0;         ///< CoM, world, m (3)
  static constexpr int kComVel = 3;      ///< CoM velocity, world, m/s (3)
  static constexpr int kCop = 6;         ///< planned CoP, world, m (3; z = the ground)
  static constexpr int kCopOffset = 9;   ///< CoP − CoM projection, m (2): ForcesAt's input
  static constexpr int kCmpOffset = 11;  ///< pivot of the force line − CoM projection, m (2)
  static constexpr int kMargin = 13;     ///< signed distance CoM projection → polygon edge, m
  static constexpr int kHullCount = 14;  ///< vertices of the support polygon (0 = no support)
  static constexpr int kHull = 15;       ///< the polygon, counter-clockwise, x y per vertex
};

class StaticBalance final : public sdk::Controller, public sdk::ForceSourceAbility {
 public:
  using Settings = StaticBalanceSettings;
  /// Checks what the schema cannot: the target is a character with a free root, the feet are
  /// bodies of it with contact points.
  StaticBalance(const StaticBalanceSettings& settings, sdk::Host& host);

  sdk::StateLayout Layout() const override;
  void InitState(sdk::StateView state) const override;
  sdk::Status Prepare(sdk::PrepareContext& scene) override;
  /// Reads the target's state, writes the CoM, the support polygon, the margin and the planned
  /// CoP into the aux state; with `feedforward`, adds the plan's static torques to the target.
  void Compute(const sdk::StepContext& ctx, sdk::StateView state,
               sdk::CommandView commands) override;
  void DescribeInterface(sdk::Interface& out) override;
  /// stiffness and damping may change while the world runs.
  sdk::Status SetLiveParam(std::string_view name, const sdk::Value& value) override;
  void Draw(sdk::ConstStateView state, sdk::DrawList& out) const override;

  // ---- sdk::ForceSourceAbility ----
  const sdk::ObjectRef& ForceTarget() const override { return target_; }
  /// The planned ground reactions at query.q, from the CoP and force-line offsets in query.own
  /// (none: the CoP under the CoM). The support is the contact points in support at the last
  /// Compute, wherever q puts them (so that the forces are continuous in q: a prediction may
  /// lift a foot a little), or, before the first Compute, those within contact_height of the
  /// ground at q; nothing without support. Thread safe; allocates.
  void ForcesAt(const sdk::ForceQuery& query, sdk::ForceReport& out) const override;
  /// False: the ground applies these forces; the controller only tells estimators about them.
  bool Applied() const override { return false; }

  /// The foot bodies, in the order given.
  const std::vector<int>& FootBodies() const { return feet_; }
  /// The convex hull (counter-clockwise) of the feet's contact points in support at q, projected
  /// on the ground: those flagged in `flags` (one per foot contact point), or without flags those
  /// lower than contact_height; `out` is cleared first.
  void SupportPolygon(const sdk::Kinematics<double>& kin, const double* flags,
                      std::vector<Eigen::Vector2d>& out) const;

 protected:
  sdk::Ability* FindAbility(std::string_view id) override;

 private:
  // the plan's forces at a configuration whose kinematics and CoM are given
  // whether foot contact point k (index into contacts_) is in support
  bool InSupport(const sdk::Kinematics<double>& kin, size_t k, const double* flags) const;
  void PlanForces(const sdk::Kinematics<double>& kin, const double* flags,
                  const Eigen::Vector3d& com, const std::vector<Eigen::Vector2d>& hull,
                  const Eigen::Vector2d& cop_offset, const Eigen::Vector2d& cmp_offset,
                  std::vector<sdk::ExternalForce<double>>& out) const;

  StaticBalanceSettings settings_;
  sdk::ObjectRef target_;
  const sdk::CharacterModel* model_ = nullptr;
  std::string name_;
  double mass_ = 0.0;
  double gravity_ = 9.81;      // m/s², magnitude (the world's gravity points down −z)
  std::vector<int> feet_;      // foot bodies
  std::vector<int> contacts_;  // the feet's contact points (model.contacts indices)
  uint32_t target_index_ = 0;
  sdk::CommandBinding torque_;
  // scratch of Compute (sized in the constructor: Compute must not allocate)
  sdk::Kinematics<double> kin_;
  std::vector<sdk::BodyVelocity<double>> vel_;
  std::vector<Eigen::Vector2d> points_, hull_;
  std::vector<sdk::ExternalForce<double>> forces_;
  sdk::DynamicsWorkspace<double> ws_;
  std::vector<double> tau_;
};

// ---- geometry of the support polygon (exposed for the tests) ----

/// The convex hull of `points`, counter-clockwise, collinear points dropped (Andrew's monotone
/// chain); `points` is sorted in place; `out` is cleared first.
void ConvexHull(std::vector<Eigen::Vector2d>& points, std::vector<Eigen::Vector2d>& out);
/// The signed distance from p to the boundary of the counter-clockwise convex polygon `hull`:
/// positive inside, negative outside (m). A single point or a segment has no inside.
double SignedDistance(const std::vector<Eigen::Vector2d>& hull, const Eigen::Vector2d& p);
/// The point of the polygon shrunk by `margin` nearest to p (p itself when inside it). Where the
/// shrunk polygon is empty, the hull's vertex mean.
Eigen::Vector2d ClampToPolygon(const std::vector<Eigen::Vector2d>& hull, const Eigen::Vector2d& p,
                               double margin);

}  // namespace choreo::balance
