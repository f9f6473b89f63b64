"""A walk in a circle straightened onto a line (the paper's Figs. 2 and 7: a dance and a search
motion re-pathed into a straight corridor): the generated circle walk (one lap of radius 3 m at
30 Hz, footprints on R ∓ 0.09 m) put onto the straight line that leaves its fitted path's start
along its start direction, as long as that path, in exact arc-length mode. The feet skate where
the turn is taken out (about 6 cm here); choreo.path_warper.warp's default cleanup (PFIK+F) puts
every heel and toe back on its plant target.

    choreo run scenes/straighten_circle.py
    choreo run scenes/straighten_circle.py --render straighten_circle.mp4
    choreo run scenes/straighten_circle.py -- cmu
    choreo run scenes/straighten_circle.py -- path/to/walk.bvh --scale 0.01 --out line_walk

`-- cmu` straightens the CMU capture in data/mocap (subject 131, trial 02, which wanders by a
few centimetres and turns a little) instead; any other BVH file can be given with its unit scale.
Writes, into ./straighten_circle/ (or --out): straighten_circle_before.bvh (re-pathed, before
cleanup) and straighten_circle_after.bvh (after cleanup), each with its annotations, and
straighten_circle.png, a top-down plot of the root and foot traces before and after cleanup with
the plant targets marked. The world plays the result with the kinematic playback character
(choreo.motion.playback), the motion before cleanup beside it (1.5 m to +x, in red), with the
camera riding along; --render makes the MP4 of that.

Prints the largest distance of a constrained heel or toe from its target before and after
cleanup, measured by the scene from Eq. 1 at each plant's middle frame and as the filter reports
it.
"""

import math
import os

import numpy as np
from path_warper_helpers import (load, parse_args, playback_world, plot, report_errors, warp,
                                 write_bvh)

import choreo

NAME = "straighten_circle"

args = parse_args(NAME + ".py", "circle", "A walk in a circle straightened onto a line.")
original, label, scale = load(args, "circle")
fitted = choreo.Path.fit(original)
heading = np.array([math.cos(fitted.start_heading), math.sin(fitted.start_heading)])
line = choreo.Path.line(fitted.start, fitted.start + fitted.length * heading)
edited, cleaned, report = warp(original, line, mode="arclength")

print(f"{label} onto a straight line of {fitted.length:.3f} m (arc-length mode, exact), "
      "cleanup PFIK+F")
target_list = report_errors(label, original, edited, cleaned, report)
write_bvh(args.out, NAME, scale, before=edited, after=cleaned)
plot(os.path.join(args.out, NAME + ".png"),
     f"{label} straightened onto a line (arc-length mode)", original, edited, cleaned, line,
     target_list)

world = playback_world([cleaned, edited], [(0.35, 0.55, 0.85), (0.85, 0.35, 0.3)], (1.5, 0, 0))
world.run(until=(original.frame_count - 1) / original.fps)
