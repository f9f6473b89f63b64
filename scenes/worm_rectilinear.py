"""Rectilinear progression of the cube spring-mesh worm on a directional-friction floor
(Stephas 1997 §3.2; digest seeds/000-snake-spring-mesh.md §3.3). Appendix A worm parameters.

    choreo run scenes/worm_rectilinear.py

Prints the speed in body lengths per wave cycle over cycles 2..N.
"""

import choreo

PERIOD = 20.0
CYCLES = 5
BODY_LENGTH = 15.0

world = choreo.World(dt=0.03, gravity=(0.0, 0.0, -0.05))
world.use_integrator("choreo.integrators.semi_implicit_euler")
worm = world.add("choreo.spring_mesh.worm", name="worm")
world.add("choreo.spring_mesh.muscle_wave", name="wave", target=worm, gait="rectilinear",
          period=PERIOD)

world.run(until=PERIOD)
x1 = world.get(worm).center_of_mass()
world.run(until=PERIOD * CYCLES)
x2 = world.get(worm).center_of_mass()
speed = (x2[0] - x1[0]) / BODY_LENGTH / (CYCLES - 1)
print(f"t = {world.time:.2f} after {world.step_count} steps")
print(f"worm rectilinear: {speed:.4f} body lengths per cycle along +x (cycles 2..{CYCLES})")
