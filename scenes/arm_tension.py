"""One gesture at three tensions: the two-link arm of digest 002 (rig C, "rig_arm2") raises from
hanging to reaching forward and lowers again, each move a 0.8 s ease-in/out Hermite transition of
choreo.antagonistic.actuator, gravity compensated. The same animation drives three arms side by
side at K = 15, 80 and 400 N·m/rad per joint: the low-tension arm lags and swings past its poses,
the high-tension one does not overshoot.

    choreo run scenes/arm_tension.py
    choreo run scenes/arm_tension.py --render arm_tension.mp4
    choreo run scenes/arm_tension.py -- zeta

The damper is the paper's k_d = 0.1 s·K by default. It lags the motion by about 0.1 s at every
tension (digest 002 G3), so raising K removes the overshoot but not the lag; with `-- zeta` the
damper is critical (ζ = 1, k_d = 2√(K·I)) and the tracking error falls with K.

Prints, per tension, the peak tracking error |q - θ_des(t)| over both joints and the overshoot
past each pose's end angle after its transition. RK4 at dt = 1e-4 s (digest 002 G4: the stiffest
arm's ω_n·dt stays below 0.2).
"""

import math
import sys

import numpy as np

import choreo

DT, SECONDS = 1e-4, 4.0
TENSIONS = (15.0, 80.0, 400.0)
DAMPING = sys.argv[1] if len(sys.argv) > 1 else "paper"
if DAMPING not in ("paper", "zeta"):
    sys.exit(f"arm_tension.py: damping '{DAMPING}' is not one of: paper, zeta")
HANG = [math.radians(-80), math.radians(10)]  # q1 from horizontal, q2 relative to link 1
REACH = [math.radians(30), math.radians(45)]
RAISE, LOWER, MOVE = 0.3, 2.0, 0.8  # s: when each move starts, and how long it takes
GESTURE = [dict(time=RAISE, duration=MOVE, pose=REACH, transition="hermite"),
           dict(time=LOWER, duration=MOVE, pose=HANG, transition="hermite")]

world = choreo.World(dt=DT)  # the ground is scenery: the arms have no contact points
world.use_integrator("choreo.integrators.rk4")
arms = []
for i, k in enumerate(TENSIONS):
    body = world.add("choreo.articulated.character", name=f"arm_{k:g}", model="rig_arm2", q0=HANG,
                     ground_contact=False, position=(1.2 * (i - 1), 0, 0))
    act = world.add("choreo.antagonistic.actuator", name=f"act_{k:g}", target=body, angle=HANG,
                    tension=[k], low_set_point=[-3.5], high_set_point=[3.5],
                    compensation="gravity", animation=GESTURE, damping_mode=DAMPING,
                    damping=1.0)
    arms.append((k, world.get(body), world.get(act)))
world.camera(eye=(0.4, -3.1, 1.1), target=(0.4, 0.0, 0.8), fov=0.8)

# per arm: the largest tracking error, and the largest excursion past each pose's end angle
# (measured along the direction of the move, from the end of its transition until the next one)
error = {k: 0.0 for k in TENSIONS}
overshoot = {k: 0.0 for k in TENSIONS}
moves = [(RAISE + MOVE, LOWER, np.array(REACH), np.sign(np.subtract(REACH, HANG))),
         (LOWER + MOVE, SECONDS, np.array(HANG), np.sign(np.subtract(HANG, REACH)))]
for _ in range(int(round(SECONDS / DT / 10))):
    world.step(10)
    for k, body, act in arms:
        q = body.q()
        error[k] = max(error[k], float(np.abs(q - act.commanded()).max()))
        for begin, end, target, direction in moves:
            if begin <= world.time < end:
                overshoot[k] = max(overshoot[k], float(((q - target) * direction).max()))
print(f"t = {world.time:.2f} s, {world.step_count} steps of {DT} s (RK4); raise at {RAISE} s, "
      f"lower at {LOWER} s, {MOVE} s each; damping_mode = {DAMPING}")
for k, body, _ in arms:
    final = np.degrees(np.abs(body.q() - HANG).max())
    print(f"K = {k:6g} N*m/rad: peak tracking error {math.degrees(error[k]):6.2f} deg, "
          f"overshoot {math.degrees(overshoot[k]):6.2f} deg, final error {final:.3f} deg")
