"""A straight walk re-pathed onto a circle (digest 003 §7 test 13 (a), the paper's catwalk use):
the generated forward walk (6 s at 30 Hz, 7.2 m) put onto a circle of radius R = 3 m that starts
where its fitted path starts, tangent to it, turning left, in exact arc-length mode, so it keeps
its speed along the new path. Eq. 1 moves the root only, so the planted feet skate on the curve
(about 4 cm here, digest §4.1); choreo.path_warper.warp's default cleanup (per-frame IK plus a
B-spline displacement filter, PFIK+F) puts every heel and toe back on its plant target.

    choreo run scenes/walk_to_circle.py
    choreo run scenes/walk_to_circle.py --render walk_to_circle.mp4
    choreo run scenes/walk_to_circle.py -- cmu
    choreo run scenes/walk_to_circle.py -- path/to/walk.bvh --scale 0.01 --out circle_walk

`-- cmu` edits the CMU capture in data/mocap (subject 131, trial 02) instead; any other BVH file
can be given with its unit scale (metres per file unit). Writes, into ./walk_to_circle/ (or
--out): walk_to_circle_before.bvh (re-pathed, before cleanup) and walk_to_circle_after.bvh (after
cleanup), each with its annotations, and walk_to_circle.png, a top-down plot of the root and foot
traces before and after cleanup with the plant targets marked. The world plays the result with
the kinematic playback character (choreo.motion.playback), the motion before cleanup beside it
(1.5 m to +x, in red), with the camera riding along; --render makes the MP4 of that.

Prints the largest distance of a constrained heel or toe from its target before and after
cleanup, measured by the scene from Eq. 1 at each plant's middle frame and as the filter reports
it.
"""

import os

from path_warper_helpers import (load, parse_args, playback_world, plot, report_errors, warp,
                                 write_bvh)

import choreo

RADIUS = 3.0  # m
NAME = "walk_to_circle"

args = parse_args(NAME + ".py", "forward", "A straight walk re-pathed onto a circle.")
original, label, scale = load(args, "forward")
fitted = choreo.Path.fit(original)
circle = choreo.Path.circle(RADIUS, start=fitted.start, heading=fitted.start_heading)
edited, cleaned, report = warp(original, circle, mode="arclength")

print(f"{label} onto a circle of R = {RADIUS:g} m (arc-length mode, exact), cleanup PFIK+F")
target_list = report_errors(label, original, edited, cleaned, report)
write_bvh(args.out, NAME, scale, before=edited, after=cleaned)
plot(os.path.join(args.out, NAME + ".png"),
     f"{label} onto a circle of R = {RADIUS:g} m (arc-length mode)", original, edited, cleaned,
     circle, target_list)

world = playback_world([cleaned, edited], [(0.35, 0.55, 0.85), (0.85, 0.35, 0.3)], (1.5, 0, 0))
world.run(until=(original.frame_count - 1) / original.fps)
