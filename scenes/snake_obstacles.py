"""Undulation through a moderate random field of cylinders on the directional-friction floor
(Stephas 1997 Ch. 5; digest §9 test 15): diameters 1-3 body widths, gaps of at least 3 body
widths, placed by seeded Poisson-disk sampling clear of the snake's start pose.

    choreo run scenes/snake_obstacles.py

Prints the path speed with and without obstacles (body lengths per cycle) and the contact
fraction.
"""

import math

import choreo

PERIOD = 20.0
CYCLES = 5
BODY_LENGTH = 15.0


def run(with_field, seed=1):
    world = choreo.World(dt=0.009, gravity=(0.0, 0.0, -0.3), seed=seed)
    world.use_integrator("choreo.integrators.semi_implicit_euler")
    snake = world.add("choreo.spring_mesh.snake", name="snake")
    if with_field:
        world.add("choreo.obstacles.field", name="field", count=60, clear_of=snake,
                  clearance=0.5, region_min=(-20.0, -15.0), region_max=(40.0, 15.0))
    world.add("choreo.spring_mesh.muscle_wave", name="wave", target=snake, period=PERIOD)
    last = world.get(snake).center_of_mass()
    path = 0.0
    touching = samples = 0
    for k in range(1, CYCLES * 20 + 1):
        world.run(until=k * PERIOD / 20)
        com = world.get(snake).center_of_mass()
        path += math.hypot(com[0] - last[0], com[1] - last[1])
        last = com
        samples += 1
        touching += float(world.get(snake).contacts()) > 0
    return path / BODY_LENGTH / CYCLES, touching / samples


free, _ = run(False)
field, contact = run(True)
print(f"no obstacles: {free:.4f} body lengths per cycle (path speed)")
print(f"random field: {field:.4f} body lengths per cycle, ratio {field / free:.3f}, "
      f"contact in {100 * contact:.1f}% of samples")
