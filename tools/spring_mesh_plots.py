#!/usr/bin/env python3
"""Measurements and plots for docs/techniques/spring_mesh.md, from real runs of the
choreo.spring_mesh snake and worm through the Python scene API.

    PYTHONPATH=build/release/python /usr/bin/python3 tools/spring_mesh_plots.py

Writes docs/techniques/images/spring_mesh_speed_vs_period.png, spring_mesh_random_field.png and
spring_mesh_stable_dt.png and prints every number it plots. Three parts (all of them by default;
name some to run only those: `... spring_mesh_plots.py speed field dt`):

  speed  COM progress along the start heading (+x) in body lengths per wave cycle, averaged over
         cycles 2..6, against the wave period T, for the snake (lateral undulation, T = 10, 20, 40)
         and the worm (rectilinear progression, T = 10, 20, 40, 80).
  field  the moderate random field of tests/python/test_snake.py test 15 (60 cylinders, radius
         0.5-1.5, gap >= 3, clear of the start pose), 10 cycles, seeds 0-4: fraction of samples
         (20 per cycle) with >= 1 and >= 3 obstacle contacts, and the path-speed ratio against
         the same snake with no field.
  dt     the largest stable time step per integrator at the preset stiffness: an unactuated snake
         (and worm) with every node perturbed by up to +-5 % of g, run for 200 model time units
         with force_dt=True; "stable" = no exploding value (the world stops the run), all
         positions finite, max strain < 1 and no node further than 100 from its start. Found by
         a geometric scan (factor 2^(1/4) from the plugin's estimate) for the first failure, then
         8 bisections (implicit Euler, about 2 ms a step: doubling from 2x the estimate, 6
         bisections); the search stops at 16x the estimate.

Model units throughout (the thesis has none): body length BL = 15, body width BW = 1.
"""

import math
import os
import sys
import time

import numpy as np

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import choreo  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
IMAGES = os.path.join(ROOT, "docs", "techniques", "images")
BODY_LENGTH = 15.0
CYCLES = 6          # speed part: progress over cycles 2..CYCLES
FIELD_CYCLES = 10   # field part, as test 15
SEEDS = range(5)
INTEGRATORS = ["semi_implicit_euler", "explicit_euler", "velocity_verlet", "rk4", "implicit_euler"]
PRESETS = {  # factory, world dt, gravity (the factories' examples and the digest's [C] settings)
    "snake": ("choreo.spring_mesh.snake", 0.009, (0.0, 0.0, -0.3)),
    "worm": ("choreo.spring_mesh.worm", 0.03, (0.0, 0.0, -0.05)),
}


def world_for(animal, dt=None, seed=0, integrator="semi_implicit_euler", **params):
    factory, preset_dt, gravity = PRESETS[animal]
    world = choreo.World(dt=dt or preset_dt, gravity=gravity, seed=seed)
    world.use_integrator("choreo.integrators." + integrator)
    body = world.add(factory, name=animal, **params)
    return world, body


# ---- (a) speed against wave period ----

def speed_per_cycle(animal, period):
    world, body = world_for(animal)
    gait = "undulation" if animal == "snake" else "rectilinear"
    world.add("choreo.spring_mesh.muscle_wave", name="wave", target=body, period=period, gait=gait)
    world.run(until=period)
    x1 = world.get(body).center_of_mass()[0]
    world.run(until=period * CYCLES)
    x2 = world.get(body).center_of_mass()[0]
    return (x2 - x1) / BODY_LENGTH / (CYCLES - 1)


def part_speed():
    periods = {"snake": [10.0, 20.0, 40.0], "worm": [10.0, 20.0, 40.0, 80.0]}
    results = {}
    print(f"(a) speed, BL per cycle over cycles 2..{CYCLES} (COM along +x)")
    for animal, ts in periods.items():
        results[animal] = [speed_per_cycle(animal, t) for t in ts]
        for t, v in zip(ts, results[animal]):
            print(f"    {animal:5s} T = {t:4.0f}: {v:.4f} BL/cycle = {v * BODY_LENGTH / t:.5f} "
                  f"length units per time unit")
    fig, ax = plt.subplots(figsize=(6.0, 4.0))
    labels = {"snake": "snake, lateral undulation (dt 0.009)",
              "worm": "worm, rectilinear (dt 0.03)"}
    for animal, ts in periods.items():
        ax.plot(ts, results[animal], "o-", label=labels[animal])
        for t, v in zip(ts, results[animal]):
            ax.annotate(f"{v:.3f}", (t, v), textcoords="offset points", xytext=(4, -12),
                        fontsize=8)
    ax.set_xscale("log", base=2)
    ax.set_xticks([10, 20, 40, 80])
    ax.set_xticklabels(["10", "20", "40", "80"])
    ax.set_xlabel("wave period T (model time)")
    ax.set_ylabel(f"speed (body lengths per cycle, cycles 2..{CYCLES})")
    ax.set_title("Progress per wave cycle on the directional-friction floor")
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    path = os.path.join(IMAGES, "spring_mesh_speed_vs_period.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    print(f"    wrote {os.path.relpath(path, ROOT)}")
    return results


# ---- (b) the moderate random field ----

def field_run(seed, with_field, period=20.0):
    world, snake = world_for("snake", seed=seed)
    if with_field:
        world.add("choreo.obstacles.field", name="field", count=60, clear_of=snake,
                  clearance=0.5, region_min=(-20.0, -15.0), region_max=(40.0, 15.0))
    world.add("choreo.spring_mesh.muscle_wave", name="wave", target=snake, period=period)
    last = world.get(snake).center_of_mass()
    path, touching, three, samples = 0.0, 0, 0, 0
    for k in range(1, FIELD_CYCLES * 20 + 1):
        world.run(until=k * period / 20)
        com = world.get(snake).center_of_mass()
        path += math.hypot(com[0] - last[0], com[1] - last[1])
        last = com
        contacts = float(world.get(snake).contacts())
        samples += 1
        touching += contacts >= 1
        three += contacts >= 3
    return path / BODY_LENGTH / FIELD_CYCLES, touching / samples, three / samples


def part_field():
    free = field_run(0, False)[0]
    print(f"(b) random field, {FIELD_CYCLES} cycles, T = 20: obstacle-free path speed "
          f"{free:.4f} BL/cycle")
    rows = []
    for seed in SEEDS:
        speed, contact, three = field_run(seed, True)
        rows.append((seed, speed, contact, three, speed / free))
        print(f"    seed {seed}: path speed {speed:.4f} BL/cycle, ratio {speed / free:.3f}, "
              f"contact {100 * contact:.1f} % of samples, >=3 contacts {100 * three:.1f} %")
    seeds = [r[0] for r in rows]
    contact = [100 * r[2] for r in rows]
    three = [100 * r[3] for r in rows]
    ratio = [r[4] for r in rows]
    print(f"    mean contact {np.mean(contact):.1f} %, mean >=3 {np.mean(three):.1f} %, "
          f"mean ratio {np.mean(ratio):.3f}")
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(9.0, 3.8))
    w = 0.38
    a1.bar(np.array(seeds) - w / 2, contact, w, label=">= 1 obstacle")
    a1.bar(np.array(seeds) + w / 2, three, w, label=">= 3 obstacles")
    a1.axhline(15.0, color="k", ls="--", lw=1, label="thesis: < 15 %")
    for s, c in zip(seeds, contact):
        a1.annotate(f"{c:.1f}", (s - w / 2, c), ha="center", va="bottom", fontsize=8)
    a1.set_ylim(0.0, 1.35 * max(contact + [15.0]))
    a1.set_xlabel("field seed")
    a1.set_ylabel("samples in contact (%)")
    a1.set_title("Contact fraction")
    a1.set_xticks(seeds)
    a1.legend(fontsize=8)
    a2.bar(seeds, ratio, 0.6, color="tab:green")
    a2.axhline(1.0, color="k", lw=1)
    a2.axhline(1.015, color="k", ls="--", lw=1, label="thesis: about 1.015")
    for s, r in zip(seeds, ratio):
        a2.annotate(f"{r:.3f}", (s, r), ha="center", va="bottom", fontsize=8)
    a2.set_ylim(0.7, 1.1)
    a2.set_xlabel("field seed")
    a2.set_ylabel("path speed with field / without")
    a2.set_title(f"Speed ratio (free: {free:.3f} BL/cycle)")
    a2.set_xticks(seeds)
    a2.legend(fontsize=8, loc="lower right")
    fig.suptitle(f"Snake in the moderate random field (60 cylinders, d = 1-3 BW, gap >= 3 BW), "
                 f"{FIELD_CYCLES} cycles", fontsize=10)
    fig.tight_layout()
    path = os.path.join(IMAGES, "spring_mesh_random_field.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    print(f"    wrote {os.path.relpath(path, ROOT)}")
    return free, rows


# ---- (c) stable dt per integrator ----

DT_HORIZON = 200.0


def stays_bounded(animal, integrator, dt):
    world, body = world_for(animal, dt=dt, integrator=integrator, force_dt=True)
    obj = world.get(body)
    q0 = np.array(obj.q())
    rng = np.random.default_rng(12345)
    q = q0 + rng.uniform(-0.05, 0.05, q0.shape)  # +-5 % of g = 1
    q[2::3] = np.maximum(q[2::3], 0.0)           # nothing starts below the floor
    obj.set_q(q)
    samples = 20
    try:
        for k in range(1, samples + 1):
            world.run(until=k * DT_HORIZON / samples)
            q = np.array(obj.q())
            if not np.all(np.isfinite(q)):
                return False
            if np.max(np.abs(q - q0)) > 100.0 or obj.max_strain() > 1.0:
                return False
    except choreo.SceneError:
        return False
    return True


def largest_stable_dt(animal, integrator, start, cap, step=2.0 ** 0.25, bisections=8):
    lo = start
    if not stays_bounded(animal, integrator, lo):
        # go down until stable
        while lo > start / 64 and not stays_bounded(animal, integrator, lo):
            lo /= step
        hi = lo * step
    else:
        hi = lo * step
        while stays_bounded(animal, integrator, hi):
            lo = hi
            hi *= step
            if hi > cap:
                return lo, True
    for _ in range(bisections):
        mid = math.sqrt(lo * hi)
        if stays_bounded(animal, integrator, mid):
            lo = mid
        else:
            hi = mid
    return lo, False


class QuietStderr:
    """The mesh warns on stderr for every world whose dt exceeds its estimate; hide those."""

    def __enter__(self):
        sys.stderr.flush()
        self.saved = os.dup(2)
        self.null = os.open(os.devnull, os.O_WRONLY)
        os.dup2(self.null, 2)

    def __exit__(self, *exc):
        sys.stderr.flush()
        os.dup2(self.saved, 2)
        os.close(self.null)
        os.close(self.saved)


def part_dt():
    table = {}
    estimates = {}
    for animal in PRESETS:
        world, body = world_for(animal)
        estimates[animal] = float(world.get(body).stable_dt())
    print(f"(c) largest stable dt, unactuated perturbed mesh, {DT_HORIZON:.0f} time units "
          f"(plugin estimate: snake {estimates['snake']:.5f}, worm {estimates['worm']:.5f})")
    for integrator in INTEGRATORS:
        for animal in PRESETS:
            est = estimates[animal]
            t0 = time.time()
            with QuietStderr():
                if integrator == "implicit_euler":
                    # about 2 ms a step: start at 2x the estimate, double, fewer bisections
                    dt, capped = largest_stable_dt(animal, integrator, 2 * est, cap=16 * est,
                                                   step=2.0, bisections=6)
                else:
                    dt, capped = largest_stable_dt(animal, integrator, est, cap=16 * est)
            table[(integrator, animal)] = (dt, capped)
            print(f"    {integrator:20s} {animal:5s}: {'>= ' if capped else ''}{dt:.5f} "
                  f"({dt / est:.2f} x estimate){'  (search capped at 16 x)' if capped else ''}"
                  f"  [{time.time() - t0:.1f} s]")
    fig, ax = plt.subplots(figsize=(7.0, 3.8))
    x = np.arange(len(INTEGRATORS))
    w = 0.38
    for j, animal in enumerate(PRESETS):
        vals = [table[(i, animal)][0] / estimates[animal] for i in INTEGRATORS]
        bars = ax.bar(x + (j - 0.5) * w, vals, w, label=f"{animal} (estimate {estimates[animal]:.4f})")
        for b, i in zip(bars, INTEGRATORS):
            dt, capped = table[(i, animal)]
            ax.annotate(("≥" if capped else "") + f"{dt:.4g}", (b.get_x() + b.get_width() / 2,
                        b.get_height()), ha="center", va="bottom", fontsize=7)
    ax.axhline(1.0, color="k", lw=1)
    ax.axhline(2.0, color="k", ls="--", lw=1, label="refused above 2x unless force_dt")
    ax.set_yscale("log", base=2)
    ax.set_ylim(0.5, 32.0)
    ax.set_xticks(x)
    ax.set_xticklabels(INTEGRATORS, fontsize=8)
    ax.set_ylabel("largest stable dt / plugin estimate")
    ax.set_title(f"Stable time step per integrator (perturbed, unactuated, {DT_HORIZON:.0f} time units)",
                 fontsize=10)
    ax.legend(fontsize=8)
    fig.tight_layout()
    path = os.path.join(IMAGES, "spring_mesh_stable_dt.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    print(f"    wrote {os.path.relpath(path, ROOT)}")
    return table


def main(argv):
    parts = argv or ["speed", "field", "dt"]
    os.makedirs(IMAGES, exist_ok=True)
    t0 = time.time()
    for part in parts:
        t = time.time()
        {"speed": part_speed, "field": part_field, "dt": part_dt}[part]()
        print(f"    [{part}: {time.time() - t:.1f} s]")
    print(f"total {time.time() - t0:.1f} s")


if __name__ == "__main__":
    main(sys.argv[1:])
