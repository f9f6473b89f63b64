<!-- A hinge whose anchor is away from the body origin, under a hinge that is also off-centre. -->
<mujoco model="joint_pos">
  <worldbody>
    <body name="upper" pos="0.1 0.2 1.2" quat="0.7 0 0.7 0">
      <joint name="hip" axis="0 1 0" pos="0 0 0.1" ref="15"/>
      <geom type="capsule" fromto="0 0 0.1 0 0 -0.4" size="0.06"/>
      <body name="lower" pos="0 0.01 -0.45" quat="1 0.2 0 0">
        <joint name="knee" axis="0 -1 0.3" pos="0.01 -0.02 0.05" range="-150 0" limited="true"/>
        <geom type="capsule" fromto="0 0 0 0 0 -0.4" size="0.05"/>
      </body>
    </body>
  </worldbody>
</mujoco>
