"""A five-link pendulum chain released from a bent pose, simulated twice side by side: by the
articulated engine (reduced coordinates, ABA) on the left and by MuJoCo on the right. The same
model, the same integrator (RK4) and the same step; switching engines is the type id alone.

    choreo run scenes/pendulum_chain.py
    choreo run scenes/pendulum_chain.py --render chain.mp4

Prints how far the two trajectories drift apart and each engine's energy drift.
"""

import numpy as np

import choreo

LINKS, LENGTH, MASS, RADIUS = 5, 0.3, 1.0, 0.02
DT, SECONDS = 1e-4, 2.0


def chain():
    c = choreo.Character("chain")
    parent = None
    for i in range(LINKS):
        i_tr = MASS * LENGTH ** 2 / 12 + MASS * RADIUS ** 2 / 4
        c.body(f"link{i}", parent=parent, joint="hinge", axis=(0, 1, 0),
               pos=(0, 0, 2.0) if parent is None else (0, 0, -LENGTH), mass=MASS,
               com=(0, 0, -LENGTH / 2), inertia=(i_tr, i_tr, MASS * RADIUS ** 2 / 2),
               capsule=((0, 0, 0), (0, 0, -LENGTH), RADIUS))
        parent = f"link{i}"
    return c


world = choreo.World(dt=DT)  # the ground is scenery: the chains have no contact points
world.use_integrator("choreo.integrators.rk4")
q0 = [1.3, -0.6, 0.4, 0.9, -0.3]
model = chain()
ours = world.add("choreo.articulated.character", name="articulated", model=model, q0=q0,
                 position=(0, -0.6, 0))
theirs = world.add("choreo.mujoco.character", name="mujoco", model=model, q0=q0,
                   position=(0, 0.6, 0), mujoco_integrator="rk4")
world.camera(eye=(2.6, -4.2, 1.6), target=(0.0, 0.0, 1.2))
world.record("pendulum_chain.chrec", every=100)

e0 = world.get(ours).energy()
worst = 0.0
for _ in range(int(SECONDS / DT / 100)):
    world.step(100)
    worst = max(worst, float(np.max(np.abs(world.get(ours).q() - world.get(theirs).q()))))
print(f"t = {world.time:.2f} s, {world.step_count} steps of {DT} s (RK4)")
print(f"largest |q_articulated - q_mujoco| over the run: {worst:.3e} rad")
print(f"articulated energy drift: {abs(world.get(ours).energy() - e0):.3e} J")
