<!-- A welded body without mass (a marker body holding a site): MuJoCo accepts it. -->
<mujoco model="massless_fixed_leaf">
  <worldbody>
    <body name="a" pos="0 0 1">
      <joint name="j" axis="0 0 1"/>
      <geom type="sphere" size="0.1"/>
      <body name="marker" pos="0 0 0.3">
        <site name="tip"/>
      </body>
    </body>
  </worldbody>
</mujoco>
