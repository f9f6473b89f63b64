"""Goal steering of the undulating snake (Stephas 1997 §3.4; digest §5 and §9 test 10a): the
nose starts at the origin heading +x and the target sits at (5, 20), on the snake's left.

    choreo run scenes/snake_steering.py

Prints the closest head-target distance (body widths), the final heading and the speed.
"""

import math

import choreo

PERIOD = 20.0
CYCLES = 15
TARGET = (5.0, 20.0, 0.0)

world = choreo.World(dt=0.009, gravity=(0.0, 0.0, -0.3))
world.use_integrator("choreo.integrators.semi_implicit_euler")
snake = world.add("choreo.spring_mesh.snake", name="snake")
world.add("choreo.spring_mesh.muscle_wave", name="wave", target=snake, period=PERIOD,
          steer=True, target_point=TARGET)

closest = float("inf")
path = 0.0
last = world.get(snake).center_of_mass()
for k in range(1, CYCLES * 20 + 1):
    world.run(until=k * PERIOD / 20)
    head = world.get(snake).head()
    closest = min(closest, math.hypot(head[0] - TARGET[0], head[1] - TARGET[1]))
    com = world.get(snake).center_of_mass()
    path += math.hypot(com[0] - last[0], com[1] - last[1])
    last = com
print(f"t = {world.time:.2f} after {world.step_count} steps")
print(f"closest head-target distance {closest:.3f} body widths (target {TARGET[:2]})")
print(f"final heading {math.degrees(float(world.get(snake).spine_heading())):.1f} deg; "
      f"path speed {path / 15.0 / CYCLES:.4f} body lengths per cycle")
