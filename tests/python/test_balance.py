"""The static balance controller through the scene API: scenes/crouch.py (the human crouches
0.28 m on the antagonistic actuator, which carries the balance's planned ground reactions) keeps
its centre of mass inside the support polygon, touches the ground with its soles only and comes
back to its start pose; the same crouch without the planned reactions in the actuator's estimate
falls; bad targets and feet are refused by name. The plan's statics (Σf = m g, the root's
generalised force) are C++ tests in plugins/balance/tests."""

import importlib.util
import os
import unittest

import choreo
from helpers import SOURCE_DIR


def has(type_id):
    return any(f["id"] == type_id for f in choreo.plugins())


def crouch_scene():
    path = os.path.join(SOURCE_DIR, "scenes", "crouch.py")
    spec = importlib.util.spec_from_file_location("crouch", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def run_crouch(compensation):
    scene = crouch_scene()
    world = choreo.World(dt=scene.DT)
    world.use_integrator("choreo.integrators.semi_implicit_euler")
    stand, _ = scene.build(world, compensation=compensation)
    return scene.run(world, stand)


@unittest.skipUnless(has("choreo.balance.static") and has("choreo.antagonistic.actuator"),
                     "needs the balance and antagonistic plugins")
class CrouchTest(unittest.TestCase):
    def test_crouch_keeps_the_centre_of_mass_over_the_feet_and_returns(self):
        r = run_crouch("all")
        # measured when written: drop 0.283 m, margin 0.080 m, others 0.175 m, error 0.51 deg
        self.assertGreaterEqual(r["drop"], 0.25)
        self.assertGreater(r["min_margin"], 0.03)
        self.assertGreater(r["others"], 0.05, "something but the soles came near the ground")
        self.assertLess(r["final_error_deg"], 3.0)
        self.assertFalse(r["fallen"])

    def test_without_the_planned_reactions_the_crouch_falls(self):
        # gravity alone in the estimate: the joints carry the body's weight as if nothing held the
        # feet up, so the legs push the pelvis the wrong way (measured: margin -1.0 m, drop 0.78 m)
        r = run_crouch("gravity")
        self.assertLess(r["min_margin"], 0.0)


@unittest.skipUnless(has("choreo.balance.static"), "needs the balance plugin")
class BadInputTest(unittest.TestCase):
    def test_a_target_without_a_free_root(self):
        world = choreo.World(dt=1e-3)
        world.add("choreo.articulated.character", name="arm", model="rig_arm2")
        world.add("choreo.balance.static", name="balance", target="arm")
        with self.assertRaisesRegex(
                choreo.SceneError,
                r"parameter 'target' = 'arm': model 'rig_arm2' has no free root"):
            world.step(1)

    def test_unknown_feet(self):
        world = choreo.World(dt=1e-3)
        world.add("choreo.articulated.character", name="human", model="human")
        world.add("choreo.balance.static", name="balance", target="human", feet="foot_l hoof")
        with self.assertRaisesRegex(
                choreo.SceneError,
                r"parameter 'feet' = 'foot_l hoof': model 'human' has no body 'hoof'"):
            world.step(1)


if __name__ == "__main__":
    unittest.main()
