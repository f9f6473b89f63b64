"""The Python scene API (`import choreo`): worlds, handles, probes, actions, parameters,
snapshots, recordings and the plugin listing."""

import gc
import os
import pickle
import runpy
import unittest

import numpy as np

import choreo
from helpers import TempDirMixin, two_world_scene


class SceneApiTest(TempDirMixin, unittest.TestCase):
    def chain_world(self, **kw):
        world = choreo.World(dt=0.001, **kw)
        chain = world.add("choreo.particles.spring_chain", name="chain", masses=6, stiffness=150.0)
        return world, chain

    def test_positions_and_center_of_mass(self):
        world, chain = self.chain_world()
        obj = world.get(chain)
        pos = obj.positions()
        self.assertEqual(pos.shape, (6, 3))
        np.testing.assert_allclose(pos[:, 0], 0.1 * np.arange(6))
        np.testing.assert_allclose(obj.center_of_mass(), pos.mean(axis=0))
        self.assertEqual(len(obj.q()), 18)
        self.assertEqual(len(obj.qdot()), 18)

    def test_handle_and_name_are_interchangeable(self):
        world, chain = self.chain_world()
        self.assertEqual(world.get(chain).stiffness, world.get("chain").stiffness)
        self.assertEqual(chain.name, "chain")
        # a handle reads like its object
        np.testing.assert_array_equal(chain.positions(), world.get("chain").positions())

    def test_generated_names_are_unique(self):
        world = choreo.World(ground=None)
        a = world.add("choreo.particles.spring_chain")
        b = world.add("choreo.particles.spring_chain")
        self.assertEqual((a.name, b.name), ("spring_chain", "spring_chain_2"))
        self.assertEqual([o["name"] for o in world.objects()], ["spring_chain", "spring_chain_2"])

    def test_ground_is_default_and_removable(self):
        with_ground = choreo.World()
        self.assertEqual(with_ground.objects()[0]["type"], "choreo.environments.ground")
        self.assertEqual(choreo.World(ground=None).objects(), [])

    def test_run_advances_time_and_gravity_pulls(self):
        world, chain = self.chain_world(ground=None)
        world.run(until=0.5)
        self.assertAlmostEqual(world.time, 0.5, places=12)
        self.assertEqual(world.step_count, 500)
        # the free chain falls with g: z = 1 − g·h²·n(n+1)/2 for semi-implicit Euler
        n, h = 500, 0.001
        self.assertAlmostEqual(world.get(chain).center_of_mass()[2], 1 - 9.81 * h * h * n * (n + 1) / 2, places=10)

    def test_snapshot_is_picklable_and_restores_exactly(self):
        world, chain = self.chain_world()
        world.step(100)
        snap = pickle.loads(pickle.dumps(world.snapshot()))
        world.step(300)
        expected = world.state_hash()
        q_expected = world.get(chain).q()
        world.restore(snap)
        self.assertEqual(world.step_count, 100)
        world.step(300)
        self.assertEqual(world.state_hash(), expected)
        np.testing.assert_array_equal(world.get(chain).q(), q_expected)

    def test_threads_give_identical_results(self):
        hashes = []
        for threads in (1, 2):
            world = choreo.World(dt=0.001, threads=threads)
            for i in range(4):
                world.add("choreo.particles.spring_chain", name=f"c{i}", masses=5 + i, start=(0, i, 1))
            world.step(300)
            hashes.append(world.state_hash())
        self.assertEqual(hashes[0], hashes[1])

    def test_actions_edit_state(self):
        world, chain = self.chain_world()
        obj = world.get(chain)
        q = obj.q()
        q[2] = 3.0
        obj.set_q(q)
        self.assertEqual(obj.q()[2], 3.0)
        with self.assertRaises(choreo.SceneError) as err:
            obj.set_q([1.0, 2.0])
        self.assertIn("set_q expects 18 values, got 2", str(err.exception))

    def test_live_parameter_write_and_non_live_refusal(self):
        world, chain = self.chain_world()
        obj = world.get(chain)
        obj.stiffness = 80.0  # before the world starts: any parameter
        world.step(1)
        obj.damping = 0.3     # live while running
        self.assertEqual(obj.damping, 0.3)
        self.assertEqual(obj.stiffness, 80.0)
        with self.assertRaises(choreo.SceneError) as err:
            obj.masses = 9
        self.assertIn("'masses' is not live", str(err.exception))

    def test_record_and_load(self):
        path = os.path.join(self.tmp, "chain.chrec")
        world, chain = self.chain_world()
        world.record(path, every=10)
        world.run(until=0.2)
        data = choreo.load(path)
        self.assertEqual(data["time"].shape, (21,))
        self.assertAlmostEqual(data["time"][-1], 0.2, places=12)
        self.assertEqual(data["chain"]["positions"].shape, (21, 6, 3))
        np.testing.assert_array_equal(data["chain"]["positions"][-1], world.get(chain).positions())
        self.assertEqual(data["chain"]["center_of_mass"].shape, (21, 3))
        self.assertIn("energy", data["chain"])

    def test_scene_imported_from_plain_python_does_what_it_says(self):
        # no host app: every world steps and records where its script says (`choreo check` and
        # `choreo run --record` change this, see test_cli)
        scene, first, second = two_world_scene(self.tmp)
        g = runpy.run_path(scene)
        self.assertEqual((g["a"].step_count, g["b"].step_count), (20, 5))
        self.assertEqual(choreo.load(first)["time"].shape, (11,))
        self.assertEqual(choreo.load(second)["time"].shape, (6,))
        self.assertEqual(sorted(os.listdir(self.tmp)), ["first.chrec", "second.chrec", "two_worlds.py"])

    def test_dropped_worlds_release_their_threads_and_memory(self):
        def threads():
            # the world's own workers only: libraries start threads of their own (TBB, under
            # Embree, starts workers when a device is released, as many as the machine has cores)
            names = []
            for task in os.listdir("/proc/self/task"):
                with open(f"/proc/self/task/{task}/comm") as f:
                    names.append(f.read().strip())
            return names.count("choreo-worker")

        def rss_mib():
            with open("/proc/self/status") as f:
                kib = next(int(line.split()[1]) for line in f if line.startswith("VmRSS:"))
            return kib / 1024

        def use_a_world():
            world = choreo.World(dt=0.001, threads=2, ground=None)
            world.add("choreo.particles.spring_chain", name="chain", masses=4)
            world.step(1)
            # the pool really runs: threads=2 is the caller plus one worker
            self.assertEqual(threads(), start_threads + 1)

        # worlds of earlier tests caught in reference cycles go first, so the count is steady
        gc.collect()
        start_threads = threads()
        # the first world loads plugins and fills allocator pools: measure from after it
        use_a_world()
        gc.collect()
        start_rss = rss_mib()
        start_all_threads = len(os.listdir("/proc/self/task"))
        for _ in range(500):
            use_a_world()
        gc.collect()
        self.assertEqual(threads(), start_threads)
        # and the library threads stay a fixed few, not one per world
        self.assertLessEqual(len(os.listdir("/proc/self/task")), start_all_threads + os.cpu_count())
        # before worlds were released: 500 threads and 9.7 MiB more after 500 worlds
        self.assertLess(rss_mib() - start_rss, 5.0)

    def test_scene_error_lists_every_problem_with_lines(self):
        world = choreo.World()
        world.add("choreo.particles.spring_chain", name="a", stifness=3)
        world.add("choreo.particles.spring_chain", name="b", masses=1)
        with self.assertRaises(choreo.SceneError) as err:
            world.run(until=0.1)
        text = str(err.exception)
        this_file = os.path.basename(__file__)
        self.assertIn(this_file, text)
        self.assertIn("did you mean 'stiffness'?", text)
        self.assertIn("parameter 'masses' = 1 is out of range [2, 10000000]", text)
        self.assertIn("2 problems in the scene", text)

    def test_plugins_lists_schemas_as_plain_data(self):
        plugins = {p["id"]: p for p in choreo.plugins()}
        chain = plugins["choreo.particles.spring_chain"]
        self.assertEqual(chain["kind"], "simulator")
        params = {p["name"]: p for p in chain["params"]}
        self.assertEqual(params["stiffness"]["unit"], "N/m")
        self.assertEqual(params["stiffness"]["default"], 100.0)
        self.assertTrue(params["stiffness"]["live"])
        self.assertEqual(params["masses"]["min"], 2)
        for integrator in ("explicit_euler", "semi_implicit_euler", "velocity_verlet", "rk4", "implicit_euler"):
            self.assertEqual(plugins["choreo.integrators." + integrator]["kind"], "integrator")

    def test_per_simulator_integrator(self):
        world = choreo.World(dt=0.001, ground=None)
        a = world.add("choreo.particles.spring_chain", name="a", integrator="choreo.integrators.rk4")
        b = world.add("choreo.particles.spring_chain", name="b", start=(0, 1, 1))
        world.step(200)
        t, h, n = 0.2, 0.001, 200
        # RK4 integrates constant gravity exactly; semi-implicit Euler follows its own closed form
        self.assertAlmostEqual(world.get(a).center_of_mass()[2], 1 - 9.81 * t * t / 2, places=12)
        self.assertAlmostEqual(world.get(b).center_of_mass()[2], 1 - 9.81 * h * h * n * (n + 1) / 2, places=12)

    def _stiff_chains(self, world):
        # a pinned chain of stiff springs swinging under gravity: one Newton iteration per step
        # cannot reach 1e-12 m/s; the second chain keeps the defaults (8 iterations) and converges
        stiff = world.add("choreo.particles.spring_chain", name="stiff", stiffness=1e5, pinned=[0],
                          integrator="choreo.integrators.implicit_euler",
                          integrator_params=dict(newton_iterations=1, tolerance=1e-12))
        calm = world.add("choreo.particles.spring_chain", name="calm", start=(0, 1, 1),
                         integrator="choreo.integrators.implicit_euler",
                         integrator_params=dict(tolerance=1e-9))
        return stiff, calm

    def test_step_report_counts_newton_solves_that_do_not_converge(self):
        world = choreo.World(dt=0.01, ground=None)
        stiff, calm = self._stiff_chains(world)
        self.assertEqual(world.get(stiff).step_report()["steps"], 0)
        world.step(20)
        r = world.get(stiff).step_report()
        self.assertEqual(r["flags"], ["not_converged"])
        self.assertEqual(r["steps"], 20)
        self.assertEqual(r["not_converged_steps"], 20)
        self.assertEqual(r["first_not_converged_step"], 0)
        self.assertEqual(r["first_not_converged_time"], 0.0)
        self.assertEqual(r["newton_iterations"], 20)
        self.assertEqual(r["max_iterations"], 1)
        self.assertEqual(r["tolerance"], 1e-12)
        self.assertGreater(r["max_residual"], 1e-12)
        self.assertEqual(r["last"]["flags"], ["not_converged"])
        ok = world.get(calm).step_report()
        self.assertEqual(ok["flags"], [])
        self.assertEqual(ok["not_converged_steps"], 0)
        self.assertIsNone(ok["first_not_converged_step"])
        self.assertGreater(ok["newton_iterations"], 0)
        self.assertLessEqual(ok["max_residual"], 1e-9)
        self.assertEqual(set(world.step_report()), {"stiff", "calm"})
        self.assertEqual(world.step_report()["stiff"], r)

    def test_step_report_is_for_simulators_only(self):
        world = choreo.World(dt=0.01)
        world.add("choreo.particles.spring_chain", name="chain")
        world.step(2)
        self.assertEqual(set(world.step_report()), {"chain"})
        with self.assertRaises(choreo.SceneError) as e:
            world.get(world.objects()[0]["name"]).step_report()
        self.assertIn("only simulators have one", str(e.exception))

    def test_not_converged_is_logged_once_per_simulator_and_summarised(self):
        from helpers import run_choreo, write_scene
        scene = write_scene(self.tmp, "import choreo\n"
                            "world = choreo.World(dt=0.01, ground=None)\n"
                            "world.add('choreo.particles.spring_chain', name='stiff', stiffness=1e5,"
                            " pinned=[0], integrator='choreo.integrators.implicit_euler',"
                            " integrator_params=dict(newton_iterations=1, tolerance=1e-12))\n"
                            "world.step(20)\n")
        summary = os.path.join(self.tmp, "summary.json")
        r = run_choreo("run", scene, "--quiet", "--summary", summary)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(r.stderr.count("did not converge"), 1, r.stderr)
        self.assertIn("simulator 'stiff' (choreo.particles.spring_chain", r.stderr)
        self.assertIn("integrator choreo.integrators.implicit_euler did not converge at step 0", r.stderr)
        self.assertIn("tolerance 1e-12", r.stderr)
        self.assertIn("raise newton_iterations (now 1)", r.stderr)
        self.assertIn("lower dt (now 0.01 s)", r.stderr)
        import json
        with open(summary) as f:
            objects = json.load(f)["worlds"][0]["objects"]
        report = next(o for o in objects if o["name"] == "stiff")["step_report"]
        self.assertEqual(report["not_converged_steps"], 20)
        self.assertEqual(report["first_not_converged_step"], 0)
        self.assertEqual(report["newton_iterations"], 20)

    def test_unknown_attribute_lists_what_exists(self):
        world, chain = self.chain_world()
        with self.assertRaises(AttributeError) as err:
            world.get(chain).nonexistent
        self.assertIn("center_of_mass", str(err.exception))


if __name__ == "__main__":
    unittest.main()
