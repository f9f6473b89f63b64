"""Bad input through the host app: each gives a clear message (asserted by substring), a
non-zero exit and no crash, and frames recorded before a fault survive."""

import os
import shutil
import signal
import unittest

import choreo
from helpers import TEST_PLUGINS, TempDirMixin, run_choreo, write_scene

HEADER = "import choreo\nworld = choreo.World(dt=0.01)\n"


class BadInputTest(TempDirMixin, unittest.TestCase):
    def run_scene(self, body, *args, env=None):
        scene = write_scene(self.tmp, HEADER + body)
        r = run_choreo("run", scene, *args, env=env)
        # never a crash: a signal shows as a negative return code
        self.assertGreater(r.returncode, 0, "expected a clean failure, got " + str(r.returncode) + r.stderr)
        return r

    def test_typo_in_parameter_name(self):
        r = self.run_scene("world.add('choreo.particles.spring_chain', stifness=3)\nworld.run(until=1)\n")
        self.assertIn("scene.py:3: object 'spring_chain'", r.stderr)
        self.assertIn("unknown parameter 'stifness'; did you mean 'stiffness'?", r.stderr)

    def test_out_of_range_value(self):
        r = self.run_scene("world.add('choreo.particles.spring_chain', stiffness=-4)\nworld.run(until=1)\n")
        self.assertIn("parameter 'stiffness' = -4 is out of range [1e-09, 1000000000000] (unit N/m)", r.stderr)

    def test_wrong_type(self):
        r = self.run_scene("world.add('choreo.particles.spring_chain', masses='ten')\nworld.run(until=1)\n")
        self.assertIn("parameter 'masses' = 'ten' has the wrong type: expected an integer, got string", r.stderr)

    def test_every_problem_in_one_report(self):
        r = self.run_scene("world.add('choreo.particles.spring_chain', stifness=3)\n"
                           "world.add('choreo.particles.spring_chain', masses=0, mass=-1)\n"
                           "world.run(until=1)\n")
        self.assertIn("scene.py:3:", r.stderr)
        self.assertIn("scene.py:4:", r.stderr)
        self.assertIn("3 problems in the scene; no object was created", r.stderr)

    def test_unknown_plugin_id(self):
        r = self.run_scene("world.add('choreo.particles.spring_chian')\nworld.run(until=1)\n")
        self.assertIn("unknown plugin id 'choreo.particles.spring_chian'; did you mean 'choreo.particles.spring_chain'?", r.stderr)

    def test_a_file_that_is_not_a_plugin(self):
        bogus = os.path.join(self.tmp, "bogus.so")
        with open(bogus, "w") as f:
            f.write("not a shared library\n")
        r = run_choreo("plugins", env={"CHOREO_PLUGIN_PATH": bogus})
        self.assertEqual(r.returncode, 0)
        self.assertIn(f"rejected {bogus}: cannot be loaded", r.stderr)
        r = run_choreo("conformance", bogus)
        self.assertEqual(r.returncode, 2)
        self.assertIn("cannot be loaded", r.stdout)
        r = run_choreo("plugins", env={"CHOREO_PLUGIN_PATH": os.path.join(TEST_PLUGINS, "not_a_plugin.so")})
        self.assertIn("not a Choreo plugin: it has no 'choreo_plugin_entry' symbol", r.stderr)

    def test_plugin_built_with_another_abi_version(self):
        plugin = os.path.join(TEST_PLUGINS, "abi_mismatch.so")
        r = run_choreo("plugins", env={"CHOREO_PLUGIN_PATH": plugin})
        self.assertIn(f"ABI version mismatch: plugin=999 host={choreo.ABI_VERSION}", r.stderr)
        # a scene that wants it is told why it is missing
        r = self.run_scene("world.add('choreo_test.abi.idle')\nworld.run(until=1)\n",
                           env={"CHOREO_PLUGIN_PATH": plugin})
        self.assertIn("unknown plugin id 'choreo_test.abi.idle'", r.stderr)
        self.assertIn("ABI version mismatch: plugin=999", r.stderr)

    def test_plugin_that_throws_in_create(self):
        r = self.run_scene("world.add('choreo_test.faulty.throwing', name='angry')\nworld.run(until=1)\n",
                           env={"CHOREO_PLUGIN_PATH": TEST_PLUGINS})
        self.assertIn("scene.py:3: object 'angry' (choreo_test.faulty.throwing, plugin 0.0.1): create failed: "
                      "deliberate failure in create", r.stderr)

    def test_python_syntax_error_shows_file_and_line(self):
        r = self.run_scene("world.add('choreo.particles.spring_chain'\nworld.run(until=1)\n")
        self.assertIn("scene.py", r.stderr)
        self.assertIn("SyntaxError", r.stderr)
        self.assertRegex(r.stderr, r'line [34]')

    def test_python_exception_shows_traceback(self):
        r = self.run_scene("x = 1 / 0\n")
        self.assertIn("ZeroDivisionError", r.stderr)
        self.assertIn('scene.py", line 3', r.stderr)

    def test_simulator_that_produces_nan_keeps_the_recording(self):
        rec = os.path.join(self.tmp, "nan.chrec")
        r = self.run_scene("world.add('choreo_test.faulty.nan', name='bad', nan_after=0.2)\n"
                           "world.run(until=1)\n", "--record", rec,
                           env={"CHOREO_PLUGIN_PATH": TEST_PLUGINS})
        self.assertIn("simulator 'bad' (choreo_test.faulty.nan, plugin 0.0.1) produced a non-finite value "
                      "at step 20", r.stderr)
        data = choreo.load(rec)
        self.assertEqual(len(data["time"]), 21)
        self.assertAlmostEqual(data["time"][-1], 0.2, places=12)

    def test_an_int_thrown_on_a_worker_thread_is_reported_and_keeps_the_recording(self):
        rec = os.path.join(self.tmp, "throw.chrec")
        scene = write_scene(self.tmp, "import choreo\nworld = choreo.World(dt=0.01, threads=2)\n"
                            "world.add('choreo.particles.spring_chain', name='ok')\n"
                            "world.add('choreo_test.faulty.throw_int', name='bad', throw_after=0.205)\n"
                            "world.run(until=1)\n")
        r = run_choreo("run", scene, "--record", rec, env={"CHOREO_PLUGIN_PATH": TEST_PLUGINS})
        self.assertGreater(r.returncode, 0, "expected a clean failure, got " + str(r.returncode) + r.stderr)
        self.assertIn("simulator 'bad' (choreo_test.faulty.throw_int, plugin 0.0.1): its step threw at "
                      "step 21 an exception not derived from std::exception", r.stderr)
        data = choreo.load(rec)
        self.assertEqual(len(data["time"]), 22)

    def test_a_handle_of_another_world_is_refused(self):
        r = self.run_scene("other = choreo.World(dt=0.01)\n"
                           "chain = other.add('choreo.particles.spring_chain', name='c')\n"
                           "world.add('choreo.particles.spring_chain', name='c')\n"
                           "world.get(chain)\n")
        self.assertIn("stale object handle", r.stderr)
        self.assertIn("it belongs to another world", r.stderr)

    def test_missing_scene_and_bad_options(self):
        r = run_choreo("run", os.path.join(self.tmp, "missing.py"))
        self.assertEqual(r.returncode, 1)
        self.assertIn("does not exist", r.stderr)
        r = run_choreo("run", "x.py", "--until", "soon")
        self.assertEqual(r.returncode, 2)
        self.assertIn("--until needs a non-negative time", r.stderr)
        r = run_choreo("frobnicate")
        self.assertEqual(r.returncode, 2)
        self.assertIn("unknown command 'frobnicate'", r.stderr)

    def test_unwritable_recording_path(self):
        r = self.run_scene("world.add('choreo.particles.spring_chain')\nworld.run(until=1)\n",
                           "--record", "/nonexistent-dir/x.chrec")
        self.assertIn("cannot write recording '/nonexistent-dir/x.chrec': No such file or directory", r.stderr)

    def test_bad_world_settings(self):
        scene = write_scene(self.tmp, "import choreo\nworld = choreo.World(dt=-1)\n")
        r = run_choreo("run", scene)
        self.assertEqual(r.returncode, 1)
        self.assertIn("scene.py:2: World: dt = -1 s is not allowed", r.stderr)

    def test_missing_target(self):
        r = self.run_scene("world.add('choreo.particles.spring_chain', name='c')\n"
                           "world.get('d')\n")
        self.assertIn("no object named 'd' in the scene", r.stderr)


if __name__ == "__main__":
    unittest.main()
