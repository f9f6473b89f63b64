"""The kinematic playback character and PD tracking of a motion through the scene API: two players
of one BVH file side by side differ by exactly their offset, a recording keeps the played pose and
the detected contacts, set_pose holds a pose and a wrong-sized one is refused naming the sizes, a
motion that does not fit its model and a PD motion of another skeleton are refused naming both
(issue: motions as data, item 6). Exactness against the motion's own forward kinematics, and PD
tracking of the CMU walk, are C++ tests (plugins/motion/tests, plugins/articulated/tests): a
character loaded from a BVH file has Euler joints and capsule bodies, on which the PD is not
stable along a motion (see plugins/articulated/tests/pd_motion_test.cc)."""

import os
import unittest

import numpy as np

import choreo
from helpers import SOURCE_DIR, TempDirMixin

WALK = os.path.join(SOURCE_DIR, "tests", "data", "bvh", "walk_small.bvh")
FPS = 1.0 / 0.0333333  # the file's frame time


def has(type_id):
    return any(f["id"] == type_id for f in choreo.plugins())


@unittest.skipUnless(has("choreo.motion.playback"), "the motion plugin is not built")
class PlaybackTest(TempDirMixin, unittest.TestCase):
    def test_two_players_side_by_side_differ_by_exactly_the_offset(self):
        world = choreo.World(dt=1.0 / FPS, ground=None)
        before = world.add("choreo.motion.playback", name="before", motion=WALK)
        after = world.add("choreo.motion.playback", name="after", motion=WALK,
                          offset=(0.0, 1.5, 0.0), color=(0.9, 0.4, 0.3))
        for _ in range(15):  # past the 12-frame file's last frame: the loop starts again
            world.step(1)
            a = world.get(before).body_positions()
            b = world.get(after).body_positions()
            np.testing.assert_allclose(b - a, np.tile([0.0, 1.5, 0.0], (len(a), 1)), atol=1e-12)
        # 15 steps of a loop whose period is 11 frame intervals show frame 4
        self.assertAlmostEqual(float(world.get(before).motion_time()), 4.0 / FPS, places=9)

    def test_a_recording_keeps_the_pose_and_the_contacts(self):
        path = os.path.join(self.tmp, "play.chrec")
        world = choreo.World(dt=1.0 / FPS, ground=None)
        world.add("choreo.motion.playback", name="walker", motion=WALK, end="hold",
                  bodies="LeftFoot, RightFoot")
        world.record(path, every=1)
        world.step(11)
        rec = choreo.load(path)
        walker = rec["walker"]
        self.assertEqual(walker["q"].shape[0], 12)
        self.assertEqual(walker["contacts"].shape[0], 12)
        self.assertEqual(walker["selected_positions"].shape[1:], (2, 3))
        self.assertTrue(set(np.unique(walker["contacts"])) <= {0.0, 1.0})
        np.testing.assert_allclose(walker["q"][-1], world.get("walker").q(), atol=0)

    def test_set_pose_holds_a_pose_and_a_wrong_size_is_refused(self):
        world = choreo.World(dt=1.0 / FPS, ground=None)
        walker = world.add("choreo.motion.playback", name="walker", motion=WALK)
        world.step(2)
        held = world.get(walker).q().copy()
        world.get(walker).set_pose(*held)
        world.step(3)
        np.testing.assert_allclose(world.get(walker).q(), held, atol=1e-12)
        self.assertEqual(float(world.get(walker).source()), 1.0)
        with self.assertRaisesRegex(Exception, r"set_pose of playback character 'walker'.*needs "
                                    rf"{held.size} values.*got 3"):
            world.get(walker).set_pose(1.0, 2.0, 3.0)

    def test_a_motion_that_does_not_fit_its_model_is_refused_naming_both(self):
        world = choreo.World(dt=0.01, ground=None)
        with self.assertRaisesRegex(choreo.SceneError,
                                    r"parameter 'model' = 'human' does not fit parameter "
                                    r"'motion'.*walk_small\.bvh.*coordinate 0"):
            world.add("choreo.motion.playback", name="wrong", motion=WALK, model="human")
            world.step(1)


@unittest.skipUnless(has("choreo.articulated.pd") and has("choreo.motion.playback"),
                     "the articulated or the motion plugin is not built")
class PdMotionTest(unittest.TestCase):
    def test_a_motion_of_another_skeleton_is_refused_naming_the_controller(self):
        world = choreo.World(dt=1e-3, ground=None)
        body = world.add("choreo.articulated.character", name="human", model="human")
        with self.assertRaisesRegex(choreo.SceneError,
                                    r"does not fit character 'human'.*PD controller 'pd'.*"
                                    r"coordinate 0 is"):
            world.add("choreo.articulated.pd", name="pd", target=body, motion=WALK)
            world.step(1)


if __name__ == "__main__":
    unittest.main()
