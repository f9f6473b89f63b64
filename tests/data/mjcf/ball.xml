<!-- Ball joints with and without an anchor offset, and a three-hinge euler3 body with a ref. -->
<mujoco model="ball">
  <worldbody>
    <body name="pelvis" pos="0 0 1">
      <freejoint name="root"/>
      <geom type="sphere" size="0.1"/>
      <body name="thigh" pos="0 0.1 -0.05" quat="0.95 0.1 0 0.05">
        <joint name="hip" type="ball" pos="0 0 0.02" range="0 60" limited="true" damping="2"/>
        <geom type="capsule" fromto="0 0 0 0 0 -0.4" size="0.06"/>
        <body name="shin" pos="0 0 -0.45">
          <joint name="knee" type="ball"/>
          <geom type="capsule" fromto="0 0 0 0.02 0 -0.4" size="0.05"/>
        </body>
      </body>
      <body name="chest" pos="0 0 0.2">
        <joint name="spine_x" axis="1 0 0" pos="0 0 -0.05" ref="10" range="-30 30" limited="true"/>
        <joint name="spine_y" axis="0 1 0" pos="0 0 -0.05" range="-20 40" limited="true"/>
        <joint name="spine_z" axis="0 0.3 1" pos="0 0 -0.05"/>
        <geom type="box" size="0.15 0.1 0.12" euler="0 0 90"/>
      </body>
    </body>
  </worldbody>
</mujoco>
