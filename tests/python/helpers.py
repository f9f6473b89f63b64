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
