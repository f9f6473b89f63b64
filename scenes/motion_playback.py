"""The CMU walk (subject 131, trial 02) played by the kinematic playback character twice, side by
side: as captured, and at half speed one metre to the side. Neither is simulated: each step's pose
is the motion's at the world time, the velocity the difference of successive poses.

    choreo run scenes/motion_playback.py
    choreo run scenes/motion_playback.py --render playback.mp4
    choreo view scenes/motion_playback.py
    choreo run scenes/motion_playback.py -- path/to/other.bvh 0.01

The capture is data/mocap/cmu_131_02.bvh in the repository; another BVH file can be given as the
scene's first argument, its scale (metres per file unit) as the second (the CMU conversion's is
0.056444).
Prints, per contact point on the feet, the share of the frames in which the contact probe
(height below 4 cm, speed below 0.2 m/s) finds it planted.
"""

import os
import sys

import numpy as np

import choreo

CMU_UNIT = 0.056444  # m per unit of the CMU conversion
here = os.path.dirname(os.path.abspath(__file__))
path = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "..", "data", "mocap",
                                                           "cmu_131_02.bvh")
scale = float(sys.argv[2]) if len(sys.argv) > 2 else CMU_UNIT
if not os.path.exists(path):
    raise SystemExit(f"motion_playback.py: no motion file at '{os.path.normpath(path)}'; pass a "
                     "BVH path as the scene's first argument")

walk = choreo.read_bvh(path, scale=scale)
world = choreo.World(dt=1.0 / 120.0)
captured = world.add("choreo.motion.playback", name="captured", motion=walk,
                     bodies="LeftAnkle, RightAnkle, LeftToe, RightToe")
slow = world.add("choreo.motion.playback", name="half_speed", motion=walk,
                 speed=0.5, offset=(1.0, 0.0, 0.0), color=(0.85, 0.45, 0.3))
world.camera(eye=(3.5, -5.0, 1.8), target=(0.7, 0.3, 0.8))  # they walk towards -y

# one pass of the capture: 1247 frames at 120 Hz
frames = 1246
planted = None
for _ in range(frames):
    world.step(1)
    c = world.get(captured).contacts()
    planted = c if planted is None else planted + c
print(f"played {frames + 1} frames ({world.time:.2f} s); the half-speed copy reached motion time "
      f"{float(world.get(slow).motion_time()):.2f} s")
print("share of frames with each foot contact point planted:")
for i, share in enumerate(planted / frames):
    if share > 0.0:
        print(f"  contact point {i}: {share:.2f}")
print(f"root height at the end {world.get(captured).body_positions()[0][2]:.3f} m")
