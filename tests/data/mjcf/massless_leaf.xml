<!-- A moving body without mass: no geom, no inertial. -->
<mujoco model="massless_leaf">
  <worldbody>
    <body name="a" pos="0 0 1">
      <joint name="j" axis="0 0 1"/>
      <geom type="sphere" size="0.1"/>
      <body name="tip" pos="0 0 0.3">
        <joint name="k" axis="0 1 0"/>
      </body>
    </body>
  </worldbody>
</mujoco>
