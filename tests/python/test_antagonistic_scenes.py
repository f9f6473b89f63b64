"""The antagonistic actuator's scenes (scenes/arm_tension.py, relaxed_swing.py, brace.py) run
through the host app the way docs/techniques/antagonistic.md §8 tells a user to, and what they
print is what the page and digest 002 say: each scene measures a claim of the digest (CT-12,
CT-13) or of the page (G3 in arm_tension), so a scene that stops running, or whose numbers drift,
fails here rather than in the documentation. RK4 at dt = 1e-4 s, as each scene sets."""

import os
import re
import unittest

from helpers import TempDirMixin, run_choreo

SCENES = os.path.join(os.environ.get("CHOREO_SOURCE_DIR", os.path.join("..", "..")), "scenes")
NUMBER = r"([-+0-9.eE]+)"


def run_scene(test, name, *args):
    result = run_choreo("run", os.path.join(SCENES, name), "--quiet", *args, cwd=test.tmp,
                        timeout=240)
    test.assertEqual(result.returncode, 0, result.stdout + result.stderr)
    return result.stdout


def rows(text, pattern):
    """{key: tuple of floats} for every line of `text` that matches `pattern` (key first)."""
    out = {}
    for line in text.splitlines():
        m = re.search(pattern, line)
        if m:
            values = [float(g) for g in m.groups()]
            out[values[0]] = tuple(values[1:])
    return out


class RelaxedSwing(TempDirMixin, unittest.TestCase):
    def test_the_relaxed_arm_swings_and_the_stiff_one_follows(self):
        # CT-13: peak deviation 22.4° at K2 = 20 and 0.178° at K2 = 2000 (±5 %); swing after
        # 1 s > 5° at K2 = 20 and < 0.05° at K2 = 2000
        out = rows(run_scene(self, "relaxed_swing.py"),
                   rf"K2 = +{NUMBER} N\*m/rad: peak deviation +{NUMBER} deg, largest after 1 s "
                   rf"+{NUMBER} deg; torso at +{NUMBER} deg")
        self.assertEqual(sorted(out), [20.0, 2000.0], out)
        self.assertAlmostEqual(out[20.0][0], 22.4, delta=0.05 * 22.4)
        self.assertAlmostEqual(out[2000.0][0], 0.178, delta=0.05 * 0.178)
        self.assertGreater(out[20.0][1], 5.0)
        self.assertLess(out[2000.0][1], 0.05)
        for k2 in out:  # the torso reached its pose at K = 3000 whatever the arm did
            self.assertAlmostEqual(out[k2][2], 60.0, delta=0.01)


class ArmTension(TempDirMixin, unittest.TestCase):
    PATTERN = (rf"K = +{NUMBER} N\*m/rad: peak tracking error +{NUMBER} deg, overshoot +{NUMBER} "
               rf"deg, final error +{NUMBER} deg")

    def test_paper_damping_removes_overshoot_but_not_lag(self):
        # G3: k_d = 0.1 s·K lags ~0.1 s at every K, so the error barely falls from K = 80 to 400
        # while the overshoot goes; the lowest tension lags and overshoots most
        out = rows(run_scene(self, "arm_tension.py"), self.PATTERN)
        self.assertEqual(sorted(out), [15.0, 80.0, 400.0], out)
        errors = [out[k][0] for k in (15.0, 80.0, 400.0)]
        overshoots = [out[k][1] for k in (15.0, 80.0, 400.0)]
        self.assertGreater(errors[0], 1.5 * errors[1])
        self.assertLess(abs(errors[1] - errors[2]), 0.15 * errors[2])
        self.assertGreater(overshoots[0], 10 * overshoots[1])
        self.assertLess(overshoots[2], 0.01)
        self.assertLess(out[400.0][2], 0.01)

    def test_critical_damping_tracks_better_with_tension(self):
        out = rows(run_scene(self, "arm_tension.py", "--", "zeta"), self.PATTERN)
        errors = [out[k][0] for k in (15.0, 80.0, 400.0)]
        self.assertGreater(errors[0], errors[1])
        self.assertGreater(errors[1], 2.0 * errors[2])
        self.assertLess(out[400.0][2], 0.01)


class Brace(TempDirMixin, unittest.TestCase):
    def test_deflection_falls_as_one_over_tension(self):
        # CT-12: peak 5.54° at K = 280, 2.76° at 560, 0.921° at 1680 (±1 %); peak·K constant
        # within 1 % for K ≥ 280, near 27 N·m (45 N × 0.6 m)
        out = rows(run_scene(self, "brace.py"),
                   rf"K = +{NUMBER} N\*m/rad: peak deflection +{NUMBER} deg, at the end of the "
                   rf"push +{NUMBER} deg, peak x K = +{NUMBER} N\*m; after release +{NUMBER} deg")
        self.assertEqual(sorted(out), [280.0, 560.0, 1680.0], out)
        for k, expected in ((280.0, 5.54), (560.0, 2.76), (1680.0, 0.921)):
            self.assertAlmostEqual(out[k][0], expected, delta=0.01 * expected)
        products = [out[k][2] for k in (280.0, 560.0, 1680.0)]
        self.assertLess(max(products) / min(products) - 1.0, 0.01)
        self.assertAlmostEqual(products[0], 27.0, delta=0.01 * 27.0)
        for k in out:  # released after 2 s, each rod is back at 90° a second later
            self.assertLess(abs(out[k][3]), 0.01)


if __name__ == "__main__":
    unittest.main()
