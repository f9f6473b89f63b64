"""The Motion API from Python (issue: motions as data, items 3-5, 7, 8, 10 and 12), on the shared
CMU capture (data/mocap/cmu_131_02.bvh, 1247 frames at 120 Hz, 0.056444 m per file unit) and on
generated walks: reading and the unit warning, the q view and forward kinematics, resample, slice
and concatenate, the BVH + annotations round trip, de Leva bodies (exact total mass, centre of
mass within 0.53-0.59 of standing height), motions from recordings, plants against a generated
walk's ground truth, IK to a pose made by forward kinematics, filters from Python and the CLI, and
each bad input's message naming the file or the object and the value."""

import json
import os
import re
import unittest
import warnings

import numpy as np

import choreo
from helpers import SOURCE_DIR, TempDirMixin, run_choreo

CMU = os.path.join(SOURCE_DIR, "data", "mocap", "cmu_131_02.bvh")
CMU_UNIT = 0.056444  # m per unit of the CMU conversion (the database's FAQ)
CMU_FRAMES = 1247


def has(type_id):
    return any(f["id"] == type_id for f in choreo.plugins())


def read_cmu(**kw):
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # the right scale gives no unit warning
        return choreo.read_bvh(CMU, scale=CMU_UNIT, **kw)


def merge(intervals, gap=1):
    """Union of inclusive frame intervals, closing gaps of up to `gap` frames, as the detector
    merges a foot's heel and toe into one plant."""
    out = []
    for first, last in sorted(intervals):
        if out and first <= out[-1][1] + gap + 1:
            out[-1][1] = max(out[-1][1], last)
        else:
            out.append([first, last])
    return [tuple(i) for i in out]


def single_pose(model, q):
    m = choreo.Motion(model, 30.0, 1)
    m.q = np.asarray(q, dtype=float).reshape(1, -1)
    return m


@unittest.skipUnless(os.path.exists(CMU), "the CMU capture is not in this checkout")
class CaptureTest(TempDirMixin, unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.walk = read_cmu()

    def test_reads_the_capture_with_its_frames_rate_and_layout(self):
        w = self.walk
        self.assertEqual(w.frame_count, CMU_FRAMES)
        self.assertEqual(len(w), CMU_FRAMES)
        self.assertAlmostEqual(w.fps, 120.0, delta=0.01)
        self.assertEqual(w.q.shape, (CMU_FRAMES, w.model.nq))
        self.assertEqual(len(w.coordinate_names), w.model.nq)
        self.assertEqual(w.coordinate_names[:7], ["Hips:x", "Hips:y", "Hips:z", "Hips:qw",
                                                 "Hips:qx", "Hips:qy", "Hips:qz"])
        # quaternions on the manifold: every ball joint's four values have unit norm
        names = w.coordinate_names
        for k, name in enumerate(names):
            if name.endswith(":qw"):
                norms = np.linalg.norm(w.q[:, k:k + 4], axis=1)
                np.testing.assert_allclose(norms, 1.0, atol=1e-12, err_msg=name)
        # world Z up, the file's floor at z = 0: the hips stay 0.93-1.01 m up (measured), at
        # least 0.46 m above the higher toe (the right foot swings 0.5 m up twice), and the toe
        # joints come down to within 3 mm of the floor
        p = w.body_positions(["Hips", "LeftToe", "RightToe"])
        self.assertEqual(p.shape, (CMU_FRAMES, 3, 3))
        self.assertTrue(np.all((p[:, 0, 2] > 0.9) & (p[:, 0, 2] < 1.05)))
        self.assertTrue(np.all(p[:, 0, 2] > p[:, 1:, 2].max(axis=1) + 0.4))
        self.assertTrue(0.0 < p[:, 1:, 2].min() < 0.005)

    def test_a_wrong_scale_warns_naming_the_file_and_the_likely_unit(self):
        for scale, height in ((1.0, r"22\.6 m"), (0.01, r"0\.226 m")):
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always")
                choreo.read_bvh(CMU, scale=scale)
            messages = [str(c.message) for c in caught]
            self.assertEqual(len(messages), 1, messages)
            self.assertRegex(messages[0], re.escape(CMU) + r": the skeleton stands " + height +
                             rf" tall with scale={scale:g}, outside 0\.3–3 m; its unit is likely "
                             r"CMU database units \(read_bvh\(\.\.\., scale=0\.056444\)")

    def test_body_positions_are_the_point_positions_of_the_body_origins(self):
        names = self.walk.model.body_names
        bodies = self.walk.body_positions()
        points = self.walk.point_positions([(n, (0.0, 0.0, 0.0)) for n in names])
        self.assertEqual(bodies.shape, (CMU_FRAMES, len(names), 3))
        np.testing.assert_allclose(bodies, points, atol=1e-12, rtol=0)
        some = self.walk.body_positions(["LeftAnkle", "Head"])
        np.testing.assert_array_equal(some[:, 0], bodies[:, names.index("LeftAnkle")])
        np.testing.assert_array_equal(some[:, 1], bodies[:, names.index("Head")])

    def test_the_q_view_is_writable_and_edits_show_in_body_positions(self):
        w = self.walk.copy()
        before = w.body_positions()
        view = w.q
        view[5, 0] += 1.0  # the root's world x at frame 5 (the boundary rotation keeps x)
        after = w.body_positions()
        np.testing.assert_allclose(after[5] - before[5],
                                   np.tile([1.0, 0.0, 0.0], (before.shape[1], 1)), atol=1e-12)
        np.testing.assert_array_equal(np.delete(after, 5, axis=0), np.delete(before, 5, axis=0))
        # the copy is its own: the class's motion is unchanged
        np.testing.assert_array_equal(self.walk.body_positions()[5], before[5])

    def test_resample_30_to_120_to_30_returns_the_frames(self):
        at30 = self.walk.resample(30)
        self.assertEqual(at30.frame_count, (CMU_FRAMES - 1) // 4 + 1)
        self.assertAlmostEqual(at30.fps, 30.0, places=12)
        up = at30.resample(120)
        self.assertEqual(up.frame_count, 4 * (at30.frame_count - 1) + 1)
        back = up.resample(30)
        self.assertEqual(back.frame_count, at30.frame_count)
        np.testing.assert_allclose(back.q, at30.q, atol=1e-12, rtol=0)
        # every 4th frame of the up-sampled motion is a frame of the original
        np.testing.assert_allclose(up.q[::4], at30.q, atol=1e-12, rtol=0)

    def test_slice_and_concatenate_give_the_whole(self):
        first, rest = self.walk.slice(0, 600), self.walk.slice(600)
        self.assertEqual((first.frame_count, rest.frame_count), (600, CMU_FRAMES - 600))
        whole = first.concatenate(rest)
        self.assertEqual(whole.frame_count, CMU_FRAMES)
        np.testing.assert_array_equal(whole.q, self.walk.q)

    def test_write_and_read_keep_body_positions_and_annotations(self):
        w = self.walk.copy()
        marks = [{"effector": "LeftAnkle", "kind": "plant", "first": 10, "last": 40,
                  "note": "by hand"},
                 {"effector": "", "kind": "mark", "first": 600, "last": 600, "note": "turn"}]
        w.annotations = marks
        path = os.path.join(self.tmp, "walk.bvh")
        w.write_bvh(path, scale=CMU_UNIT)
        self.assertTrue(os.path.exists(os.path.join(self.tmp, "walk.annotations.json")))
        back = choreo.read_bvh(path, scale=CMU_UNIT)
        self.assertEqual(back.frame_count, CMU_FRAMES)
        self.assertEqual(back.model.body_names, w.model.body_names)
        err = np.abs(back.body_positions() - w.body_positions()).max()
        self.assertLessEqual(err, 1e-9)
        self.assertEqual(back.annotations, marks)
        # the annotation file is meant to be edited by hand: an edit shows on the next read
        notes = os.path.join(self.tmp, "walk.annotations.json")
        with open(notes) as f:
            saved = json.load(f)
        self.assertEqual(saved["version"], 1)
        saved["annotations"][0]["last"] = 55
        with open(notes, "w") as f:
            json.dump(saved, f)
        self.assertEqual(choreo.read_bvh(path, scale=CMU_UNIT).annotations[0]["last"], 55)

    def test_de_leva_bodies_total_mass_and_centre_of_mass_height(self):
        walk = read_cmu(body="de_leva", mass=75)
        self.assertEqual(walk.model.total_mass, 75.0)
        self.assertAlmostEqual(sum(b["mass"] for b in walk.model.bodies), 75.0, places=12)
        self.assertTrue(all(b["mass"] > 0 for b in walk.model.bodies))
        # standing height as the SDK test measures it: from the bottom of the lowest contact
        # sphere to the top of the highest, at the neutral pose. A playback character of the same
        # skeleton holding the neutral pose reports each sphere's lowest point; its centre comes
        # from forward kinematics, so its top is 2 * centre - lowest.
        neutral = single_pose(walk.model, walk.model.neutral_q())
        world = choreo.World(dt=1.0 / 120.0, ground=None)
        player = world.add("choreo.motion.playback", name="p", motion=read_cmu())
        world.step(1)
        world.get(player).set_pose(*walk.model.neutral_q())
        world.step(1)
        lowest = np.asarray(world.get(player).contact_heights(), dtype=float)
        centres = neutral.effector_positions([f"contact{i}" for i in range(len(lowest))])
        centre_z = np.array([centres[f"contact{i}"][0, 2] for i in range(len(lowest))])
        bottom, top = lowest.min(), (2.0 * centre_z - lowest).max()
        standing = top - bottom
        ratio = (neutral.center_of_mass()[0, 2] - bottom) / standing
        # 1.410 m and 0.582 in docs/techniques/inverse_kinematics.md §3
        self.assertAlmostEqual(standing, 1.410, delta=0.005)
        self.assertGreaterEqual(ratio, 0.53)
        self.assertLessEqual(ratio, 0.59)
        # 75 kg scales every segment: 60 kg gives 0.8 of each body's mass
        light = read_cmu(body="de_leva", mass=60)
        np.testing.assert_allclose([b["mass"] for b in light.model.bodies],
                                   [0.8 * b["mass"] for b in walk.model.bodies], rtol=1e-12)


class FromRecordingTest(TempDirMixin, unittest.TestCase):
    @unittest.skipUnless(has("choreo.articulated.character"), "the articulated plugin is not built")
    def test_from_recording_reproduces_the_recorded_q(self):
        path = os.path.join(self.tmp, "human.chrec")
        world = choreo.World(dt=1e-3)
        world.add("choreo.articulated.character", name="human", model="human")
        world.record(path, every=5)
        world.step(100)
        rec = choreo.load(path)
        motion = choreo.Motion.from_recording(rec, "human")
        self.assertEqual(motion.model.name, "human")
        self.assertEqual(motion.model.nq, 54)
        self.assertAlmostEqual(motion.fps, 200.0, places=6)
        np.testing.assert_array_equal(motion.q, rec["human"]["q"])
        # from the path as well
        np.testing.assert_array_equal(choreo.Motion.from_recording(path, "human").q, motion.q)
        # the human falls under gravity: the recorded motion moves
        self.assertGreater(np.abs(motion.q[-1] - motion.q[0]).max(), 1e-3)


class PlantsAndIkTest(unittest.TestCase):
    def test_contacts_on_generated_walks_match_the_ground_truth_within_two_frames(self):
        for variant in ("forward", "backward", "sidestep", "circle"):
            walk = choreo.walk(variant)
            truth = {}
            for a in walk.annotations:
                self.assertEqual(a["kind"], "plant")
                self.assertEqual(a["note"], "ground truth")
                truth.setdefault(a["effector"][-2:], []).append((a["first"], a["last"]))
            detected = walk.contacts()
            self.assertEqual(sorted(detected), ["LeftFoot", "RightFoot"])
            min_frames = 0.1 * walk.fps  # plants the clip cuts below 0.1 s cannot be found
            for foot, side in (("LeftFoot", "_l"), ("RightFoot", "_r")):
                gt = [i for i in merge(truth[side]) if i[1] - i[0] + 1 >= min_frames]
                found = detected[foot]
                self.assertEqual(len(found), len(gt), f"{variant} {foot}: {found} vs {gt}")
                for (f0, l0), (f1, l1) in zip(gt, found):
                    self.assertLessEqual(abs(f0 - f1), 2, f"{variant} {foot}: {gt} vs {found}")
                    self.assertLessEqual(abs(l0 - l1), 2, f"{variant} {foot}: {gt} vs {found}")
            # a frame with a plant is ground (digest 001 §3.3)
            stages = walk.stages()
            support = stages["support"]
            self.assertEqual(len(support), walk.frame_count)
            for kind, first, last in stages["runs"]:
                if kind == "flight":
                    self.assertTrue(np.all(support[first:last + 1] == 0))

    def test_ik_reaches_targets_made_by_forward_kinematics_of_a_random_pose(self):
        model = choreo.motion.model("human")
        names = model.coordinate_names
        rng = np.random.default_rng(7)
        worst = 0.0
        for trial in range(10):
            goal = model.neutral_q().copy()
            for side in ("_l", "_r"):
                axis = rng.normal(size=3)
                angle = rng.uniform(0.0, 0.8)
                k = names.index(f"hip{side}:qw")
                goal[k:k + 4] = np.concatenate(
                    [[np.cos(angle / 2)], np.sin(angle / 2) * axis / np.linalg.norm(axis)])
                # within the joint limits (sdk/src/builtin_characters.cc)
                goal[names.index(f"knee{side}")] = rng.uniform(0.1, 2.0)
                goal[names.index(f"ankle{side}_y")] = rng.uniform(-0.7, 0.25)
                goal[names.index(f"ankle{side}_x")] = rng.uniform(-0.2, 0.4)
            # a point under the ball of each foot, off the body origin
            feet = [("foot_l", (0.12, 0.0, -0.05)), ("foot_r", (0.12, 0.0, -0.05))]
            made = single_pose(model, goal).point_positions(feet)[0]
            targets = [{"body": b, "point": p, "position": x} for (b, p), x in zip(feet, made)]
            q, report = choreo.ik(model, None, targets=targets)
            self.assertTrue(report["converged"], f"trial {trial}: {report}")
            self.assertTrue(report["reachable"])
            reached = single_pose(model, q).point_positions(feet)[0]
            err = np.linalg.norm(reached - made, axis=1).max()
            self.assertLessEqual(err, 1e-8, f"trial {trial}")
            self.assertLessEqual(report["residual"], 1e-8)
            worst = max(worst, err)
            # the root is locked by default
            np.testing.assert_array_equal(q[:7], model.neutral_q()[:7])
        self.assertLess(worst, 1e-8)

    def test_ik_reports_an_unreachable_target_with_its_residual(self):
        model = choreo.motion.model("human")
        hip = single_pose(model, model.neutral_q()).body_positions(["thigh_l"])[0, 0]
        target = hip + np.array([0.0, 0.0, -2.0])  # 2 m below the hip: beyond the leg
        q, report = choreo.ik(model, None, targets=[{"body": "foot_l", "position": target}])
        self.assertFalse(report["reachable"])
        self.assertFalse(report["converged"])
        reached = single_pose(model, q).body_positions(["foot_l"])[0, 0]
        self.assertAlmostEqual(report["residual"], np.linalg.norm(reached - target), places=9)
        self.assertGreater(report["residual"], 1.0)


@unittest.skipUnless(os.path.exists(CMU), "the CMU capture is not in this checkout")
class FilterTest(TempDirMixin, unittest.TestCase):
    @unittest.skipUnless(has("choreo.motion.resample"), "the resample filter is not built")
    def test_resample_filter_round_trip(self):
        at30 = read_cmu().resample(30)
        up, report = choreo.filter("choreo.motion.resample", at30, progress=False, fps=120)
        self.assertAlmostEqual(up.fps, 120.0, places=9)
        self.assertEqual(up.frame_count, 4 * (at30.frame_count - 1) + 1)
        self.assertFalse(report["interrupted"])
        self.assertFalse(report["best_so_far"])
        back, _ = choreo.filter("choreo.motion.resample", up, progress=False, fps=30)
        self.assertEqual(back.frame_count, at30.frame_count)
        np.testing.assert_allclose(back.q, at30.q, atol=1e-12, rtol=0)
        # the filter and the Motion method agree
        np.testing.assert_allclose(up.q, at30.resample(120).q, atol=1e-12, rtol=0)

    @unittest.skipUnless(has("choreo.motion.detect_plants"), "the plant filter is not built")
    def test_detect_plants_filter_writes_the_plants_as_annotations(self):
        walk = read_cmu()
        out, report = choreo.filter("choreo.motion.detect_plants", walk, progress=False)
        expected = walk.contacts()
        np.testing.assert_array_equal(out.q, walk.q)
        plants = {}
        for a in out.annotations:
            if a["kind"] == "plant":
                plants.setdefault(a["effector"], []).append((a["first"], a["last"]))
        for foot, intervals in expected.items():
            self.assertEqual(sorted(plants[foot]), intervals)
            self.assertEqual(int(report["values"][f"plants_{foot}"]), len(intervals))

    @unittest.skipUnless(has("choreo.motion.detect_plants"), "the plant filter is not built")
    def test_the_filter_command_writes_a_bvh_and_its_annotations(self):
        out = os.path.join(self.tmp, "planted.bvh")
        r = run_choreo("filter", CMU, "--with", "choreo.motion.detect_plants", "--param",
                       "height=0.04", "-o", out, "--scale", str(CMU_UNIT), "--quiet")
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertTrue(os.path.exists(out))
        notes = os.path.join(self.tmp, "planted.annotations.json")
        self.assertTrue(os.path.exists(notes), os.listdir(self.tmp))
        with open(notes) as f:
            saved = json.load(f)
        plants = {}
        for a in saved["annotations"]:
            if a["kind"] == "plant":
                plants.setdefault(a["effector"], []).append((a["first"], a["last"]))
        expected = read_cmu().contacts()
        self.assertEqual({k: sorted(v) for k, v in plants.items()},
                         {k: v for k, v in expected.items()})
        # the written motion reads back as the capture, with the plants
        back = choreo.read_bvh(out, scale=CMU_UNIT)
        self.assertEqual(back.frame_count, CMU_FRAMES)
        self.assertLessEqual(np.abs(back.body_positions() - read_cmu().body_positions()).max(),
                             1e-9)
        self.assertEqual(len([a for a in back.annotations if a["kind"] == "plant"]),
                         sum(len(v) for v in expected.values()))


class MotionBadInputTest(TempDirMixin, unittest.TestCase):
    def test_de_leva_on_a_skeleton_the_mapping_misses_lists_the_joints(self):
        path = os.path.join(self.tmp, "odd.bvh")
        choreo.walk("forward", duration=0.5).write_bvh(path)
        with open(path) as f:
            text = f.read()
        with open(path, "w") as f:
            f.write(text.replace("JOINT LeftToeBase", "JOINT Tentacle"))
        with self.assertRaises(choreo.MotionError) as caught:
            choreo.read_bvh(path, body="de_leva", mass=75)
        message = str(caught.exception)
        self.assertIn(f"de Leva bodies for character 'odd' ({path})", message)
        self.assertIn("1 body is in no segment: Tentacle", message)
        self.assertIn("give a mapping from each segment to its bodies", message)
        # reading it without bodies still works
        self.assertIn("Tentacle", choreo.read_bvh(path).model.body_names)

    @unittest.skipUnless(has("choreo.motion.playback") and os.path.exists(CMU),
                         "the motion plugin or the capture is missing")
    def test_a_motion_that_does_not_fit_the_character_names_both(self):
        world = choreo.World(dt=0.01, ground=None)
        with self.assertRaisesRegex(choreo.SceneError, r"parameter 'model' = 'human' does not fit "
                                    r"parameter 'motion' = '[^']*cmu_131_02\.bvh'.*coordinate 0"):
            world.add("choreo.motion.playback", name="wrong", motion=read_cmu(), model="human")
            world.step(1)

    @unittest.skipUnless(has("choreo.articulated.pd") and os.path.exists(CMU),
                         "the articulated plugin or the capture is missing")
    def test_a_pd_motion_of_another_skeleton_names_the_file_and_the_character(self):
        world = choreo.World(dt=1e-3, ground=None)
        body = world.add("choreo.articulated.character", name="human", model="human")
        expected = (r"parameter 'motion' = '[^']*cmu_131_02\.bvh' does not fit character 'human' "
                    r"\(model 'human'\) that PD controller 'pd' drives: coordinate 0 is 'Hips:x' "
                    r"in the motion and 'root:x' in the character \(the motion has 127 "
                    r"coordinates, the character 54\)")
        with self.assertRaisesRegex(choreo.SceneError, expected):
            world.add("choreo.articulated.pd", name="pd", target=body, motion=read_cmu())
            world.step(1)

    @unittest.skipUnless(has("choreo.motion.resample"), "the resample filter is not built")
    def test_a_filter_parameter_typo_names_the_nearest_parameter(self):
        walk = choreo.walk("forward", duration=0.5)
        with self.assertRaisesRegex(choreo.SceneError, r"(?s)'choreo\.motion\.resample'.*"
                                    r"unknown parameter 'fsp'; did you mean 'fps'\?"):
            choreo.filter("choreo.motion.resample", walk, progress=False, fsp=30)

    def test_an_ik_target_naming_an_unknown_body_lists_the_bodies(self):
        expected = (r"(?s)inverse kinematics on character 'human': 1 bad target:.*"
                    r"IK target 0: body 'foot_left' is not a body of character 'human'; "
                    r"did you mean 'foot_l'\? The bodies of character 'human' are: pelvis, ")
        with self.assertRaisesRegex(choreo.SceneError, expected):
            choreo.ik("human", None, targets=[{"body": "foot_left", "position": (0.1, 0.1, 0.0)}])

    def test_a_type_id_that_is_not_a_filter_lists_the_filters(self):
        walk = choreo.walk("forward", duration=0.5)
        with self.assertRaisesRegex(choreo.SceneError, r"'choreo\.integrators\.rk4' is an "
                                    r"integrator, not a motion filter; the motion filters are: "):
            choreo.filter("choreo.integrators.rk4", walk, progress=False)
        with self.assertRaisesRegex(choreo.SceneError, r"choreo\.motion\.nothing"):
            choreo.filter("choreo.motion.nothing", walk, progress=False)

    def test_a_motion_that_is_not_a_motion_is_refused(self):
        with self.assertRaisesRegex(choreo.MotionError, r"the motion is a list, not a "
                                    r"choreo\.Motion"):
            choreo.filter("choreo.motion.resample", [1, 2, 3], fps=30)


if __name__ == "__main__":
    unittest.main()
