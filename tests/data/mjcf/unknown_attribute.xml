<mujoco model="typo">
  <worldbody>
    <body name="a" pos="0 0 1">
      <joint name="j" axis="0 0 1" stifness="3"/>
      <geom type="sphere" size="0.1"/>
    </body>
  </worldbody>
</mujoco>
