// Conformance tests 1–12 of digest seeds/000-snake-spring-mesh.md §9 for the spring-mesh snake
// and worm, plus determinism, rigid-motion invariance and the Jacobian against finite
// differences. Each test keeps the digest's criterion; measured values are printed.
#include "spring_mesh.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "../../../core/src/geometry_service.h"
#include "collision.h"
#include "muscle_wave.h"

namespace choreo::spring_mesh {
namespace {

constexpr double kBL = 15.0;
constexpr double kPeriod = 20.0;

glm::dvec3 At(const std::vector<double>& x, int i) {
  return {x[3 * i], x[3 * i + 1], x[3 * i + 2]};
}

// a world of one mesh (and optionally its muscle wave), stepped like
// choreo.integrators.semi_implicit_euler (or explicit Euler) followed by Project
struct MeshRun {
  SpringMesh mesh;
  std::optional<MuscleWave> wave;
  std::vector<double> q, v, aux, commands, a, q0, v0;
  sdk::StepContext ctx;
  bool explicit_euler = false;

  MeshRun(const SpringMeshSettings& s, double dt, glm::dvec3 gravity,
      std::optional<MuscleWaveSettings> w = std::nullopt)
      : mesh(s, nullptr, dt) {
    const auto layout = mesh.Layout();
    q.assign(layout.nq, 0.0);
    v.assign(layout.nv, 0.0);
    aux.assign(layout.naux, 0.0);
    commands.assign(mesh.springs().size(), 0.0);
    a.assign(layout.nv, 0.0);
    mesh.InitState({q, v, aux});
    ctx.dt = dt;
    ctx.gravity = gravity;
    if (w) wave.emplace(*w);
  }
  sdk::ConstStateView Const() const { return sdk::ConstStateView(q, v, aux); }
  void Step() {
    if (wave) wave->RestLengths(mesh, ctx.time, q, commands);
    q0 = q;
    v0 = v;
    mesh.Accelerations(ctx, Const(), commands, a);
    for (size_t i = 0; i < v.size(); ++i) v[i] += a[i] * ctx.dt;
    if (explicit_euler) {
      mesh.Integrate(q, v0, ctx.dt);
    } else {
      mesh.FilterVelocity(ctx, q, v);
      mesh.Integrate(q, v, ctx.dt);
    }
    mesh.Project(ctx, sdk::ConstStateView(q0, v0, aux), {q, v, aux});
    ctx.time += ctx.dt;
    ++ctx.step;
  }
  glm::dvec3 Com() const { return mesh.CenterOfMass(Const()); }
  double Energy() const { return mesh.Energy(Const(), commands, ctx.gravity); }
  bool Finite() const {
    for (double x : q) {
      if (!std::isfinite(x)) return false;
    }
    return true;
  }
};

int StepsPerCycle(double dt) { return static_cast<int>(std::lround(kPeriod / dt)); }

SpringMeshSettings FreeSpace(SpringMeshSettings s) {
  s.floor = false;
  s.drag = 0.0;
  s.directional_friction = false;
  s.obstacles = false;
  return s;
}

MuscleWaveSettings Wave() {
  MuscleWaveSettings w;
  w.period = kPeriod;
  return w;
}

// ---- test 1: spring law ----

TEST(SpringLaw, MatchesTheFormulaSumsToZeroAndHasTheRightSign) {
  const glm::dvec3 p1(0.1, -0.2, 0.3), p2(1.4, 0.5, -0.2), v1(0.3, 0.1, -0.2), v2(-0.4, 0.2, 0.6);
  const double ks = 4.0, kd = 28.0, rest = 1.1;
  const glm::dvec3 d = p2 - p1;
  const double l = std::sqrt(glm::dot(d, d));
  const glm::dvec3 e = d / l;
  const double f = ks * (rest - l) - kd * glm::dot(v2 - v1, e);
  const glm::dvec3 f2 = SpringForce(p1, p2, v1, v2, rest, ks, kd);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(f2[c], f * e[c], 1e-12 * std::fabs(f));
  // the mesh applies +F to b and −F to a: check through Accelerations on a 2-segment snake
  SpringMeshSettings s = FreeSpace(SnakePreset());
  s.segments = 2;
  MeshRun run(s, 0.009, {0, 0, 0});
  for (double& x : run.v) x = 0.01 * (&x - run.v.data()) - 0.3;
  run.q[0] += 0.05;
  run.mesh.Accelerations(run.ctx, run.Const(), run.commands, run.a);
  glm::dvec3 sum(0.0);
  for (int i = 0; i < run.mesh.node_count(); ++i) sum += At(run.a, i);
  EXPECT_NEAR(glm::length(sum), 0.0, 1e-12);
  // stretched attracts, compressed repels
  const glm::dvec3 stretched = SpringForce({0, 0, 0}, {2, 0, 0}, {}, {}, 1.0, ks, 0.0);
  const glm::dvec3 compressed = SpringForce({0, 0, 0}, {0.5, 0, 0}, {}, {}, 1.0, ks, 0.0);
  EXPECT_LT(stretched.x, 0.0);   // b pulled back toward a
  EXPECT_GT(compressed.x, 0.0);  // b pushed away from a
}

// ---- test 2: momentum ----

TEST(Momentum, LinearAndAngularMomentumStayZeroInFreeSpace) {
  MeshRun run(FreeSpace(SnakePreset()), 0.009, {0, 0, 0}, Wave());
  const glm::dvec3 com0 = run.Com();
  const double mass = run.mesh.node_count() * run.mesh.settings().mass;
  double v_max = 0.0, p_max = 0.0, l_max = 0.0, com_max = 0.0;
  for (int k = 0; k < 5 * StepsPerCycle(0.009); ++k) {
    run.Step();
    const glm::dvec3 com = run.Com();
    glm::dvec3 p(0.0), l(0.0);
    for (int i = 0; i < run.mesh.node_count(); ++i) {
      const glm::dvec3 vi = At(run.v, i);
      v_max = std::max(v_max, glm::length(vi));
      p += vi;
      l += glm::cross(At(run.q, i) - com, vi);
    }
    p_max = std::max(p_max, glm::length(p));
    l_max = std::max(l_max, glm::length(l));
    com_max = std::max(com_max, glm::length(com - com0) / kBL);
  }
  std::printf("test 2: |P| max %.3g (bound %.3g), |L| max %.3g (bound %.3g), COM %.3g BL\n",
              p_max, 1e-9 * mass * v_max, l_max, 1e-9 * mass * kBL * v_max, com_max);
  EXPECT_LE(p_max, 1e-9 * mass * v_max);
  EXPECT_LE(l_max, 1e-9 * mass * kBL * v_max);
  EXPECT_LT(com_max, 1e-9);
}

// ---- test 3: undamped energy ----

double UndampedEnergyRatio(bool explicit_euler, double* out_max_dev) {
  SpringMeshSettings s = FreeSpace(SnakePreset());
  s.damping = 0.0;
  MeshRun run(s, 0.009, {0, 0, 0});
  run.explicit_euler = explicit_euler;
  sdk::RandomStream rng(7);
  for (int i = 0; i < run.mesh.node_count(); ++i) {
    glm::dvec3 dir(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-1, 1));
    dir *= 0.5 * rng.Uniform() / std::max(glm::length(dir), 1e-9);
    for (int c = 0; c < 3; ++c) run.v[3 * i + c] = dir[c];
  }
  const double e0 = run.Energy();
  double dev = 0.0;
  for (int k = 0; k < 10000; ++k) {
    run.Step();
    dev = std::max(dev, std::fabs(run.Energy() / e0 - 1.0));
    if (!run.Finite()) break;
  }
  *out_max_dev = dev;
  return run.Energy() / e0;
}

TEST(UndampedEnergy, SemiImplicitStaysBoundedExplicitGrows) {
  double dev_semi = 0.0, dev_explicit = 0.0;
  UndampedEnergyRatio(false, &dev_semi);
  const double ratio_explicit = UndampedEnergyRatio(true, &dev_explicit);
  std::printf("test 3: semi-implicit max |E/E0 - 1| = %.4f (bound 0.05); explicit E/E0 = %.3g\n",
              dev_semi, ratio_explicit);
  EXPECT_LE(dev_semi, 0.05);
  EXPECT_TRUE(!(ratio_explicit <= 1.0));  // grows (or overflows to inf / nan)
}

// ---- test 4: passive relaxation ----

struct Relaxation {
  double worst_increase = 0.0, e0 = 0.0, strain_at_30 = 0.0;
  bool finite = true;
  // Only when asked to run on to its static rest: the strain it rests at (the static sag under
  // gravity); max |l(30) − l(rest)| / L_nat over the springs, i.e. how far the shape at t = 30
  // still is from the shape it settles in; and how much that rest shape still changes over its
  // last 10 s (the nodes on the floor keep a velocity of about g·dt that the floor removes each
  // step, so speeds do not show rest; the spring lengths do).
  double strain_at_rest = 0.0, distance_from_rest_at_30 = 0.0, drift_at_rest = 0.0;
};

std::vector<double> SpringLengths(const SpringMesh& mesh, std::span<const double> q) {
  std::vector<double> out;
  for (const Spring& sp : mesh.springs()) {
    const glm::dvec3 a(q[3 * sp.a], q[3 * sp.a + 1], q[3 * sp.a + 2]);
    const glm::dvec3 b(q[3 * sp.b], q[3 * sp.b + 1], q[3 * sp.b + 2]);
    out.push_back(glm::length(b - a));
  }
  return out;
}

Relaxation Relax(const SpringMeshSettings& s, double dt, double gravity,
                 double rest_time = 0.0) {
  MeshRun run(s, dt, {0, 0, -gravity});
  sdk::RandomStream rng(11);
  for (double& x : run.q) x += rng.Uniform(-0.05, 0.05) * s.segment_length;
  for (int i = 0; i < run.mesh.node_count(); ++i) {
    run.q[3 * i + 2] = std::max(run.q[3 * i + 2], 0.0);
  }
  Relaxation r;
  r.e0 = run.Energy();
  double e = r.e0;
  const int steps = static_cast<int>(std::lround(30.0 / dt));
  for (int k = 0; k < steps; ++k) {
    run.Step();
    const double next = run.Energy();
    r.worst_increase = std::max(r.worst_increase, next - e);
    e = next;
  }
  r.finite = run.Finite();
  r.strain_at_30 = run.mesh.MaxStrain(run.q, {});
  if (rest_time <= 30.0) return r;
  const std::vector<double> at_30 = SpringLengths(run.mesh, run.q);
  const int more = static_cast<int>(std::lround((rest_time - 40.0) / dt));
  for (int k = 0; k < more; ++k) run.Step();
  const std::vector<double> before_rest = SpringLengths(run.mesh, run.q);
  for (int k = 0; k < static_cast<int>(std::lround(10.0 / dt)); ++k) run.Step();
  r.finite = r.finite && run.Finite();
  r.strain_at_rest = run.mesh.MaxStrain(run.q, {});
  const std::vector<double> at_rest = SpringLengths(run.mesh, run.q);
  for (size_t i = 0; i < at_rest.size(); ++i) {
    const double natural = run.mesh.springs()[i].natural;
    r.distance_from_rest_at_30 =
        std::max(r.distance_from_rest_at_30, std::fabs(at_30[i] - at_rest[i]) / natural);
    r.drift_at_rest = std::max(r.drift_at_rest, std::fabs(before_rest[i] - at_rest[i]) / natural);
  }
  return r;
}

TEST(PassiveRelaxation, SnakeAndWormSettleWithoutGainingEnergy) {
  const Relaxation snake = Relax(SnakePreset(), 0.009, 0.3);
  const Relaxation worm = Relax(WormPreset(), 0.03, 0.05);
  std::printf("test 4: snake worst step dE %.3g (bound %.3g), strain at t=30 %.4f; "
              "worm dE %.3g (bound %.3g), strain %.4f (bound 0.01)\n",
              snake.worst_increase, 1e-6 * snake.e0, snake.strain_at_30, worm.worst_increase,
              1e-6 * worm.e0, worm.strain_at_30);
  EXPECT_TRUE(snake.finite && worm.finite);
  EXPECT_LE(snake.worst_increase, 1e-6 * snake.e0);
  EXPECT_LE(worm.worst_increase, 1e-6 * worm.e0);
}

// With the presets' gravity the digest's 1 % (check 4.3, stated without gravity and asserted
// that way below) cannot hold: the cage's static sag alone strains it by about 4 % (snake) and
// 6 % (worm). What relaxation owes is to reach that static shape, so the perturbed run goes on
// to t = 150, where it rests (no spring length changes by 1e-4 L_nat over the last 10 s), and
// the criterion is the digest's
// 1 % measured from the shape it rests in rather than from the natural lengths.
TEST(PassiveRelaxation, WithGravityTheShapeAtT30IsWithinOnePercentOfItsStaticSag) {
  const Relaxation snake = Relax(SnakePreset(), 0.009, 0.3, 150.0);
  const Relaxation worm = Relax(WormPreset(), 0.03, 0.05, 150.0);
  std::printf("test 4 (gravity): static strain snake %.4f, worm %.4f; at t=30 strain %.4f / %.4f, "
              "max |l(30) - l(rest)|/L_nat %.2e / %.2e; drift at rest %.1e / %.1e\n",
              snake.strain_at_rest, worm.strain_at_rest, snake.strain_at_30, worm.strain_at_30,
              snake.distance_from_rest_at_30, worm.distance_from_rest_at_30, snake.drift_at_rest,
              worm.drift_at_rest);
  EXPECT_TRUE(snake.finite && worm.finite);
  EXPECT_LT(snake.drift_at_rest, 1e-4);
  EXPECT_LT(worm.drift_at_rest, 1e-4);
  EXPECT_LE(snake.distance_from_rest_at_30, 0.01);
  EXPECT_LE(worm.distance_from_rest_at_30, 0.01);
  // the sag is real: the static strain exceeds the gravity-free bound it replaces
  EXPECT_GT(snake.strain_at_rest, 0.01);
  EXPECT_GT(worm.strain_at_rest, 0.01);
}

// ---- test 5: thesis-parameter stability ----

struct GaitRun {
  bool finite = true;
  double max_strain = 0.0, min_z = 0.0;
};

GaitRun RunGait(const SpringMeshSettings& s, double dt, double gravity, int cycles) {
  MeshRun run(s, dt, {0, 0, -gravity}, Wave());
  GaitRun r;
  const int steps = cycles * StepsPerCycle(dt);
  for (int k = 0; k < steps && r.finite; ++k) {
    run.Step();
    r.finite = run.Finite();
    r.max_strain = std::max(r.max_strain, run.mesh.MaxStrain(run.q, run.commands));
    for (int i = 0; i < run.mesh.node_count(); ++i) r.min_z = std::min(r.min_z, run.q[3 * i + 2]);
  }
  return r;
}

TEST(ThesisStability, SnakeAndWormGaitsStayFiniteAndBounded) {
  const GaitRun snake = RunGait(SnakePreset(), 0.009, 0.3, 10);
  const GaitRun worm = RunGait(WormPreset(), 0.03, 0.05, 10);
  std::printf("test 5: snake strain %.3f, worm strain %.3f (bound 0.60); min z %.3g / %.3g\n",
              snake.max_strain, worm.max_strain, snake.min_z, worm.min_z);
  EXPECT_TRUE(snake.finite);
  EXPECT_TRUE(worm.finite);
  EXPECT_LT(snake.max_strain, 0.60);
  EXPECT_LT(worm.max_strain, 0.60);
  EXPECT_GE(snake.min_z, 0.0);
  EXPECT_GE(worm.min_z, 0.0);
}

TEST(ThesisStability, SnakeAtDt0012GoesUnstable) {
  SpringMeshSettings s = SnakePreset();
  const GaitRun r = RunGait(s, 0.012, 0.3, 2);
  std::printf("test 5 (optional): snake at dt 0.012: finite %d, strain %.3g; estimate %.5f\n",
              r.finite, r.max_strain, SpringMesh(s).StableDtEstimate());
  EXPECT_TRUE(!r.finite || r.max_strain > 1.0);
}

// ---- gravity that flattens the cage (digest §2.4) ----

TEST(Gravity, TheWorldDefaultFlattensBothPresetsAndTheirTunedWorldsDoNot) {
  const SpringMesh snake(SnakePreset()), worm(WormPreset());
  EXPECT_EQ(snake.CollapseWarning({0, 0, -0.3}), "");
  EXPECT_EQ(worm.CollapseWarning({0, 0, -0.05}), "");
  const std::string s = snake.CollapseWarning({0, 0, -9.81});
  EXPECT_NE(s.find("gravity (0, 0, -9.81) m/s² would flatten the snake (static sag "
                   "m*g/(2*k_s) = 1.226 of height 0.5"),
            std::string::npos)
      << s;
  EXPECT_NE(s.find("World(dt=0.009, gravity=(0, 0, -0.3))"), std::string::npos) << s;
  EXPECT_NE(s.find("raise 'stiffness' (now 4) to at least 65.4"), std::string::npos) << s;
  const std::string w = worm.CollapseWarning({0, 0, -9.81});
  EXPECT_NE(w.find("would flatten the worm (static sag m*g/(2*k_s) = 9.81 of height 1"),
            std::string::npos)
      << w;
  EXPECT_NE(w.find("World(dt=0.03, gravity=(0, 0, -0.05))"), std::string::npos) << w;
}

TEST(Gravity, TheBoundIsFifteenPercentOfTheHeightAndNeedsAFloor) {
  // snake: sag = g/8 reaches 0.15 * 0.5 at g = 0.6
  const SpringMesh snake(SnakePreset());
  EXPECT_EQ(snake.CollapseWarning({0, 0, -0.59}), "");
  EXPECT_NE(snake.CollapseWarning({0, 0, -0.61}), "");
  EXPECT_EQ(snake.CollapseWarning({0, 0, 0}), "");
  EXPECT_EQ(snake.CollapseWarning({0, 0, 9.81}), "") << "gravity pulling up leaves the floor";
  SpringMeshSettings stiff = SnakePreset();
  stiff.stiffness = 65.5;
  EXPECT_EQ(SpringMesh(stiff).CollapseWarning({0, 0, -9.81}), "") << "the suggested stiffness";
  SpringMeshSettings floating = SnakePreset();
  floating.floor = false;
  EXPECT_EQ(SpringMesh(floating).CollapseWarning({0, 0, -9.81}), "");
}

TEST(ThesisStability, EstimateMatchesTheDigestCalibration) {
  const double snake = SpringMesh(SnakePreset()).StableDtEstimate();
  const double worm = SpringMesh(WormPreset()).StableDtEstimate();
  std::printf("stable dt estimate: snake %.5f (digest ~0.0093), worm %.4f (digest ~0.06)\n",
              snake, worm);
  EXPECT_NEAR(snake, 0.0093, 0.0005);
  EXPECT_GT(worm, 0.03);
  // above twice the estimate the constructor refuses, naming both numbers
  try {
    SpringMesh refused(SnakePreset(), nullptr, 0.02);
    ADD_FAILURE() << "dt 0.02 was accepted";
  } catch (const sdk::Error& e) {
    EXPECT_NE(std::string(e.what()).find("0.02"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("force_dt"), std::string::npos) << e.what();
  }
  SpringMeshSettings forced = SnakePreset();
  forced.force_dt = true;
  EXPECT_NO_THROW(SpringMesh(forced, nullptr, 0.02));
}

// ---- test 6: floor ----

TEST(Floor, NoPenetrationInelasticAndComesToRest) {
  SpringMeshSettings s = SnakePreset();
  s.origin = {0, 0, 0.2};
  MeshRun run(s, 0.009, {0, 0, -0.3});
  bool touched = false;
  double max_after_touch = 0.0, worst_vz = 0.0, min_z = 0.0;
  for (int k = 0; k < static_cast<int>(60.0 / 0.009); ++k) {
    run.Step();
    for (int i = 0; i < run.mesh.node_count(); ++i) {
      const double z = run.q[3 * i + 2];
      min_z = std::min(min_z, z);
      // a node that would have ended below the floor leaves it with v_z >= 0
      if (run.q0[3 * i + 2] + run.ctx.dt * (run.v0[3 * i + 2] + run.a[3 * i + 2] * run.ctx.dt) <
          0.0) {
        worst_vz = std::min(worst_vz, run.v[3 * i + 2]);
      }
      if (run.mesh.ventral(i)) {
        if (z == 0.0) touched = true;
        if (touched) max_after_touch = std::max(max_after_touch, z);
      }
    }
  }
  double rest_z = 0.0;
  for (int i = 0; i < run.mesh.node_count(); ++i) {
    if (run.mesh.ventral(i)) rest_z = std::max(rest_z, run.q[3 * i + 2]);
  }
  std::printf("test 6: min z %.3g, worst v_z after floor contact %.3g, ventral z at rest %.3g, "
              "max ventral z after touch-down %.3g\n",
              min_z, worst_vz, rest_z, max_after_touch);
  EXPECT_GE(min_z, 0.0);
  EXPECT_GE(worst_vz, 0.0);
  EXPECT_LE(rest_z, 1e-3);
  EXPECT_LE(max_after_touch, 0.2);
}

// ---- test 7: directional friction ----

TEST(DirectionalFriction, UnitCheck) {
  const glm::dvec3 s(1, 0, 0);
  const glm::dvec3 back = Ratchet({-1, 0.5, 0}, s, 1.0);
  const glm::dvec3 fwd = Ratchet({1, 0.5, 0}, s, 1.0);
  EXPECT_EQ(back, glm::dvec3(0, 0.5, 0));
  EXPECT_EQ(fwd, glm::dvec3(1, 0.5, 0));
}

TEST(DirectionalFriction, NoContactNodeMovesBackward) {
  MeshRun run(SnakePreset(), 0.009, {0, 0, -0.3}, Wave());
  std::vector<glm::dvec3> spines;
  double worst_v = 0.0, worst_dx = 0.0;
  const double contact_z = 1e-3;
  for (int k = 0; k < 3 * StepsPerCycle(0.009); ++k) {
    run.wave->RestLengths(run.mesh, run.ctx.time, run.q, run.commands);
    const std::vector<double> q0 = run.q, v0 = run.v;
    run.mesh.Accelerations(run.ctx, run.Const(), run.commands, run.a);
    for (size_t i = 0; i < run.v.size(); ++i) run.v[i] += run.a[i] * run.ctx.dt;
    run.mesh.FilterVelocity(run.ctx, run.q, run.v);
    run.mesh.NodeSpines(q0, spines);
    for (int i = 0; i < run.mesh.node_count(); ++i) {
      if (run.mesh.ventral(i) && q0[3 * i + 2] <= contact_z) {
        worst_v = std::min(worst_v, glm::dot(At(run.v, i), spines[i]));
      }
    }
    run.mesh.Integrate(run.q, run.v, run.ctx.dt);
    run.mesh.Project(run.ctx, sdk::ConstStateView(q0, v0, run.aux), {run.q, run.v, run.aux});
    for (int i = 0; i < run.mesh.node_count(); ++i) {
      if (run.mesh.ventral(i) && q0[3 * i + 2] <= contact_z) {
        worst_dx = std::min(worst_dx, glm::dot(At(run.q, i) - At(q0, i), spines[i]));
      }
    }
    run.ctx.time += run.ctx.dt;
  }
  std::printf("test 7: worst v.s %.3g, worst dx.s %.3g (bound -1e-12)\n", worst_v, worst_dx);
  EXPECT_GE(worst_v, -1e-12);
  EXPECT_GE(worst_dx, -1e-12);
}

// ---- tests 8 and 9: locomotion needs anisotropy ----

// COM progress along +x per cycle for cycles 2..n, and the worst single cycle after the first
struct Progress {
  double mean = 0.0, worst_cycle = 0.0, total_bl = 0.0;
};

Progress Locomote(SpringMeshSettings s, double dt, double gravity, int cycles) {
  MeshRun run(s, dt, {0, 0, -gravity}, Wave());
  const int per = StepsPerCycle(dt);
  const glm::dvec3 start = run.Com();
  std::vector<double> x = {start.x};
  for (int c = 0; c < cycles; ++c) {
    for (int k = 0; k < per; ++k) run.Step();
    x.push_back(run.Com().x);
  }
  Progress p;
  p.mean = (x[cycles] - x[1]) / kBL / (cycles - 1);
  p.worst_cycle = 1e300;
  for (int c = 2; c <= cycles; ++c) p.worst_cycle = std::min(p.worst_cycle, (x[c] - x[c - 1]) / kBL);
  const glm::dvec3 end = run.Com();
  p.total_bl = std::hypot(end.x - start.x, end.y - start.y) / kBL;
  return p;
}

TEST(NoAnisotropy, DragOnAllNodesGivesNoNetMotion) {
  SpringMeshSettings s = SnakePreset();
  s.directional_friction = false;
  s.drag_all_nodes = true;
  const Progress p = Locomote(s, 0.009, 0.3, 10);
  std::printf("test 8a: horizontal COM displacement %.3g BL (bound 1e-9)\n", p.total_bl);
  EXPECT_LE(p.total_bl, 1e-9);
}

TEST(NoAnisotropy, VentralDragOnlyGivesAlmostNoMotion) {
  SpringMeshSettings s = SnakePreset();
  s.directional_friction = false;
  const Progress p = Locomote(s, 0.009, 0.3, 10);
  std::printf("test 8b: %.3g BL/cycle (bound 0.005)\n", std::fabs(p.mean));
  EXPECT_LE(std::fabs(p.mean), 0.005);
}

TEST(Locomotion, SnakeUndulatesAndWormCrawlsForward) {
  const Progress snake = Locomote(SnakePreset(), 0.009, 0.3, 10);
  const Progress worm = Locomote(WormPreset(), 0.03, 0.05, 10);
  SpringMeshSettings off = SnakePreset();
  off.directional_friction = false;
  const Progress snake_off = Locomote(off, 0.009, 0.3, 10);
  SpringMeshSettings worm_off_s = WormPreset();
  worm_off_s.directional_friction = false;
  const Progress worm_off = Locomote(worm_off_s, 0.03, 0.05, 10);
  std::printf("test 9: snake %.4f BL/cycle (>= 0.05), worst cycle %.4f; worm %.4f BL/cycle "
              "(>= 0.05), worst cycle %.4f; ratchet off: snake %.3g, worm %.3g\n",
              snake.mean, snake.worst_cycle, worm.mean, worm.worst_cycle, snake_off.mean,
              worm_off.mean);
  EXPECT_GE(snake.mean, 0.05);
  EXPECT_GE(worm.mean, 0.05);
  EXPECT_GT(snake.worst_cycle, 0.0);
  EXPECT_GT(worm.worst_cycle, 0.0);
  EXPECT_TRUE(std::fabs(snake_off.mean) <= 1e-3 || snake.mean >= 50 * std::fabs(snake_off.mean));
  EXPECT_TRUE(std::fabs(worm_off.mean) <= 1e-3 || worm.mean >= 50 * std::fabs(worm_off.mean));
}

// ---- test 10: steering ----

struct SteerRun {
  double min_distance = 1e300, heading_at_min = 0.0;
  std::vector<double> q;
};

SteerRun Steer(bool steer, glm::dvec3 target, double amplitude, int cycles = 15,
               double yaw = 0.0, glm::dvec3 origin = glm::dvec3(0.0)) {
  SpringMeshSettings s = SnakePreset();
  s.yaw = yaw;
  s.origin = origin;
  MuscleWaveSettings w = Wave();
  w.steer = steer;
  w.target_point = target;
  w.amplitude = amplitude;
  MeshRun run(s, 0.009, {0, 0, -0.3}, w);
  SteerRun r;
  std::vector<glm::dvec3> spines;
  for (int k = 0; k < cycles * StepsPerCycle(0.009); ++k) {
    run.Step();
    const glm::dvec3 h = run.mesh.Head(run.q);
    const double d = std::hypot(h.x - target.x, h.y - target.y);
    if (d < r.min_distance) {
      r.min_distance = d;
      run.mesh.SegmentSpines(run.q, spines);
      glm::dvec3 sum(0.0);
      for (int i = 0; i < 12; ++i) sum += spines[i];
      r.heading_at_min = std::atan2(sum.y, sum.x);
    }
  }
  r.q = run.q;
  return r;
}

TEST(Steering, ReachesATargetOnTheLeft) {
  const SteerRun on = Steer(true, {5, 20, 0}, 0.0);
  const SteerRun off = Steer(false, {5, 20, 0}, 0.0);
  std::printf("test 10a: min head-target distance %.3f BW (<= 2), unsteered %.3f (>= 10), "
              "heading at closest approach %.3f rad (> 0: turned left)\n",
              on.min_distance, off.min_distance, on.heading_at_min);
  EXPECT_LE(on.min_distance, 2.0);
  EXPECT_GE(off.min_distance, 10.0);
  EXPECT_GT(on.heading_at_min, 0.0);
}

TEST(Steering, MirroredTargetMirrorsTheTrajectory) {
  const SteerRun a = Steer(true, {5, 20, 0}, 0.32, 5);
  const SteerRun b = Steer(true, {5, -20, 0}, -0.32, 5);
  // mirror y → −y swaps each L_i with R_i
  SpringMesh mesh(SnakePreset());
  const int n = mesh.settings().segments;
  auto mirror = [n](int i) {
    if (i >= n + 1 && i < 2 * n + 1) return i + n;
    if (i >= 2 * n + 1 && i < 3 * n + 1) return i - n;
    return i;
  };
  double worst = 0.0;
  for (int i = 0; i < mesh.node_count(); ++i) {
    const glm::dvec3 pa = At(a.q, i), pb = At(b.q, mirror(i));
    worst = std::max(worst, glm::length(pa - glm::dvec3(pb.x, -pb.y, pb.z)));
  }
  std::printf("test 10b: worst mirror mismatch after 5 cycles %.3g (bound 1e-9)\n", worst);
  EXPECT_LE(worst, 1e-9);
}

TEST(Steering, ControllerUnitChecks) {
  const glm::dvec3 fw(1, 0, 0);
  // rear dead zone: target behind, |n·t| <= ε
  const glm::dvec3 behind = glm::normalize(glm::dvec3(-1, 0.1, 0));
  EXPECT_EQ(DecideSteer(fw, behind, 0.2).side, 0);
  // abeam: a = 0, left for +y
  const SteerDecision abeam = DecideSteer(fw, {0, 1, 0}, 0.2);
  EXPECT_EQ(abeam.side, -1);
  EXPECT_EQ(abeam.a, 0.0);
  // a = s_fw·t when positive
  const glm::dvec3 t = glm::normalize(glm::dvec3(1, -1, 0));
  const SteerDecision right = DecideSteer(fw, t, 0.2);
  EXPECT_EQ(right.side, 1);
  EXPECT_DOUBLE_EQ(right.a, glm::dot(fw, t));
  // d_TARGET > 0 with a = 0: both sides at L_nat exactly; otherwise unmodified
  double l, r;
  SteeredLengths(1.0, 0.3, {1, 0.0}, l, r);  // turning right, right muscle lengthening
  EXPECT_EQ(l, 1.0);
  EXPECT_EQ(r, 1.0);
  SteeredLengths(1.0, -0.3, {1, 0.0}, l, r);
  EXPECT_EQ(l, 1.3);
  EXPECT_EQ(r, 0.7);
  SteeredLengths(1.0, 0.3, {0, 0.0}, l, r);
  EXPECT_EQ(l, 0.7);
  EXPECT_EQ(r, 1.3);
}

// ---- tests 11 and 12: collision geometry ----

TEST(CollisionGeometry, LineCircleRootsSegmentTestAndEnclosure) {
  // line y = 0.5 through a unit circle at the origin: x = ±√0.75, with p1 = (−2, .5), w = (4, 0)
  const Circle c{{0, 0, 0}, 1.0};
  auto roots = LineCircleRoots({-2, 0.5, 0}, {2, 0.5, 0}, c);
  ASSERT_TRUE(roots);
  EXPECT_NEAR((*roots)[0], (2 - std::sqrt(0.75)) / 4, 1e-12);
  EXPECT_NEAR((*roots)[1], (2 + std::sqrt(0.75)) / 4, 1e-12);
  EXPECT_TRUE(EdgeHitsCircle({-2, 0.5, 0}, {0, 0.5, 0}, c));
  EXPECT_FALSE(EdgeHitsCircle({-3, 0.5, 0}, {-1, 0.5, 0}, c));  // roots outside [0, 1]
  EXPECT_TRUE(EdgeHitsCircle({-0.1, 0, 0}, {0.1, 0, 0}, c));    // wholly inside
  EXPECT_FALSE(LineCircleRoots({-2, 1.5, 0}, {2, 1.5, 0}, c));
  EXPECT_TRUE(PointInQuad({0.05, 0.02, 0}, {0.5, 0, 0}, {0, 0.5, 0}, {-0.5, 0, 0}, {0, -0.5, 0}));
  EXPECT_FALSE(PointInQuad({0.45, 0.3, 0}, {0.5, 0, 0}, {0, 0.5, 0}, {-0.5, 0, 0}, {0, -0.5, 0}));
}

TEST(CollisionGeometry, BisectedContactTimeAndReflection) {
  // an edge at x = −2 moving +x by 2 per step toward a unit circle: contact at x = −1, τ = 0.5
  const Circle c{{0, 0, 0}, 1.0};
  const ContactTime t =
      BisectContact({-2, -0.5, 0}, {0, -0.5, 0}, {-2, 0.5, 0}, {0, 0.5, 0}, c);
  const double analytic = (2 - 1) / 2.0;  // the edge x = −2 + 2τ touches x = −1 at τ = 0.5
  EXPECT_NEAR(t.tau, analytic, 1e-6);
  EXPECT_NEAR(t.u, 0.5, 1e-6);
  const glm::dvec3 n(-1, 0, 0), v(2, 0.7, 0);
  const glm::dvec3 r = Reflect(v, n, 1.0);
  EXPECT_NEAR(r.x, -2.0, 1e-12);
  EXPECT_NEAR(r.y, 0.7, 1e-12);
  EXPECT_NEAR(glm::length(r), glm::length(v), 1e-12);
  EXPECT_EQ(Reflect(-v, n, 1.0), -v);  // separating: unchanged
}

TEST(CollisionResolution, NoOutlineEdgeStaysInsideAPegAndEndNodesShareDv) {
  SpringMeshSettings s = SnakePreset();
  s.extra_obstacles = {{{-5.0, -1.3, 0}, 0.5}, {{-8.5, 1.3, 0}, 0.5}, {{-12.0, -1.3, 0}, 0.5}};
  s.directional_friction = false;
  MeshRun run(s, 0.009, {0, 0, -0.3}, Wave());
  double worst_node = 0.0, worst_edge = 0.0;
  int contacts = 0;
  for (int k = 0; k < 3 * StepsPerCycle(0.009); ++k) {
    run.Step();
    contacts += run.aux[0] > 0;
    for (const Circle& c : s.extra_obstacles) {
      for (int i = 0; i < run.mesh.node_count(); ++i) {
        if (!run.mesh.ventral(i)) continue;
        const glm::dvec3 p = At(run.q, i);
        worst_node = std::max(worst_node, c.radius - std::hypot(p.x - c.centre.x, p.y - c.centre.y));
      }
      for (const auto& [a, b] : run.mesh.outline()) {
        const glm::dvec3 pa = At(run.q, a), pb = At(run.q, b), w = pb - pa;
        double u = -((pa.x - c.centre.x) * w.x + (pa.y - c.centre.y) * w.y) /
                   (w.x * w.x + w.y * w.y);
        u = std::clamp(u, 0.0, 1.0);
        const glm::dvec3 p = pa + u * w;
        worst_edge = std::max(worst_edge, c.radius - std::hypot(p.x - c.centre.x, p.y - c.centre.y));
      }
    }
  }
  std::printf("test 13-like (pegs, 3 cycles): %d contact steps, worst node penetration %.3g BW "
              "(bound 1e-3), worst edge penetration %.3g BW (bound 0.02)\n",
              contacts, worst_node, worst_edge);
  EXPECT_GT(contacts, 0);
  EXPECT_LE(worst_node, 1e-3);
  EXPECT_LE(worst_edge, 0.02);
}

// ---- implementation quality ----

TEST(Quality, IdenticalRunsAreBitwiseIdentical) {
  const SteerRun a = Steer(true, {5, 20, 0}, 0.0, 2);
  const SteerRun b = Steer(true, {5, 20, 0}, 0.0, 2);
  EXPECT_EQ(a.q, b.q);
}

TEST(Quality, RigidMotionInvariance) {
  const double yaw = 0.7;
  const glm::dvec3 shift(3.0, -2.0, 0.0);
  auto move = [&](const glm::dvec3& p) {
    return shift + glm::dvec3(std::cos(yaw) * p.x - std::sin(yaw) * p.y,
                              std::sin(yaw) * p.x + std::cos(yaw) * p.y, p.z);
  };
  const glm::dvec3 target(5, 20, 0);
  const SteerRun a = Steer(true, target, 0.0, 2);
  const SteerRun b = Steer(true, move(target), 0.0, 2, yaw, shift);
  double worst = 0.0, scale = 0.0;
  for (size_t i = 0; i < a.q.size() / 3; ++i) {
    const glm::dvec3 pa = move(At(a.q, static_cast<int>(i)));
    worst = std::max(worst, glm::length(pa - At(b.q, static_cast<int>(i))));
    scale = std::max(scale, glm::length(pa));
  }
  std::printf("rigid motion: worst mismatch %.3g relative to %.3g\n", worst, scale);
  EXPECT_LE(worst, 1e-9 * scale);
}

TEST(Quality, JacobianMatchesFiniteDifferences) {
  SpringMeshSettings s = SnakePreset();
  s.segments = 3;
  MeshRun run(s, 0.009, {0, 0, -0.3});
  sdk::RandomStream rng(3);
  for (double& x : run.q) x += rng.Uniform(-0.1, 0.1);
  for (double& x : run.v) x = rng.Uniform(-0.3, 0.3);
  for (size_t k = 0; k < run.commands.size(); ++k) {
    run.commands[k] = run.mesh.springs()[k].natural * rng.Uniform(0.8, 1.2);
  }
  sdk::SparseTriplets dq, dv;
  ASSERT_TRUE(run.mesh.Jacobian(run.ctx, run.Const(), run.commands, dq, dv));
  const int n = static_cast<int>(run.q.size());
  std::vector<double> jq(n * n, 0.0), jv(n * n, 0.0);
  for (size_t k = 0; k < dq.value.size(); ++k) jq[dq.row[k] * n + dq.col[k]] += dq.value[k];
  for (size_t k = 0; k < dv.value.size(); ++k) jv[dv.row[k] * n + dv.col[k]] += dv.value[k];
  double worst = 0.0;
  std::vector<double> ap(n), am(n);
  for (int j = 0; j < n; ++j) {
    for (int which = 0; which < 2; ++which) {
      std::vector<double>& x = which == 0 ? run.q : run.v;
      const double h = 1e-6, keep = x[j];
      x[j] = keep + h;
      run.mesh.Accelerations(run.ctx, run.Const(), run.commands, ap);
      x[j] = keep - h;
      run.mesh.Accelerations(run.ctx, run.Const(), run.commands, am);
      x[j] = keep;
      for (int i = 0; i < n; ++i) {
        const double fd = (ap[i] - am[i]) / (2 * h);
        const double an = (which == 0 ? jq : jv)[i * n + j];
        worst = std::max(worst, std::fabs(fd - an) / std::max(1.0, std::fabs(fd)));
      }
    }
  }
  EXPECT_LE(worst, 1e-4);
}

// Test 4 check 3 as the digest states it, without gravity: the perturbation has relaxed below
// 1 % by t = 30 (measured: 0.16 % snake, 0.14 % worm; [C]: 0.2 %). With the presets' gravity the
// static sag of the cage (apex sag m·g/(2k_s) = 0.0375 for the snake) keeps the strain at 4–6 %,
// so that case is judged against the shape it rests in (WithGravityTheShapeAtT30...).
TEST(PassiveRelaxation, PerturbationRelaxesBelowOnePercentByT30WithoutGravity) {
  const Relaxation snake = Relax(SnakePreset(), 0.009, 0.0);
  const Relaxation worm = Relax(WormPreset(), 0.03, 0.0);
  EXPECT_LE(snake.strain_at_30, 0.01);
  EXPECT_LE(worm.strain_at_30, 0.01);
}


// ---- test 11d: broad-phase equivalence ----

// The kernel's reference geometry service (core/src/geometry_service.h, compiled into this test)
// behind a counter of the shapes its sphere queries hand out, so the test can tell that the
// plugin's broad phase did cull.
class CountingGeometry final : public sdk::GeometryService {
 public:
  sdk::Result<sdk::ShapeId> Add(const sdk::Shape& shape) override { return impl_.Add(shape); }
  sdk::Status Move(sdk::ShapeId id, const sdk::Shape& shape) override {
    return impl_.Move(id, shape);
  }
  sdk::Status Remove(sdk::ShapeId id) override { return impl_.Remove(id); }
  const sdk::Shape* Get(sdk::ShapeId id) const override { return impl_.Get(id); }
  uint64_t Version() const override { return impl_.Version(); }
  void ForEach(const std::function<void(sdk::ShapeId, const sdk::Shape&)>& fn) const override {
    impl_.ForEach(fn);
  }
  std::optional<sdk::RayHit> RayCast(const glm::dvec3& origin, const glm::dvec3& direction,
                                     double max_distance) const override {
    return impl_.RayCast(origin, direction, max_distance);
  }
  std::optional<sdk::ClosestPoint> Closest(const glm::dvec3& point, double radius) const override {
    return impl_.Closest(point, radius);
  }
  void OverlapSphere(const glm::dvec3& centre, double radius,
                     const std::function<void(sdk::ShapeId, const sdk::Shape&)>& fn)
      const override {
    impl_.OverlapSphere(centre, radius, [&](sdk::ShapeId id, const sdk::Shape& shape) {
      ++handed_out;
      fn(id, shape);
    });
  }
  mutable long handed_out = 0;

 private:
  core::BruteForceGeometry impl_;
};

class GeometryHost final : public sdk::Host {
 public:
  void Log(sdk::LogLevel, std::string_view) override {}
  sdk::GeometryService& Geometry() override { return geometry; }
  uint64_t Seed() const override { return 0; }
  const std::string& Name() const override { return name_; }
  sdk::Object* Lookup(const sdk::ObjectRef&) override { return nullptr; }
  glm::dvec3 Gravity() const override { return {0.0, 0.0, -0.3}; }
  double TimeStep() const override { return 0.009; }
  CountingGeometry geometry;

 private:
  std::string name_ = "snake";
};

// The plugin's own Project, with its obstacles from the kernel's geometry service (one sphere
// query about the swept box, then the per-edge prefilter), against the same Project with every
// vertical cylinder handed to it directly (SpringMeshSettings::extra_obstacles, which skips the
// geometry service and so every culling step): over 1000 random poses among 50 cylinders, both
// must leave the same positions, velocities and count of touched obstacles. Shapes the plugin
// must ignore (a tilted cylinder, a box) sit in the field too.
TEST(CollisionGeometry, BroadPhaseMatchesBruteForce) {
  constexpr double kDt = 0.009;
  const SpringMeshSettings preset = SnakePreset();
  const SpringMesh shape_of(preset);
  const int nodes = shape_of.node_count();
  std::vector<double> rest(3 * nodes), zero(3 * nodes), aux(1);
  shape_of.InitState({rest, zero, aux});
  sdk::RandomStream rng(1111);
  const double bw = preset.width;
  sdk::StepContext ctx;
  ctx.dt = kDt;
  ctx.gravity = {0.0, 0.0, -0.3};
  int mismatched_poses = 0, poses_with_contacts = 0;
  long touched_in_all = 0;
  double worst = 0.0;
  std::string first_mismatch;
  for (int pose = 0; pose < 1000; ++pose) {
    const double yaw = rng.Uniform(-std::numbers::pi, std::numbers::pi);
    const glm::dvec3 shift(rng.Uniform(-20, 20), rng.Uniform(-20, 20), 0.0);
    std::vector<double> before(3 * nodes), after(3 * nodes), vel(3 * nodes);
    glm::dvec2 lo(1e300), hi(-1e300);
    for (int i = 0; i < nodes; ++i) {
      glm::dvec3 p = At(rest, i);
      p.x += rng.Uniform(-0.3, 0.3) * bw;
      p.y += rng.Uniform(-0.3, 0.3) * bw;
      const glm::dvec3 r = shift + glm::dvec3(std::cos(yaw) * p.x - std::sin(yaw) * p.y,
                                              std::sin(yaw) * p.x + std::cos(yaw) * p.y, p.z);
      // one step's motion: a few hundredths of a body width in the ground plane
      const glm::dvec3 e = r + glm::dvec3(rng.Uniform(-0.05, 0.05), rng.Uniform(-0.05, 0.05), 0);
      for (int c = 0; c < 3; ++c) {
        before[3 * i + c] = r[c];
        after[3 * i + c] = e[c];
        vel[3 * i + c] = (e[c] - r[c]) / kDt;
      }
      lo = glm::min(lo, glm::dvec2(e.x, e.y));
      hi = glm::max(hi, glm::dvec2(e.x, e.y));
    }
    // 50 cylinders (diameters 1–3 BW) in the body's box grown by 4 BW
    GeometryHost host;
    SpringMeshSettings brute_settings = preset;
    for (int o = 0; o < 50; ++o) {
      sdk::Shape s;
      s.type = sdk::ShapeType::kCylinder;
      s.radius = rng.Uniform(0.5, 1.5) * bw;
      s.half_height = 1.0;
      s.position = {rng.Uniform(lo.x - 4 * bw, hi.x + 4 * bw),
                    rng.Uniform(lo.y - 4 * bw, hi.y + 4 * bw), s.half_height};
      ASSERT_TRUE(host.geometry.Add(s).ok());
      brute_settings.extra_obstacles.push_back({s.position, s.radius});
    }
    sdk::Shape tilted;
    tilted.type = sdk::ShapeType::kCylinder;
    tilted.radius = bw;
    tilted.half_height = 1.0;
    tilted.axis = glm::normalize(glm::dvec3(1.0, 0.0, 1.0));
    tilted.position = glm::dvec3(0.5 * (lo + hi), 1.0);
    ASSERT_TRUE(host.geometry.Add(tilted).ok());
    sdk::Shape box;
    box.type = sdk::ShapeType::kBox;
    box.half_extents = {bw, bw, 1.0};
    box.position = glm::dvec3(lo, 1.0);
    ASSERT_TRUE(host.geometry.Add(box).ok());

    SpringMesh served(preset, &host, kDt);
    SpringMesh brute(brute_settings, nullptr, kDt);
    std::vector<double> q1 = after, v1 = vel, a1(1, 0.0), q2 = after, v2 = vel, a2(1, 0.0);
    const sdk::ConstStateView was(before, vel, aux);
    served.Project(ctx, was, {q1, v1, a1});
    brute.Project(ctx, was, {q2, v2, a2});
    double diff = 0.0;
    for (int k = 0; k < 3 * nodes; ++k) {
      diff = std::max({diff, std::fabs(q1[k] - q2[k]), kDt * std::fabs(v1[k] - v2[k])});
    }
    worst = std::max(worst, diff);
    touched_in_all += static_cast<long>(a2[0]);
    poses_with_contacts += a2[0] > 0.0;
    if (diff > 1e-12 || a1[0] != a2[0]) {
      if (mismatched_poses == 0) {
        first_mismatch = "pose " + std::to_string(pose) + ": geometry service touched " +
                         std::to_string(a1[0]) + ", brute force " + std::to_string(a2[0]) +
                         ", max difference " + std::to_string(diff);
      }
      ++mismatched_poses;
    }
  }
  std::printf("test 11d: %d of 1000 poses differ (%s), worst difference %.3g; %d poses touch "
              "obstacles (%ld touched in all)\n",
              mismatched_poses, first_mismatch.c_str(), worst, poses_with_contacts,
              touched_in_all);
  EXPECT_EQ(mismatched_poses, 0) << first_mismatch;
  EXPECT_GT(poses_with_contacts, 100);  // the field actually touches the body
}

// The broad phase culls: a sphere query about the swept box hands the plugin only the cylinders
// near the body, far fewer than the field holds (the equivalence above shows it loses none).
TEST(CollisionGeometry, TheSphereQueryHandsOutOnlyCylindersNearTheBody) {
  const SpringMeshSettings preset = SnakePreset();
  GeometryHost host;
  sdk::RandomStream rng(7);
  for (int o = 0; o < 400; ++o) {
    sdk::Shape s;
    s.type = sdk::ShapeType::kCylinder;
    s.radius = 0.5;
    s.half_height = 1.0;
    s.position = {rng.Uniform(-100, 100), rng.Uniform(-100, 100), 1.0};
    ASSERT_TRUE(host.geometry.Add(s).ok());
  }
  SpringMesh mesh(preset, &host, 0.009);
  const int nodes = mesh.node_count();
  std::vector<double> q(3 * nodes), v(3 * nodes), aux(1);
  mesh.InitState({q, v, aux});
  const std::vector<double> before = q;
  sdk::StepContext ctx;
  ctx.dt = 0.009;
  mesh.Project(ctx, sdk::ConstStateView(before, v, aux), {q, v, aux});
  std::printf("test 11d: the sphere query handed out %ld of 400 cylinders\n",
              host.geometry.handed_out);
  EXPECT_LT(host.geometry.handed_out, 40);
}

// ---- tests 12c–e: resolution of hand-built contacts ----

// One call of Project on hand-built states: before = q0, the step's velocity v (semi-implicit
// Euler: after = q0 + dt·v), no floor, no friction, the given circles as the only obstacles.
struct HandStep {
  SpringMesh mesh;
  std::vector<double> q0, v_in, q_pre, q, v, aux;
  sdk::StepContext ctx;
  HandStep(int segments, std::vector<Circle> circles, double restitution, double dt)
      : mesh(
            [&] {
              SpringMeshSettings s = SnakePreset();
              s.segments = segments;
              s.floor = false;
              s.directional_friction = false;
              s.restitution = restitution;
              s.extra_obstacles = std::move(circles);
              return s;
            }(),
            nullptr, 0.0) {
    q0.assign(3 * mesh.node_count(), 0.0);
    v_in.assign(3 * mesh.node_count(), 0.0);
    aux.assign(1, 0.0);
    mesh.InitState({q0, v_in, aux});
    ctx.dt = dt;
  }
  void SetV(int i, const glm::dvec3& x) {
    for (int c = 0; c < 3; ++c) v_in[3 * i + c] = x[c];
  }
  void SetQ0(int i, const glm::dvec3& x) {
    for (int c = 0; c < 3; ++c) q0[3 * i + c] = x[c];
  }
  void Run() {
    q_pre.resize(q0.size());
    for (size_t k = 0; k < q0.size(); ++k) q_pre[k] = q0[k] + ctx.dt * v_in[k];
    q = q_pre;
    v = v_in;
    mesh.Project(ctx, sdk::ConstStateView(q0, v_in, aux), {q, v, aux});
  }
  int HitCount(const Circle& c, int* which = nullptr) const {
    int hits = 0;
    for (size_t e = 0; e < mesh.outline().size(); ++e) {
      const auto [a, b] = mesh.outline()[e];
      if (EdgeHitsCircle(At(q_pre, a), At(q_pre, b), c)) {
        ++hits;
        if (which) *which = static_cast<int>(e);
      }
    }
    return hits;
  }
  glm::dvec3 Dv(int i) const { return At(v, i) - At(v_in, i); }
  // τ of the plugin's record for edge (a, b): the same BisectContact call on the same inputs
  double Tau(int a, int b, const Circle& c) const {
    return BisectContact(At(q0, a), At(q_pre, a), At(q0, b), At(q_pre, b), c).tau;
  }
};

// pyramid node indices for N segments
int NodeL(int n, int i) { return n + 1 + i; }

TEST(CollisionResolution, BothEndNodesOfTheHittingEdgeGetTheIdenticalDv) {
  // edge L0–L1 (y = 0.5, x from −0.5 to −1.5) moves by (0.025, 0.1) into a circle of radius 0.2
  // whose lowest point is (−0.8, 0.55): contact at τ = 0.5, u = 0.3125 (not the midpoint)
  const Circle c{{-0.8, 0.75, 0}, 0.2};
  const int n = 3, l0 = NodeL(n, 0), l1 = NodeL(n, 1);
  {
    HandStep h(n, {c}, 1.0, 0.1);
    for (int i = 0; i < h.mesh.node_count(); ++i) h.SetV(i, {0.25, 1.0, 0.0});
    h.Run();
    int edge = -1;
    ASSERT_EQ(h.HitCount(c, &edge), 1);
    ASSERT_EQ(h.mesh.outline()[edge], std::make_pair(l0, l1));
    // equal velocities before: identical Δv means identical v' to the bit
    EXPECT_EQ(At(h.v, l0), At(h.v, l1));
    EXPECT_EQ(h.Dv(l0), h.Dv(l1));
    EXPECT_NEAR(At(h.v, l0).x, 0.25, 1e-9);  // reflection about n ≈ (0, −1): v' ≈ (0.25, −1)
    EXPECT_NEAR(At(h.v, l0).y, -1.0, 1e-9);
    for (int i = 0; i < h.mesh.node_count(); ++i) {
      if (i != l0 && i != l1) {
        EXPECT_EQ(At(h.v, i), At(h.v_in, i)) << "node " << i;
      }
    }
    std::printf("test 12c (equal end velocities): dv L0 (%.17g, %.17g), dv L1 (%.17g, %.17g)\n",
                h.Dv(l0).x, h.Dv(l0).y, h.Dv(l1).x, h.Dv(l1).y);
  }
  {
    // different end velocities: v' − v can differ only by the rounding of v + Δv
    HandStep h(n, {c}, 1.0, 0.1);
    for (int i = 0; i < h.mesh.node_count(); ++i) h.SetV(i, {0.25, 1.0, 0.0});
    h.SetV(l1, {0.125, 0.75, 0.0});
    h.Run();
    ASSERT_EQ(h.HitCount(c), 1);
    const glm::dvec3 da = h.Dv(l0), db = h.Dv(l1);
    std::printf("test 12c (different end velocities): dv L0 (%.17g, %.17g), dv L1 (%.17g, "
                "%.17g)\n", da.x, da.y, db.x, db.y);
    EXPECT_GT(glm::length(da), 0.1);
    EXPECT_LE(glm::length(da - db), 4e-16 * glm::length(da));
  }
}

// A V-shaped chain L0–L1–L2 (L1 at the bottom) rises into a large circle that sits in the V: the
// edge L0–L1 touches first (τ1), L1–L2 later (τ2), both well inside the edges and both still
// crossing the circle at the end of the step, so both records reach the flag test.
HandStep SharedNodeStep(double* tau1, double* tau2, Circle* circle) {
  const int n = 3;
  const double slope = 0.8, r = 1.2, dy = 0.1, t1 = 0.7, t2 = 0.85;
  const double cos_t = 1.0 / std::sqrt(1 + slope * slope), tan_t = slope;
  const glm::dvec3 l1(-1.5, 0.5, 0.0);
  // centre tangent to line L0–L1 at τ1 and to line L1–L2 at τ2 (L1 at y1 + dy·τ)
  const double yc = r / cos_t + l1.y + dy * 0.5 * (t1 + t2);
  const double delta = dy * (t2 - t1) / (2 * tan_t);
  const Circle c{{l1.x + delta, yc, 0.0}, r};
  HandStep h(n, {c}, 1.0, 0.1);
  h.SetQ0(NodeL(n, 0), {-0.5, 0.5 + slope, 0.0});
  h.SetQ0(NodeL(n, 2), {-2.5, 0.5 + slope, 0.0});
  for (int i = 0; i < h.mesh.node_count(); ++i) h.SetV(i, {0.0, dy / h.ctx.dt, 0.0});
  h.Run();
  *tau1 = h.Tau(NodeL(n, 0), NodeL(n, 1), c);
  *tau2 = h.Tau(NodeL(n, 1), NodeL(n, 2), c);
  *circle = c;
  return h;
}

TEST(CollisionResolution, SharedNodeTakesItsDvOnce) {
  double tau1 = 0, tau2 = 0;
  Circle c;
  const HandStep h = SharedNodeStep(&tau1, &tau2, &c);
  const int n = 3, l0 = NodeL(n, 0), l1 = NodeL(n, 1), l2 = NodeL(n, 2);
  // preconditions: exactly the two edges at L1 hit, L0–L1 first, and L1–L2 still crosses the
  // circle with L1 where the first resolution put it (so the plugin's re-test keeps the record)
  ASSERT_EQ(h.HitCount(c), 2);
  ASSERT_TRUE(EdgeHitsCircle(At(h.q_pre, l0), At(h.q_pre, l1), c));
  ASSERT_TRUE(EdgeHitsCircle(At(h.q_pre, l1), At(h.q_pre, l2), c));
  ASSERT_LT(tau1, tau2);
  ASSERT_TRUE(EdgeHitsCircle(At(h.q, l1), At(h.q_pre, l2), c));
  const glm::dvec3 d0 = h.Dv(l0), d1 = h.Dv(l1), d2 = h.Dv(l2);
  std::printf("test 12d: tau1 %.6f tau2 %.6f; dv L0 (%.6g, %.6g), L1 (%.6g, %.6g), "
              "L2 (%.6g, %.6g)\n", tau1, tau2, d0.x, d0.y, d1.x, d1.y, d2.x, d2.y);
  // L1 took the first record's Δv (the same as its partner L0, to the bit: equal v before) ...
  EXPECT_GT(glm::length(d0), 0.1);
  EXPECT_EQ(d1, d0);
  // ... the second record was resolved (L2 got its own, different Δv) but added nothing to L1
  EXPECT_GT(glm::length(d2), 0.1);
  EXPECT_GT(glm::length(d2 - d0), 0.1);
  for (int i = 0; i < h.mesh.node_count(); ++i) {
    if (i != l0 && i != l1 && i != l2) {
      EXPECT_EQ(h.Dv(i), glm::dvec3(0.0)) << "node " << i;
    }
  }
}

TEST(CollisionResolution, ReintegratedPositionsFinishTheStepFromTheContact) {
  // every node whose velocity changed ends at x(τ) + (1 − τ)·Δt·v', with τ of its record and
  // x(τ) on the straight path from the start to the unresolved end; the others are untouched
  double worst = 0.0;
  int changed = 0;
  auto check = [&](const HandStep& h, const std::vector<std::array<int, 3>>& node_edge,
                   const Circle& c) {
    for (int i = 0; i < h.mesh.node_count(); ++i) {
      int a = -1, b = -1;
      for (const auto& ne : node_edge) {
        if (ne[0] == i) a = ne[1], b = ne[2];
      }
      if (a < 0) {
        EXPECT_EQ(At(h.q, i), At(h.q_pre, i)) << "node " << i;
        continue;
      }
      ++changed;
      const double tau = h.Tau(a, b, c);
      const glm::dvec3 x_tau = At(h.q0, i) + tau * (At(h.q_pre, i) - At(h.q0, i));
      const glm::dvec3 expect = x_tau + (1.0 - tau) * h.ctx.dt * At(h.v, i);
      worst = std::max(worst, glm::length(At(h.q, i) - expect));
    }
  };
  const int n = 3, l0 = NodeL(n, 0), l1 = NodeL(n, 1), l2 = NodeL(n, 2);
  {
    const Circle c{{-0.8, 0.75, 0}, 0.2};
    HandStep h(n, {c}, 1.0, 0.1);
    for (int i = 0; i < h.mesh.node_count(); ++i) h.SetV(i, {0.25, 1.0, 0.0});
    h.SetV(l1, {0.125, 0.75, 0.0});
    h.Run();
    check(h, {{l0, l0, l1}, {l1, l0, l1}}, c);
  }
  {
    double tau1, tau2;
    Circle c;
    const HandStep h = SharedNodeStep(&tau1, &tau2, &c);
    check(h, {{l0, l0, l1}, {l1, l0, l1}, {l2, l1, l2}}, c);
  }
  std::printf("test 12e: %d re-integrated nodes, worst |x_end - (x(tau) + (1-tau) dt v')| %.3g "
              "(bound 1e-12)\n", changed, worst);
  EXPECT_EQ(changed, 5);
  EXPECT_LE(worst, 1e-12);
}

// §6.3 item 7: a contact exactly on a node. L1 of a 3-segment snake is pushed up (+y) into a small
// circle centred above it, with every other node at rest on the straight line of the L chain, so
// the tip L1 touches first (u = 1 on edge L0–L1). With the rule, L1 and its two neighbours around
// the body, R1 and D1, each take 2/3 of Δv = −2V ŷ; without it, the edge's end nodes L0 and L1
// take Δv in full.
TEST(CollisionResolution, ContactExactlyOnANodeSharesTwoThirdsAroundTheBody) {
  const int L0 = 4, L1 = 5, R1 = 8, D1 = 11;  // pyramid numbering for N = 3 (spring_mesh.cc Build)
  const double V = 2.0, dt = 0.1;
  for (bool rule : {true, false}) {
    SpringMeshSettings s = SnakePreset();
    s.segments = 3;
    s.floor = false;
    s.directional_friction = false;
    s.node_contact_rule = rule;
    std::vector<double> q0(3 * 13), v0(3 * 13, 0.0), aux(1, 0.0);
    SpringMesh probe(s, nullptr, 0.0);
    probe.InitState({q0, v0, aux});
    const glm::dvec3 l1 = At(q0, L1);
    s.extra_obstacles = {Circle{l1 + glm::dvec3(0.0, 0.3, 0.0), 0.2}};
    SpringMesh mesh(s, nullptr, 0.0);
    v0[3 * L1 + 1] = V;
    std::vector<double> q(q0), v(v0);
    for (size_t k = 0; k < q.size(); ++k) q[k] += dt * v0[k];
    sdk::StepContext ctx;
    ctx.dt = dt;
    mesh.Project(ctx, sdk::ConstStateView(q0, v0, aux), {q, v, aux});
    if (rule) {
      EXPECT_NEAR(v[3 * L1 + 1], V - 4.0 * V / 3.0, 1e-12);
      EXPECT_NEAR(v[3 * R1 + 1], -4.0 * V / 3.0, 1e-12);
      EXPECT_NEAR(v[3 * D1 + 1], -4.0 * V / 3.0, 1e-12);
      EXPECT_EQ(v[3 * L0 + 1], 0.0);  // the edge's other end is not a neighbour around the body
    } else {
      EXPECT_NEAR(v[3 * L1 + 1], -V, 1e-12);
      EXPECT_NEAR(v[3 * L0 + 1], -2.0 * V, 1e-12);
      EXPECT_EQ(v[3 * R1 + 1], 0.0);
    }
  }
}

}  // namespace
}  // namespace choreo::spring_mesh
