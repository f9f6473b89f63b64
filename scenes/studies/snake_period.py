"""Study: the spring-mesh snake's speed against its muscle wave's period and amplitude, through a
random field of cylinders placed from the world seed (the moderate field of
scenes/snake_obstacles.py: diameters 1-3 body widths, gaps of at least 3, clear of the start pose).

    choreo run scenes/studies/snake_period.py
    choreo sweep scenes/studies/snake_period.py --param period=10,15,20,25,30 \
        --param amplitude=0.2,0.3,0.4 --seeds 4 -o results/snake_period/

Declares period (model time per wave cycle), amplitude (the wave's c, a fraction of the muscles'
natural length), cycles (how many wave cycles to run; fractions for quick checks) and obstacles
(cylinders in the field; 0 for open ground). Reports, per point:
  speed             forward progress of the centre of mass along +x, body lengths per cycle
  path_speed        length of the centre of mass's path, body lengths per cycle
  contact_fraction  share of the samples (20 per cycle) in which the snake touches a cylinder
  lateral_drift     |sideways displacement| of the centre of mass at the end, body lengths
"""

import math

import choreo

BODY_LENGTH = 15.0  # the snake's 15 segments, one unit each
DT = 0.009
SAMPLES_PER_CYCLE = 20

period = choreo.sweep_param("period", 20.0)
amplitude = choreo.sweep_param("amplitude", 0.40)
cycles = choreo.sweep_param("cycles", 10.0)
obstacles = choreo.sweep_param("obstacles", 60)

# the seed is the sweep's (every field placement is one seed), 0 when the scene runs alone
world = choreo.World(dt=DT, gravity=(0.0, 0.0, -0.3))
world.use_integrator("choreo.integrators.semi_implicit_euler")
snake = world.add("choreo.spring_mesh.snake", name="snake")
if obstacles > 0:
    world.add("choreo.obstacles.field", name="field", count=obstacles, clear_of=snake,
              clearance=0.5, region_min=(-20.0, -15.0), region_max=(40.0, 15.0))
world.add("choreo.spring_mesh.muscle_wave", name="wave", target=snake, period=period,
          amplitude=amplitude)

# sample the centre of mass 20 times a cycle (at least once for a fraction of one): the path
# length and the contacts come from these samples
start = last = world.get(snake).center_of_mass()
path = 0.0
touching = 0
samples = max(1, round(cycles * SAMPLES_PER_CYCLE))
for k in range(1, samples + 1):
    world.run(until=k * period / SAMPLES_PER_CYCLE)
    com = world.get(snake).center_of_mass()
    path += math.hypot(com[0] - last[0], com[1] - last[1])
    last = com
    touching += float(world.get(snake).contacts()) > 0

choreo.report(speed=(last[0] - start[0]) / BODY_LENGTH / cycles,
              path_speed=path / BODY_LENGTH / cycles,
              contact_fraction=touching / samples,
              lateral_drift=abs(last[1] - start[1]) / BODY_LENGTH)
