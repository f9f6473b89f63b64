"""Out-of-tree plugins: install the SDK, scaffold one plugin of each kind with `choreo new-plugin`,
build each against the installed package, pass the conformance kit, and load one in a scene."""

import os
import re
import subprocess
import unittest

from helpers import BUILD_DIR, SOURCE_DIR, TempDirMixin, run_choreo


def sh(*cmd, cwd=None):
    r = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, stdin=subprocess.DEVNULL)
    if r.returncode != 0:
        raise AssertionError(f"{' '.join(cmd)} failed ({r.returncode}):\n{r.stdout}\n{r.stderr}")
    return r


class OutOfTreeTest(TempDirMixin, unittest.TestCase):
    def setUp(self):
        super().setUp()
        self.prefix = os.path.join(self.tmp, "prefix")
        sh("cmake", "--install", BUILD_DIR, "--prefix", self.prefix)
        self.installed_choreo = os.path.join(self.prefix, "bin", "choreo")

    def scaffold_build_conform(self, name, kind):
        r = run_choreo("new-plugin", name, "--kind", kind, cwd=self.tmp)
        self.assertEqual(r.returncode, 0, r.stderr)
        src = os.path.join(self.tmp, name)
        build = os.path.join(src, "build")
        sh("cmake", "-S", src, "-B", build, "-G", "Ninja", f"-DCMAKE_PREFIX_PATH={self.prefix}",
           "-DCMAKE_BUILD_TYPE=RelWithDebInfo")
        sh("cmake", "--build", build)
        plugin = os.path.join(build, "plugins", name + ".so")
        self.assertTrue(os.path.exists(plugin))
        # the installed host runs the kit; the shipped plugins come from the install tree
        r = subprocess.run([self.installed_choreo, "conformance", plugin], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertRegex(r.stdout, r"\n\d+ passed, 0 failed\n")
        # ctest in the plugin's build runs the same kit
        r = subprocess.run(["ctest", "--test-dir", build, "--output-on-failure"], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        return plugin

    def test_every_kind_scaffolds_builds_and_conforms(self):
        for kind in ("integrator", "environment", "motion_filter", "renderer"):
            with self.subTest(kind=kind):
                self.scaffold_build_conform("my_" + kind, kind)

    def test_controller_and_simulator(self):
        self.scaffold_build_conform("my_pusher", "controller")
        plugin = self.scaffold_build_conform("my_bob", "simulator")
        # and it loads in a scene next to the shipped plugins
        scene = os.path.join(self.tmp, "bob.py")
        with open(scene, "w") as f:
            f.write("import choreo\nw = choreo.World(dt=0.001)\n"
                    "b = w.add('user.my_bob.simulator', stiffness=10.0)\n"
                    "w.add('choreo.particles.spring_chain')\nw.run(until=0.5)\n"
                    "print('bob z', w.get(b).center_of_mass()[2])\n")
        env = dict(os.environ, CHOREO_PLUGIN_PATH=os.path.dirname(plugin))
        r = subprocess.run([self.installed_choreo, "run", scene], capture_output=True, text=True, env=env)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("bob z", r.stdout)

    def test_plugin_authoring_guide_runs_as_written(self):
        # every ```sh block of the guide, in order, as one bash -e script from the repository root
        guide = open(os.path.join(SOURCE_DIR, "docs", "plugin_authoring.md")).read()
        blocks = re.findall(r"```sh\n(.*?)```", guide, re.S)
        self.assertGreaterEqual(len(blocks), 3, "the guide lost its runnable commands")
        work = os.path.join(self.tmp, "work")
        os.makedirs(work)
        env = dict(os.environ, WORK=work, CHOREO_PREFIX=self.prefix)
        env.pop("CHOREO_PLUGIN_PATH", None)
        r = subprocess.run(["bash", "-e", "-c", "\n".join(blocks)], cwd=SOURCE_DIR, env=env,
                           capture_output=True, text=True, stdin=subprocess.DEVNULL)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertRegex(r.stdout, r"\d+ passed, 0 failed")


if __name__ == "__main__":
    unittest.main()
