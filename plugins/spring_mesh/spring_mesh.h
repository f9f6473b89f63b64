// Damped spring-mass mesh for legless locomotion: the pyramid snake and the cube worm of
// T. Stephas, "A Physically-Based Model of Snake Locomotion Using Environmental Obstacles"
// (MSc thesis, University of Toronto, 1997), after G. Miller, "The Motion Dynamics of Snakes and
// Worms" (SIGGRAPH 1988). Follows technique digest seeds/000-snake-spring-mesh.md: §2 model,
// §4 directional friction, §6 obstacle collisions.
#pragma once

#include <cstdint>
#include <array>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "choreo/sdk/settings.h"
#include "choreo/sdk/simulator.h"
#include "collision.h"

namespace choreo::spring_mesh {

/// Segment cage: the snake's pyramid (digest §2.3) or the worm's cube (§2.2).
enum class Topology { kPyramid, kCube };

/// Settings of a mesh, read from its parameters. Units are the thesis's model units (§7).
struct SpringMeshSettings {
  Topology topology = Topology::kPyramid;
  int segments = 15;
  double mass = 1.0;            ///< per node
  double stiffness = 4.0;       ///< k_s of every spring
  double damping = 28.0;        ///< k_d of every spring, along the spring axis
  double drag = 0.02;           ///< μ of the ventral viscous drag −μv
  bool drag_all_nodes = false;  ///< apply the drag to dorsal nodes too (digest §9 test 8a)
  double segment_length = 1.0;  ///< g
  double width = 1.0;           ///< h
  double height = 0.5;          ///< apex height z_d (pyramid) or cube height H
  glm::dvec3 origin{0.0};       ///< nose position at rest
  double yaw = 0.0;             ///< heading of the body, rad about +z (0 = +x)
  bool floor = true;            ///< the inelastic floor z = 0 (§2.4)
  bool directional_friction = true;
  double ratchet = 1.0;         ///< ρ of §4: fraction of the backward velocity removed
  bool obstacles = true;        ///< collide with vertical cylinders of the geometry service
  double restitution = 1.0;     ///< obstacle restitution c (§6.3)
  bool node_contact_rule = true;  ///< 2/3 of Δv to a node hit exactly and its two neighbours
  double amplitude = 0.32;      ///< preset muscle amplitude c, read by muscle_wave
  double wavelength = 12.0;     ///< preset wavelength λ in segments, read by muscle_wave
  bool force_dt = false;        ///< accept a time step above the hard stability bound
  std::vector<Circle> extra_obstacles;  ///< test hook: circles besides the geometry service's

  /// The field table shared by the `snake` and `worm` factories (topology and extra_obstacles
  /// are no parameters: the factory's preset sets them).
  static sdk::FieldList<SpringMeshSettings> Fields();
};

/// The Appendix presets of the thesis, as defaults of the `snake` and `worm` factories.
SpringMeshSettings SnakePreset();
SpringMeshSettings WormPreset();

/// One damped spring between nodes a and b.
struct Spring {
  int a = 0, b = 0;
  double natural = 1.0;  ///< rest length when no command is written
};

/// Spring force on node b (node a gets the negative): `(k_s (L − l) − k_d (Δv·e)) e`, with
/// e = unit(p_b − p_a) and Δv = v_b − v_a (digest §2.1).
/// Inline: it runs once per spring per force evaluation.
inline glm::dvec3 SpringForce(const glm::dvec3& pa, const glm::dvec3& pb, const glm::dvec3& va,
                              const glm::dvec3& vb, double rest, double ks, double kd) {
  const glm::dvec3 d = pb - pa;
  const double l = glm::length(d);
  if (!(l > 0.0)) return glm::dvec3(0.0);
  const glm::dvec3 e = d / l;
  const double rate = glm::dot(vb - va, e);
  return (ks * (rest - l) - kd * rate) * e;
}

/// Directional friction of one contact node (digest §4): removes ρ times the backward component
/// of v along the unit spine s.
glm::dvec3 Ratchet(const glm::dvec3& v, const glm::dvec3& s, double rho);

class SpringMesh : public sdk::Simulator {
 public:
  using Settings = SpringMeshSettings;
  /// Builds the mesh and checks the world's time step against the stability estimate.
  SpringMesh(const SpringMeshSettings& settings, sdk::Host& host);
  /// `dt` is checked against the stability estimate as the world's TimeStep() would be.
  explicit SpringMesh(const SpringMeshSettings& settings, sdk::Host* host = nullptr,
                      double dt = 0.0);

  sdk::StateLayout Layout() const override;
  void InitState(sdk::StateView state) const override;
  std::vector<sdk::CommandSlot> CommandSlots() const override;
  void Accelerations(const sdk::StepContext& ctx, sdk::ConstStateView state,
                     std::span<const double> commands, std::span<double> out_a) override;
  bool Jacobian(const sdk::StepContext& ctx, sdk::ConstStateView state,
                std::span<const double> commands, sdk::SparseTriplets& out_dadq,
                sdk::SparseTriplets& out_dadv) override;
  void FilterVelocity(const sdk::StepContext& ctx, std::span<const double> q,
                      std::span<double> v) override;
  void Project(const sdk::StepContext& ctx, sdk::ConstStateView before,
               sdk::StateView after) override;
  void Positions(sdk::ConstStateView state, std::vector<glm::dvec3>& out) const override;
  glm::dvec3 CenterOfMass(sdk::ConstStateView state) const override;
  void DescribeInterface(sdk::Interface& out) override;
  sdk::Status SetLiveParam(std::string_view name, const sdk::Value& value) override;
  void Draw(sdk::ConstStateView state, sdk::DrawList& out) const override;

  // ---- topology, for controllers and tests ----
  const SpringMeshSettings& settings() const { return s_; }
  int node_count() const { return static_cast<int>(ventral_.size()); }
  const std::vector<Spring>& springs() const { return springs_; }
  bool ventral(int node) const { return ventral_[node] != 0; }
  /// Springs driven as muscles: per joint (pyramid, N−1) or segment (cube, N), the left and right
  /// muscle springs (cube: both longitudinals of the side) and the dorsal muscle (pyramid only).
  struct MuscleGroup {
    std::vector<int> left, right, dorsal;
    std::vector<int> left_diag, right_diag;        ///< cube side-face diagonals
    std::vector<int> ventral_diag, dorsal_diag;    ///< cube top/bottom face diagonals
  };
  const std::vector<MuscleGroup>& muscles() const { return muscles_; }
  /// Unit forward spine of each segment in the ground plane, from positions q (digest §4).
  void SegmentSpines(std::span<const double> q, std::vector<glm::dvec3>& out) const;
  /// Unit spine used by directional friction at each node, from positions q (digest §10 item 10).
  void NodeSpines(std::span<const double> q, std::vector<glm::dvec3>& out);
  /// The nose point (J_0, or the head ring's centre).
  glm::dvec3 Head(std::span<const double> q) const;
  /// Kinetic + spring + gravitational energy (gravity potential about z = 0).
  double Energy(sdk::ConstStateView state, std::span<const double> rest,
                const glm::dvec3& gravity) const;
  /// Largest |l − L_nat| / L_nat over the springs (L from `rest`, or natural when empty).
  double MaxStrain(std::span<const double> q, std::span<const double> rest) const;
  /// The estimated explicit stability limit of the damping term, 2 / λ_max(M⁻¹C) at rest.
  double StableDtEstimate() const { return dt_estimate_; }
  /// Why `gravity` would flatten this mesh on its floor, or "" when it would not. The estimate
  /// of digest §2.4: a top node rests on about two springs, so its static sag is
  /// m·|g_z| / (2·k_s); above 15 % of the body height the cage flattens (at the world default
  /// of 9.81 the preset snake sags 245 % of its height). The text names the sag, the world's
  /// gravity and the values the preset was tuned for, as a World(...) call to copy.
  std::string CollapseWarning(const glm::dvec3& gravity) const;
  /// Outline edges tested against obstacles (§6.2), as node pairs.
  const std::vector<std::pair<int, int>>& outline() const { return outline_; }

 private:
  void Build();
  double EstimateStableDt() const;
  void CheckTimeStep(double dt);
  void GatherObstacles(sdk::ConstStateView before, sdk::ConstStateView after);
  double RestOf(std::span<const double> commands, int spring) const {
    const double c = commands.empty() ? 0.0 : commands[spring];
    return c > 0.0 ? c : springs_[spring].natural;
  }
  int ResolveObstacles(const sdk::StepContext& ctx, sdk::ConstStateView before,
                       sdk::StateView after);

  SpringMeshSettings s_;
  sdk::Host* host_ = nullptr;
  std::vector<glm::dvec3> rest_pose_;
  std::vector<Spring> springs_;
  std::vector<char> ventral_;
  std::vector<MuscleGroup> muscles_;
  std::vector<std::pair<int, int>> outline_;
  std::vector<std::array<int, 3>> skin_;
  std::vector<std::array<int, 2>> around_;  // each node's two neighbours around the body (§6.3.7)  // triangles drawn over the cage (pyramid faces)
  std::vector<std::array<int, 4>> footprints_;  ///< ground quadrilateral of each segment
  double dt_estimate_ = 0.0;

  // caches: rebuilt from the geometry service, or per-step scratch that never outlives a call
  std::vector<Circle> circles_;
  // a cache of the geometry service, rebuilt when its version changes (not simulation state)
  uint64_t geometry_version_ = ~0ull;
  int cylinder_count_ = 0;
  std::vector<glm::dvec3> seg_spine_, node_spine_;
  std::vector<char> flagged_;
  std::vector<ContactRecord> records_;
  std::vector<double> x_end_;
};

}  // namespace choreo::spring_mesh
