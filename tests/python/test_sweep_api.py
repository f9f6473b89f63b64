"""Parameter sweeps: the scene API (sweep_param, report), run_point, the designs, resume, failing
points, a LocalCluster against the calling process, and `choreo sweep` end to end.

The tiny scene data/sweep_tiny.py reports `scaled` = gain × level (× -1 with flip), so converted
values are checked exactly; `field_x` sums the x of an obstacle field placed from the world seed,
so it tells seeds apart; `runs` counts the scene's runs through a counter file."""

import contextlib
import io
import os
import runpy
import unittest

import pandas

import choreo
from helpers import TempDirMixin, run_choreo, write_scene

SCENE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "data", "sweep_tiny.py")
GRID = {"gain": [1.0, 2.0], "level": [1, 3]}


def _counting(directory):
    """Points the scene's run counter at a fresh file; returns its path."""
    path = os.path.join(directory, "runs.txt")
    os.environ["CHOREO_SWEEP_COUNTER"] = path
    return path


def _runs(path):
    if not os.path.exists(path):
        return 0
    with open(path) as f:
        return len(f.readlines())


class SceneApiTest(TempDirMixin, unittest.TestCase):
    def tearDown(self):
        os.environ.pop("CHOREO_SWEEP_COUNTER", None)
        super().tearDown()

    def test_alone_sweep_param_is_the_default_and_report_prints(self):
        out = io.StringIO()
        with contextlib.redirect_stdout(out):
            self.assertEqual(choreo.sweep_param("period", 20.0), 20.0)
            self.assertEqual(choreo.sweep_param("seed", 7), 7)
            choreo.report(speed=0.25, turns=3)
        self.assertEqual(out.getvalue(), "report: speed = 0.25, turns = 3\n")
        self.assertEqual(choreo.last_report()["speed"], 0.25)
        self.assertIsInstance(choreo.last_report()["turns"], float)

    def test_report_rejects_a_non_number_naming_the_metric(self):
        with self.assertRaises(choreo.SweepError) as e:
            choreo.report(speed="fast")
        self.assertIn("metric 'speed' = 'fast' is not a number", str(e.exception))
        with self.assertRaises(choreo.SweepError) as e:
            choreo.report(status=1.0)
        self.assertIn("'status'", str(e.exception))

    def test_point_values_convert_to_the_default_type(self):
        # text, as the command line gives it: "2" → float 2.0, "3" → int 3, "yes" → True
        row = choreo.run_point(SCENE, {"gain": "2", "level": "3", "flip": "yes"}, seed=1)
        self.assertEqual(row["status"], "ok", row["error"])
        self.assertEqual(row["scaled"], -6.0)
        self.assertEqual(row["seed_seen"], 1.0)
        self.assertEqual(row["gain"], "2")  # the row keeps the value as given
        self.assertEqual(list(row)[:3], ["gain", "level", "flip"])
        self.assertEqual(list(row)[-3:], ["wall_time", "status", "error"])
        self.assertEqual(row["error"], "")
        self.assertGreater(row["wall_time"], 0.0)

    def test_a_value_that_does_not_convert_fails_the_point_naming_it(self):
        row = choreo.run_point(SCENE, {"gain": "fast"})
        self.assertEqual(row["status"], "failed")
        self.assertIn("sweep parameter 'gain' = 'fast' does not convert to float", row["error"])
        row = choreo.run_point(SCENE, {"level": 2.5})
        self.assertIn("'level' = 2.5 does not convert to int", row["error"])
        row = choreo.run_point(SCENE, {"flip": "maybe"})
        self.assertIn("'flip' = 'maybe' does not convert to bool", row["error"])

    def test_scene_stdout_is_captured(self):
        out = io.StringIO()
        with contextlib.redirect_stdout(out):
            row = choreo.run_point(SCENE, {})
        self.assertEqual(row["status"], "ok", row["error"])
        self.assertEqual(out.getvalue(), "")

    def test_seed_reaches_the_world(self):
        a = choreo.run_point(SCENE, {}, seed=0)
        b = choreo.run_point(SCENE, {}, seed=1)
        again = choreo.run_point(SCENE, {}, seed=1)
        # the obstacle field is placed from the world seed: another seed, another field
        self.assertNotEqual(a["field_x"], b["field_x"])
        # the same seed gives the same numbers to the bit
        self.assertEqual(b["field_x"], again["field_x"])
        self.assertEqual(b["chain_z"], again["chain_z"])
        # run alone, World() keeps its old default seed 0
        with contextlib.redirect_stdout(io.StringIO()):
            runpy.run_path(SCENE, run_name="__main__")
        self.assertEqual(choreo.last_report()["field_x"], a["field_x"])

    def test_an_explicit_world_seed_wins_over_the_point(self):
        scene = write_scene(self.tmp, """import choreo
w = choreo.World(dt=0.01, ground=None, seed=5)
w.add("choreo.obstacles.field", name="field", count=4, region_min=[0, 0], region_max=[10, 10])
w.check()
choreo.report(x=float(w.get("field").obstacles()[:, 0].sum()))
""")
        rows = [choreo.run_point(scene, {}, seed=s) for s in (0, 1)]
        self.assertEqual(rows[0]["status"], "ok", rows[0]["error"])
        self.assertEqual(rows[0]["x"], rows[1]["x"])

    def test_undeclared_param_fails_the_point_listing_the_declared(self):
        row = choreo.run_point(SCENE, {"gian": 2.0})
        self.assertEqual(row["status"], "failed")
        self.assertIn("sweep parameter 'gian' is never declared", row["error"])
        self.assertIn("it declares: gain, level, mode, flip, seed", row["error"])
        # a sweep stops at the first point instead of failing every one
        counter = _counting(self.tmp)
        with self.assertRaises(choreo.SweepError) as e:
            choreo.sweep(SCENE, params={"gian": [1.0, 2.0, 3.0]}, workers=0)
        self.assertIn("'gian'", str(e.exception))
        self.assertEqual(_runs(counter), 1)

    def test_record_writes_the_first_world(self):
        rec = os.path.join(self.tmp, "p.chrec")
        row = choreo.run_point(SCENE, {}, record=rec)
        self.assertEqual(row["status"], "ok", row["error"])
        data = choreo.load(rec)
        # 0.05 s at dt 0.01 recorded every step: the start and 5 steps
        self.assertEqual(len(data["time"]), 6)
        self.assertIn("chain", data)


class DesignTest(unittest.TestCase):
    def test_grid_order_is_the_design_then_seeds_innermost(self):
        table = choreo.sweep(SCENE, params=GRID, seeds=2, workers=0)
        self.assertEqual(len(table), 8)
        self.assertEqual(list(table.columns[:4]), ["gain", "level", "seed", "repeat"])
        self.assertEqual(list(table.columns[-3:]), ["wall_time", "status", "error"])
        self.assertEqual(list(table["gain"]), [1.0] * 4 + [2.0] * 4)
        self.assertEqual(list(table["level"]), [1, 1, 3, 3] * 2)
        self.assertEqual(list(table["seed"]), [0, 1] * 4)
        self.assertEqual(list(table["scaled"]), [g * lv for g, lv in zip(table.gain, table.level)])
        self.assertTrue((table["status"] == "ok").all())

    def test_values_may_be_an_array_or_one_value(self):
        import numpy
        table = choreo.sweep(SCENE, params={"gain": numpy.array([1.5, 2.5]), "level": 2},
                             workers=0)
        self.assertEqual(list(table["scaled"]), [3.0, 5.0])
        self.assertIsInstance(table["gain"].tolist()[0], float)

    def test_seed_list_and_repeats(self):
        table = choreo.sweep(SCENE, params={"gain": [1.0]}, seeds=[4, 9], repeats=2, workers=0)
        self.assertEqual(list(table["seed"]), [4, 9, 4, 9])
        self.assertEqual(list(table["repeat"]), [0, 0, 1, 1])
        # a repeat of the same seed is the same deterministic world
        self.assertEqual(table["field_x"][0], table["field_x"][2])

    def test_random_design_is_reproducible_and_in_range(self):
        params = {"gain": [0.5, 4.0], "level": [1, 10]}
        a = choreo.sweep(SCENE, params=params, design="random", samples=6, workers=0)
        b = choreo.sweep(SCENE, params=params, design="random", samples=6, workers=0)
        self.assertEqual(len(a), 6)
        pandas.testing.assert_frame_equal(a.drop(columns="wall_time"), b.drop(columns="wall_time"))
        self.assertTrue(a["gain"].between(0.5, 4.0).all())
        self.assertTrue(a["level"].between(1, 10).all())
        self.assertTrue(all(isinstance(v, int) for v in a["level"].tolist()))
        self.assertGreater(a["gain"].nunique(), 1)
        with self.assertRaises(choreo.SweepError):
            choreo.sweep(SCENE, params=params, design="random", workers=0)

    def test_list_design_from_a_frame(self):
        points = pandas.DataFrame({"gain": [3.0, 0.5], "level": [2, 4]})
        table = choreo.sweep(SCENE, design=points, seeds=1, workers=0)
        self.assertEqual(list(table["scaled"]), [6.0, 2.0])

    def test_record_needs_an_output_folder(self):
        with self.assertRaises(choreo.SweepError) as e:
            choreo.sweep(SCENE, params={"gain": [1.0]}, workers=0, record=True)
        self.assertIn("give out=DIR", str(e.exception))

    def test_reserved_names_cannot_be_swept(self):
        with self.assertRaises(choreo.SweepError) as e:
            choreo.sweep(SCENE, params={"seed": [1, 2]}, workers=0)
        self.assertIn("seeds=", str(e.exception))


class OutputTest(TempDirMixin, unittest.TestCase):
    def tearDown(self):
        os.environ.pop("CHOREO_SWEEP_COUNTER", None)
        super().tearDown()

    def test_list_design_from_csv(self):
        path = os.path.join(self.tmp, "points.csv")
        pandas.DataFrame({"gain": [3.0, 0.5], "level": [2, 4]}).to_csv(path, index=False)
        table = choreo.sweep(SCENE, design=path, seeds=2, workers=0)
        self.assertEqual(list(table["scaled"]), [6.0, 6.0, 2.0, 2.0])

    def test_failing_point_is_reported_and_the_rest_finish(self):
        out = os.path.join(self.tmp, "res")
        table = choreo.sweep(SCENE, params={"gain": [1.0, 2.0], "mode": ["calm", "boom"]},
                             seeds=1, workers=0, out=out)
        self.assertEqual(list(table["status"]), ["ok", "failed", "ok", "failed"])
        failed = table[table["status"] == "failed"]
        self.assertTrue(failed["error"].str.contains("RuntimeError: boom at gain").all())
        self.assertTrue(failed["error"].str.contains("sweep_tiny.py\", line").all())
        self.assertEqual(list(table.loc[table.status == "ok", "scaled"]), [2.0, 4.0])
        with open(os.path.join(out, "failures.txt")) as f:
            text = f.read()
        self.assertIn("point gain = 2.0, mode = 'boom', seed = 0, repeat = 0", text)
        self.assertIn("RuntimeError: boom at gain 2.0", text)
        on_disk = pandas.read_csv(os.path.join(out, "results.csv"), keep_default_na=False)
        self.assertEqual(list(on_disk["status"]), list(table["status"]))
        pickled = pandas.read_pickle(os.path.join(out, "results.pkl"))
        pandas.testing.assert_frame_equal(pickled, table)
        for name in ("scaled_vs_gain.png", "field_x_vs_mode.png"):
            self.assertTrue(os.path.getsize(os.path.join(out, "plots", name)) > 1000, name)

    def test_resume_skips_finished_points_and_reruns_failed_ones(self):
        out = os.path.join(self.tmp, "res")
        counter = _counting(self.tmp)
        params = {"gain": [1.0, 2.0], "mode": ["calm", "boom"]}
        first = choreo.sweep(SCENE, params=params, seeds=2, workers=0, out=out)
        self.assertEqual(_runs(counter), 4)  # boom raises before the counter
        second = choreo.sweep(SCENE, params=params, seeds=2, workers=0, out=out)
        self.assertEqual(_runs(counter), 4)  # the 4 ok points are not run again
        self.assertEqual(list(second["status"]), list(first["status"]))
        ok = first["status"] == "ok"
        pandas.testing.assert_frame_equal(
            first[ok].drop(columns=["wall_time", "error"]).reset_index(drop=True),
            second[ok].drop(columns=["wall_time", "error"]).reset_index(drop=True),
            check_dtype=False)
        # a grown design runs only its new points
        params["gain"].append(3.0)
        third = choreo.sweep(SCENE, params=params, seeds=2, workers=0, out=out)
        self.assertEqual(_runs(counter), 6)
        self.assertEqual(len(third), 12)

    def test_record_writes_one_recording_per_point(self):
        out = os.path.join(self.tmp, "res")
        choreo.sweep(SCENE, params={"gain": [1.0, 2.0]}, seeds=1, workers=0, out=out, record=True)
        names = sorted(os.listdir(os.path.join(out, "recordings")))
        self.assertEqual(names, ["gain=1.0_seed=0_repeat=0.chrec",
                                 "gain=2.0_seed=0_repeat=0.chrec"])
        data = choreo.load(os.path.join(out, "recordings", names[0]))
        self.assertEqual(len(data["time"]), 6)


class LocalClusterTest(TempDirMixin, unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        from distributed import Client, LocalCluster
        # one cluster for the class, as a notebook would hold it
        cls.cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                   dashboard_address=":0", host="127.0.0.1", silence_logs=40)
        cls.client = Client(cls.cluster)

    @classmethod
    def tearDownClass(cls):
        cls.client.close()
        cls.cluster.close()

    def test_an_existing_client_gives_the_table_of_the_calling_process(self):
        serial = choreo.sweep(SCENE, params=GRID, seeds=3, workers=0)
        remote = choreo.sweep(SCENE, params=GRID, seeds=3, client=self.client)
        pandas.testing.assert_frame_equal(serial.drop(columns="wall_time"),
                                          remote.drop(columns="wall_time"), check_exact=True)
        # the points ran in the two worker processes, not here
        self.assertEqual(len(self.client.scheduler_info()["workers"]), 2)
        # the client is the caller's: still usable after the sweep
        self.assertEqual(self.client.submit(sum, [1, 2], pure=False).result(), 3)

    def test_a_point_listed_twice_fills_both_rows(self):
        # one key, one task: both rows of the design get its result
        points = pandas.DataFrame({"gain": [3.0, 0.5, 3.0], "level": [2, 4, 2]})
        table = choreo.sweep(SCENE, design=points, seeds=1, client=self.client)
        self.assertEqual(list(table["scaled"]), [6.0, 2.0, 6.0])
        self.assertEqual(list(table["status"]), ["ok"] * 3)

    def test_two_workers_give_the_table_of_the_calling_process(self):
        points = dict(GRID, mode=["calm", "boom"])
        serial = choreo.sweep(SCENE, params=points, seeds=2, workers=0)
        parallel = choreo.sweep(SCENE, params=points, seeds=2, workers=2)
        self.assertEqual(len(parallel), 16)
        # every metric to the bit, in the same order; tracebacks name the same scene line
        pandas.testing.assert_frame_equal(serial.drop(columns=["wall_time", "error"]),
                                          parallel.drop(columns=["wall_time", "error"]),
                                          check_exact=True)
        self.assertTrue(
            (serial["error"].str.len() > 0).equals(parallel["error"].str.len() > 0))


class CliTest(TempDirMixin, unittest.TestCase):
    def test_all_ok_exits_0_and_writes_the_files(self):
        out = os.path.join(self.tmp, "res")
        r = run_choreo("sweep", SCENE, "--param", "gain=1,2.5", "--param", "level=2",
                       "--seeds", "2", "--workers", "2", "--record", "-o", out, timeout=120)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("sweep: 4 points, 4 ok, 0 failed", r.stdout)
        table = pandas.read_csv(os.path.join(out, "results.csv"))
        self.assertEqual(list(table["scaled"]), [2.0, 2.0, 5.0, 5.0])
        self.assertEqual(list(table["seed"]), [0, 1, 0, 1])
        self.assertTrue(os.path.exists(os.path.join(out, "results.pkl")))
        self.assertTrue(os.path.exists(os.path.join(out, "plots", "scaled_vs_gain.png")))
        self.assertEqual(len(os.listdir(os.path.join(out, "recordings"))), 4)
        # the same command again finds every point done
        counter = os.path.join(self.tmp, "runs.txt")
        r = run_choreo("sweep", SCENE, "--param", "gain=1,2.5", "--param", "level=2",
                       "--seeds", "2", "--workers", "0", "-o", out,
                       env={"CHOREO_SWEEP_COUNTER": counter})
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(_runs(counter), 0)

    def test_a_failed_point_exits_1(self):
        out = os.path.join(self.tmp, "res")
        r = run_choreo("sweep", SCENE, "--param", "mode=calm,boom", "--workers", "0", "-o", out)
        self.assertEqual(r.returncode, 1, r.stderr)
        self.assertIn("1 failed", r.stdout)
        with open(os.path.join(out, "failures.txt")) as f:
            self.assertIn("RuntimeError: boom", f.read())

    def test_list_and_random_designs(self):
        points = os.path.join(self.tmp, "points.csv")
        with open(points, "w") as f:
            f.write("gain,level\n2,3\n0.5,2\n")
        r = run_choreo("sweep", SCENE, "--design", "list", points, "--workers", "0", "-o",
                       os.path.join(self.tmp, "a"))
        self.assertEqual(r.returncode, 0, r.stderr)
        table = pandas.read_csv(os.path.join(self.tmp, "a", "results.csv"))
        self.assertEqual(list(table["scaled"]), [6.0, 1.0])
        r = run_choreo("sweep", SCENE, "--param", "gain=1,3", "--design", "random", "3",
                       "--workers", "0", "-o", os.path.join(self.tmp, "b"))
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(len(pandas.read_csv(os.path.join(self.tmp, "b", "results.csv"))), 3)

    def test_usage_errors_exit_2_naming_option_and_value(self):
        out = os.path.join(self.tmp, "res")
        cases = [
            (["--param", "gain"], "--param 'gain' must be NAME=V1,V2,..."),
            (["--param", "gain=1", "--seeds", "two"], "--seeds 'two' must be a whole number ≥ 1"),
            (["--param", "gain=1", "--design", "random", "x"], "--design random 'x'"),
            (["--param", "gain=1", "--design", "lattice"], "--design 'lattice' must be grid"),
            (["--design", "list", "nope.csv"], "--design list 'nope.csv': no such file"),
            (["--param", "gian=1,2"], "sweep parameter 'gian' is never declared"),
        ]
        for extra, message in cases:
            r = run_choreo("sweep", SCENE, *extra, "--workers", "0", "-o", out)
            self.assertEqual(r.returncode, 2, (extra, r.stderr))
            self.assertIn(message, r.stderr, extra)
        r = run_choreo("sweep", os.path.join(self.tmp, "missing.py"), "-o", out)
        self.assertEqual(r.returncode, 2)
        self.assertIn("missing.py' does not exist", r.stderr)
        r = run_choreo("sweep", SCENE, "--param", "gain=1")
        self.assertEqual(r.returncode, 2)
        self.assertIn("-o", r.stderr)
        r = run_choreo("sweep", "--help")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("--param NAME=V1,V2,...", r.stdout)
        self.assertIn("sweep SCENE.py --param", run_choreo("--help").stderr)


if __name__ == "__main__":
    unittest.main()
