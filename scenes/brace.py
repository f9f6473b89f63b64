"""Bracing (digest 002 CT-12, G15): the paper's arm (rig P, "rig_hinge": a 5 kg, 0.6 m rod) is
held horizontal by choreo.antagonistic.actuator, gravity compensated, and pushed down at its tip
by a firm 45 N push (choreo.forces.push, perpendicular to the rod, 27 N·m about the hinge) held
for 2 s. Three rods side by side at rising tension, K = 280, 560 and 1680 N·m/rad: the deflection
falls as 1/K, so peak deflection × K stays near 27 N·m (the calibration curve of §5.3).

    choreo run scenes/brace.py
    choreo run scenes/brace.py --render brace.mp4

Prints each rod's peak deflection, the deflection at the end of the push and peak × K. Paper
damping (k_d = 0.1 s·K), RK4 at dt = 1e-4 s.
"""

import math

import choreo

DT = 1e-4
TENSIONS = (280.0, 560.0, 1680.0)
FORCE, TIP = 45.0, 0.6  # N, m
PUSH_START, HOLD, AFTER = 0.5, 2.0, 1.0  # s

world = choreo.World(dt=DT)  # the ground is scenery: the rods have no contact points
world.use_integrator("choreo.integrators.rk4")
rods = []
for i, k in enumerate(TENSIONS):
    name = f"rod_{k:g}"
    body = world.add("choreo.articulated.character", name=name, model="rig_hinge",
                     q0=[math.pi / 2], ground_contact=False, position=(1.0 * (i - 1), 0, 0))
    world.add("choreo.antagonistic.actuator", name=f"act_{k:g}", target=body,
              angle=[math.pi / 2], tension=[k], low_set_point=[-3.5], high_set_point=[3.5],
              compensation="gravity")
    # the rod hangs along -z in its own frame: the tip is at -0.6 z, and the frame's -x axis
    # points down while the rod is horizontal, so the push stays perpendicular as it deflects
    world.add("choreo.forces.push", name=f"push_{k:g}", target=body, body="rod",
              point=(0, 0, -TIP), force=(-FORCE, 0, 0), frame="body", profile="pulse",
              start=PUSH_START, duration=HOLD)
    rods.append((k, world.get(body)))
world.camera(eye=(0.3, -3.6, 1.5), target=(0.3, 0.0, 0.9), fov=0.8)

peak = {k: 0.0 for k, _ in rods}
held = {}
for _ in range(int(round((PUSH_START + HOLD + AFTER) / DT / 10))):
    world.step(10)
    for k, body in rods:
        peak[k] = max(peak[k], 90.0 - math.degrees(body.q()[0]))
        if k not in held and world.time >= PUSH_START + HOLD - 1e-9:
            held[k] = 90.0 - math.degrees(body.q()[0])
print(f"t = {world.time:.2f} s, {world.step_count} steps of {DT} s (RK4); {FORCE:g} N at the tip "
      f"({FORCE * TIP:g} N*m) from {PUSH_START} s for {HOLD} s")
for k, body in rods:
    print(f"K = {k:6g} N*m/rad: peak deflection {peak[k]:6.3f} deg, at the end of the push "
          f"{held[k]:6.3f} deg, peak x K = {math.radians(peak[k]) * k:6.3f} N*m; after release "
          f"{90.0 - math.degrees(body.q()[0]):+.4f} deg")
