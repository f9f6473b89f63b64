"""The renderer's reference scene: a short chain swinging from one end over the ground, seen from a
fixed camera. The golden image test renders its state at t = 0.5 s and compares it with
tests/golden/images/render_reference.png (PSNR >= 40 dB).

    choreo run scenes/render_reference.py --render out/reference.png --size 320x180
"""

import choreo

world = choreo.World(dt=0.001)
chain = world.add("choreo.particles.spring_chain", name="chain", masses=8, spacing=0.2,
                  start=(-0.7, 0.0, 1.2), stiffness=500.0, damping=1.0, pinned=[0])
world.camera(eye=(1.5, -3.5, 2.0), target=(0.0, 0.0, 0.7), fov=0.7)
world.run(until=0.5)
