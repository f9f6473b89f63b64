<!-- Every geom type on a body, a static body under the world, and geoms that do not collide. -->
<mujoco model="shapes">
  <asset>
    <mesh name="tet" vertex="0 0 0  0.1 0 0  0 0.1 0  0 0 0.1"/>
  </asset>
  <worldbody>
    <geom name="floor" type="plane" size="5 5 0.1"/>
    <body name="post" pos="1 0 0">
      <geom type="box" size="0.05 0.05 0.5"/>
    </body>
    <body name="thing" pos="0 0 1">
      <freejoint/>
      <geom type="sphere" size="0.1" pos="0.1 0 0"/>
      <geom type="capsule" size="0.05 0.2" pos="0 0.1 0" euler="90 0 0"/>
      <geom type="box" size="0.1 0.2 0.3" pos="0 0 0.2" euler="0 0 30"/>
      <geom type="cylinder" size="0.05 0.15" pos="-0.1 0 0"/>
      <geom type="ellipsoid" size="0.05 0.2 0.08" pos="0 -0.2 0"/>
      <geom type="mesh" mesh="tet" pos="0 0 -0.3"/>
      <geom type="sphere" size="0.02" contype="0" conaffinity="0"/>
    </body>
  </worldbody>
</mujoco>
