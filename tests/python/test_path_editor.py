"""The path editor (choreo.path_warper.editor) through the scene API, without a viewer: the
characters it drives show the edited and the original walk side by side, the original moved by
exactly its offset; the action move_control_point edits like a drag that ends there (the edited
character follows, the original does not, the cleanup restores the plants); a character of
another skeleton is refused naming both. The drags themselves are tested in test_viewer.py and
plugins/path_warper/tests/editor_test.cc."""

import unittest

import numpy as np

import choreo


def has(type_id):
    return any(f["id"] == type_id for f in choreo.plugins())


@unittest.skipUnless(has("choreo.path_warper.editor"), "the path_warper plugin is not built")
class PathEditorTest(unittest.TestCase):
    def world(self, **editor):
        walk = choreo.walk("forward")
        world = choreo.World(dt=1.0 / 30.0, ground=None)
        edited = world.add("choreo.motion.playback", name="edited", motion=walk)
        original = world.add("choreo.motion.playback", name="original", motion=walk)
        ed = world.add("choreo.path_warper.editor", name="editor", motion=walk, target=edited,
                       original=original, **editor)
        return world, world.get(edited), world.get(original), world.get(ed)

    def test_the_characters_show_the_edit_and_the_original_beside_it(self):
        world, edited, original, editor = self.world(offset=(1.5, -0.25))
        world.step(40)
        # unedited: the edited character is the motion itself, the original the same moved rigidly
        a, b = edited.body_positions(), original.body_positions()
        np.testing.assert_allclose(b - a, np.tile([1.5, -0.25, 0.0], (len(a), 1)), atol=1e-9)
        root = np.asarray(editor.root_path()).reshape(-1, 2)
        np.testing.assert_allclose(a[0][:2], root[40], atol=1e-9)

        points = np.asarray(editor.probe("control_points"))
        editor.move_control_point(2, points[2][0] + 0.6, points[2][1])
        self.assertEqual(float(editor.edits()), 1.0)
        moved = np.asarray(editor.probe("control_points"))
        np.testing.assert_array_equal(moved[2], points[2] + [0.6, 0.0])
        self.assertLessEqual(float(editor.max_target_error()), 1e-3)
        world.step(1)
        # the next step shows the edit on the edited character (its root where the root path
        # says), while the original keeps walking where it did
        root = np.asarray(editor.root_path()).reshape(-1, 2)
        np.testing.assert_allclose(edited.body_positions()[0][:2], root[41], atol=1e-9)
        self.assertGreater(np.linalg.norm(root[41] - a[0][:2]), 0.05)
        walk = choreo.walk("forward")
        np.testing.assert_allclose(original.body_positions()[0][:2] - [1.5, -0.25],
                                   walk.body_positions()[41][0][:2], atol=1e-9)

    def test_a_character_of_another_skeleton_is_refused(self):
        world = choreo.World(dt=1.0 / 30.0)
        human = world.add("choreo.motion.playback", name="human")  # the built-in human
        world.add("choreo.path_warper.editor", name="editor", motion=choreo.walk("forward"),
                  target=human)
        with self.assertRaises(choreo.SceneError) as caught:
            world.step(1)
        text = str(caught.exception)
        self.assertIn("'editor'", text)
        self.assertIn("parameter 'target' = 'human'", text)
        self.assertRegex(text, r"character 'human' has \d+ coordinates, the motion '.*' has 87")

    def test_a_bad_action_names_the_editor(self):
        world, _, _, editor = self.world()
        with self.assertRaises(choreo.SceneError) as caught:
            editor.move_control_point(9, 0.0, 0.0)
        self.assertIn("control point 9 does not exist (the path has 6)", str(caught.exception))


if __name__ == "__main__":
    unittest.main()
