"""Interactive motion path editing (Gleicher 2001, "Motion Path Editing"; digest 003): a generated
6 s walk and the cubic B-spline path fitted to it (six control points). In the viewer, press the
left button near a control point (an orange ball on the yellow curve) and drag it: the walk is
re-warped onto the new path at every move, and when the button comes up its foot plants are
restored (per-frame IK and a displacement fit). The original walks beside it, 1.5 m to the side,
with its path in grey; both draw their foot traces (left blue, right red).

    choreo view scenes/path_edit.py
    choreo run scenes/path_edit.py -- edit

With the argument `edit` it makes one edit through the editor's action instead of a drag (the
fourth control point 0.8 m to the side) and prints how the root path moved, the largest
distance of a foot from its target after the cleanup, and how long the re-warp and the cleanup
took.
"""

import sys

import numpy as np

import choreo

walk = choreo.walk("forward")  # 6 s at 30 Hz, facing and walking towards world -y
world = choreo.World(dt=1.0 / 300.0)
edited = world.add("choreo.motion.playback", name="edited", motion=walk)
original = world.add("choreo.motion.playback", name="original", motion=walk,
                     color=(0.6, 0.6, 0.6))
editor = world.add("choreo.path_warper.editor", name="editor", motion=walk, target=edited,
                   original=original, offset=(1.5, 0.0))
# from above and to the side, so every control point can be grabbed
world.camera(eye=(5.5, -3.6, 8.5), target=(0.75, -3.6, 0.0), fov=0.8)
world.run(until=6.0)

if "edit" in sys.argv[1:]:
    before = np.asarray(editor.root_path())
    points = np.asarray(world.get(editor).probe("control_points"))
    editor.move_control_point(3, points[3][0] + 0.8, points[3][1])
    after = np.asarray(editor.root_path())
    moved = np.linalg.norm(after - before, axis=1)
    warp_ms, cleanup_ms = (float(v) for v in editor.timings())
    print(f"control point 3 moved 0.8 m along +x: the root moved up to {moved.max():.3f} m "
          f"(frame {int(moved.argmax())} of {len(moved)}), its first and last frames by "
          f"{moved[0]:.1e} and {moved[-1]:.1e} m")
    print(f"after the cleanup every foot point is within "
          f"{1000 * float(editor.max_target_error()):.2g} mm of its target")
    print(f"re-warp {warp_ms:.2f} ms, cleanup {cleanup_ms:.2f} ms")
