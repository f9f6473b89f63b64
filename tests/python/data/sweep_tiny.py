"""A tiny sweep scene: an obstacle field seeded from the world seed, a few steps of a chain.

Reports `scaled` (gain × level, exact), `field_x` (the sum of the random cylinder x: differs
between seeds), `chain_z` (after a few steps) and `runs` (how many times this scene ran with the
counter file CHOREO_SWEEP_COUNTER, when set). Raises for mode == "boom".
"""

import os

import choreo

gain = choreo.sweep_param("gain", 1.0)
level = choreo.sweep_param("level", 2)
mode = choreo.sweep_param("mode", "calm")
flip = choreo.sweep_param("flip", False)
seed = choreo.sweep_param("seed", 0)
if mode == "boom":
    raise RuntimeError(f"boom at gain {gain}")

world = choreo.World(dt=0.01, ground=None)
world.add("choreo.obstacles.field", name="field", layout="random", count=4, radius_min=0.05,
          radius_max=0.1, region_min=[0.0, 0.0], region_max=[10.0, 10.0])
chain = world.add("choreo.particles.spring_chain", name="chain", masses=4)
world.run(until=0.05)
field = world.get("field").obstacles()

runs = 0
counter = os.environ.get("CHOREO_SWEEP_COUNTER")
if counter:
    with open(counter, "a") as f:
        f.write(f"{gain} {level} {seed}\n")
    with open(counter) as f:
        runs = len(f.readlines())

print("this line is captured in sweeps")
choreo.report(scaled=gain * level * (-1 if flip else 1), field_x=float(field[:, 0].sum()),
              chain_z=float(world.get("chain").center_of_mass()[2]), seed_seen=seed, runs=runs)
