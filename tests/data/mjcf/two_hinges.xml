<!-- Two hinges on one body with one anchor: a chain of one massless link and the body. -->
<mujoco model="two_hinges">
  <worldbody>
    <body name="base" pos="0 0 1" quat="0.9 0.1 0.3 0.2">
      <joint name="base_slide" type="slide" axis="0 0 1"/>
      <geom type="capsule" fromto="0 0 0 0.3 0 0" size="0.05"/>
      <body name="arm" pos="0.3 0 0" euler="10 20 30">
        <joint name="shoulder_a" axis="0 1 0" pos="0.02 0 0" range="-90 60" limited="true"
               damping="0.5" armature="0.01"/>
        <joint name="shoulder_b" axis="1 1 0" pos="0.02 0 0" damping="0.7"/>
        <geom type="capsule" fromto="0 0 0 0.25 0 0.05" size="0.04"/>
        <body name="hand" pos="0.3 0 0.05">
          <geom type="sphere" size="0.05" pos="0.02 0.01 0"/>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
