"""Articulated characters through the scene API: energy and momentum conservation, the articulated
engine against MuJoCo, a dropped body coming to rest (and the ground's force on it), a push
(choreo.forces.push), and bad input (issue: articulated characters).
ABA against CRBA + RNEA and the kinematic derivatives are C++ tests (plugins/articulated/tests,
tests/unit/sdk)."""

import math
import os
import unittest

import numpy as np

import choreo
from helpers import TempDirMixin, run_choreo, write_scene

ENGINES = ("choreo.articulated.character", "choreo.mujoco.character")


def has_engine(type_id):
    return any(f["id"] == type_id for f in choreo.plugins())


def hinge_chain(links=5, length=0.3, mass=1.0, radius=0.02):
    """An undamped chain of uniform rods hinged about y, hanging from (0, 0, 2)."""
    c = choreo.Character(f"chain{links}")
    parent = None
    for i in range(links):
        i_long = 0.5 * mass * radius * radius
        i_tr = mass * length * length / 12.0 + 0.25 * mass * radius * radius
        c.body(f"link{i}", parent=parent, joint="hinge", axis=(0, 1, 0),
               pos=(0, 0, 2.0) if parent is None else (0, 0, -length), mass=mass,
               com=(0, 0, -length / 2), inertia=(i_tr, i_tr, i_long),
               capsule=((0, 0, 0), (0, 0, -length), radius))
        parent = f"link{i}"
    return c


def floating_body():
    """A free root with a ball-jointed and a hinged child: rotation, translation, quaternions."""
    c = choreo.Character("floater")
    c.body("torso", joint="free", pos=(0, 0, 1), mass=10.0, com=(0.01, 0.02, 0.1),
           inertia=(0.3, 0.25, 0.1), capsule=((0, 0, -0.2), (0, 0, 0.3), 0.12))
    c.body("arm", parent="torso", joint="ball", pos=(0.0, 0.2, 0.25), mass=2.0, com=(0, 0.15, 0),
           inertia=(0.02, 0.003, 0.02), capsule=((0, 0, 0), (0, 0.3, 0), 0.04))
    c.body("hand", parent="arm", joint="hinge", axis=(1, 0, 0), pos=(0, 0.3, 0), mass=0.5,
           com=(0, 0.05, 0), inertia=(0.001, 0.0005, 0.001))
    c.body("leg", parent="torso", joint="euler3", pos=(0, -0.1, -0.2), mass=4.0, com=(0, 0, -0.2),
           inertia=(0.05, 0.05, 0.01), capsule=((0, 0, 0), (0, 0, -0.4), 0.06))
    return c


def box_body(half=(0.2, 0.15, 0.1), mass=5.0, z=0.5):
    c = choreo.Character("box")
    hx, hy, hz = half
    c.body("box", joint="free", pos=(0, 0, z), mass=mass,
           inertia=(mass / 3 * (hy * hy + hz * hz), mass / 3 * (hx * hx + hz * hz), mass / 3 * (hx * hx + hy * hy)))
    for sx in (-1, 1):
        for sy in (-1, 1):
            for sz in (-1, 1):
                c.contact("box", (sx * hx, sy * hy, sz * hz), radius=0.01)
    return c


def energy_series(integrator, dt, seconds):
    world = choreo.World(dt=dt, ground=None)
    world.use_integrator(integrator)
    chain = world.add("choreo.articulated.character", name="chain", model=hinge_chain(),
                      q0=[1.2, -0.4, 0.3, 0.8, -0.2])
    energies = []
    for _ in range(int(round(seconds / dt / 10))):
        world.step(10)
        energies.append(float(world.get(chain).energy()))
    return np.array(energies)


class ConservationTest(unittest.TestCase):
    def test_undamped_chain_energy_rk4_conserved_semi_implicit_bounded(self):
        e = energy_series("choreo.integrators.rk4", 1e-3, 5.0)
        scale = np.max(np.abs(e - e.min())) + abs(e[0])
        drift = np.max(np.abs(e - e[0])) / scale
        self.assertLess(drift, 1e-6, f"RK4 energy drift {drift:.3g}")
        # Semi-implicit Euler steps the velocity, not the momentum H(q)·v, so with a mass matrix
        # that depends on q it is not symplectic: over 60 s the error wanders to about 12 % of E0
        # (measured), then stays there. Bounded means: below 15 %, and the last 20 s reach no
        # further than 1.25 × the 20 s before.
        e = energy_series("choreo.integrators.semi_implicit_euler", 1e-3, 60.0)
        dev = np.abs(e - e[0]) / abs(e[0])
        third = len(dev) // 3
        self.assertLess(dev.max(), 0.15, f"semi-implicit Euler energy error {dev.max():.3g} of E0")
        self.assertLess(dev[2 * third:].max(), 1.25 * dev[third:2 * third].max(),
                        f"energy error still growing: {dev[third:2 * third].max():.3g} then {dev[2 * third:].max():.3g}")

    def test_every_kernel_integrator_drives_the_chain(self):
        # explicit Euler gains energy, implicit Euler (the plugin's Jacobian) loses it, the rest
        # stay close; none blows up
        for name in ("explicit_euler", "semi_implicit_euler", "velocity_verlet", "rk4", "implicit_euler"):
            with self.subTest(integrator=name):
                e = energy_series(f"choreo.integrators.{name}", 1e-3, 2.0)
                self.assertTrue(np.all(np.isfinite(e)))
                change = (e[-1] - e[0]) / abs(e[0])
                self.assertLess(abs(change), 0.2, f"{name}: energy changed by {change:.3g}")
                if name == "explicit_euler":
                    self.assertGreater(change, 0.0)
                if name == "implicit_euler":
                    self.assertLess(change, 0.0)

    def test_free_floating_momentum_conserved_in_zero_gravity(self):
        for engine in ENGINES:
            if not has_engine(engine):
                continue
            with self.subTest(engine=engine):
                # RK4 conserves only linear invariants exactly; momenta are nonlinear in (q, v),
                # and the stage velocities of ball and free joints are retracted without the dexp
                # correction, which makes RK4 second order there: 7e-7 at dt = 1e-3, 7e-9 at 1e-4
                world = choreo.World(dt=2e-5, gravity=(0, 0, 0), ground=None)
                world.use_integrator("choreo.integrators.rk4")
                extra = {"mujoco_integrator": "rk4"} if "mujoco" in engine else {}
                body = world.add(engine, name="floater", model=floating_body(), ground_contact=False,
                                 qdot0=[0.3, -0.2, 0.5, 1.5, -2.0, 0.7, 3.0, -1.0, 2.0, 4.0, 1.0, -2.0, 0.5],
                                 **extra)
                p0 = world.get(body).linear_momentum()
                l0 = world.get(body).angular_momentum()
                world.run(until=1.0)
                p1 = world.get(body).linear_momentum()
                l1 = world.get(body).angular_momentum()
                self.assertLess(np.linalg.norm(p1 - p0) / np.linalg.norm(p0), 1e-9, f"P {p0} -> {p1}")
                self.assertLess(np.linalg.norm(l1 - l0) / np.linalg.norm(l0), 1e-9, f"L {l0} -> {l1}")
                # the centre of mass moves in a straight line at P/m
                self.assertGreater(np.linalg.norm(world.get(body).qdot()), 1.0)


@unittest.skipUnless(has_engine("choreo.mujoco.character"), "built without MuJoCo")
class EngineAgreementTest(unittest.TestCase):
    def test_pendulum_chains_agree_with_mujoco(self):
        for links in (1, 3, 8):
            with self.subTest(links=links):
                trajectories = []
                for engine in ENGINES:
                    world = choreo.World(dt=1e-4, ground=None)
                    world.use_integrator("choreo.integrators.rk4")
                    q0 = [0.9 * (-1) ** i / (1 + i) for i in range(links)]
                    extra = {"mujoco_integrator": "rk4"} if "mujoco" in engine else {}
                    chain = world.add(engine, name="chain", model=hinge_chain(links), q0=q0, **extra)
                    samples = []
                    for _ in range(100):
                        world.step(100)
                        samples.append(world.get(chain).q())
                    trajectories.append(np.array(samples))
                diff = np.max(np.abs(trajectories[0] - trajectories[1]))
                self.assertLess(diff, 1e-6, f"{links} links: max |q_articulated - q_mujoco| = {diff:.3g} rad")


class ContactTest(unittest.TestCase):
    PENETRATION_BOUND = 2e-3  # m, the 5 kg box: documented in docs/techniques/characters.md
    RAGDOLL_PENETRATION_BOUND = 5e-3  # m, the human lying on its (softened) contact springs

    def test_dropped_box_comes_to_rest_on_the_ground(self):
        world = choreo.World(dt=1e-3)
        world.use_integrator("choreo.integrators.semi_implicit_euler")
        box = world.add("choreo.articulated.character", name="box", model=box_body(), yaw=0.3,
                        qdot0=[0.5, 0.0, 0.0, 0.4, -0.3, 1.0])
        world.run(until=4.0)
        proxy = world.get(box)
        speed = np.linalg.norm(proxy.qdot())
        heights = proxy.contact_heights()
        self.assertLess(speed, 1e-3, f"still moving at {speed:.3g}")
        self.assertLess(-heights.min(), self.PENETRATION_BOUND)
        self.assertGreater(-heights.min(), 0.0)  # resting on penalty springs: slightly in
        # the bottom four corners carry the weight, the top four are in the air
        self.assertEqual(int(np.sum(heights < 0.0)), 4)
        # static balance: 5 kg · 9.81 = the springs' total push (each at the stiffness in use,
        # which the plugin may lower for a stable step)
        k = proxy.contact_gains()[:, 0]
        down = heights < 0.0
        self.assertAlmostEqual(float(-(heights[down] * k[down]).sum()), 5.0 * 9.81, delta=0.05)
        # and the ground's forces the probes report carry the same weight, straight up
        np.testing.assert_allclose(proxy.contact_force_total(), [0.0, 0.0, 5.0 * 9.81], atol=0.05)
        self.assertEqual(proxy.contact_forces().shape, (8, 3))


    def test_ragdoll_human_comes_to_rest(self):
        # scenes/ragdoll_drop.py in short: the limp human (joint damping 1) dropped from 1 m
        world = choreo.World(dt=5e-4)
        world.use_integrator("choreo.integrators.semi_implicit_euler")
        human = world.add("choreo.articulated.character", name="human", model="human",
                          position=(0, 0, 1.0), yaw=0.4, joint_damping=1.0)
        world.step(1)
        qdot = world.get(human).qdot()
        qdot[0], qdot[4] = 0.8, 2.0
        world.get(human).set_qdot(qdot)
        world.run(until=8.0)
        p = world.get(human)
        self.assertLess(np.abs(p.qdot()).max(), 1e-3)
        self.assertLess(-p.contact_heights().min(), self.RAGDOLL_PENETRATION_BOUND)
        self.assertLess(p.center_of_mass()[2], 0.15)  # lying down


class PushTest(unittest.TestCase):
    """choreo.forces.push in a scene (the C++ tests in plugins/forces/tests cover the rest)."""

    def rod_world(self, **push):
        world = choreo.World(dt=1e-3)
        world.use_integrator("choreo.integrators.semi_implicit_euler")
        rod = world.add("choreo.articulated.character", name="rod", model="rig_hinge",
                        q0=[math.pi / 2])
        if push:
            world.add("choreo.forces.push", name="push", target=rod, body="rod",
                      point=(0, 0, -0.6), **push)
        return world, rod

    def test_the_45_newton_calibration_push_on_the_horizontal_rod(self):
        # digest 002 CT-12: 45 N perpendicular at the tip is 27 N·m against gravity's
        # −14.715 N·m, so one step from rest gives φ̇ = dt (27 − 14.715) / I_pivot
        world, rod = self.rod_world(force=(45, 0, 0), frame="body")
        world.step(1)
        self.assertAlmostEqual(float(world.get(rod).qdot()[0]), 1e-3 * (27.0 - 14.715) / 0.6,
                               delta=1e-12)
        push = world.get("push")
        np.testing.assert_allclose(push.world_force(), [0.0, 0.0, 45.0], atol=1e-12)
        np.testing.assert_allclose(push.world_point(), [0.6, 0.0, 1.0], atol=1e-12)

    def test_a_push_only_told_to_estimators_moves_nothing(self):
        told, rod = self.rod_world(force=(45, 0, 0), frame="body", applied=False)
        alone, rod_alone = self.rod_world()
        told.step(500)
        alone.step(500)
        np.testing.assert_array_equal(told.get(rod).q(), alone.get(rod_alone).q())
        self.assertAlmostEqual(float(np.linalg.norm(told.get("push").world_force())), 45.0,
                               delta=1e-9)


class BvhExportTest(TempDirMixin, unittest.TestCase):
    def test_a_recorded_run_exports_to_bvh_and_loads_back(self):
        rec, out = os.path.join(self.tmp, "drop.chrec"), os.path.join(self.tmp, "drop.bvh")
        world = choreo.World(dt=1e-3)
        world.add("choreo.articulated.character", name="human", model="human", position=(0, 0, 0.3))
        world.record(rec, every=10)
        world.run(until=0.3)
        data = choreo.load(rec)
        q = data["human"]["q"]
        joints, channels, frames = choreo.export_bvh(out, "human", q, fps=100.0)
        self.assertEqual(frames, len(q))
        self.assertGreater(channels, 46)  # ball joints and rotated hinges write three channels
        with open(out) as f:
            self.assertEqual(f.readline().strip(), "HIERARCHY")
        # the file is a character of its own, with the human's bodies
        again = choreo.World(dt=1e-3, ground=None)
        h = again.add("choreo.articulated.character", name="from_bvh", model=out)
        again.step(1)
        self.assertEqual(len(again.get(h).body_positions()), 27)
        with self.assertRaisesRegex(choreo.SceneError, r"not a whole number of 54-coordinate frames"):
            choreo.export_bvh(out, "human", q[:, :10], fps=100.0)


class BadInputTest(TempDirMixin, unittest.TestCase):
    def test_builder_errors_name_body_and_value(self):
        c = choreo.Character("bad")
        c.body("root", joint="free", mass=1.0)
        with self.assertRaisesRegex(choreo.CharacterError, r"body 'arm'.*parent 'torso' does not exist"):
            c.body("arm", parent="torso")
        with self.assertRaisesRegex(choreo.CharacterError, r"body 'leg'.*mass -2.0 kg.*must be > 0"):
            c.body("leg", parent="root", mass=-2.0)
        with self.assertRaisesRegex(choreo.CharacterError, r"body 'leg'.*mass 0(\.0)? kg"):
            c.body("leg", parent="root", mass=0)
        with self.assertRaisesRegex(choreo.CharacterError, r"not positive definite"):
            c.body("leg", parent="root", inertia=(1.0, -0.1, 1.0))
        with self.assertRaisesRegex(choreo.CharacterError, r"not positive definite"):
            c.body("leg", parent="root", inertia=[[1, 2, 0], [2, 1, 0], [0, 0, 1]])

    def test_mjcf_that_mujoco_rejects_passes_its_message_on(self):
        path = os.path.join(self.tmp, "broken.xml")
        with open(path, "w") as f:
            f.write('<mujoco><worldbody><body name="a"><joint type="hinge"/>'
                    '<geom type="sphere" size="0.1"/></body></worldbody>\n<bogus/></mujoco>\n')
        world = choreo.World(dt=1e-3)
        world.add("choreo.articulated.character", name="x", model=path)
        with self.assertRaises(choreo.SceneError) as ctx:
            world.check()
        msg = str(ctx.exception)
        self.assertIn("broken.xml", msg)
        self.assertIn("MuJoCo", msg)
        self.assertIn("bogus", msg)

    def test_unknown_model_lists_the_built_in_names(self):
        world = choreo.World(dt=1e-3)
        world.add("choreo.articulated.character", name="x", model="humanoid_42")
        with self.assertRaisesRegex(choreo.SceneError, r"humanoid_42.*rig_hinge"):
            world.check()

    def test_wrong_length_q0_names_the_lengths(self):
        world = choreo.World(dt=1e-3, ground=None)
        world.add("choreo.articulated.character", name="x", model=hinge_chain(3), q0=[0.1, 0.2])
        with self.assertRaisesRegex(choreo.SceneError, r"q0.*needs 3 values.*got 2"):
            world.check()

    @unittest.skipUnless(has_engine("choreo.mujoco.character"), "built without MuJoCo")
    def test_mujoco_blowing_up_stops_the_run_instead_of_resetting(self):
        world = choreo.World(dt=1e-3, ground=None)
        world.add("choreo.mujoco.character", name="chain", model=hinge_chain(3), qdot0=[1e11, 0.0, 0.0])
        with self.assertRaisesRegex(choreo.SceneError, r"'chain' \(choreo.mujoco.character.*step 0"):
            world.step(5)

    def test_set_q_checks_its_length(self):
        world = choreo.World(dt=1e-3, ground=None)
        chain = world.add("choreo.articulated.character", name="x", model=hinge_chain(3))
        world.step(1)
        with self.assertRaisesRegex(Exception, r"set_q.*needs 3 values.*link0"):
            world.get(chain).set_q([0.0] * 4)


if __name__ == "__main__":
    unittest.main()
