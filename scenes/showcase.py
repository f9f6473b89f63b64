"""Showcase: two damped spring chains. One hangs from both ends and sags into a catenary-like
curve; the other is dropped onto the ground and comes to rest on it.

    choreo run scenes/showcase.py --record out/showcase.chrec --summary out/showcase_summary.json

Prints the sag of the bridge and the resting height of the dropped chain.
"""

import choreo

GOLDEN = dict(steps=2000, dt=0.001, threads=1)

world = choreo.World(dt=0.001, gravity=(0.0, 0.0, -9.81))
world.use_integrator("choreo.integrators.semi_implicit_euler")

bridge = world.add("choreo.particles.spring_chain", name="bridge", masses=21, spacing=0.1,
                   stiffness=400.0, damping=0.5, start=(-1.0, 0.0, 1.5), pinned=[0, 20])
rope = world.add("choreo.particles.spring_chain", name="rope", masses=15, spacing=0.08,
                 stiffness=300.0, damping=0.3, start=(-0.5, 1.0, 0.8), direction=(1.0, 0.2, 0.3))

world.run(until=2.0)

sag = 1.5 - world.get(bridge).positions()[10][2]
rope_z = world.get(rope).positions()[:, 2]
print(f"t = {world.time:.3f} s after {world.step_count} steps")
print(f"bridge: mid-span sag {sag:.4f} m, energy {world.get(bridge).energy():.4f} J")
print(f"rope:   lowest mass at z = {rope_z.min():.5f} m, centre of mass {world.get(rope).center_of_mass()}")
