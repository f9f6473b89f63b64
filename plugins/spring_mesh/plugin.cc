// ABI glue of choreo.spring_mesh: the snake and worm presets of the thesis's Appendix A and the
// muscle_wave controller (digest seeds/000-snake-spring-mesh.md §7.1).
#include "choreo/sdk/plugin.h"
#include "muscle_wave.h"
#include "spring_mesh.h"

namespace choreo::spring_mesh {

// the factories need one constructible type per preset
class Snake final : public SpringMesh {
 public:
  Snake(const sdk::Params& p, sdk::Host& h) : SpringMesh(p, h, Topology::kPyramid) {}
};
class Worm final : public SpringMesh {
 public:
  Worm(const sdk::Params& p, sdk::Host& h) : SpringMesh(p, h, Topology::kCube) {}
};

// parameters shared by both presets, with the preset's values as defaults
#define CHOREO_MESH_PARAMS(KS, KD, HEIGHT, AMPLITUDE)                                            \
  sdk::Int("segments", 15, {2, 256}, "Number of body segments N."),                               \
      sdk::Real("mass", "1", 1.0, {1e-6, 1e6}, "Mass m of every node (model units)."),           \
      sdk::Real("stiffness", "1", KS, {1e-9, 1e6},                                                \
                "Spring constant k_s of every spring (model force per length; must be > 0)."),   \
      sdk::Real("damping", "1", KD, {0.0, 1e6},                                                   \
                "Damping constant k_d of every spring, on the rate of length change."),          \
      sdk::Real("drag", "1", 0.02, {0.0, 1e3},                                                    \
                "Ventral viscous drag coefficient mu: force -mu*v on each ventral node.",        \
                CHOREO_PARAM_LIVE),                                                               \
      sdk::Bool("drag_all_nodes", false, "Apply the viscous drag to dorsal nodes as well."),      \
      sdk::Real("segment_length", "1", 1.0, {1e-3, 1e3}, "Segment length g (model length)."),    \
      sdk::Real("width", "1", 1.0, {1e-3, 1e3}, "Body width h (model length)."),                 \
      sdk::Real("height", "1", HEIGHT, {1e-3, 1e3},                                               \
                "Dorsal apex height z_d (snake) or cube height H (worm), model length."),        \
      sdk::Vec3("origin", "1", "(0, 0, 0)", sdk::kAnyReal, "Nose position of the rest pose."),   \
      sdk::Real("yaw", "rad", 0.0, {-10.0, 10.0}, "Initial heading about +z (0 = nose to +x)."), \
      sdk::Bool("floor", true, "Inelastic floor at z = 0 with interpolated contact time."),       \
      sdk::Bool("directional_friction", true,                                                     \
                "Remove the backward velocity of ventral floor-contact nodes (belly scales).",   \
                CHOREO_PARAM_LIVE),                                                               \
      sdk::Real("ratchet", "1", 1.0, {0.0, 1.0},                                                  \
                "Fraction rho of the backward velocity removed per step (1 = thesis).",          \
                CHOREO_PARAM_LIVE),                                                               \
      sdk::Bool("obstacles", true,                                                                \
                "Collide the ventral outline with vertical cylinders of the geometry service."), \
      sdk::Real("restitution", "1", 1.0, {0.0, 1.0},                                              \
                "Obstacle restitution c (1 = elastic, frictionless, as the thesis).",            \
                CHOREO_PARAM_LIVE),                                                               \
      sdk::Bool("node_contact_rule", true,                                                        \
                "A contact exactly on a node gives 2/3 of the impulse to it and to each of its "  \
                "two neighbours around the body (thesis 4.4)."),                                  \
      sdk::Real("amplitude", "1", AMPLITUDE, {-0.9, 0.9},                                         \
                "Preset muscle amplitude c (fraction of L_nat) used by muscle_wave by default."), \
      sdk::Real("wavelength", "1", 12.0, {1.0, 1000.0},                                           \
                "Preset muscle wavelength lambda in segments, used by muscle_wave by default."), \
      sdk::Bool("force_dt", false,                                                                \
                "Run even when the world dt exceeds twice the estimated stability limit.")

constexpr sdk::ParamSpec kSnakeParams[] = {CHOREO_MESH_PARAMS(4.0, 28.0, 0.5, 0.32)};
constexpr sdk::ParamSpec kWormParams[] = {CHOREO_MESH_PARAMS(0.5, 3.5, 1.0, 0.40)};
#undef CHOREO_MESH_PARAMS

constexpr sdk::ParamSpec kWaveParams[] = {
    sdk::ObjectParam("target", "simulator", "The snake or worm whose muscles this drives."),
    sdk::Enum("gait", "auto", "auto|undulation|rectilinear",
              "Gait; auto = undulation for the snake, rectilinear for the worm."),
    sdk::Enum("direction", "head_to_tail", "head_to_tail|tail_to_head",
              "Direction the wave travels along the body."),
    sdk::Real("amplitude", "1", 0.0, {-0.9, 0.9},
              "Wave amplitude c as a fraction of L_nat; 0 takes the target's preset, negative "
              "mirrors the wave."),
    sdk::Real("wavelength", "1", 0.0, {0.0, 1000.0},
              "Wavelength lambda in segments; 0 takes the target's preset."),
    sdk::Real("period", "1", 20.0, {1e-3, 1e6}, "Wave period T (model time per cycle).",
              CHOREO_PARAM_LIVE),
    sdk::Bool("steer", false, "Steer the undulation toward target_point (thesis eq. 33-38).",
              CHOREO_PARAM_LIVE),
    sdk::Vec3("target_point", "1", "(0, 0, 0)", sdk::kAnyReal, "Goal point for steering.",
              CHOREO_PARAM_LIVE),
    sdk::Real("epsilon", "1", 0.2, {0.0, 1.0},
              "Steering dead band on cos(alpha) = n.t (no turn while |n.t| <= epsilon).",
              CHOREO_PARAM_LIVE),
    sdk::Int("window", 0, {0, 256},
             "Segments averaged for the forward vector s_fw; 0 = the wavelength."),
};

}  // namespace choreo::spring_mesh

using namespace choreo;
CHOREO_PLUGIN("choreo.spring_mesh", "1.0.0",
              sdk::MakeFactory<spring_mesh::Snake>(
                  "snake", spring_mesh::kSnakeParams,
                  "Pyramid spring-mesh snake (Stephas 1997) on a directional-friction floor",
                  nullptr, "world dt=0.009 gravity=(0,0,-0.3)"),
              sdk::MakeFactory<spring_mesh::Worm>(
                  "worm", spring_mesh::kWormParams,
                  "Cube spring-mesh worm (Miller 1988, Stephas 1997)", nullptr,
                  "world dt=0.03 gravity=(0,0,-0.05)"),
              sdk::MakeFactory<spring_mesh::MuscleWave>(
                  "muscle_wave", spring_mesh::kWaveParams,
                  "Travelling muscle wave (rectilinear, undulation) with goal steering",
                  "target=@snake",
                  "world dt=0.009 gravity=(0,0,-0.3); snake=choreo.spring_mesh.snake"));
