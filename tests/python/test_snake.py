"""The spring-mesh snake through the scene API: digest 000 §9 tests 13 (no penetration in random
fields), 14 (peg-row propulsion without directional friction) and 15 (random-field band), and
the technique's bad input. The unit-level tests 1-12 are plugins/spring_mesh/tests/."""

import math
import os
import unittest

import numpy as np

import choreo
from helpers import TempDirMixin, run_choreo, write_scene

PERIOD = 20.0
BODY_LENGTH = 15.0
DT = 0.009


def snake_world(seed=0, **snake_params):
    world = choreo.World(dt=DT, gravity=(0.0, 0.0, -0.3), seed=seed)
    world.use_integrator("choreo.integrators.semi_implicit_euler")
    snake = world.add("choreo.spring_mesh.snake", name="snake", **snake_params)
    return world, snake


def random_field(world, snake, count=60):
    # moderate field of the digest: diameters 1-3 BW, gaps >= 3 BW, clear of the start pose
    return world.add("choreo.obstacles.field", name="field", count=count, clear_of=snake, clearance=0.5,
                     region_min=(-20.0, -15.0), region_max=(40.0, 15.0))


def penetration(positions, outline, circles):
    """Deepest node and outline-edge penetration into any circle, in the ground plane."""
    p = positions[:, :2]
    centres, radii = circles[:, :2], circles[:, 2]
    node_d = np.linalg.norm(p[:, None, :] - centres[None, :, :], axis=2)
    node_pen = max(0.0, float(np.max(radii[None, :] - node_d)))
    a, b = p[outline[:, 0]], p[outline[:, 1]]
    ab = b - a
    t = np.clip(np.einsum("eij,ej->ei", centres[None, :, :] - a[:, None, :], ab) /
                np.maximum(np.einsum("ej,ej->e", ab, ab), 1e-300)[:, None], 0.0, 1.0)
    closest = a[:, None, :] + t[..., None] * ab[:, None, :]
    edge_d = np.linalg.norm(closest - centres[None, :, :], axis=2)
    edge_pen = max(0.0, float(np.max(radii[None, :] - edge_d)))
    return node_pen, edge_pen


class SnakeObstacleTest(unittest.TestCase):
    def test_13_no_penetration_in_random_fields(self):
        worst_node = worst_edge = 0.0
        for seed in range(5):
            world, snake = snake_world(seed=seed)
            field = random_field(world, snake)
            world.add("choreo.spring_mesh.muscle_wave", name="wave", target=snake, period=PERIOD)
            world.step(1)
            outline = world.get(snake).outline().astype(int)
            circles = world.get(field).obstacles()
            for _ in range(int(10 * PERIOD / DT)):
                world.step(1)
                n, e = penetration(world.get(snake).positions(), outline, circles)
                worst_node, worst_edge = max(worst_node, n), max(worst_edge, e)
        print(f"test 13: deepest node penetration {worst_node:.3g} BW, edge {worst_edge:.3g} BW")
        self.assertLessEqual(worst_node, 1e-3)
        self.assertLessEqual(worst_edge, 0.02)

    def peg_row_speed(self, direction, pegs=True):
        world, snake = snake_world(directional_friction=False)
        if pegs:
            world.add("choreo.obstacles.field", name="pegs", layout="peg_row", pitch=3.5, row_start=-16.0,
                      row_end=80.0, row_offset=1.3, radii=[0.5])
        world.add("choreo.spring_mesh.muscle_wave", name="wave", target=snake, period=PERIOD,
                  direction=direction)
        x0 = world.get(snake).center_of_mass()[0]
        world.run(until=10 * PERIOD)
        return (world.get(snake).center_of_mass()[0] - x0) / BODY_LENGTH / 10

    def test_14_peg_row_propels_only_the_head_to_tail_wave(self):
        forward = self.peg_row_speed("head_to_tail")
        backward = self.peg_row_speed("tail_to_head")
        no_pegs = self.peg_row_speed("head_to_tail", pegs=False)
        print(f"test 14: head->tail {forward:+.4f}, tail->head {backward:+.4f}, no pegs {no_pegs:+.2g} BL/cycle")
        self.assertGreaterEqual(forward, 0.01)
        self.assertLessEqual(backward, -0.01)
        self.assertLessEqual(abs(no_pegs), 0.001)

    def test_15_random_field_band(self):
        def run(seed, with_field):
            world, snake = snake_world(seed=seed)
            if with_field:
                random_field(world, snake)
            world.add("choreo.spring_mesh.muscle_wave", name="wave", target=snake, period=PERIOD)
            last, path, touching, three, samples = world.get(snake).center_of_mass(), 0.0, 0, 0, 0
            for k in range(1, 10 * 20 + 1):
                world.run(until=k * PERIOD / 20)
                com = world.get(snake).center_of_mass()
                path += math.hypot(com[0] - last[0], com[1] - last[1])
                last = com
                contacts = world.get(snake).contacts()
                samples += 1
                touching += contacts >= 1
                three += contacts >= 3
            return path / BODY_LENGTH / 10, touching / samples, three / samples

        free = run(0, False)[0]
        fractions, ratios, threes = [], [], []
        for seed in range(5):
            speed, contact, three = run(seed, True)
            fractions.append(contact)
            threes.append(three)
            ratios.append(speed / free)
        print("test 15: contact fraction " + ", ".join(f"{100 * f:.1f}%" for f in fractions) +
              "; >=3 contacts " + ", ".join(f"{100 * f:.1f}%" for f in threes) +
              "; speed ratio " + ", ".join(f"{r:.3f}" for r in ratios))
        self.assertTrue(0.02 <= np.mean(fractions) <= 0.40, np.mean(fractions))
        self.assertTrue(0.75 <= np.mean(ratios) <= 1.25, np.mean(ratios))


class SnakeBadInputTest(TempDirMixin, unittest.TestCase):
    def run_scene(self, body):
        scene = write_scene(self.tmp, "import choreo\nworld = choreo.World(dt=0.009, gravity=(0, 0, -0.3))\n" + body)
        r = run_choreo("run", scene)
        return r

    def test_zero_stiffness(self):
        r = self.run_scene("world.add('choreo.spring_mesh.snake', stiffness=0)\nworld.run(until=1)\n")
        self.assertEqual(r.returncode, 1)
        self.assertIn("parameter 'stiffness' = 0 is out of range", r.stderr)

    def test_one_segment(self):
        r = self.run_scene("world.add('choreo.spring_mesh.worm', segments=1)\nworld.run(until=1)\n")
        self.assertEqual(r.returncode, 1)
        self.assertIn("parameter 'segments' = 1 is out of range [2, 256]", r.stderr)

    def test_time_step_above_the_stability_limit(self):
        # just above the estimate: a warning with the estimate, the run goes on
        scene = write_scene(self.tmp, "import choreo\nworld = choreo.World(dt=0.0105, gravity=(0, 0, -0.3))\n"
                                      "world.add('choreo.spring_mesh.snake', name='s')\nworld.step(1)\n", "warn.py")
        r = run_choreo("run", scene)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("stab", r.stderr.lower())
        self.assertIn("0.009", r.stderr)
        # far above: refused, unless forced
        r = self.run_scene("world.add('choreo.spring_mesh.snake', name='s')\n"
                           "world2 = choreo.World(dt=0.05, gravity=(0, 0, -0.3))\n"
                           "world2.add('choreo.spring_mesh.snake', name='s')\nworld2.step(1)\n")
        self.assertEqual(r.returncode, 1)
        self.assertIn("force_dt", r.stderr)

    def test_obstacle_over_the_start_pose(self):
        r = self.run_scene("s = world.add('choreo.spring_mesh.snake')\n"
                           "world.add('choreo.obstacles.field', layout='list', centres=[(30, 0, 0), (-5, 0, 0)],"
                           " radii=[0.5, 0.5], clear_of=s)\nworld.run(until=1)\n")
        self.assertEqual(r.returncode, 1)
        self.assertIn("obstacle 1", r.stderr)

    def test_steering_target_for_the_worm_gait(self):
        r = self.run_scene("w = world.add('choreo.spring_mesh.worm')\n"
                           "world.add('choreo.spring_mesh.muscle_wave', target=w, steer=True, target_point=(5, 5, 0))\n"
                           "world.run(until=1)\n")
        self.assertEqual(r.returncode, 1)
        self.assertIn("steer", r.stderr)
        self.assertIn("rectilinear", r.stderr)


class SnakeIntegratorTest(unittest.TestCase):
    def test_rk4_applies_directional_friction_so_the_snake_advances(self):
        # body lengths per cycle over cycles 2-3 (cycle 1 starts the wave)
        advance = {}
        for integrator in ("semi_implicit_euler", "rk4"):
            world = choreo.World(dt=DT, gravity=(0.0, 0.0, -0.3))
            world.use_integrator("choreo.integrators." + integrator)
            snake = world.add("choreo.spring_mesh.snake", name="snake")
            world.add("choreo.spring_mesh.muscle_wave", target=snake, period=PERIOD)
            world.run(until=PERIOD)
            x1 = world.get(snake).center_of_mass()[0]
            world.run(until=3 * PERIOD)
            x3 = world.get(snake).center_of_mass()[0]
            advance[integrator] = (x3 - x1) / (2 * BODY_LENGTH)
        semi, rk4 = advance["semi_implicit_euler"], advance["rk4"]
        self.assertGreater(semi, 0.1, advance)
        # comparable to semi-implicit Euler (before FilterVelocity: -4e-6 BL/cycle)
        self.assertGreater(rk4, 0.8 * semi, advance)
        self.assertLess(rk4, 1.25 * semi, advance)


class SpringMeshGravityTest(TempDirMixin, unittest.TestCase):
    def test_world_defaults_warn_with_the_preset_values(self):
        scene = write_scene(self.tmp, "import choreo\nworld = choreo.World()\n"
                                      "world.add('choreo.spring_mesh.snake', name='s')\n"
                                      "world.add('choreo.spring_mesh.worm', name='w', origin=(0, 5, 0))\n"
                                      "world.step(1)\n")
        r = run_choreo("run", scene, "--quiet")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("'s': gravity (0, 0, -9.81) m/s² would flatten the snake (static sag m*g/(2*k_s) = "
                      "1.226 of height 0.5, 245.2 %", r.stderr)
        self.assertIn("the preset was tuned for gravity (0, 0, -0.3) and dt 0.009: "
                      "World(dt=0.009, gravity=(0, 0, -0.3))", r.stderr)
        self.assertIn("raise 'stiffness' (now 4) to at least 65.4", r.stderr)
        self.assertIn("'w': gravity (0, 0, -9.81) m/s² would flatten the worm", r.stderr)
        self.assertIn("World(dt=0.03, gravity=(0, 0, -0.05))", r.stderr)

    def test_the_tuned_worlds_and_free_space_do_not_warn(self):
        scene = write_scene(self.tmp, "import choreo\n"
                                      "a = choreo.World(dt=0.009, gravity=(0, 0, -0.3))\n"
                                      "a.add('choreo.spring_mesh.snake')\na.step(1)\n"
                                      "b = choreo.World(dt=0.03, gravity=(0, 0, -0.05))\n"
                                      "b.add('choreo.spring_mesh.worm')\nb.step(1)\n"
                                      "c = choreo.World(dt=0.001, ground=None)\n"
                                      "c.add('choreo.spring_mesh.snake', floor=False)\nc.step(1)\n")
        r = run_choreo("run", scene, "--quiet")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertNotIn("flatten", r.stderr)


class SnakeScenesTest(unittest.TestCase):
    def test_every_snake_scene_runs_and_reports(self):
        scenes = os.path.join(os.environ.get("CHOREO_SOURCE_DIR", "."), "scenes")
        for name in ("snake_undulation", "worm_rectilinear", "snake_steering", "snake_obstacles", "snake_peg_row",
                     "showcase"):
            with self.subTest(scene=name):
                r = run_choreo("run", os.path.join(scenes, name + ".py"), "--quiet", timeout=300)
                self.assertEqual(r.returncode, 0, r.stderr)
                if name != "showcase":
                    self.assertIn("per cycle", r.stdout)
                # the shipped worlds are the ones the presets were tuned for
                self.assertNotIn("would flatten", r.stderr)
                self.assertNotIn("did not converge", r.stderr)


if __name__ == "__main__":
    unittest.main()
