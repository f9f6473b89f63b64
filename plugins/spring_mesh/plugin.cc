// ABI glue of choreo.spring_mesh: the snake and worm presets of the thesis's Appendix A and the
// muscle_wave controller (digest seeds/000-snake-spring-mesh.md §7.1). The parameters are
// SpringMeshSettings (spring_mesh.h) and MuscleWaveSettings (muscle_wave.h).
#include "choreo/sdk/plugin.h"
#include "muscle_wave.h"
#include "spring_mesh.h"

namespace choreo::spring_mesh {

// one factory type per preset: the same settings struct with the preset's values as defaults
class Snake final : public SpringMesh {
 public:
  static SpringMeshSettings Defaults() { return SnakePreset(); }
  Snake(const SpringMeshSettings& s, sdk::Host& h) : SpringMesh(s, h) {}
};
class Worm final : public SpringMesh {
 public:
  static SpringMeshSettings Defaults() { return WormPreset(); }
  Worm(const SpringMeshSettings& s, sdk::Host& h) : SpringMesh(s, h) {}
};

}  // namespace choreo::spring_mesh

using namespace choreo;
CHOREO_PLUGIN(
    "choreo.spring_mesh", "1.0.0",
    sdk::MakeFactory<spring_mesh::Snake>(
        "snake", "Pyramid spring-mesh snake (Stephas 1997) on a directional-friction floor",
        nullptr, "world dt=0.009 gravity=(0,0,-0.3)"),
    sdk::MakeFactory<spring_mesh::Worm>("worm", "Cube spring-mesh worm (Miller 1988, Stephas 1997)",
                                        nullptr, "world dt=0.03 gravity=(0,0,-0.05)"),
    sdk::MakeFactory<spring_mesh::MuscleWave>(
        "muscle_wave", "Travelling muscle wave (rectilinear, undulation) with goal steering",
        "target=@snake", "world dt=0.009 gravity=(0,0,-0.3); snake=choreo.spring_mesh.snake"));
