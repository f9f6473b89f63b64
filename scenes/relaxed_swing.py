"""A relaxed arm swings passively when the torso turns (transference, digest 002 CT-13): rig T
("rig_torso_arm", a 30 kg torso with a 3.5 kg, 0.6 m arm on a shoulder 0.2 m off its axis, both
turning about the vertical, so gravity does no work). choreo.antagonistic.actuator turns the
torso 0 → 60° in 0.5 s (ease-in/out Hermite) at K = 3000 N·m/rad and holds the arm at 0° relative
to it. Two rigs side by side: the arm held by a low tension (K2 = 20) and by a stiff one
(K2 = 2000). Nothing moves the arm but the torso: the low-tension arm lags, swings past and rings,
the stiff one is carried along.

    choreo run scenes/relaxed_swing.py
    choreo run scenes/relaxed_swing.py --render relaxed_swing.mp4

Prints each arm's peak deviation from 0° relative and its largest deviation after the turn's
first second. Paper damping (k_d = 0.1 s·K), RK4 at dt = 1e-4 s.
"""

import math

import numpy as np

import choreo

DT, SECONDS = 1e-4, 3.0
TURN_START, TURN = 0.2, 0.5  # s
TORSO_K, ARM_K = 3000.0, (20.0, 2000.0)

world = choreo.World(dt=DT)  # the ground is scenery: the rigs have no contact points
world.use_integrator("choreo.integrators.rk4")
rigs = []
for i, k2 in enumerate(ARM_K):
    body = world.add("choreo.articulated.character", name=f"rig_{k2:g}", model="rig_torso_arm",
                     ground_contact=False, position=(0, 2.0 * i - 1.0, 0))
    # compensation none: gravity has no component along the vertical axes, so E = 0 exactly
    world.add("choreo.antagonistic.actuator", name=f"act_{k2:g}", target=body, angle=[0.0, 0.0],
              tension=[TORSO_K, k2], low_set_point=[-3.5], high_set_point=[3.5],
              compensation="none",
              animation=[dict(time=TURN_START, duration=TURN, joints="torso",
                              pose=[math.radians(60)])])
    rigs.append((k2, world.get(body)))
world.camera(eye=(2.6, -2.6, 2.2), target=(0.3, 0.0, 0.6), fov=0.8)

peak = {k2: 0.0 for k2, _ in rigs}
late = {k2: 0.0 for k2, _ in rigs}
for _ in range(int(round(SECONDS / DT / 10))):
    world.step(10)
    for k2, body in rigs:
        arm = abs(body.q()[1])
        peak[k2] = max(peak[k2], arm)
        if world.time > TURN_START + 1.0:
            late[k2] = max(late[k2], arm)
print(f"t = {world.time:.2f} s, {world.step_count} steps of {DT} s (RK4); torso 0 -> 60 deg in "
      f"{TURN} s at K = {TORSO_K:g} N*m/rad")
for k2, body in rigs:
    print(f"arm K2 = {k2:6g} N*m/rad: peak deviation {math.degrees(peak[k2]):7.3f} deg, largest "
          f"after 1 s {math.degrees(late[k2]):6.3f} deg; torso at "
          f"{np.degrees(body.q()[0]):.3f} deg")
