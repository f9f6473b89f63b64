"""Showcase: a spring-mesh snake (Stephas 1997) undulates through a random field of cylinders
towards a target on its left, steering with the thesis's amplitude-reduction rule, pushing off
the floor's directional friction and off the obstacles it touches.

    choreo run scenes/showcase.py --render out/showcase.mp4 --fps 24 --speed 8

Prints the closest approach to the target, the path speed and the fraction of time in contact.
Model units throughout (the thesis has none): body length 15, body width 1, wave period 20.
"""

import math

import choreo

GOLDEN = dict(steps=13333, dt=0.009, threads=1)

PERIOD = 20.0
CYCLES = 6
TARGET = (8.0, 7.0, 0.0)
BODY_LENGTH = 15.0

world = choreo.World(dt=0.009, gravity=(0.0, 0.0, -0.3), seed=7)
world.use_integrator("choreo.integrators.semi_implicit_euler")
snake = world.add("choreo.spring_mesh.snake", name="snake")
world.add("choreo.obstacles.field", name="field", count=40, clear_of=snake, clearance=0.5,
          region_min=(-20.0, -12.0), region_max=(30.0, 22.0))
world.add("choreo.spring_mesh.muscle_wave", name="wave", target=snake, period=PERIOD,
          steer=True, target_point=TARGET)
world.camera(eye=(0.0, -26.0, 24.0), target=(0.0, 2.0, 0.0), fov=0.8)

closest = float("inf")
path = 0.0
touching = samples = 0
last = world.get(snake).center_of_mass()
for k in range(1, CYCLES * 20 + 1):
    world.run(until=k * PERIOD / 20)
    head = world.get(snake).head()
    closest = min(closest, math.hypot(head[0] - TARGET[0], head[1] - TARGET[1]))
    com = world.get(snake).center_of_mass()
    path += math.hypot(com[0] - last[0], com[1] - last[1])
    last = com
    samples += 1
    touching += world.get(snake).contacts() > 0
print(f"t = {world.time:.2f} after {world.step_count} steps")
print(f"closest head-target distance {closest:.2f} body widths (target at {TARGET[:2]})")
print(f"path speed {path / BODY_LENGTH / CYCLES:.4f} body lengths per cycle; "
      f"in contact with obstacles {100 * touching / samples:.0f}% of the time")
