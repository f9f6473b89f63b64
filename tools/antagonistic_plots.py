#!/usr/bin/env python3
"""Plots for docs/techniques/antagonistic.md, from real runs of choreo.antagonistic.actuator on
the digest 002 reference rigs (§8), each on the articulated engine with RK4 at dt = 1e-4 s (the
digest's reference integrator and step).

    PYTHONPATH=build/release/python /usr/bin/python3 tools/antagonistic_plots.py [a b c d e]

With letters, only those figures are made. Writes to docs/techniques/images/ and prints every
number the page quotes:

  antagonistic_sag.png          (a) rig P held horizontal with compensation = none: the sag
      90° − φ after 10 s against the tension K, with the root of K(π/2 − φ) = m g r sin φ (CT-03).
  antagonistic_tracking.png     (b) rig P, 30° → 120° in 1 s (ease-in/out Hermite, curved path,
      gravity compensated, constant K): the largest |φ − θ_des| against K for the paper's damper
      k_d = 0.1 s·K and for zeta = 1 (CT-10).
  antagonistic_overshoot.png    (c) rig P compensated at 90°, released at 60° (a step of the set
      point), paper damping: the overshoot past 90° against K, with the linear estimate (CT-11).
  antagonistic_calibration.png  (d) rig P at 90°, compensated, a 45 N push perpendicular to the
      rod at its tip held 2 s (choreo.forces.push): the peak deflection against K on log axes,
      with 27 N·m / K (CT-12, G15).
  antagonistic_swing.png        (e) rig T: the torso turns 0 → 60° in 0.5 s at K = 3000; the arm,
      held at 0° relative by K2, swings passively; its deviation over time per K2 (CT-13).
"""

import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402 (the backend is chosen first)
import numpy as np  # noqa: E402

import choreo  # noqa: E402

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
IMAGES = os.path.join(ROOT, "docs", "techniques", "images")
DT = 1e-4
MGR = 5.0 * 9.81 * 0.3  # rig P: m g r = 14.715 N·m
I_PIVOT = 0.6  # rig P: kg·m²
SET_POINTS = dict(low_set_point=[-3.5], high_set_point=[3.5])
START = 0.1  # s: animation poses start here (the actuator's first step holds the start pose)


def rig_p(q0, **actuator):
    """Rig P (rig_hinge) with one actuator; returns (world, body proxy, actuator proxy)."""
    world = choreo.World(dt=DT, ground=False)
    world.use_integrator("choreo.integrators.rk4")
    body = world.add("choreo.articulated.character", name="arm", model="rig_hinge", q0=[q0],
                     ground_contact=False)
    act = world.add("choreo.antagonistic.actuator", name="act", target=body, **SET_POINTS,
                    **actuator)
    return world, world.get(body), world.get(act)


def save(fig, name):
    path = os.path.join(IMAGES, name)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    print(f"  wrote {os.path.relpath(path, ROOT)}")


def grid(lo, hi, n, keep):
    """A geometric grid from lo to hi with the digest's tensions `keep` added, dropping grid
    points within 5 % of one of them (they would plot on top of each other)."""
    points = [k for k in np.round(np.geomspace(lo, hi, n), 1).tolist()
              if all(abs(k / c - 1.0) > 0.05 for c in keep)]
    return sorted(set(points + list(keep)))


def sag_root(k):
    """The φ in (0, π/2] with K(π/2 − φ) = m g r sin φ, by bisection (the left side falls, the
    right side rises on the interval, so the root is unique)."""
    lo, hi = 0.0, math.pi / 2
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if k * (math.pi / 2 - mid) - MGR * math.sin(mid) > 0.0:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


# ---- (a) sag ----

def figure_sag():
    print("(a) sag against tension, rig P at 90°, compensation = none, 10 s, paper damping")
    ks = grid(20, 5000, 13, (50.0, 280.0, 1680.0))
    sag, root = [], []
    for k in ks:
        world, body, _ = rig_p(math.pi / 2, angle=[math.pi / 2], tension=[k], compensation="none")
        world.step(int(round(10.0 / DT)))
        sag.append(90.0 - math.degrees(body.q()[0]))
        root.append(90.0 - math.degrees(sag_root(k)))
        marker = "  <- CT-03" if k in (50.0, 280.0, 1680.0) else ""
        print(f"  K = {k:7.1f}: sag {sag[-1]:8.4f}°, root {root[-1]:8.4f}°, "
              f"difference {sag[-1] - root[-1]:+.1e}°{marker}")
    fine = np.geomspace(ks[0], ks[-1], 300)
    fig, ax = plt.subplots(figsize=(8, 5))
    ax.loglog(fine, [90.0 - math.degrees(sag_root(k)) for k in fine], color="0.3", lw=1.2,
              label="root of K(π/2 − φ) = m g r sin φ")
    ax.loglog(ks, sag, "o", color="tab:blue", ms=5, label="simulated, 10 s (RK4, dt 1e-4 s)")
    ax.loglog(fine, np.degrees(MGR / fine), ":", color="tab:orange", lw=1,
              label="small-angle estimate m g r / K")
    for k in (280.0, 1680.0):
        s = sag[ks.index(k)]
        ax.annotate(f"K = {k:g}: {s:.3f}°", (k, s), textcoords="offset points", xytext=(8, 6),
                    fontsize=8)
    ax.set_xlabel("tension K (N·m/rad)")
    ax.set_ylabel("sag 90° − φ (deg)")
    ax.set_title("Rig P held horizontal without compensation: the sag falls as 1/K", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, "antagonistic_sag.png")


# ---- (b) tracking ----

def tracking_error(k, mode):
    """The largest |φ − θ_des(t)| over the 1 s motion and 1 s after it, and the final error."""
    damping = dict(damping_mode="paper") if mode == "paper" else dict(damping_mode="zeta",
                                                                       damping=1.0)
    world, body, act = rig_p(math.radians(30), angle=[math.radians(30)], tension=[k],
                             compensation="gravity",
                             animation=[dict(time=START, duration=1.0,
                                             pose=[math.radians(120)])],
                             **damping)
    worst = 0.0
    every = 10
    for _ in range(int(round((START + 2.0) / DT / every))):
        world.step(every)
        worst = max(worst, abs(body.q()[0] - act.commanded()[0]))
    return math.degrees(worst), math.degrees(abs(body.q()[0] - math.radians(120)))


def figure_tracking():
    print("(b) tracking error against tension, rig P 30° -> 120° in 1 s, Hermite ease-in/out, "
          "curved path, compensation = gravity")
    ks = grid(30, 10000, 11, (280.0, 1680.0, 10000.0))
    errors = {"paper": [], "zeta": []}
    for mode in ("paper", "zeta"):
        for k in ks:
            worst, final = tracking_error(k, mode)
            errors[mode].append(worst)
            marker = "  <- CT-10" if k in (280.0, 1680.0, 10000.0) else ""
            print(f"  {mode:5s} K = {k:7.1f}: max error {worst:7.3f}°, final error at t = 2 s "
                  f"{final:.1e}°{marker}")
    fig, ax = plt.subplots(figsize=(8, 5))
    ax.semilogx(ks, errors["paper"], "o-", color="tab:red", ms=4,
                label="damping_mode = paper: k_d = 0.1 s·K")
    ax.semilogx(ks, errors["zeta"], "s-", color="tab:blue", ms=4,
                label="damping_mode = zeta, ζ = 1: k_d = 2√(K·I)")
    # the lag law of the paper's damper: k_d θ̇_des / K = 0.1 s × the peak speed 1.5 × 90°/s
    ax.axhline(0.1 * 1.5 * 90.0, color="tab:red", ls=":", lw=1,
               label="0.1 s × peak speed 135°/s = 13.5°")
    ax.set_xlabel("tension K (N·m/rad)")
    ax.set_ylabel("largest |φ − θ_des| (deg)")
    ax.set_ylim(bottom=0)
    ax.set_title("Rig P, 30° → 120° in 1 s: the paper's damper lags 0.1 s at every K; "
                 "ζ = 1 tracks better as K grows", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, "antagonistic_tracking.png")


# ---- (c) overshoot ----

def overshoot(k, seconds=6.0):
    world, body, _ = rig_p(math.radians(60), angle=[math.pi / 2], tension=[k],
                           compensation="gravity")
    peak = -1e9
    every = 10
    for _ in range(int(round(seconds / DT / every))):
        world.step(every)
        peak = max(peak, body.q()[0])
    return max(0.0, math.degrees(peak) - 90.0)


def linear_overshoot(k, step=30.0):
    """The linearised step response's overshoot: gravity's stiffness is zero at 90°, so the
    oscillator is I φ'' + 0.1 K φ' + K φ = 0."""
    zeta = 0.1 * k / (2.0 * math.sqrt(k * I_PIVOT))
    return step * math.exp(-math.pi * zeta / math.sqrt(1 - zeta ** 2)) if zeta < 1 else 0.0


def figure_overshoot():
    print("(c) overshoot against tension, rig P compensated at 90°, start 60°, paper damping")
    ks = grid(8, 2000, 12, (20.0, 50.0, 280.0, 1680.0))
    over = []
    for k in ks:
        over.append(overshoot(k))
        marker = "  <- CT-11" if k in (20.0, 50.0, 280.0, 1680.0) else ""
        print(f"  K = {k:7.1f}: overshoot {over[-1]:8.4f}° (linear estimate "
              f"{linear_overshoot(k):7.3f}°){marker}")
    fine = np.geomspace(ks[0], ks[-1], 300)
    fig, ax = plt.subplots(figsize=(8, 5))
    ax.semilogx(fine, [linear_overshoot(k) for k in fine], color="0.4", lw=1,
                label="linear oscillator, ζ = 0.1 K / (2√(K·0.6))")
    ax.semilogx(ks, over, "o", color="tab:purple", ms=5, label="simulated (RK4, dt 1e-4 s)")
    ax.axvline(4 * I_PIVOT / 0.01, color="0.6", ls=":", lw=1, label="ζ = 1 at K = 240")
    ax.set_xlabel("tension K (N·m/rad)")
    ax.set_ylabel("overshoot past 90° (deg)")
    ax.set_title("Rig P released 30° below its target: low tension rings, high tension does not",
                 fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, "antagonistic_overshoot.png")


# ---- (d) 45 N calibration ----

def deflection(k, force=45.0, hold=2.0):
    """Peak deflection (deg) under a push perpendicular to the rod at its tip, held `hold` s from
    START, and the deflection at its end (the static one)."""
    world, body, _ = rig_p(math.pi / 2, angle=[math.pi / 2], tension=[k], compensation="gravity")
    # in the rod's frame the tip is at -0.6 z; its -x axis points down when the rod is horizontal
    world.add("choreo.forces.push", name="push", target="arm", body="rod", point=(0, 0, -0.6),
              force=(-force, 0, 0), frame="body", profile="pulse", start=START, duration=hold)
    peak = 0.0
    every = 10
    for _ in range(int(round((START + hold) / DT / every))):
        world.step(every)
        peak = max(peak, 90.0 - math.degrees(body.q()[0]))
    return peak, 90.0 - math.degrees(body.q()[0])


def figure_calibration():
    print("(d) 45 N calibration: rig P at 90°, compensated, 45 N at the tip (27 N·m) held 2 s")
    ks = grid(50, 10000, 12, (280.0, 560.0, 1680.0))
    peaks = []
    for k in ks:
        peak, static = deflection(k)
        peaks.append(peak)
        marker = "  <- CT-12" if k in (280.0, 560.0, 1680.0) else ""
        print(f"  K = {k:7.1f}: peak {peak:7.4f}°, at 2 s {static:7.4f}°, peak·K "
              f"{math.radians(peak) * k:7.3f} N·m{marker}")
    fine = np.geomspace(ks[0], ks[-1], 100)
    fig, ax = plt.subplots(figsize=(8, 5))
    ax.loglog(fine, np.degrees(27.0 / fine), color="0.3", lw=1.2, label="27 N·m / K")
    ax.loglog(ks, peaks, "o", color="tab:green", ms=5, label="simulated peak (RK4, dt 1e-4 s)")
    ax.set_xlabel("tension K (N·m/rad)")
    ax.set_ylabel("peak deflection (deg)")
    ax.set_title("Rig P braced against a 45 N push at the tip: deflection ∝ 1/K", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, "antagonistic_calibration.png")


# ---- (e) rig T passive swing ----

def swing(k2, seconds=3.0):
    world = choreo.World(dt=DT, ground=False)
    world.use_integrator("choreo.integrators.rk4")
    body = world.add("choreo.articulated.character", name="rig", model="rig_torso_arm",
                     ground_contact=False)
    # compensation none: gravity has no component along the vertical axes, so E = 0 exactly
    world.add("choreo.antagonistic.actuator", name="act", target=body, angle=[0.0, 0.0],
              tension=[3000.0, k2], compensation="none", **SET_POINTS,
              animation=[dict(time=START, duration=0.5, joints="torso", pose=[math.radians(60)])])
    b = world.get(body)
    every = 20
    t, arm = [], []
    for _ in range(int(round(seconds / DT / every))):
        world.step(every)
        t.append(world.time - START)
        arm.append(math.degrees(b.q()[1]))
    return np.array(t), np.array(arm)


def figure_swing():
    print("(e) rig T: torso 0 -> 60° in 0.5 s at K = 3000, arm held at 0° relative by K2")
    fig, ax = plt.subplots(figsize=(9, 5))
    colors = ("tab:red", "tab:orange", "tab:green", "tab:blue")
    for k2, color in zip((20.0, 50.0, 200.0, 2000.0), colors):
        t, arm = swing(k2)
        peak = np.abs(arm).max()
        late = np.abs(arm[t > 1.0]).max()
        print(f"  K2 = {k2:6.0f}: peak arm deviation {peak:7.3f}°, largest after 1 s "
              f"{late:7.3f}°")
        ax.plot(t, arm, color=color, lw=1.2, label=f"K2 = {k2:g}: peak {peak:.3g}°")
    ax.axvspan(0.0, 0.5, color="0.85", lw=0, label="torso turning")
    ax.set_xlabel("time since the turn began (s)")
    ax.set_ylabel("arm angle relative to the torso (deg)")
    ax.set_title("Rig T: a relaxed arm swings when the torso turns, a tense one follows",
                 fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, "antagonistic_swing.png")


FIGURES = {"a": figure_sag, "b": figure_tracking, "c": figure_overshoot, "d": figure_calibration,
           "e": figure_swing}


def main(argv):
    wanted = argv or sorted(FIGURES)
    unknown = [w for w in wanted if w not in FIGURES]
    if unknown:
        sys.exit(f"antagonistic_plots.py: unknown figure(s) {unknown}; choose from "
                 f"{' '.join(sorted(FIGURES))}")
    os.makedirs(IMAGES, exist_ok=True)
    for w in wanted:
        FIGURES[w]()


if __name__ == "__main__":
    main(sys.argv[1:])
