"""Lateral undulation of the pyramid spring-mesh snake on a directional-friction floor
(Stephas 1997; digest seeds/000-snake-spring-mesh.md §3.4, §4). Appendix A parameters, T = 20.

    choreo run scenes/snake_undulation.py

Prints the speed in body lengths per wave cycle over cycles 2..N.
"""

import choreo

PERIOD = 20.0
CYCLES = 5

world = choreo.World(dt=0.009, gravity=(0.0, 0.0, -0.3))
world.use_integrator("choreo.integrators.semi_implicit_euler")
snake = world.add("choreo.spring_mesh.snake", name="snake")
world.add("choreo.spring_mesh.muscle_wave", name="wave", target=snake, period=PERIOD)

body_length = 15.0
world.run(until=PERIOD)
x1 = world.get(snake).center_of_mass()
world.run(until=PERIOD * CYCLES)
x2 = world.get(snake).center_of_mass()
speed = (x2[0] - x1[0]) / body_length / (CYCLES - 1)
print(f"t = {world.time:.2f} after {world.step_count} steps")
print(f"snake undulation: {speed:.4f} body lengths per cycle along +x (cycles 2..{CYCLES})")
print(f"lateral drift {(x2[1] - x1[1]) / body_length:.4f} BL, stable dt estimate "
      f"{world.get(snake).stable_dt():.5f}")
