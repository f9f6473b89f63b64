"""The built-in human (de Leva 1996 segments, 75 kg, 1.75 m) dropped as a limp ragdoll (joint
damping 1 N·m·s/rad, no actuation) from 1 m above the ground, tumbling forward; it lands on its
contact spheres and comes to rest.

    choreo run scenes/ragdoll_drop.py
    choreo run scenes/ragdoll_drop.py --render ragdoll.mp4

Prints the landing, the resting height of the centre of mass and the deepest penetration.
Change the type id to "choreo.mujoco.character" (and drop joint_damping, which MuJoCo takes
from the model) to drop the same human in MuJoCo.
"""


import numpy as np

import choreo

world = choreo.World(dt=5e-4)
world.use_integrator("choreo.integrators.semi_implicit_euler")
human = world.add("choreo.articulated.character", name="human", model="human",
                  position=(0, 0, 1.0), yaw=0.4, joint_damping=1.0)
# a small push so the body tips forward (its joints are unactuated: a limp ragdoll)
world.step(1)
qdot = world.get(human).qdot()
qdot[0], qdot[4] = 0.8, 2.0
world.get(human).set_qdot(qdot)
world.camera(eye=(2.2, -1.5, 1.0), target=(0.6, 0.2, 0.1))
world.record("ragdoll_drop.chrec", every=20)

landing = None
for _ in range(int(8.0 / world.dt / 20)):
    world.step(20)
    if landing is None and world.get(human).contact_heights().min() < 0.0:
        landing = world.time
p = world.get(human)
print(f"t = {world.time:.2f} s; first contact at t = {landing:.3f} s")
print(f"resting centre of mass height {p.center_of_mass()[2]:.3f} m, "
      f"fastest joint {np.abs(p.qdot()).max():.2e} (rad/s or m/s)")
print(f"deepest penetration {max(0.0, -p.contact_heights().min()) * 1000:.2f} mm")
