<mujoco model="broken">
  <worldbody>
    <body name="a" pos="0 0 1">
      <geom type="sphere" size="0.1"/>
    </bod>
  </worldbody>
</mujoco>
