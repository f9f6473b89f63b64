// The MJCF text and the compiled MuJoCo model of an sdk::CharacterModel, with the map between the
// two coordinate layouts (DESIGN.md §3 "Characters").
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "choreo/sdk/character.h"
#include "choreo/sdk/status.h"

namespace choreo::mujoco {

/// The mass (kg) and the principal moments of inertia (kg·m²) given to a massless link that has to
/// stay a MuJoCo body of its own (see WriteMjcf); MuJoCo refuses moving bodies without mass.
inline constexpr double kTinyMass = 1e-9;
inline constexpr double kTinyInertia = 1e-12;
/// The smallest radius of a contact sphere, m (a contact point may have radius 0).
inline constexpr double kMinContactRadius = 0.005;

/// What the MJCF model gets besides the character itself.
struct MjcfOptions {
  double timestep = 1e-3;  ///< MuJoCo's step, s (the world step divided by the sub-steps)
  Eigen::Vector3d gravity{0.0, 0.0, -9.81};  ///< m/s²
  std::string integrator = "RK4";            ///< MuJoCo's keyword: "RK4", "Euler" or "implicit"
  double friction = 1.0;                     ///< sliding friction of the contact spheres and ground
  bool joint_limits = true;                  ///< write the joints' ranges as MuJoCo limits
  bool ground_contact = true;  ///< add the plane z = 0; without it contacts are disabled
};

/// One MuJoCo joint the writer emitted, and the character coordinates it carries.
struct MjcfJoint {
  std::string name;  ///< MuJoCo's joint name (unique)
  int body = 0;      ///< character body whose joint it is (part of)
  int q = 0;         ///< first character coordinate
  int v = 0;         ///< first character velocity
  int nq = 0;        ///< coordinates (1 hinge/slide, 4 ball, 7 free)
  int nv = 0;        ///< velocities (1, 3, 6)
};

/// The MJCF text of a character and what the mapping decided.
struct Mjcf {
  std::string xml;
  std::vector<MjcfJoint> joints;  ///< in the order written
  /// Per character body: the MuJoCo body name carrying its frame, or "" when the body was folded
  /// into its only child (its joints then sit on the child's MuJoCo body).
  std::vector<std::string> body_names;
  std::vector<int> folded;     ///< massless links folded into their child
  std::vector<int> tiny_mass;  ///< massless links kept as bodies with kTinyMass
};

/// Writes the MJCF of `model` (validated). Mapping, body by body:
/// - Frames: a MuJoCo body's frame is the character body's frame (at its joint), so body_pos and
///   body_quat are the offset and orientation, inertials and geoms are written in the same frame,
///   and every joint sits at pos 0. revolute → hinge, prismatic → slide, ball → ball, free → free,
///   euler3 → three hinges in order on one body (MuJoCo applies a body's joints one after the
///   other in the moving frame: intrinsic, like ours), free_euler → three slides along the body
///   frame's x, y, z then three hinges, fixed → no joint (welded).
/// - Massless links: MuJoCo refuses a moving body whose mass or inertia is below mjMINVAL. A
///   massless link with exactly one child, no contact points and a fixed, revolute, prismatic,
///   euler3 or free_euler joint is folded into that child, as long as the child's MuJoCo body
///   keeps at most 6 dofs (MuJoCo's limit; links are folded greedily from the root down): the
///   child's MuJoCo body gets the link's joints first, their anchors and axes expressed in the
///   child's neutral frame (exact, since a body's joints compose in order; the link's drawing
///   shapes are not written). Ball joints are never folded: MuJoCo defines a ball's velocity in the
///   body's final frame ("no subsequent rotations"), which differs from ours when joints follow it.
///   Any other massless link stays a body with mass kTinyMass and inertia kTinyInertia: the total
///   mass grows by that much and the dynamics change by about kTinyMass relative to the smallest
///   body's mass.
/// - Mass properties: `<inertial pos quat mass diaginertia>` with the principal axes and moments
///   computed here (Eigen); MuJoCo's own diagonalisation of fullinertia is good to ~1e-8 only.
/// - Contacts: each contact point is a sphere geom of radius max(r, kMinContactRadius) with
///   contype 1, conaffinity 0 (so spheres never touch each other) and the ground plane has
///   contype 0, conaffinity 1. Shapes are geoms in group 1 that collide with nothing. Geoms carry
///   no mass (inertiafromgeom="false").
/// - Limits: a joint's range is written with limited="true" when `joint_limits`; an empty range
///   (lower == upper) is widened by 1e-12·max(1, |lower|), which MuJoCo needs.
/// Names are the character's (XML-escaped); multi-joint types add ":0", ":1", ... per axis.
Mjcf WriteMjcf(const sdk::CharacterModel& model, const MjcfOptions& options);

/// Deletes a MuJoCo model (for std::unique_ptr).
struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;

/// A compiled MuJoCo model of a character and the map between the coordinate layouts.
struct MujocoModel {
  ModelPtr model;
  Mjcf mjcf;
  std::vector<int> qpos_of_q;     ///< per character coordinate: its index in MuJoCo's qpos
  std::vector<int> dof_of_v;      ///< per character velocity: its index in MuJoCo's qvel
  std::vector<int> body_id;       ///< per character body: MuJoCo body id, -1 when folded
  std::vector<int> contact_geom;  ///< per character contact point: its sphere's MuJoCo geom id
};

/// Compiles an MJCF text with MuJoCo from memory; the error carries MuJoCo's message.
sdk::Result<ModelPtr> CompileMjcf(const std::string& xml, const std::string& what);

/// WriteMjcf + CompileMjcf + the layout map. Fails with MuJoCo's message when MuJoCo refuses the
/// model, and with an internal error when MuJoCo's nq/nv differ from the character's.
sdk::Result<MujocoModel> BuildMujocoModel(const sdk::CharacterModel& model,
                                          const MjcfOptions& options);

}  // namespace choreo::mujoco
