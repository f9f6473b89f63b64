"""The host app: run, check, plugins, conformance, --version, progress and the recording of a
run killed with SIGKILL."""

import json
import os
import signal
import subprocess
import time
import unittest

import choreo
from helpers import (CHOREO, SOURCE_DIR, TEST_PLUGINS, TempDirMixin, run_choreo, two_world_scene,
                     write_scene)


class CliTest(TempDirMixin, unittest.TestCase):
    def test_version_names_abi_and_build(self):
        r = run_choreo("--version")
        self.assertEqual(r.returncode, 0)
        self.assertIn(f"ABI version {choreo.ABI_VERSION}", r.stdout)
        self.assertIn("build: ", r.stdout)

    def test_showcase_runs_and_writes_outputs(self):
        rec = os.path.join(self.tmp, "showcase.chrec")
        summary = os.path.join(self.tmp, "summary.json")
        r = run_choreo("run", os.path.join(SOURCE_DIR, "scenes", "showcase.py"), "--record", rec,
                       "--every", "100", "--summary", summary)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("closest head-target distance", r.stdout)
        data = choreo.load(rec)
        self.assertEqual(len(data["time"]), 13333 // 100 + 1)
        self.assertEqual(data["snake"]["positions"].shape[1:], (61, 3))
        with open(summary) as f:
            s = json.load(f)
        names = [o["name"] for o in s["worlds"][0]["objects"]]
        self.assertEqual(names, ["ground", "snake", "field", "wave"])
        self.assertEqual(s["worlds"][0]["steps"], 13333)
        # piped output carries no progress line
        self.assertNotIn("steps/s", r.stderr)

    def test_until_overrides_the_scene(self):
        scene = write_scene(self.tmp, "import choreo\nw = choreo.World(dt=0.01)\n"
                                      "w.add('choreo.particles.spring_chain')\nw.run(until=100)\n"
                                      "print('t=%.2f' % w.time)\n")
        r = run_choreo("run", scene, "--until", "0.5")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("t=0.50", r.stdout)

    def test_scene_that_never_runs_is_run_with_until(self):
        scene = write_scene(self.tmp, "import choreo\nw = choreo.World(dt=0.01)\n"
                                      "w.add('choreo.particles.spring_chain')\n")
        summary = os.path.join(self.tmp, "s.json")
        r = run_choreo("run", scene, "--until", "0.3", "--summary", summary)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(summary) as f:
            self.assertEqual(json.load(f)["worlds"][0]["steps"], 30)

    def test_check_validates_without_stepping(self):
        scene = write_scene(self.tmp, "import choreo\nw = choreo.World(dt=0.01)\n"
                                      "w.add('choreo.particles.spring_chain')\nw.run(until=1e9)\n"
                                      "assert w.step_count == 0\n")
        r = run_choreo("check", scene)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("is valid", r.stdout)

    def test_check_neither_steps_nor_records_any_world(self):
        scene, first, second = two_world_scene(self.tmp)
        r = run_choreo("check", scene)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("steps 0 0", r.stdout)
        self.assertIn("is valid (2 world(s))", r.stdout)
        self.assertFalse(os.path.exists(first) or os.path.exists(second))

    def test_record_takes_over_the_first_world_only(self):
        scene, first, second = two_world_scene(self.tmp)
        rec = os.path.join(self.tmp, "host.chrec")
        summary = os.path.join(self.tmp, "s.json")
        r = run_choreo("run", scene, "--record", rec, "--every", "5", "--summary", summary)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("steps 20 5", r.stdout)
        # the host's path and rate win for the first world; the second records as the script says
        self.assertEqual(choreo.load(rec)["time"].shape, (5,))
        self.assertIn("a", choreo.load(rec))
        self.assertFalse(os.path.exists(first))
        self.assertEqual(choreo.load(second)["time"].shape, (6,))
        with open(summary) as f:
            self.assertEqual([w["steps"] for w in json.load(f)["worlds"]], [20, 5])

    def test_plugins_json_and_describe(self):
        r = run_choreo("plugins", "--json")
        self.assertEqual(r.returncode, 0, r.stderr)
        ids = {f["id"]: f for f in json.loads(r.stdout)}
        self.assertIn("choreo.environments.ground", ids)
        # one serialiser: the Python listing equals the JSON listing whole, every field of every
        # parameter of every shipped factory (they once disagreed on ENUM choices and OBJECT kinds)
        self.assertEqual(choreo.plugins(), json.loads(r.stdout))
        wave = {p["name"]: p for p in ids["choreo.spring_mesh.muscle_wave"]["params"]}
        self.assertEqual(wave["gait"]["choices"], ["auto", "undulation", "rectilinear"])
        self.assertEqual(wave["target"]["object_kind"], "simulator")
        self.assertTrue(wave["target"]["required"])
        self.assertEqual(wave["period"]["default"], 20)
        worm = {p["name"]: p for p in ids["choreo.spring_mesh.worm"]["params"]}
        self.assertEqual(worm["stiffness"]["default"], 0.5)  # the preset's, not the snake's 4
        r = run_choreo("plugins", "--describe", "choreo.particles.spring_chain")
        self.assertEqual(r.returncode, 0)
        self.assertIn("stiffness : real [N/m] = 100", r.stdout)
        self.assertIn("LIVE", r.stdout)
        r = run_choreo("plugins", "--verbose")
        self.assertIn("loaded   ", r.stdout)

    def test_conformance_passes_on_shipped_plugins(self):
        plugins = os.path.join(os.environ["CHOREO_BUILD_DIR"], "plugins", "particles.so")
        r = run_choreo("conformance", plugins)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertIn("PASS live choreo.particles.spring_chain", r.stdout)
        self.assertRegex(r.stdout, r"\n9 passed, 0 failed\n")

    def test_conformance_reports_a_crashing_plugin_and_survives(self):
        r = run_choreo("conformance", os.path.join(TEST_PLUGINS, "faulty.so"))
        self.assertEqual(r.returncode, 1)
        self.assertIn("crashed with signal 11", r.stdout)
        self.assertIn("create choreo_test.faulty.throwing: creating with the defaults", r.stdout)
        self.assertIn("finite choreo_test.faulty.nan", r.stdout)
        self.assertRegex(r.stdout, r"\d+ passed, \d+ failed\n$")

    def test_killed_run_keeps_every_completed_frame(self):
        rec = os.path.join(self.tmp, "killed.chrec")
        scene = write_scene(self.tmp, "import choreo\nw = choreo.World(dt=0.001)\n"
                                      "w.add('choreo.particles.spring_chain', masses=2000)\n"
                                      "w.run(until=1e6)\n")
        env = dict(os.environ)
        env.pop("CHOREO_PLUGIN_PATH", None)
        proc = subprocess.Popen([CHOREO, "run", scene, "--record", rec, "--every", "5"], env=env,
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        try:
            deadline = time.time() + 60
            while time.time() < deadline:
                if os.path.exists(rec) and os.path.getsize(rec) > 2_000_000:
                    break
                time.sleep(0.05)
        finally:
            proc.send_signal(signal.SIGKILL)
            proc.wait()
        self.assertEqual(proc.returncode, -signal.SIGKILL)
        data = choreo.load(rec)
        frames = len(data["time"])
        self.assertGreater(frames, 5)
        # frames are consecutive samples every 5 steps
        self.assertAlmostEqual(data["time"][1] - data["time"][0], 0.005, places=12)
        self.assertEqual(data["spring_chain"]["positions"].shape, (frames, 2000, 3))

    def test_progress_shows_on_a_terminal(self):
        import pty
        scene = write_scene(self.tmp, "import choreo\nw = choreo.World(dt=0.001)\n"
                                      "w.add('choreo.particles.spring_chain', masses=5000)\n"
                                      "w.run(until=3)\n")
        pid, fd = pty.fork()
        if pid == 0:
            os.execv(CHOREO, [CHOREO, "run", scene])
        out = b""
        while True:
            try:
                chunk = os.read(fd, 4096)
            except OSError:
                break
            if not chunk:
                break
            out += chunk
        os.waitpid(pid, 0)
        self.assertIn(b"steps/s", out)
        self.assertIn(b"ETA", out)


if __name__ == "__main__":
    unittest.main()
