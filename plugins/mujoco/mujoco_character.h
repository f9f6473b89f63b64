// choreo.mujoco.character: an sdk::CharacterModel simulated by MuJoCo 2.2 (mj_step) behind the same
// interface as choreo.articulated.character, so a scene switches engines by changing the type id.
#pragma once

#include <mujoco/mujoco.h>

#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "choreo/sdk/character.h"
#include "choreo/sdk/character_interface.h"
#include "choreo/sdk/force_source.h"
#include "choreo/sdk/settings.h"
#include "choreo/sdk/simulator.h"
#include "mjcf_writer.h"

namespace choreo::mujoco {

/// Deletes MuJoCo data (for std::unique_ptr).
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};

/// How a MujocoCharacter is set up, from its parameters (FromParams) or directly (tests).
struct CharacterSettings {
  std::string integrator = "rk4";  ///< "rk4", "euler" (semi-implicit) or "implicit"
  int substeps = 1;                ///< mj_step calls per world step
  double dt = 1e-3;                ///< the world step, s (MuJoCo's timestep is dt / substeps)
  Eigen::Vector3d gravity{0.0, 0.0, -9.81};  ///< m/s²
  double friction = 1.0;                     ///< sliding friction of the contact spheres
  bool joint_limits = true;
  bool ground_contact = true;
  sdk::Color color{0.85, 0.55, 0.35, 1.0};
  std::vector<double> q0;  ///< initial coordinates (nq; empty = neutral)
  std::vector<double> v0;  ///< initial velocities (nv; empty = at rest)
};

/// The parameters of choreo.mujoco.character: the engines' shared character block, then MuJoCo's
/// own (kept in `engine`, whose initialisers are the defaults; dt and gravity come from the world).
struct MujocoSettings {
  sdk::CharacterSettings character;
  CharacterSettings engine;

  /// The field table of the `character` factory.
  static sdk::FieldList<MujocoSettings> Fields();
};

/// The character as a self-integrating simulator. State: q and v in the character's layout (equal
/// to MuJoCo's qpos/qvel up to the order of bodies), aux = MuJoCo's qacc_warmstart (nv, in
/// MuJoCo's dof order), the only mjData value besides qpos/qvel that carries over between steps,
/// so snapshots and thread counts give bit-identical results. Each object owns its mjModel and
/// mjData; Step touches nothing shared.
///
/// Also a force source (sdk::ForceSourceAbility): the ground's contact forces. MuJoCo's contact
/// force is the solution of its constraint problem, so it depends on the accelerations and hence
/// on the commands, which neither a probe nor a query at a hypothetical state knows. Both report
/// the soft-contact law at zero acceleration instead (mj_inverse with qacc = 0 on scratch data):
/// the force the ground exerts while the character holds the state still. That is what mj_step
/// applies to a character at rest and differs from it while the character accelerates against
/// the ground (an impact, a push off).
class MujocoCharacter : public sdk::Simulator,
                        public sdk::CharacterAbility,
                        public sdk::ForceSourceAbility {
 public:
  /// Builds and compiles the MuJoCo model of `model` (validated). Throws sdk::Error with MuJoCo's
  /// message when MuJoCo refuses it.
  MujocoCharacter(sdk::CharacterModel model, CharacterSettings settings);

  /// The engine settings the parameters describe for `model`, with the world's dt and gravity;
  /// throws sdk::Error naming the parameter on a bad q0/qdot0.
  static CharacterSettings FromSettings(const sdk::CharacterModel& model,
                                        const MujocoSettings& settings, const sdk::Host& host);

  sdk::StateLayout Layout() const override;
  void InitState(sdk::StateView state) const override;
  std::vector<sdk::CommandSlot> CommandSlots() const override;
  void DescribeInterface(sdk::Interface& out) override;
  void Draw(sdk::ConstStateView state, sdk::DrawList& out) const override;

  bool SelfIntegrating() const override { return true; }
  bool NeedsStateBeforeStep() const override { return false; }
  /// Copies q, v, the warm start and the torques into mjData, runs mj_step `substeps` times and
  /// copies the result back. Called from a worker thread; allocates nothing.
  void Step(const sdk::StepContext& ctx, sdk::StateView state,
            std::span<const double> commands) override;
  /// dv/dt at the state by mj_forward (nothing calls it for a self-integrating simulator; it is
  /// here for completeness and for tests). Uses this object's mjData as scratch.
  void Accelerations(const sdk::StepContext& ctx, sdk::ConstStateView state,
                     std::span<const double> commands, std::span<double> out_a) override;

  /// Body frame origins, world frame, m (the character's kinematics, like the articulated engine).
  void Positions(sdk::ConstStateView state, std::vector<glm::dvec3>& out) const override;
  glm::dvec3 CenterOfMass(sdk::ConstStateView state) const override;

  /// The simulated model (sdk::CharacterAbility).
  const sdk::CharacterModel& Model() const override { return model_; }
  const MujocoModel& mujoco() const { return mj_; }

  // sdk::ForceSourceAbility: the ground pushing this character
  const sdk::ObjectRef& ForceTarget() const override { return self_; }
  /// GroundForces at (query.q, query.v); query.own is not needed. Thread-safe.
  void ForcesAt(const sdk::ForceQuery& query, sdk::ForceReport& out) const override;
  /// The scene name ForceTarget() carries (the plugin's factory sets it; default the model's).
  void set_scene_name(const std::string& name) { self_.name = name; }

  /// The ground's force on each contact point (world, N; zero off the ground) and the point it
  /// acts at (MuJoCo's contact point; the sphere's lowest point off the ground), at (q, v;
  /// nullptr = at rest) at zero acceleration (see the class comment; no iterative solve, so no
  /// warm start). `out` gets one entry per contact point. Thread-safe: a scratch mjData of its
  /// own, guarded.
  void GroundForces(const double* q, const double* v,
                    std::vector<sdk::ExternalForce<double>>& out) const;
  /// The object's mjData (tests read MuJoCo's quantities after Step/Accelerations).
  mjData* data() const { return data_.get(); }

 protected:
  sdk::Ability* FindAbility(std::string_view id) override;

 private:
  // copies the world state and commands into mjData
  void Load(const sdk::StepContext& ctx, sdk::ConstStateView state,
            std::span<const double> commands);

  sdk::CharacterModel model_;
  CharacterSettings settings_;
  MujocoModel mj_;
  std::unique_ptr<mjData, DataDeleter> data_;
  // probes and force queries come from any thread: their mjData is guarded
  sdk::ObjectRef self_;
  mutable std::mutex scratch_mutex_;
  std::unique_ptr<mjData, DataDeleter> scratch_;
  std::vector<bool> unactuated_;
  std::vector<int> root_velocities_;  // the unactuated ones, in order: the 'root_force' slot
  std::vector<double> q0_, v0_;
  double dt_ = 0.0;  // the world step the model's timestep was set for
};

}  // namespace choreo::mujoco
