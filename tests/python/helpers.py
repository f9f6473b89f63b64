"""Shared helpers for the Python and CLI tests: where the build is, and running the host app."""

import os
import subprocess
import tempfile

CHOREO = os.environ.get("CHOREO_EXE", "choreo")
TEST_PLUGINS = os.environ.get("CHOREO_TEST_PLUGIN_DIR", "")
SOURCE_DIR = os.environ.get("CHOREO_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
BUILD_DIR = os.environ.get("CHOREO_BUILD_DIR", "")


def run_choreo(*args, env=None, cwd=None, timeout=120):
    """Runs the host app; returns the CompletedProcess (text mode, stdout and stderr captured)."""
    full_env = dict(os.environ)
    full_env.pop("CHOREO_PLUGIN_PATH", None)
    if env:
        full_env.update(env)
    return subprocess.run([CHOREO, *args], capture_output=True, text=True, env=full_env, cwd=cwd,
                          timeout=timeout, stdin=subprocess.DEVNULL)


def write_scene(directory, text, name="scene.py"):
    """Writes a scene script and returns its path."""
    path = os.path.join(directory, name)
    with open(path, "w") as f:
        f.write(text)
    return path


class TempDirMixin:
    def setUp(self):
        self._tmp = tempfile.TemporaryDirectory()
        self.tmp = self._tmp.name

    def tearDown(self):
        self._tmp.cleanup()


def two_world_scene(directory):
    """Writes a scene with two worlds that each record to a file of their own and step (the
    first 20 steps with a frame every 2, the second 5 steps with a frame every step); returns
    (scene path, first world's recording, second world's recording)."""
    first = os.path.join(directory, "first.chrec")
    second = os.path.join(directory, "second.chrec")
    scene = write_scene(directory, f"""import choreo
a = choreo.World(dt=0.01, ground=None)
a.add('choreo.particles.spring_chain', name='a')
a.record({first!r}, every=2)
a.run(until=0.2)
b = choreo.World(dt=0.01, ground=None)
b.add('choreo.particles.spring_chain', name='b')
b.record({second!r})
b.step(5)
print('steps', a.step_count, b.step_count)
""", name="two_worlds.py")
    return scene, first, second
