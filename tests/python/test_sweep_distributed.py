"""Parameter sweeps on a real Dask cluster (issue 17, item 6): a scheduler and two workers started
as `dask scheduler` and `dask worker` processes on loopback, a 12-point sweep of the snake's wave
period (scenes/studies/snake_period.py through tests/python/data/counted_snake.py, four cycles a
point) checked against the same points run serially in this process, to the bit; a worker killed
mid-sweep; and a `choreo sweep` client interrupted mid-sweep and run again."""

import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time
import unittest

import pandas as pd

import choreo
from helpers import CHOREO, SOURCE_DIR

DASK = shutil.which("dask")
SCENE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "data", "counted_snake.py")
PERIODS = [8.0 + 2.0 * i for i in range(12)]
# four wave cycles keep a point near 0.1-0.2 s, so a kill or an interrupt lands mid-sweep
PARAMS = {"period": PERIODS, "cycles": [4.0]}
METRICS = ["speed", "path_speed", "contact_fraction", "lateral_drift"]
START_TIMEOUT = 30.0


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def bits(frame):
    """The table's point columns and metrics, floats as their exact hex text, row by row."""
    columns = ["period", "cycles", "seed", "repeat", *METRICS]
    return [tuple(v.hex() if isinstance(v, float) else v for v in row)
            for row in frame[columns].itertuples(index=False, name=None)]


def wait_for(condition, timeout, what):
    deadline = time.monotonic() + timeout
    while not condition():
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out after {timeout} s waiting for {what}")
        time.sleep(0.05)


def csv_rows(path):
    try:
        return len(pd.read_csv(path))
    except (FileNotFoundError, pd.errors.EmptyDataError):
        return 0


_serial = []


def serial_reference():
    """The 12 points run one by one in this process (workers=0), computed once."""
    if not _serial:
        _serial.append(choreo.sweep(SCENE, params=PARAMS, workers=0, progress=False))
    return _serial[0]


class SerialReferenceTest(unittest.TestCase):
    def test_the_reference_is_a_moving_snake_that_differs_between_points(self):
        serial = serial_reference()
        self.assertEqual(list(serial["status"]), ["ok"] * len(PERIODS), serial["error"])
        self.assertEqual(list(serial["period"]), PERIODS)
        self.assertTrue((serial["path_speed"] > 0.0).all(), serial)
        self.assertEqual(len(set(serial["path_speed"])), len(PERIODS), serial)


@unittest.skipIf(DASK is None, "the dask CLI (python3-distributed) is not installed")
class DistributedSweepTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.serial = serial_reference()

    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="choreo_sweep_test_")
        self.addCleanup(shutil.rmtree, self.tmp, ignore_errors=True)
        self.log = os.path.join(self.tmp, "runs.log")
        self.env = dict(os.environ, CHOREO_SWEEP_TEST_LOG=self.log)
        self.env.pop("CHOREO_PLUGIN_PATH", None)
        self.address = f"tcp://127.0.0.1:{free_port()}"
        self.spawn("scheduler", [DASK, "scheduler", "--host", "127.0.0.1", "--port",
                                 self.address.rsplit(":", 1)[1], "--no-dashboard"])
        self.workers = [self.spawn(f"worker{i}", [
            DASK, "worker", self.address, "--nthreads", "1", "--nworkers", "1", "--no-dashboard",
            "--local-directory", os.path.join(self.tmp, f"worker{i}")]) for i in range(2)]
        from dask.distributed import Client
        self.client = Client(self.address, timeout=START_TIMEOUT)
        self.addCleanup(self.client.close)
        self.client.wait_for_workers(2, timeout=START_TIMEOUT)

    def spawn(self, name, argv):
        """Starts a process in a session of its own (a worker's nanny and worker process die
        together) and registers its killing, so a failing test leaves nothing behind."""
        out = open(os.path.join(self.tmp, f"{name}.log"), "w")
        self.addCleanup(out.close)
        process = subprocess.Popen(argv, stdout=out, stderr=subprocess.STDOUT, env=self.env,
                                   cwd=self.tmp, start_new_session=True,
                                   stdin=subprocess.DEVNULL)
        self.addCleanup(self.kill, process)
        return process

    @staticmethod
    def kill(process):
        try:
            os.killpg(process.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        process.wait()

    def runs(self):
        try:
            with open(self.log) as f:
                return f.read().splitlines()
        except FileNotFoundError:
            return []

    def assert_equals_serial(self, frame):
        self.assertEqual(list(frame["status"]), ["ok"] * len(PERIODS),
                         "\n".join(map(str, frame["error"])))
        self.assertEqual(bits(frame), bits(self.serial))

    def test_two_workers_match_the_serial_run_to_the_bit(self):
        frame = choreo.sweep(SCENE, params=PARAMS, client=self.client, progress=False)
        self.assert_equals_serial(frame)
        # both workers took part: each run logs its worker's process id
        self.assertEqual(len({line.split()[0] for line in self.runs()}), 2, self.runs())

    def test_a_worker_killed_mid_sweep_loses_and_repeats_nothing(self):
        out = os.path.join(self.tmp, "killed")
        result = {}

        def sweep():
            try:
                result["frame"] = choreo.sweep(SCENE, params=PARAMS, client=self.client, out=out,
                                               progress=False)
            except BaseException as e:  # reported below, on the test's thread
                result["error"] = e

        thread = threading.Thread(target=sweep, daemon=True)
        thread.start()
        wait_for(lambda: csv_rows(os.path.join(out, "results.csv")) >= 1 or not thread.is_alive(),
                 60, "the first result")
        self.kill(self.workers[0])
        killed_at = csv_rows(os.path.join(out, "results.csv"))
        thread.join(120)
        self.assertFalse(thread.is_alive(), "the sweep did not finish after a worker was lost")
        if "error" in result:
            raise result["error"]
        self.assertLess(killed_at, len(PERIODS), "the sweep finished before the kill")
        print(f"worker killed after {killed_at} of {len(PERIODS)} results; "
              f"{len(self.runs())} runs in all")
        self.assert_equals_serial(result["frame"])
        # the table on disk holds every point exactly once too
        on_disk = pd.read_pickle(os.path.join(out, "results.pkl"))
        self.assert_equals_serial(on_disk)
        self.assertFalse(on_disk.duplicated(["period", "cycles", "seed", "repeat"]).any())

    def test_an_interrupted_client_resumes_where_it_stopped(self):
        out = os.path.join(self.tmp, "resumed")
        argv = [CHOREO, "sweep", SCENE, "--param", "period=" + ",".join(map(repr, PERIODS)),
                "--param", "cycles=4.0", "--scheduler", self.address, "-o", out]
        first = subprocess.Popen(argv, env=self.env, stdout=subprocess.PIPE,
                                 stderr=subprocess.STDOUT, text=True, start_new_session=True,
                                 stdin=subprocess.DEVNULL)
        self.addCleanup(self.kill, first)
        results = os.path.join(out, "results.csv")
        wait_for(lambda: csv_rows(results) >= 2 or first.poll() is not None, 60,
                 "two results of the first run")
        if first.poll() is not None:
            self.fail(f"the first run ended (exit {first.returncode}) with "
                      f"{csv_rows(results)} results:\n{first.communicate()[0]}")
        first.send_signal(signal.SIGINT)
        first_output = first.communicate(timeout=60)[0]
        self.assertNotEqual(first.returncode, 0, "the first run finished before the interrupt:\n"
                            + first_output)
        # points already given to the workers finish there; count the second run's alone
        wait_for(lambda: not self.client.processing() or
                 not any(self.client.processing().values()), 60, "the workers to go idle")
        done = pd.read_csv(results)
        finished = int((done["status"] == "ok").sum())
        self.assertLess(finished, len(PERIODS))
        before = len(self.runs())

        second = subprocess.run(argv, env=self.env, capture_output=True, text=True, timeout=120,
                                stdin=subprocess.DEVNULL)
        self.assertEqual(second.returncode, 0, second.stdout + second.stderr)
        executed = self.runs()[before:]
        print(f"interrupted after {finished} of {len(PERIODS)} points; the second run ran "
              f"{len(executed)}")
        self.assertEqual(len(executed), len(PERIODS) - finished, "\n".join(executed))
        finished_periods = set(done.loc[done["status"] == "ok", "period"])
        rerun = {float(line.split("period=")[1]) for line in executed}
        self.assertFalse(finished_periods & rerun, "finished points ran again")
        self.assert_equals_serial(pd.read_pickle(os.path.join(out, "results.pkl")))
        self.assert_equals_serial(pd.read_csv(results, float_precision="round_trip"))


if __name__ == "__main__":
    unittest.main()
