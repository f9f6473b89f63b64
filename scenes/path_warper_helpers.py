"""What scenes/walk_to_circle.py and scenes/straighten_circle.py share (not a scene itself): their
arguments, the motion they edit, the edit before and after cleanup, the plant targets measured
independently of the filter, the files they write and the playback world.

The targets are computed here from Eq. 1 as digest 003 §4.2 defines them, not read from the
filter: per plant, the transform A_t* that took the root from the original motion to the edited
one at the plant's middle frame t* moves every frame of the plant's heel and toe. The scenes print
the errors measured against these targets beside the filter's own report, so the two are checked
against each other on every run.
"""

import argparse
import math
import os
import sys

import numpy as np

import choreo

CMU_UNIT = 0.056444  # m per unit of the CMU conversion
HERE = os.path.dirname(os.path.abspath(__file__))
CMU = os.path.join(HERE, "..", "data", "mocap", "cmu_131_02.bvh")
WARP = "choreo.path_warper.warp"


def parse_args(scene, default_variant, description):
    """`[walk|cmu|FILE.bvh] [--scale S] [--out DIR] [--fps F]` from the scene's arguments."""
    parser = argparse.ArgumentParser(prog=scene, description=description)
    parser.add_argument("source", nargs="?", default="walk",
                        help=f"walk (the generated {default_variant} walk), cmu (the CMU "
                        "capture in data/mocap) or a BVH file")
    parser.add_argument("--scale", type=float, default=CMU_UNIT,
                        help="metres per file unit of a BVH file (default: the CMU conversion's)")
    parser.add_argument("--out", default=None,
                        help="folder for the BVH files and the plot (default: ./SCENE_NAME/)")
    parser.add_argument("--fps", type=float, default=30.0, help="frame rate of the generated walk")
    args = parser.parse_args(sys.argv[1:])
    if args.out is None:
        args.out = os.path.join(os.getcwd(), os.path.splitext(scene)[0])
    return args


def load(args, variant):
    """The motion to edit and a label for it; the BVH's unit scale for writing it back."""
    if args.source == "walk":
        return choreo.walk(variant, fps=args.fps), f"generated {variant} walk", 1.0
    path = CMU if args.source == "cmu" else args.source
    if not os.path.exists(path):
        raise SystemExit(f"no motion file at '{os.path.normpath(path)}'; pass walk, cmu or the "
                         "path of a BVH file")
    motion = choreo.read_bvh(path, scale=args.scale)
    return motion, os.path.basename(path), args.scale


def warp(motion, path, **params):
    """The motion re-pathed without cleanup and with the default PFIK+F: (edited, cleaned,
    report of the cleaned run)."""
    edited, _ = choreo.filter(WARP, motion, progress=False, path=path, cleanup="none", **params)
    cleaned, report = choreo.filter(WARP, motion, progress=False, path=path, **params)
    return edited, cleaned, report


def turn_between(q_from, q_to):
    """The angle about +z of the rotation R with q_to = R·q_from, for (w, x, y, z) quaternions
    that differ by a turn about the vertical only (as Eq. 1 turns the root)."""
    w0, x0, y0, z0 = q_from
    w1, x1, y1, z1 = q_to
    # q_to · conj(q_from): its w and z parts
    w = w1 * w0 + x1 * x0 + y1 * y0 + z1 * z0
    z = -w1 * z0 - x1 * y0 + y1 * x0 + z1 * w0
    return 2.0 * math.atan2(z, w)


def plants(motion):
    """The plants the filter constrains, from the motion's plant annotations (the generator's
    ground truth, or the detector's that the filter writes on its output): [(foot, first, last,
    [(point, first, last), ...])], a foot's overlapping or touching heel and toe intervals merged
    into one plant (digest A10)."""
    points = sorted(((a["effector"][-1], a["first"], a["last"], a["effector"])
                     for a in motion.annotations if a["kind"] == "plant"
                     and a["effector"][:4] in ("heel", "toe_") and "tip" not in a["effector"]))
    out = []
    for foot, first, last, name in points:
        if out and out[-1][0] == foot and first <= out[-1][2] + 1:
            out[-1][2] = max(out[-1][2], last)
            out[-1][3].append((name, first, last))
        else:
            out.append([foot, first, last, [(name, first, last)]])
    return out


def targets(original, edited, plant_list):
    """Per constrained point and plant: (name, first, last, targets [k, 3]), each the original
    point moved by A_t* = T(x'_t* − R·x_t*)·R with R = Rz(turn), the turn of the root between
    the original and the edited frame t* (Eq. 1 at the plant's middle frame)."""
    w = original.effector_positions()
    q0, q1 = original.q, edited.q
    out = []
    for _, first, last, members in plant_list:
        t = (first + last) // 2
        turn = turn_between(q0[t, 3:7], q1[t, 3:7])
        c, s = math.cos(turn), math.sin(turn)
        rot = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
        shift = q1[t, 0:3] - rot @ q0[t, 0:3]
        for name, a, b in members:
            out.append((name, a, b, w[name][a:b + 1] @ rot.T + shift))
    return out


def target_error(motion, target_list):
    """The largest distance of a constrained point of `motion` from its target, m."""
    w = motion.effector_positions()
    return max(float(np.linalg.norm(w[name][a:b + 1] - goal, axis=1).max())
               for name, a, b, goal in target_list)


def report_errors(label, original, edited, cleaned, report):
    """Prints the worst target error before and after cleanup, measured here and as the filter
    reports it; returns the target list."""
    plant_list = plants(cleaned)
    if not plant_list:
        raise SystemExit(f"{label}: no plant annotations on heel_l, toe_l, heel_r or toe_r to "
                         "measure (plants annotated on a whole foot are constrained by the "
                         "filter, but this scene measures points)")
    target_list = targets(original, edited, plant_list)
    before, after = target_error(edited, target_list), target_error(cleaned, target_list)
    values = report["values"]
    print(f"{label}: {original.frame_count} frames at {original.fps:g} Hz, "
          f"{int(values['plants'])} plants, {int(values['constrained_scalars'])} scalar "
          f"constraints")
    print(f"  new path {values['path_length']:.3f} m (fitted {values['fitted_path_length']:.3f} "
          f"m), {int(values['extrapolated_frames'])} frames extrapolated")
    print(f"  max target error before cleanup {before * 1e3:.3f} mm (filter: "
          f"{values['max_target_error_before'] * 1e3:.3f} mm)")
    print(f"  max target error after cleanup  {after * 1e3:.3g} mm (filter: "
          f"{values['max_target_error'] * 1e3:.3g} mm)")
    print(f"  max plant drift before {values['max_plant_drift_before'] * 1e3:.3f} mm, after "
          f"{values['max_plant_drift'] * 1e3:.3g} mm; root lowered by at most "
          f"{values['max_root_lowering'] * 1e3:.3f} mm")
    return target_list


def write_bvh(out_dir, name, scale, **motions):
    """Writes each motion as OUT/NAME_KEY.bvh (with its annotations beside it)."""
    os.makedirs(out_dir, exist_ok=True)
    for key, motion in motions.items():
        path = os.path.join(out_dir, f"{name}_{key}.bvh")
        motion.write_bvh(path, scale=scale)
        print(f"  wrote {os.path.relpath(path)}")


def plot(path_png, title, original, edited, cleaned, new_path, target_list):
    """Top-down plot: the root and foot traces before and after cleanup with the plant targets,
    and a close-up of the plant whose point strayed furthest before cleanup."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax, zoom) = plt.subplots(1, 2, figsize=(11.5, 5.2),
                                   gridspec_kw=dict(width_ratios=[1.6, 1.0]))
    u = np.linspace(0.0, new_path.domain, 400)
    curve = new_path.point(u)
    before, after = edited.effector_positions(), cleaned.effector_positions()
    # the worst plant before cleanup, for the close-up
    worst = max(target_list, key=lambda t: np.linalg.norm(
        before[t[0]][t[1]:t[2] + 1] - t[3], axis=1).max())
    ax.plot(original.q[:, 0], original.q[:, 1], color="0.7", lw=1.0, label="original root")
    ax.plot(curve[:, 0], curve[:, 1], "k--", lw=0.8, label="new path")
    ax.plot(cleaned.q[:, 0], cleaned.q[:, 1], color="k", lw=1.2, label="new root")
    for k, name in enumerate(("heel_l", "toe_l", "heel_r", "toe_r")):
        ax.plot(before[name][:, 0], before[name][:, 1], color="tab:red", lw=0.7, alpha=0.8,
                label="feet before cleanup" if k == 0 else None)
        ax.plot(after[name][:, 0], after[name][:, 1], color="tab:blue", lw=0.7,
                label="feet after cleanup" if k == 0 else None)
    goals = np.concatenate([t[3] for t in target_list])
    ax.plot(goals[:, 0], goals[:, 1], "x", color="tab:green", ms=3.0, mew=0.8,
            label="plant targets")
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(title, fontsize=10)
    ax.legend(fontsize=7, loc="best")
    # close-up: the worst point over its plant, in mm about its targets' mean
    name, a, b, goal = worst
    centre = goal.mean(axis=0)
    skate, fixed = (before[name][a:b + 1] - centre) * 1e3, (after[name][a:b + 1] - centre) * 1e3
    rel = (goal - centre) * 1e3
    zoom.plot(skate[:, 0], skate[:, 1], ".-", color="tab:red", lw=0.8, ms=3,
              label="before cleanup (one dot a frame)")
    zoom.plot(fixed[:, 0], fixed[:, 1], "o", color="tab:blue", ms=5, mfc="none",
              label="after cleanup")
    zoom.plot(rel[:, 0], rel[:, 1], "x", color="tab:green", ms=6, label="targets")
    zoom.set_aspect("equal", adjustable="datalim")
    zoom.set_xlabel("x (mm, about the targets' mean)")
    zoom.set_ylabel("y (mm)")
    zoom.legend(fontsize=7, loc="best")
    err = np.linalg.norm(before[name][a:b + 1] - goal, axis=1).max()
    err_after = np.linalg.norm(after[name][a:b + 1] - goal, axis=1).max()
    zoom.set_title(f"worst plant: {name}, frames {a}–{b}\n{err * 1e3:.1f} mm off its targets "
                   f"before cleanup, {err_after * 1e3:.1g} mm after", fontsize=9)
    fig.tight_layout()
    fig.savefig(path_png, dpi=100)
    plt.close(fig)
    print(f"  wrote {os.path.relpath(path_png)}")


def playback_world(motions, colors, spacing):
    """A world in which each motion is played by a kinematic character, the k-th offset by
    k·spacing (m, a horizontal vector), and a camera that rides along with the first one, ahead
    of it and to the side, so that all of them stay in view; run it with
    world.run(until=duration)."""
    world = choreo.World(dt=1.0 / motions[0].fps)
    names = [world.add("choreo.motion.playback", name=f"character_{k}", motion=motion,
                       offset=tuple(k * np.asarray(spacing, dtype=float)), color=color)
             for k, (motion, color) in enumerate(zip(motions, colors))]
    q = motions[0].q
    middle = q[0, :3] + 0.5 * (len(motions) - 1) * np.asarray(spacing, dtype=float)
    ahead = q[min(len(q) - 1, int(motions[0].fps)), :3] - q[0, :3]  # where it goes in 1 s
    ahead[2] = 0.0
    ahead /= np.linalg.norm(ahead)
    away = -np.asarray(spacing, dtype=float) / np.linalg.norm(spacing)
    eye = middle + 5.0 * ahead + 2.5 * away + (0.0, 0.0, 1.6)
    world.camera(eye=tuple(eye), target=(middle[0], middle[1], 0.8), follow=names[0], fov=0.8)
    return world
