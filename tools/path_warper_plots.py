#!/usr/bin/env python3
"""Plots for docs/techniques/path_warper.md, from real runs of choreo.path_warper.warp.

    PYTHONPATH=build/release/python /usr/bin/python3 tools/path_warper_plots.py [a b c]

With letters, only those figures are made. Writes to docs/techniques/images/ and prints every
number the page quotes:

  path_warper_walk_to_circle.png      (a) the plot scenes/walk_to_circle.py makes: the generated
      straight walk on a circle of R = 3 m, arc-length mode, root and foot traces before and
      after the default cleanup (PFIK+F), the plant targets, and the worst plant close up.
  path_warper_straighten_circle.png   (b) the same for scenes/straighten_circle.py: the circle
      walk straightened onto a line.
  path_warper_negative_control.png    (c) the negative control: the straight walk on the
      circle (Euler-angle joints, so each leg DOF is one number), the displacement
      D = q_clean − q_edit of the leg DOF per-frame IK snaps worst and its second difference, for
      plain per-frame IK and for PFIK+F, with digest test 14's bound on Δ²D.

(a) and (b) run the scenes themselves (with --out into a scratch folder), so the page shows what
a user's run of them draws.
"""

import os
import shutil
import subprocess
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402 (the backend is chosen first)
import numpy as np  # noqa: E402

import choreo  # noqa: E402

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
IMAGES = os.path.join(ROOT, "docs", "techniques", "images")
WARP = "choreo.path_warper.warp"


def scene_figure(scene, image):
    """Runs scenes/SCENE.py into a scratch folder, prints what it prints, keeps its plot."""
    with tempfile.TemporaryDirectory() as out:
        r = subprocess.run([sys.executable, os.path.join(ROOT, "scenes", scene + ".py"), "--out",
                            out], capture_output=True, text=True, cwd=ROOT)
        if r.returncode != 0:
            raise SystemExit(f"{scene}.py failed:\n{r.stdout}{r.stderr}")
        print("\n".join(line for line in r.stdout.splitlines() if "wrote" not in line))
        shutil.copyfile(os.path.join(out, scene + ".png"), os.path.join(IMAGES, image))
    print(f"  wrote {os.path.relpath(os.path.join(IMAGES, image), ROOT)}")


def negative_control():
    walk = choreo.walk("forward", quaternions=False)
    path = {"circle": {"radius": 3.0}}
    runs = {}
    for cleanup in ("none", "pfik", "pfik_filter"):
        out, report = choreo.filter(WARP, walk, progress=False, path=path, mode="arclength",
                                    cleanup=cleanup)
        runs[cleanup] = (np.degrees(out.q), report)
    names = walk.coordinate_names
    legs = [j for j, n in enumerate(names) if n.split(":")[0] in
            ("LeftUpLeg", "LeftLeg", "LeftFoot", "RightUpLeg", "RightLeg", "RightFoot")]
    q_edit = runs["none"][0]
    print("straight walk → circle R = 3 m, arc-length mode, Euler joints (degrees at 30 Hz):")
    d2_edit = np.abs(np.diff(q_edit[:, legs], 2, axis=0)).max(axis=0)
    bound = np.maximum(0.5 * d2_edit, 0.3)
    plotted = None
    for cleanup, label in (("pfik", "per-frame IK"), ("pfik_filter", "PFIK+F")):
        q, report = runs[cleanup]
        d = q[:, legs] - q_edit[:, legs]
        d2 = np.abs(np.diff(d, 2, axis=0)).max(axis=0)
        worst = int(np.argmax(d2 / bound))
        print(f"  {label}: max target error {report['values']['max_target_error'] * 1e3:.2g} mm; "
              f"max |Δ²D| over the 18 leg DOFs {d2.max():.3f}°, {int((d2 > bound).sum())} of "
              f"{len(legs)} over test 14's bound max(0.5·max|Δ²q_edit|, 0.3°) (worst "
              f"{names[legs[worst]]}: {d2[worst]:.3f}° against {bound[worst]:.3f}°)")
        plotted = plotted or legs[worst]  # the DOF per-frame IK snaps worst, against its bound
    knee = plotted
    t = np.arange(walk.frame_count) / walk.fps
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(9.0, 5.6), sharex=True)
    side = "l" if names[knee].startswith("Left") else "r"
    plants = [(a["first"], a["last"]) for a in walk.annotations
              if a["kind"] == "plant" and a["effector"].endswith("_" + side)]
    for first, last in plants:
        for axis in (top, bottom):
            axis.axvspan(first / walk.fps, last / walk.fps, color="0.92", lw=0)
    for cleanup, label, color in (("pfik", "per-frame IK (PFIK)", "tab:red"),
                                  ("pfik_filter", "PFIK+F (default)", "tab:blue")):
        d = runs[cleanup][0][:, knee] - q_edit[:, knee]
        top.plot(t, d, color=color, lw=1.2, label=label)
        bottom.plot(t[1:-1], np.diff(d, 2), color=color, lw=1.0, label=label)
    b = max(0.5 * np.abs(np.diff(q_edit[:, knee], 2)).max(), 0.3)
    for sign in (1, -1):
        bottom.axhline(sign * b, color="k", ls=":", lw=0.8,
                       label="digest test 14 bound" if sign == 1 else None)
    top.set_ylabel("D = q_clean − q_edit (°)")
    bottom.set_ylabel("Δ²D per frame (°)")
    bottom.set_xlabel("time (s); grey: the plants of that foot's heel and toe")
    top.set_title(f"{names[knee]}, straight walk → circle R = 3 m (arc-length mode)",
                  fontsize=10)
    top.legend(fontsize=8, loc="upper right")
    bottom.legend(fontsize=8, loc="upper right")
    fig.tight_layout()
    path = os.path.join(IMAGES, "path_warper_negative_control.png")
    fig.savefig(path, dpi=100)
    plt.close(fig)
    print(f"  wrote {os.path.relpath(path, ROOT)}")


def main():
    which = set(sys.argv[1:]) or {"a", "b", "c"}
    if "a" in which:
        scene_figure("walk_to_circle", "path_warper_walk_to_circle.png")
    if "b" in which:
        scene_figure("straighten_circle", "path_warper_straighten_circle.png")
    if "c" in which:
        negative_control()


if __name__ == "__main__":
    main()
