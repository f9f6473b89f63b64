#!/usr/bin/env python3
"""Plots for docs/techniques/motions.md, from real runs of the plant detector through the Python
Motion API.

    PYTHONPATH=build/release/python /usr/bin/python3 tools/motion_plots.py

Writes two figures and prints every number the document quotes:

  docs/techniques/images/cmu_plants.png   the shared CMU walk (data/mocap/cmu_131_02.bvh, subject
      131 trial 02, 120 Hz, read at scale 0.056444 m per unit): the heights of the heel and the toe
      of each foot over time, with the plants that Motion.contacts() detects (digest 003 §4.3
      defaults: 4 cm, 0.2 m/s, 0.1 s, ±1 frame) shaded per foot.
  docs/techniques/images/walk_plants.png  a generated forward walk (choreo.walk, 30 Hz): the same
      heights, and per foot the ground-truth plant intervals the generator exports against the
      detected ones.
"""

import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402 (the backend is chosen first)
import numpy as np  # noqa: E402

import choreo  # noqa: E402

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
CMU = os.path.join(ROOT, "data", "mocap", "cmu_131_02.bvh")
CMU_UNIT = 0.056444  # m per unit of the CMU conversion
IMAGES = os.path.join(ROOT, "docs", "techniques", "images")
HEIGHT = 0.04  # the detector's default height threshold (m)
SIDES = (("left", "_l", "tab:blue"), ("right", "_r", "tab:orange"))


def foot_of(plants, suffix):
    """The detector's key for one side's foot (LeftAnkle, LeftFoot, foot_l, ...)."""
    word = "left" if suffix == "_l" else "right"
    for name in plants:
        if word in name.lower() or name.lower().endswith(suffix):
            return name
    raise SystemExit(f"motion_plots.py: no {word} foot among the detected effectors {list(plants)}")


def merge(intervals, gap=1):
    """Union of inclusive frame intervals, closing gaps of up to `gap` frames (as the detector
    merges a foot's heel and toe)."""
    out = []
    for first, last in sorted(intervals):
        if out and first <= out[-1][1] + gap + 1:
            out[-1][1] = max(out[-1][1], last)
        else:
            out.append([first, last])
    return [tuple(i) for i in out]


def planted_frames(intervals):
    return sum(last - first + 1 for first, last in intervals)


def shade(ax, intervals, fps, color, label):
    for k, (first, last) in enumerate(intervals):
        # a plant of inclusive frames [first, last] covers the time from first to last frame
        ax.axvspan(first / fps, last / fps, color=color, alpha=0.18, lw=0,
                   label=label if k == 0 else None)


def height_panel(ax, points, fps, suffix, color, title):
    t = np.arange(len(points["heel" + suffix])) / fps
    ax.plot(t, 100 * points["heel" + suffix][:, 2], color=color, lw=1.4, label="heel")
    ax.plot(t, 100 * points["toe" + suffix][:, 2], color=color, lw=1.0, ls="--", label="toe joint")
    if "toe_tip" + suffix in points:  # the toe's End Site: on a capture, often the lowest point
        ax.plot(t, 100 * points["toe_tip" + suffix][:, 2], color="0.15", lw=0.8, ls="-.",
                label="toe tip (End Site)")
    ax.axhline(100 * HEIGHT, color="0.4", lw=0.8, ls=":", label="height threshold 4 cm")
    ax.set_ylabel("height above ground (cm)")
    ax.set_title(title, fontsize=10, loc="left")
    ax.grid(True, alpha=0.3)


def cmu_figure():
    walk = choreo.read_bvh(CMU, scale=CMU_UNIT)
    fps = walk.fps
    plants = walk.contacts()
    points = walk.effector_positions()
    fig, axes = plt.subplots(2, 1, figsize=(11, 6.2), sharex=True)
    print(f"CMU 131_02: {walk.frame_count} frames at {fps:.3f} fps ({walk.duration:.2f} s)")
    planted_any = np.zeros(walk.frame_count, dtype=bool)
    for ax, (side, suffix, color) in zip(axes, SIDES):
        foot = foot_of(plants, suffix)
        intervals = plants[foot]
        for first, last in intervals:
            planted_any[first:last + 1] = True
        height_panel(ax, points, fps, suffix, color,
                     f"{side} foot ({foot}): {len(intervals)} detected plants, "
                     f"{planted_frames(intervals)} of {walk.frame_count} frames")
        shade(ax, intervals, fps, color, "detected plant")
        ax.set_ylim(top=ax.get_ylim()[1] * 1.3)  # room for the legend above the curves
        ax.legend(loc="upper right", fontsize=8, ncol=5)
        heel = points["heel" + suffix][:, 2]
        toe = points["toe" + suffix][:, 2]
        tip = points["toe_tip" + suffix][:, 2]
        print(f"  {side} ({foot}): {len(intervals)} plants, {planted_frames(intervals)} frames "
              f"planted; heights: heel {100 * heel.min():.1f}–{100 * heel.max():.1f} cm, toe joint "
              f"{100 * toe.min():.1f}–{100 * toe.max():.1f} cm, toe tip {100 * tip.min():.1f}–"
              f"{100 * tip.max():.1f} cm")
    print(f"  frames with a foot planted: {planted_any.sum()} of {walk.frame_count} "
          f"({100 * planted_any.mean():.0f}%)")
    axes[-1].set_xlabel("time (s)")
    fig.suptitle("CMU walk 131_02 (120 Hz): heel and toe heights, detected foot plants shaded "
                 "(4 cm, 0.2 m/s, 0.1 s, ±1 frame)", fontsize=11)
    fig.tight_layout()
    path = os.path.join(IMAGES, "cmu_plants.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    print(f"  wrote {os.path.relpath(path, ROOT)}")


def walk_figure(variant="forward", fps=30.0):
    walk = choreo.walk(variant, fps=fps)
    plants = walk.contacts()
    points = walk.effector_positions()
    truth = {}
    for a in walk.annotations:
        if a["kind"] == "plant" and a["note"] == "ground truth":
            truth.setdefault(a["effector"], []).append((a["first"], a["last"]))
    fig, axes = plt.subplots(3, 1, figsize=(11, 7.0), sharex=True,
                             gridspec_kw={"height_ratios": [2, 2, 1.3]})
    print(f"generated {variant} walk: {walk.frame_count} frames at {fps:g} fps")
    rows, labels = [], []
    worst = 0
    for ax, (side, suffix, color) in zip(axes, SIDES):
        foot = foot_of(plants, suffix)
        detected = plants[foot]
        gt = merge(truth.get("heel" + suffix, []) + truth.get("toe" + suffix, []))
        height_panel(ax, points, fps, suffix, color,
                     f"{side} foot ({foot}): {len(gt)} ground-truth plants, {len(detected)} "
                     "detected")
        shade(ax, detected, fps, color, "detected plant")
        ax.set_ylim(top=ax.get_ylim()[1] * 1.3)  # room for the legend above the curves
        ax.legend(loc="upper right", fontsize=8, ncol=5)
        ends = []
        for g, d in zip(gt, detected):
            ends += [abs(g[0] - d[0]), abs(g[1] - d[1])]
        side_worst = max(ends) if ends else 0
        worst = max(worst, side_worst)
        print(f"  {side} ({foot}): ground truth {len(gt)}, detected {len(detected)}, worst end "
              f"{side_worst} frame(s)")
        rows += [(gt, "0.35"), (detected, color)]
        labels += [f"{side}: ground truth", f"{side}: detected"]
    bars = axes[-1]
    for k, (intervals, color) in enumerate(rows):
        y = len(rows) - 1 - k
        bars.broken_barh([(f / fps, (l - f) / fps) for f, l in intervals], (y - 0.35, 0.7),
                         color=color)
    bars.set_yticks(range(len(rows)))
    bars.set_yticklabels(list(reversed(labels)), fontsize=8)
    bars.set_title(f"plant intervals (worst end difference {worst} frame(s))", fontsize=10,
                   loc="left")
    bars.grid(True, axis="x", alpha=0.3)
    bars.set_xlabel("time (s)")
    fig.suptitle(f"generated {variant} walk (digest 003 §8, {fps:g} Hz): ground truth against "
                 "detected plants", fontsize=11)
    fig.tight_layout()
    path = os.path.join(IMAGES, "walk_plants.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    print(f"  wrote {os.path.relpath(path, ROOT)}")


def main():
    if not os.path.exists(CMU):
        sys.exit(f"motion_plots.py: the capture is missing at {os.path.relpath(CMU, ROOT)}")
    os.makedirs(IMAGES, exist_ok=True)
    cmu_figure()
    walk_figure()


if __name__ == "__main__":
    main()
