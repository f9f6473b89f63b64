"""The antagonistic actuator's conformance tests of digest 002 §8 that need a simulation, through the
scene API on the reference rigs (rig P = rig_hinge, rig C = rig_arm2, rig T = rig_torso_arm), with
the digest's numbers and tolerances. Each names its damping mode, integrator and step (G4): RK4
throughout, dt = 1e-4 s, and 1e-3 s on rig C in CT-02. The algebra (CT-01, the root counts of
CT-07, CT-08a, CT-09's closed forms, CT-15) is in plugins/antagonistic/tests/algebra_test.cc; the
tests that push (CT-06, CT-12) are with the push in test_forces.py."""

import math
import unittest

import numpy as np

import choreo
from helpers import TempDirMixin, run_choreo, write_scene

D = math.pi / 180.0
MGR = 5.0 * 9.81 * 0.3  # rig P: m g r = 14.715 N·m
ENGINES = ("choreo.articulated.character", "choreo.mujoco.character")
RK4 = "choreo.integrators.rk4"


def has_engine(type_id):
    return any(f["id"] == type_id for f in choreo.plugins())


def rig(model, q0, dt=1e-4, engine=ENGINES[0], gravity=(0.0, 0.0, -9.81), **actuator):
    """A world with one rig and one actuator (set points ±3.5 rad, the digest's rigs)."""
    w = choreo.World(dt=dt, gravity=gravity, ground=False)
    w.use_integrator(RK4)
    body = w.add(engine, name="arm", model=model, q0=list(q0), ground_contact=False)
    actuator.setdefault("low_set_point", [-3.5])
    actuator.setdefault("high_set_point", [3.5])
    act = w.add("choreo.antagonistic.actuator", name="act", target=body, **actuator)
    return w, w.get(body), w.get(act)


def sag_root(k):
    """The exact static angle of the uncompensated rod: K(π/2 − φ) = m g r sin φ (Newton)."""
    phi = math.pi / 2
    for _ in range(50):
        f = k * (math.pi / 2 - phi) - MGR * math.sin(phi)
        phi -= f / (-k - MGR * math.cos(phi))
    return phi


def run_trace(w, body, seconds, every=10, probe=None):
    """q (and a probe) every `every` steps: times, q rows, probe rows."""
    times, qs, ps = [], [], []
    for _ in range(int(round(seconds / (w.dt * every)))):
        w.step(every)
        times.append(w.time)
        qs.append(np.array(body.q(), dtype=float))
        if probe is not None:
            ps.append(np.array(probe(), dtype=float).ravel())
    return np.array(times), np.array(qs), (np.array(ps) if probe is not None else None)


class AntagonisticConformanceTest(unittest.TestCase):
    def test_ct02_pd_equivalence_in_simulation(self):
        # rig C, K = 60 per joint compensated for q* = (40°, 60°), k_d = 6 (absolute); start
        # (−30°, 10°); 3 s; RK4, dt = 1e-3, both engines
        for engine in ENGINES:
            if not has_engine(engine):
                continue
            with self.subTest(engine=engine):
                qstar = [40 * D, 60 * D]
                wa, ba, aa = rig("rig_arm2", [-30 * D, 10 * D], dt=1e-3, engine=engine, angle=qstar,
                                 tension=[60.0], damping_mode="absolute", damping=6.0)
                wa.step(0)
                wa.step(1)
                gains = np.array(aa.gains())
                theta_s = (gains[:, 0] * -3.5 + gains[:, 1] * 3.5) / gains.sum(axis=1)
                # the PD twin in a world of its own, same engine, integrator and step
                wp = choreo.World(dt=1e-3, ground=False)
                wp.use_integrator(RK4)
                bp = wp.add(engine, name="arm", model="rig_arm2", q0=[-30 * D, 10 * D],
                            ground_contact=False)
                pd = wp.add("choreo.antagonistic.pd", name="pd", target=bp, set_point=list(theta_s),
                            stiffness=[60.0], damping_mode="absolute", damping=6.0,
                            low_set_point=[-3.5], high_set_point=[3.5])
                bp, pd = wp.get(bp), wp.get(pd)
                wp.step(1)
                np.testing.assert_allclose(np.array(pd.antagonistic_gains()), gains, rtol=1e-12)
                worst_q = worst_tau = 0.0
                for _ in range(2999):
                    ta, tp = np.array(aa.torques()), np.array(pd.torques())
                    # relative to the springs' terms K·(θ_H − θ_L), which is what rounding scales with
                    worst_tau = max(worst_tau, float(np.max(np.abs(ta - tp))) / (60.0 * 7.0))
                    worst_q = max(worst_q, float(np.max(np.abs(np.array(ba.q()) - np.array(bp.q())))))
                    wa.step(1)
                    wp.step(1)
                self.assertLessEqual(worst_q, 1e-9)
                self.assertLessEqual(worst_tau, 1e-12)
                # and the arm did go somewhere: the comparison is not of two resting arms
                self.assertLess(np.max(np.abs(np.array(ba.q()) - qstar)), 0.01)

    def test_ct03_uncompensated_sag(self):
        # rig P, compensation none, θ* = 90°, settle 10 s; paper damping (k_d = 0.1 K); RK4 1e-4
        for k, expected, tol in ((280.0, 3.007, 0.01), (1680.0, 0.502, 0.005), (50.0, 16.19, 0.05)):
            w, body, _ = rig("rig_hinge", [90 * D], angle=[90 * D], tension=[k], compensation="none")
            w.step(100000)
            sag = 90.0 - body.q()[0] / D
            self.assertAlmostEqual(sag, expected, delta=tol, msg=f"K={k}")
            self.assertAlmostEqual(sag, 90.0 - sag_root(k) / D, delta=0.01, msg=f"K={k}")

    def test_ct04_exact_equilibrium_control(self):
        # (a) rig P compensated, targets 30°/90°/135°, K ∈ {50, 280, 1680}, start 0°, 8 s; both engines
        for engine in ENGINES:
            if not has_engine(engine):
                continue
            for target in (30.0, 90.0, 135.0):
                finals = []
                for k in (50.0, 280.0, 1680.0):
                    with self.subTest(engine=engine, target=target, K=k):
                        w, body, act = rig("rig_hinge", [0.0], engine=engine, angle=[target * D],
                                           tension=[k])
                        w.step(80000)
                        phi = body.q()[0]
                        self.assertLess(abs(phi / D - target), 0.01)
                        kl, kh = np.array(act.gains())[0]
                        self.assertAlmostEqual(kl * (-3.5 - phi) + kh * (3.5 - phi),
                                               MGR * math.sin(phi), delta=1e-6)
                        finals.append(phi / D)
                self.assertLess(max(finals) - min(finals), 0.01)
        # (b) rig C compensated with G(q*), q* = (40°, 60°), K ∈ {30, 100, 1000}, 10 s (dt 1e-3 does
        # not carry K = 1000 with k_d = 100 on link 2: the actuator says so, G4)
        finals = []
        for k in (30.0, 100.0, 1000.0):
            w, body, act = rig("rig_arm2", [0.0, 0.0], angle=[40 * D, 60 * D], tension=[k])
            w.step(100000)
            q = np.array(body.q())
            np.testing.assert_array_less(np.abs(q / D - [40.0, 60.0]), 0.01)
            finals.append(q / D)
        self.assertLess(float(np.max(np.ptp(np.array(finals), axis=0))), 0.01)

    def test_ct05_isoangle_tension_change_needs_no_load(self):
        # rig P at rest at 90°, compensated, K = 100; tension to 1000 over 1 s then to 30 over 1 s
        # by tension-only poses (the isoangle line, slope σ only); paper damping; RK4 1e-4
        anim = [{"time": 0.0, "duration": 1.0, "tension": [1000.0], "transition": "linear"},
                {"time": 1.0, "duration": 1.0, "tension": [30.0], "transition": "linear"}]
        w, body, act = rig("rig_hinge", [90 * D], angle=[90 * D], tension=[100.0], animation=anim)
        _, q, k = run_trace(w, body, 2.5, every=10, probe=act.stiffness)
        self.assertLessEqual(float(np.max(np.abs(q[:, 0] - 90 * D))), 1e-6)
        self.assertGreater(float(np.max(k)), 999.0)  # the ramp happened
        self.assertAlmostEqual(float(k[-1, 0]), 30.0, delta=1e-9)
        # PD with its K = 100-compensated set point, k_s raised to 1000: pulled to the set point
        w = choreo.World(dt=1e-4, ground=False)
        w.use_integrator(RK4)
        b = w.add("choreo.articulated.character", name="arm", model="rig_hinge", q0=[90 * D],
                  ground_contact=False)
        pd = w.add("choreo.antagonistic.pd", name="pd", target=b, angle=[90 * D], stiffness=[100.0])
        b, pd = w.get(b), w.get(pd)
        w.step(1)
        self.assertAlmostEqual(pd.pd_gains()[0][1] / D, 98.431, delta=0.001)
        pd.stiffness = [1000.0]
        w.step(50000)
        self.assertAlmostEqual(b.q()[0] / D, 97.60, delta=0.05)

    def pushed(self, k, force, frame, seconds, push=None, **actuator):
        """Rig P held at 90° (compensated) with a step force at its 0.6 m tip from t = 0; the
        deflection from 90° (degrees) every 1 ms."""
        w = choreo.World(dt=1e-4, ground=False)
        w.use_integrator(RK4)
        b = w.add("choreo.articulated.character", name="arm", model="rig_hinge", q0=[90 * D],
                  ground_contact=False)
        w.add("choreo.forces.push", name="push", target=b, body="rod", point=(0, 0, -0.6),
              force=force, frame=frame, profile="step", start=0.0, **(push or {}))
        w.add("choreo.antagonistic.actuator", name="act", target=b, angle=[90 * D], tension=[k],
              low_set_point=[-3.5], high_set_point=[3.5], **actuator)
        _, q, _ = run_trace(w, w.get(b), seconds, every=10)
        return q[:, 0] / D - 90.0

    def test_ct06_sag_scales_as_one_over_k_under_an_unmodelled_load(self):
        # a 1 kg point mass at the tip (9.81 N down, 5.886 N·m at the horizontal) that the
        # compensation does not know; the mirror: a load only told to the estimate (applied =
        # False, compensation = all) that the body does not carry; paper damping; RK4 1e-4
        sags, rises = {}, {}
        for k, want in ((140.0, 2.402), (280.0, 1.2035), (560.0, 0.602), (1120.0, 0.301)):
            sags[k] = -self.pushed(k, (0, 0, -9.81), "world", 6.0)[-1]
            self.assertAlmostEqual(sags[k], want, delta=0.01 * want, msg=f"K={k}")
            rises[k] = self.pushed(k, (0, 0, -9.81), "world", 6.0, push={"applied": False},
                                   compensation="all", loads="push")[-1]
        for k in (560.0, 1120.0):
            self.assertAlmostEqual(sags[k / 2] / sags[k], 2.00, delta=0.01)
        self.assertAlmostEqual(rises[280.0], 1.205, delta=0.01 * 1.205)
        for k in sags:
            self.assertAlmostEqual(rises[k], sags[k], delta=0.01 * sags[k])

    def test_ct12_bracing_the_45_newton_calibration(self):
        # 45 N perpendicular to the rod at the tip (27 N·m), a step held 2 s; paper damping
        peaks = {}
        for k, want in ((280.0, 5.54), (560.0, 2.76), (1680.0, 0.921), (2800.0, None)):
            peaks[k] = float(np.max(np.abs(self.pushed(k, (45, 0, 0), "body", 2.0))))
            if want is not None:
                self.assertAlmostEqual(peaks[k], want, delta=0.01 * want, msg=f"K={k}")
        products = [peaks[k] * k * D for k in sorted(peaks)]
        self.assertLess(max(products) / min(products) - 1.0, 0.01)
        ordered = [peaks[k] for k in sorted(peaks)]
        self.assertTrue(all(a > b for a, b in zip(ordered, ordered[1:])))
        self.assertGreaterEqual(peaks[280.0] / peaks[2800.0], 8.0)

    def test_ct07_low_gain_instability(self):
        # rig P compensated, φ* = 150°, K* = −m g r cos φ* = 12.744; ±0.01 rad, 10 s; paper damping
        kstar = -MGR * math.cos(150 * D)
        for sign in (1.0, -1.0):
            w, body, act = rig("rig_hinge", [150 * D + sign * 0.01], angle=[150 * D],
                               tension=[1.2 * kstar], stability="allow")
            w.step(100000)
            self.assertLess(abs(body.q()[0] / D - 150.0), 0.01)
            self.assertEqual(act.stable()[0], 1.0)
        w, body, act = rig("rig_hinge", [150 * D - 0.01], angle=[150 * D], tension=[0.8 * kstar],
                           stability="allow")
        w.step(1)
        np.testing.assert_allclose(np.array(act.gains())[0], [0.233, 9.961], atol=1e-3)
        self.assertEqual(act.stable()[0], 0.0)
        w.step(99999)
        self.assertAlmostEqual(body.q()[0] / D, 119.06, delta=0.1)
        # the default policy raises the unstable request to 1.2 dE/dθ and holds the pose
        w, body, act = rig("rig_hinge", [150 * D - 0.01], angle=[150 * D], tension=[0.8 * kstar])
        w.step(100000)
        self.assertAlmostEqual(act.stiffness()[0], 1.2 * kstar, delta=1e-4)
        self.assertLess(abs(body.q()[0] / D - 150.0), 0.01)

    def test_ct08_straight_constant_stiffness_path(self):
        # rig P 30° → 120° in 1 s, linear s, E at the end points only (straight path), constant K;
        # the quasi-static equilibrium of the gains under the true gravity against the ramp
        for k, bound in ((280.0, 0.85), (1680.0, 0.145), (1e4, 0.025)):
            anim = [{"time": 0.1, "duration": 1.0, "pose": [120 * D], "transition": "linear",
                     "path": "straight"}]
            w, body, act = rig("rig_hinge", [30 * D], angle=[30 * D], tension=[k], animation=anim)
            t, q, gains = run_trace(w, body, 2.2, every=20, probe=act.gains)
            worst = 0.0
            for ti, (kl, kh) in zip(t, gains):
                # the gains read after a step are those set at its start, t − dt
                u = min(max((ti - w.dt - 0.1) / 1.0, 0.0), 1.0)
                phi = (30 + 90 * u) * D
                for _ in range(30):  # Newton on kL(θL−φ) + kH(θH−φ) − m g r sin φ = 0
                    f = kl * (-3.5 - phi) + kh * (3.5 - phi) - MGR * math.sin(phi)
                    phi -= f / (-(kl + kh) - MGR * math.cos(phi))
                self.assertAlmostEqual(kl + kh, k, delta=1e-9 * k)
                worst = max(worst, abs(phi / D - (30 + 90 * u)))
            self.assertLessEqual(worst, bound, msg=f"K={k}")
            self.assertGreater(worst, 0.2 * bound, msg=f"K={k}: the deviation falls as 1/K")
            self.assertLess(abs(q[-1, 0] / D - 120.0), 0.01)

    def test_ct09_tension_change_warps_timing(self):
        # E = 0 (no gravity), straight path (0°, K0) → (90°, K1) in 1 s, linear s, ζ = 1
        crossing = {}
        for k0, k1 in ((2000.0, 500.0), (500.0, 2000.0)):
            anim = [{"time": 0.0, "duration": 1.0, "pose": [90 * D], "tension": [k1],
                     "transition": "linear", "path": "straight"}]
            w, body, _ = rig("rig_hinge", [0.0], gravity=(0.0, 0.0, 0.0), angle=[0.0], tension=[k0],
                             animation=anim, damping_mode="zeta", damping=1.0)
            t, q, _ = run_trace(w, body, 1.2, every=5)
            crossing[k0] = float(t[np.argmax(q[:, 0] >= 45 * D)])
        self.assertGreater(crossing[2000.0], 0.5)  # high → low starts slowly
        self.assertLess(crossing[500.0], 0.5)  # low → high starts fast

    def test_ct10_tracking_and_the_damping_lag(self):
        # rig P 30° → 120°, ease-in/out Hermite, T = 1 s, curved, constant K; RK4 1e-4
        def hermite(u):
            u = min(max(u, 0.0), 1.0)
            return 3 * u * u - 2 * u ** 3

        expected = {"paper": {280.0: 12.98, 1680.0: 12.98, 1e4: 12.98},
                    "zeta": {280.0: 12.08, 1680.0: 5.08, 1e4: 2.09}}
        for mode, rows in expected.items():
            errors = []
            for k, want in rows.items():
                anim = [{"time": 0.0, "duration": 1.0, "pose": [120 * D]}]
                extra = {"damping_mode": "zeta", "damping": 1.0} if mode == "zeta" else {}
                w, body, act = rig("rig_hinge", [30 * D], angle=[30 * D], tension=[k],
                                   animation=anim, **extra)
                t, q, eq = run_trace(w, body, 2.0, every=10, probe=act.equilibrium)
                des = np.array([(30 + 90 * hermite(ti - w.dt * 10 * 0)) * D for ti in t])
                # the commanded equilibrium is θ_des at the start of each step
                prev = np.array([(30 + 90 * hermite(ti - w.dt)) * D for ti in t])
                self.assertLess(float(np.max(np.abs(eq[:, 0] - prev))), 1e-9)
                err = float(np.max(np.abs(q[:, 0] - des))) / D
                tol = 0.3 if mode == "paper" else 0.03 * want
                self.assertAlmostEqual(err, want, delta=tol, msg=f"{mode} K={k}")
                self.assertLess(abs(q[-1, 0] / D - 120.0), 0.01)
                errors.append(err)
            if mode == "zeta":
                self.assertTrue(errors[0] > errors[1] > errors[2])

    def test_ct11_low_tension_bounces(self):
        # rig P compensated at 90°, start at 60° (a step), paper damping; overshoot past 90°
        for k, want, tol in ((20.0, 13.0, 0.3), (50.0, 6.34, 0.2), (280.0, 0.0, 0.01),
                             (1680.0, 0.0, 0.01)):
            w, body, _ = rig("rig_hinge", [60 * D], angle=[90 * D], tension=[k])
            _, q, _ = run_trace(w, body, 6.0, every=10)
            over = max(0.0, float(np.max(q[:, 0])) / D - 90.0)
            if want > 0:
                self.assertAlmostEqual(over, want, delta=tol, msg=f"K={k}")
            else:
                self.assertLess(over, tol, msg=f"K={k}")

    def test_ct13_relaxed_limb_swings_passively(self):
        # rig T (horizontal plane, gravity off): torso K = 3000, 0 → 60° ease-in/out in 0.5 s; arm
        # held at relative 0° with K2; paper damping; RK4 1e-4
        peaks, late = {}, {}
        for k2, want in ((20.0, 22.4), (50.0, 8.81), (200.0, 1.89), (2000.0, 0.178)):
            anim = [{"time": 0.0, "duration": 0.5, "joints": "torso", "pose": [60 * D]}]
            w, body, _ = rig("rig_torso_arm", [0.0, 0.0], gravity=(0.0, 0.0, 0.0),
                             angle=[0.0, 0.0], tension=[3000.0, k2], animation=anim)
            t, q, _ = run_trace(w, body, 3.0, every=10)
            peaks[k2] = float(np.max(np.abs(q[:, 1]))) / D
            late[k2] = float(np.max(np.abs(q[t > 1.0, 1]))) / D
            self.assertAlmostEqual(peaks[k2], want, delta=0.05 * want, msg=f"K2={k2}")
        self.assertGreaterEqual(peaks[20.0] / peaks[200.0], 8.0)
        self.assertGreaterEqual(peaks[200.0] / peaks[2000.0], 8.0)
        self.assertGreater(late[20.0], 5.0)
        self.assertLess(late[2000.0], 0.05)

    def test_ct14_low_gain_lag_lead_overshoot(self):
        # rig P, straight constant-K path, E at the end points, ease-in/out, T = 1 s, K = 15, paper
        # damping; signed error along the motion direction against the kinematic curve
        def trace(start, end, k, **extra):
            anim = [{"time": 0.0, "duration": 1.0, "pose": [end * D], "path": "straight"}]
            w, body, act = rig("rig_hinge", [start * D], angle=[start * D], tension=[k],
                               animation=anim, **extra)
            t, q, cmd = run_trace(w, body, 3.0, every=10, probe=act.commanded)
            sign = 1.0 if end > start else -1.0
            # the commanded angle is read after the step that used it: compare with the q before
            err = sign * (q[:-1, 0] - cmd[1:, 0]) / D
            over = sign * (q[:, 0] / D - end)
            return t[:-1], err, float(np.max(over))

        t, err, over = trace(120.0, 30.0, 15.0)
        self.assertTrue(np.all(err[t <= 0.6] < 0.0))
        self.assertTrue(np.any(err[(t >= 0.8) & (t <= 1.0)] > 0.0))
        self.assertGreaterEqual(over, 5.0)
        t, err, over = trace(30.0, 120.0, 15.0)
        self.assertTrue(np.all(err[(t > 0.01) & (t <= 1.0)] < 0.0))
        self.assertGreaterEqual(over, 5.0)
        for start, end in ((120.0, 30.0), (30.0, 120.0)):
            t, err, over = trace(start, end, 2000.0, damping_mode="zeta", damping=1.0)
            self.assertLess(float(np.max(np.abs(err))), 6.0)
            self.assertLess(over, 0.01)

    def test_overlapping_poses_the_latest_owns_the_dof(self):
        # G12: a pose started while another moves the same DOF takes it from the commanded angle
        # of that moment; the DOFs it does not list keep following the first pose
        anim = [{"time": 0.0, "duration": 1.0, "pose": [90 * D, 40 * D]},
                {"time": 0.5, "duration": 0.5, "joints": "torso", "pose": [0.0],
                 "transition": "linear"}]
        w, body, act = rig("rig_torso_arm", [0.0, 0.0], gravity=(0.0, 0.0, 0.0), angle=[0.0, 0.0],
                           tension=[3000.0, 3000.0], animation=anim)
        w.step(5000)  # t = 0.5: the first pose's ease-in/out is half way (s = 0.5)
        np.testing.assert_allclose(act.commanded(), [45 * D, 20 * D], atol=1e-3)
        w.step(2500)  # t = 0.75: the torso half way from 45° to 0° on its linear ramp
        self.assertAlmostEqual(act.commanded()[0], 22.5 * D, delta=2e-3)
        w.step(12500)
        np.testing.assert_allclose(body.q(), [0.0, 40 * D], atol=0.01 * D)
        np.testing.assert_allclose(act.commanded(), [0.0, 40 * D], atol=1e-12)


class AntagonisticInputTest(TempDirMixin, unittest.TestCase):
    HEADER = ("import choreo, math\nworld = choreo.World(dt=1e-3, ground=False)\n"
              "arm = world.add('choreo.articulated.character', name='arm', model='rig_hinge', "
              "ground_contact=False)\n")

    def run_scene(self, body):
        r = run_choreo("run", write_scene(self.tmp, self.HEADER + body))
        return r

    def failing(self, body):
        r = self.run_scene(body + "world.run(until=0.01)\n")
        self.assertGreater(r.returncode, 0, r.stderr)
        return r.stderr

    def test_bad_input_names_the_dof_the_value_and_the_range(self):
        err = self.failing("world.add('choreo.antagonistic.actuator', name='act', target=arm, "
                           "angle=[4.2])\n")
        self.assertIn("'act'", err)
        self.assertIn("DOF 'hinge' = 4.2 rad", err)
        self.assertIn("(-3.9, 3.9) rad", err)
        err = self.failing("world.add('choreo.antagonistic.actuator', target=arm, tension=[-5])\n")
        self.assertIn("parameter 'tension' of DOF 'hinge' = -5", err)
        self.assertIn("K >= 0", err)
        err = self.failing("world.add('choreo.antagonistic.actuator', target=arm, joints='elbow')\n")
        self.assertIn("'elbow' is not a joint of character 'rig_hinge' (allowed: hinge)", err)
        err = self.failing("g = world.add('choreo.particles.spring_chain', name='other')\n"
                           "world.add('choreo.antagonistic.actuator', target=g)\n")
        self.assertIn("'other' is not a character simulator", err)
        err = self.failing("world.add('choreo.antagonistic.actuator', target=arm, "
                           "animation=[{'time': 1, 'pose': [9]}])\n")
        self.assertIn("animation[0] 'pose' of DOF 'hinge' = 9 rad", err)
        err = self.failing("world.add('choreo.antagonistic.actuator', target=arm, "
                           "low_set_point=[-3.0])\n")
        self.assertIn("DOF 'hinge': set points (-3, 3.9) rad must lie outside its joint range "
                      "[-3.4, 3.4] rad", err)

    def test_infeasible_and_unstable_requests_are_reported(self):
        # below K_min at the horizontal (7.63 N·m/rad): raised, with the numbers in the warning
        r = self.run_scene("a = world.add('choreo.antagonistic.actuator', target=arm, "
                           "angle=[math.pi / 2], tension=[5], low_set_point=[-3.5], "
                           "high_set_point=[3.5])\nworld.run(until=0.01)\n"
                           "print('K %.4f' % world.get(a).stiffness()[0])\n")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("cannot hold 90 deg against E = -14.715 N*m", r.stderr)
        self.assertIn("K >= K_min = 7.6275", r.stderr)
        self.assertIn("damping_mode=paper", r.stderr)
        self.assertIn("K 7.6275", r.stdout)
        # the unstable 0.8 K* at 150° with stability = warn: kept, with the bound named
        r = self.run_scene("a = world.add('choreo.antagonistic.actuator', target=arm, "
                           "angle=[150 * math.pi / 180], tension=[10.2], stability='warn')\n"
                           "world.run(until=0.01)\n")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("unstable request at the start: DOF 'hinge' K = 10.2 <= dE/dtheta = 12.74", r.stderr)

    def test_gains_the_step_does_not_carry_are_kept_and_reported(self):
        # G4: K = 1e6 on rig P (I = 0.6) at dt = 1e-3 gives ω_n·dt = 1.29; the actuator keeps the
        # gains and names the step that would carry them (0.2/ω_n = 1.5e-4 s and I/(2 k_d) = 3e-6 s)
        r = self.run_scene("a = world.add('choreo.antagonistic.actuator', target=arm, "
                           "angle=[0.5], tension=[1e6])\nworld.run(until=0.001)\n"
                           "print('K %.0f' % world.get(a).stiffness()[0])\n")
        self.assertIn("DOF 'hinge' is stiffer than a step of 0.001 s carries", r.stderr)
        self.assertIn("omega_n * dt = 1.29099 (carried: <= 0.2)", r.stderr)
        self.assertIn("use a step of at most 3e-06 s", r.stderr)
        self.assertIn("damping_mode=paper", r.stderr)
        self.assertIn("K 1000000", r.stdout)


if __name__ == "__main__":
    unittest.main()
