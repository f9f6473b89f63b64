"""Obstacle-driven undulation against a row of alternating pegs, with directional friction off
(digest seeds/000-snake-spring-mesh.md §9 test 14, after Gray & Lissmann's peg experiments).

    choreo run scenes/snake_peg_row.py

Prints the COM speed in body lengths per cycle for the head-to-tail and the reversed wave, and
the fraction of sampled steps with an obstacle contact.
"""

import choreo

PERIOD = 20.0
CYCLES = 10
BODY_LENGTH = 15.0


def run(direction):
    world = choreo.World(dt=0.009, gravity=(0.0, 0.0, -0.3))
    world.use_integrator("choreo.integrators.semi_implicit_euler")
    snake = world.add("choreo.spring_mesh.snake", name="snake", directional_friction=False)
    world.add("choreo.obstacles.field", name="pegs", layout="peg_row", clear_of=snake)
    world.add("choreo.spring_mesh.muscle_wave", name="wave", target=snake, period=PERIOD,
              direction=direction)
    x0 = world.get(snake).center_of_mass()
    touching = samples = 0
    for k in range(1, CYCLES * 10 + 1):
        world.run(until=k * PERIOD / 10)
        samples += 1
        touching += float(world.get(snake).contacts()) > 0
    x1 = world.get(snake).center_of_mass()
    return (x1[0] - x0[0]) / BODY_LENGTH / CYCLES, touching / samples


for direction in ("head_to_tail", "tail_to_head"):
    speed, contact = run(direction)
    print(f"{direction}: {speed:+.4f} body lengths per cycle, contact in {100 * contact:.0f}% "
          f"of samples")
