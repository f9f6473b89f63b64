"""The path warper from Python and the CLI (issue 13 items 1, 2, 5 and 7): choreo.path_warper.warp
through choreo.filter with every form its `path` takes, the cleanup's target errors on the
straight walk re-pathed onto a circle, the bad inputs of item 7, choreo.Path's fit, drag and
point, the notebook example, `choreo filter` on the CMU capture, and the two headless scenes.

Each expectation is measured on the result, not read back from the filter's own report alone:
where the report claims something (targets met, frames extrapolated, a cusp), the test checks it
on the motion too."""

import math
import os
import re
import unittest

import numpy as np

import choreo
from helpers import SOURCE_DIR, TempDirMixin, run_choreo

WARP = "choreo.path_warper.warp"
CMU = os.path.join(SOURCE_DIR, "data", "mocap", "cmu_131_02.bvh")
CMU_UNIT = 0.056444
SCENES = os.path.join(SOURCE_DIR, "scenes")
REPORT_VALUES = {"max_target_error", "max_target_error_before", "max_plant_drift",
                 "max_plant_drift_before", "max_root_lowering", "plants", "constrained_scalars",
                 "fitted_path_length", "path_length", "extrapolated_frames", "cusps"}
REPORT_ARRAYS = {"fitted_path", "path_control_points", "path_points", "constraint_error"}
REPORT_INTERVALS = {"plants", "extrapolated", "cusps"}


def warp(motion, **params):
    return choreo.filter(WARP, motion, progress=False, **params)


def planted_points(motion):
    """[(point name, first, last)] of the motion's plant annotations on heels and toes."""
    return [(a["effector"], a["first"], a["last"]) for a in motion.annotations
            if a["kind"] == "plant" and a["effector"].split("_")[0] in ("heel", "toe")]


class WarpFilter(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.walk = choreo.walk("forward")  # 6 s at 30 Hz, 7.2 m towards world -y
        cls.fitted = choreo.Path.fit(cls.walk)

    def test_identity_leaves_the_motion_as_it_is(self):
        # digest test 1 through the filter: path 'auto' is the fitted path, unchanged
        out, report = warp(self.walk, cleanup="none")
        self.assertEqual(out.frame_count, self.walk.frame_count)
        self.assertEqual(out.fps, self.walk.fps)
        self.assertLessEqual(np.abs(out.q[:, :3] - self.walk.q[:, :3]).max(), 1e-9)
        np.testing.assert_array_equal(out.q[:, 3:], self.walk.q[:, 3:])
        self.assertLessEqual(report["values"]["max_target_error_before"], 1e-9)
        # the default cleanup finds the targets met and leaves the joints as they are
        out, report = warp(self.walk)
        self.assertLessEqual(np.abs(out.q[:, :3] - self.walk.q[:, :3]).max(), 1e-9)
        np.testing.assert_array_equal(out.q[:, 3:], self.walk.q[:, 3:])
        self.assertEqual(report["values"]["max_root_lowering"], 0.0)

    def check_report(self, out, report):
        self.assertTrue(REPORT_VALUES <= set(report["values"]), report["values"].keys())
        self.assertTrue(REPORT_ARRAYS <= set(report["arrays"]), report["arrays"].keys())
        self.assertTrue(REPORT_INTERVALS <= set(report["intervals"]), report["intervals"].keys())
        self.assertEqual(out.frame_count, self.walk.frame_count)
        self.assertTrue(np.isfinite(out.q).all())
        self.assertEqual(report["arrays"]["path_points"].shape, (self.walk.frame_count, 2))
        np.testing.assert_array_equal(report["arrays"]["fitted_path"], self.fitted.control_points)
        self.assertLessEqual(report["values"]["max_target_error"], 1e-3)

    def test_every_path_form_is_followed(self):
        start, heading = self.fitted.start, self.fitted.start_heading
        ahead = np.array([math.cos(heading), math.sin(heading)])
        left = np.array([-ahead[1], ahead[0]])
        # a gentle S bend from the walk's start, 7 m long in its direction
        bend = [start + a * ahead + b * left for a, b in
                [(0, 0), (1.5, 0.3), (3.5, -0.3), (5.5, 0.3), (7.0, 0.0)]]
        points = [tuple(p) for p in bend]
        # control-point forms in time mode: the path's first and last frames are its ends
        for name, path in [("bare list", points), ("bspline", {"bspline": points}),
                           ("polyline", {"polyline": points}),
                           ("choreo.Path bspline", choreo.Path.bspline(points)),
                           ("choreo.Path polyline", choreo.Path.polyline(points))]:
            with self.subTest(path=name):
                out, report = warp(self.walk, path=path)
                self.check_report(out, report)
                np.testing.assert_array_equal(report["arrays"]["path_control_points"],
                                              np.array(points))
                p = report["arrays"]["path_points"]
                np.testing.assert_allclose(p[0], points[0], atol=1e-9)
                np.testing.assert_allclose(p[-1], points[-1], atol=1e-9)
        # a line in arc-length mode: every path point on it, as far along as the fitted path is
        line_end = start + 7.0 * ahead
        self.assertGreater(self.fitted.length, 7.0)  # so no frame runs past the line's end
        for name, path in [("line", {"line": {"from": tuple(start), "to": tuple(line_end)}}),
                           ("choreo.Path line", choreo.Path.line(start, line_end))]:
            with self.subTest(path=name):
                out, report = warp(self.walk, path=path, mode="arclength")
                self.check_report(out, report)
                rel = report["arrays"]["path_points"] - start
                self.assertLessEqual(np.abs(rel @ left).max(), 1e-9)  # on the line's axis
                np.testing.assert_allclose(report["values"]["path_length"], 7.0, rtol=1e-12)
        # circles and arcs: the path points at distance R from the centre, left of the start
        for name, path, radius, centre in [
                ("circle", {"circle": {"radius": 3.0}}, 3.0, start + 3.0 * left),
                ("circle right", {"circle": {"radius": 4.0, "turn": "right"}}, 4.0,
                 start - 4.0 * left),
                ("arc", {"arc": {"radius": 5.0, "angle": 2.0}}, 5.0, start + 5.0 * left),
                ("arc_at", {"arc_at": {"start": (1.0, 2.0), "heading": 0.5, "radius": 2.5,
                                       "sweep": -4.0}},
                 2.5, np.array([1.0, 2.0]) - 2.5 * np.array([-math.sin(0.5), math.cos(0.5)])),
                ("choreo.Path circle", choreo.Path.circle(3.0, start=start, heading=heading),
                 3.0, start + 3.0 * left),
                ("choreo.Path arc", choreo.Path.arc(6.0, 1.5, start=start, heading=heading,
                                                    turn="right"), 6.0, start - 6.0 * left)]:
            with self.subTest(path=name):
                out, report = warp(self.walk, path=path, mode="arclength")
                self.check_report(out, report)
                p = report["arrays"]["path_points"]
                inside = report["values"]["extrapolated_frames"] == 0
                on = np.arange(len(p))
                for first, last in report["intervals"]["extrapolated"]:
                    on = on[(on < first) | (on > last)]
                self.assertGreater(len(on), 0)
                np.testing.assert_allclose(np.linalg.norm(p[on] - centre, axis=1), radius,
                                           atol=1e-9)
                if inside:
                    self.assertEqual(report["intervals"]["extrapolated"], [])

    def test_cleanup_puts_the_feet_of_the_circle_walk_on_their_targets(self):
        # digest test 13 (a): straight walk → circle R = 3 m, arc-length mode
        edited, before = warp(self.walk, path={"circle": {"radius": 3.0}}, mode="arclength",
                              cleanup="none")
        out, report = warp(self.walk, path={"circle": {"radius": 3.0}}, mode="arclength")
        values = report["values"]
        self.assertGreater(values["max_target_error_before"], 1e-2)
        self.assertGreater(values["max_plant_drift_before"], 1e-2)
        self.assertLessEqual(values["max_target_error"], 1e-3)
        self.assertLessEqual(values["max_plant_drift"], 1e-3)
        self.assertLessEqual(report["arrays"]["constraint_error"].max(), 1e-3)
        self.assertTrue(report["converged"])
        # measured on the motions: the generator's planted points stand exactly still, so after
        # the edit each must stand still again (to 1 mm), which it did not before cleanup
        p_edit, p_out = edited.effector_positions(), out.effector_positions()
        worst_before = worst_after = 0.0
        for name, first, last in planted_points(self.walk):
            for positions, worst in ((p_edit, "before"), (p_out, "after")):
                span = positions[name][first:last + 1]
                spread = np.linalg.norm(span - span[(last - first) // 2], axis=1).max()
                if worst == "before":
                    worst_before = max(worst_before, spread)
                else:
                    worst_after = max(worst_after, spread)
        self.assertGreater(worst_before, 1e-2)
        self.assertLessEqual(worst_after, 1e-3)
        # the path is the cleanup's to keep: the root's horizontal track is unchanged by it
        np.testing.assert_array_equal(out.q[:, :2], edited.q[:, :2])

    def test_a_motion_without_root_translation_is_refused(self):
        arm = choreo.Motion(choreo.motion.model("rig_arm2"), 30, 50)
        with self.assertRaisesRegex(choreo.SceneError,
                                    r"has no root translation \(its first body 'link1' on a "
                                    r"revolute joint\)"):
            warp(arm)
        with self.assertRaisesRegex(choreo.SceneError, "has no root translation"):
            choreo.Path.fit(arm)

    def test_too_few_control_points_are_refused(self):
        three = [(0.0, 0.0), (1.0, 0.0), (2.0, 0.0)]
        for path in (three, {"bspline": three}):
            with self.assertRaisesRegex(choreo.SceneError,
                                        r"parameter 'path'.bspline has 3 rows; expected at least "
                                        r"4"):
                warp(self.walk, path=path)
        with self.assertRaisesRegex(choreo.SceneError,
                                    r"a cubic B-spline needs at least 4 control points, got 3"):
            choreo.Path.bspline(three)
        with self.assertRaisesRegex(choreo.SceneError,
                                    r"parameter 'control_points' = 3 is out of range \[4, 1000\]"):
            warp(self.walk, control_points=3)
        with self.assertRaisesRegex(choreo.SceneError, r"'path'.polyline has 1 rows"):
            warp(self.walk, path={"polyline": [(0.0, 0.0)]})

    def test_a_path_that_folds_back_is_reported_never_nan(self):
        # out 3 m along the walk's direction and straight back beside itself: the tangent
        # reverses at the fold, which the report names as a cusp at the frame that reaches it
        start = self.fitted.start
        ahead = np.array([math.cos(self.fitted.start_heading),
                          math.sin(self.fitted.start_heading)])
        side = np.array([-ahead[1], ahead[0]])
        fold = [tuple(start), tuple(start + 3.0 * ahead), tuple(start + 0.05 * side)]
        out, report = warp(self.walk, path={"polyline": fold}, mode="arclength")
        self.assertTrue(np.isfinite(out.q).all())
        self.assertGreater(report["values"]["cusps"], 0)
        [(frame, _)] = report["intervals"]["cusps"]
        # the frame at the fold: the root's progress crosses 3 m there, so the new path
        # points of the frames either side lie on the two legs of the fold
        p = report["arrays"]["path_points"]
        self.assertLess(np.dot(p[frame] - p[frame - 1], p[frame + 2] - p[frame + 1]), 0.0)
        # the character turns with the path: about 180° of heading within a frame or two
        q = out.q[:, 3:7]
        turn = 2.0 * math.degrees(math.acos(min(1.0, abs(float(np.dot(q[frame - 1],
                                                                        q[frame + 1]))))))
        self.assertGreater(turn, 120.0)

    def test_an_arc_length_edit_past_the_curve_end_is_extrapolated(self):
        # a 2 m line for a 7.2 m walk: 5 m of the walk lie past its end, on the end tangent
        start = self.fitted.start
        ahead = np.array([math.cos(self.fitted.start_heading),
                          math.sin(self.fitted.start_heading)])
        out, report = warp(self.walk, path=choreo.Path.line(start, start + 2.0 * ahead),
                           mode="arclength")
        self.assertTrue(np.isfinite(out.q).all())
        [(first, last)] = report["intervals"]["extrapolated"]
        self.assertEqual(last, self.walk.frame_count - 1)
        self.assertEqual(report["values"]["extrapolated_frames"], last - first + 1)
        p = report["arrays"]["path_points"]
        # the frames off the end lie on the ray beyond it, at the arc length the walk covered
        rel = p[first:] - (start + 2.0 * ahead)
        self.assertLessEqual(np.abs(rel @ np.array([-ahead[1], ahead[0]])).max(), 1e-9)
        self.assertGreater((rel @ ahead).min(), 0.0)
        np.testing.assert_allclose(np.linalg.norm(p[-1] - start),
                                   report["values"]["fitted_path_length"], atol=1e-6)


class PathApi(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.walk = choreo.walk("forward")

    def test_fit_is_the_filters_initial_path(self):
        path = choreo.Path.fit(self.walk, control_points=6)
        self.assertEqual(path.kind, "bspline")
        self.assertEqual(path.control_points.shape, (6, 2))
        self.assertAlmostEqual(path.domain, 3.0)
        # the walk goes 7.2 m towards -y: so does its path, from near the root's start
        np.testing.assert_allclose(path.start, self.walk.q[0, :2], atol=0.05)
        self.assertAlmostEqual(path.start_heading, -math.pi / 2, delta=math.radians(3))
        self.assertAlmostEqual(path.length, 7.2, delta=0.1)
        _, report = warp(self.walk, control_points=6)
        np.testing.assert_array_equal(report["arrays"]["fitted_path"], path.control_points)

    def test_drag_puts_the_curve_point_on_its_goal(self):
        path = choreo.Path.fit(self.walk)
        goal = np.array([1.0, -3.0])
        moved = path.drag(1.2, goal)
        np.testing.assert_allclose(moved.point(1.2), goal, atol=1e-12)
        # the minimum-norm change: ΔC_j ∝ B_j(u*), so the control points move along one line,
        # the ones with no weight at u* not at all
        delta = moved.control_points - path.control_points
        direction = goal - path.point(1.2)
        cross = delta[:, 0] * direction[1] - delta[:, 1] * direction[0]
        self.assertLessEqual(np.abs(cross).max(), 1e-12)
        self.assertTrue(np.array_equal(delta[-1], [0.0, 0.0]))  # B_5(1.2) = 0 on a 6-point path
        # several pins at once, each on its goal; the original is a value and stays as it was
        pins = moved.drag([0.5, 2.5], [(0.5, -1.0), (-0.5, -6.0)])
        np.testing.assert_allclose(pins.point(0.5), (0.5, -1.0), atol=1e-12)
        np.testing.assert_allclose(pins.point(2.5), (-0.5, -6.0), atol=1e-12)
        np.testing.assert_allclose(path.point(1.2), choreo.Path.fit(self.walk).point(1.2))
        with self.assertRaisesRegex(choreo.SceneError, "2 parameters u for 1 goals"):
            path.drag([0.5, 1.0], [(0.0, 0.0)])

    def test_the_notebook_example(self):
        # the three lines of docs/techniques/path_warper.md: the walk's path pulled 1 m to the
        # side at u = 1.5 (about halfway), the walk re-applied on the old timing
        path = choreo.Path.fit(self.walk, control_points=6)
        path = path.drag(1.5, (1.0, -3.6))
        out, report = choreo.filter(WARP, self.walk, path=path, progress=False)
        np.testing.assert_array_equal(report["arrays"]["path_control_points"],
                                      path.control_points)
        # time mode: frame i follows the new curve at its fitted u0_i, so the frames about
        # u0 = 1.5 have their path points at the goal (1.2 m/s at 30 Hz: 4 cm a frame)
        d = np.linalg.norm(report["arrays"]["path_points"] - (1.0, -3.6), axis=1)
        self.assertLess(d.min(), 0.03)
        self.assertGreater(np.abs(out.q[:, 0] - self.walk.q[:, 0]).max(), 0.9)
        self.assertGreater(report["values"]["max_target_error_before"], 1e-2)
        self.assertLessEqual(report["values"]["max_target_error"], 1e-3)
        self.assertTrue(report["converged"])

    def test_an_edit_the_legs_cannot_follow_is_reported(self):
        # the Path docstring's example drags the midpoint 2.7 m across, back towards the start:
        # in time mode the first half of the walk covers 2.7 m less ground in the same steps,
        # which no leg reaches; the report says so, and arc-length mode (the old speed along
        # the new path) cleans it up
        path = choreo.Path.fit(self.walk).drag(1.5, (2.0, -1.0))
        _, report = warp(self.walk, path=path)
        self.assertGreater(report["values"]["max_target_error"], 1e-2)
        self.assertFalse(report["converged"])
        _, report = warp(self.walk, path=path, mode="arclength")
        self.assertLessEqual(report["values"]["max_target_error"], 1e-3)
        self.assertTrue(report["converged"])


class Cli(TempDirMixin, unittest.TestCase):
    def test_the_filter_command_repaths_the_capture(self):
        out = os.path.join(self.tmp, "circle.bvh")
        r = run_choreo("filter", CMU, "--with", WARP, "--param",
                       "path={'circle': {'radius': 3}} mode=arclength", "-o", out, "--scale",
                       str(CMU_UNIT))
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        m = re.search(r"max_target_error_before = ([0-9.e+-]+)", r.stdout)
        after = re.search(r"max_target_error = ([0-9.e+-]+)", r.stdout)
        self.assertTrue(m and after, r.stdout)
        self.assertGreater(float(m.group(1)), 1e-2)
        self.assertLessEqual(float(after.group(1)), 1e-3)
        self.assertIn("wrote", r.stdout)
        # the written file reads back on the new path: the same frames, the root at distance
        # R from the circle's centre offset by the fitted path's detail
        capture = choreo.read_bvh(CMU, scale=CMU_UNIT)
        written = choreo.read_bvh(out, scale=CMU_UNIT)
        self.assertEqual(written.frame_count, capture.frame_count)
        fitted = choreo.Path.fit(capture)
        left = np.array([-math.sin(fitted.start_heading), math.cos(fitted.start_heading)])
        centre = fitted.start + 3.0 * left
        reach = np.linalg.norm(written.q[:, :2] - centre, axis=1)
        self.assertLess(np.abs(reach - 3.0).max(), 0.3)  # the capture's sway about its path
        self.assertTrue(os.path.exists(os.path.join(self.tmp, "circle.annotations.json")))

    def test_a_bad_path_names_the_parameter(self):
        r = run_choreo("filter", CMU, "--with", WARP, "--param", "path={'circle': {'radius': -3}}",
                       "-o", os.path.join(self.tmp, "x.bvh"), "--scale", str(CMU_UNIT),
                       "--quiet")
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("parameter 'path'.circle.radius = -3 is out of range [0.001, 1000000] "
                      "(unit m)", r.stdout + r.stderr)


class Scenes(TempDirMixin, unittest.TestCase):
    NUMBER = r"([0-9.e+-]+)"

    def run_scene(self, name, *args):
        r = run_choreo("run", os.path.join(SCENES, name), "--quiet", "--", *args, "--out",
                       self.tmp, cwd=self.tmp, timeout=240)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        before = re.search(rf"before cleanup {self.NUMBER} mm \(filter: {self.NUMBER} mm\)",
                           r.stdout)
        after = re.search(rf"after cleanup +{self.NUMBER} mm \(filter: {self.NUMBER} mm\)",
                          r.stdout)
        self.assertTrue(before and after, r.stdout)
        stem = os.path.splitext(name)[0]
        for suffix in ("_before.bvh", "_after.bvh", ".png"):
            self.assertTrue(os.path.exists(os.path.join(self.tmp, stem + suffix)), suffix)
        return [float(g) for g in before.groups()], [float(g) for g in after.groups()]

    def check(self, before, after, least_before):
        # the scene's own targets (Eq. 1 at each plant's middle frame) and the filter's agree
        self.assertAlmostEqual(before[0], before[1], delta=1e-3)
        self.assertGreater(before[0], least_before)
        self.assertLessEqual(max(after), 1.0)

    def test_walk_to_circle(self):
        self.check(*self.run_scene("walk_to_circle.py"), 10.0)

    def test_straighten_circle(self):
        self.check(*self.run_scene("straighten_circle.py"), 10.0)

    def test_both_on_the_capture(self):
        self.check(*self.run_scene("walk_to_circle.py", "cmu"), 5.0)
        self.check(*self.run_scene("straighten_circle.py", "cmu"), 5.0)


if __name__ == "__main__":
    unittest.main()
