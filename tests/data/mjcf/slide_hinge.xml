<!-- A slide and a hinge on one body with different anchors, both with a non-zero ref. -->
<mujoco model="slide_hinge">
  <worldbody>
    <body name="cart" pos="0 0 0.5" euler="0 0 30">
      <joint name="rail" type="slide" axis="1 0.5 0" pos="0.1 0 0" ref="0.2" range="-1 1"
             limited="true"/>
      <joint name="pivot" axis="0 0 1" pos="0 0.1 0.05" ref="-20"/>
      <geom type="box" size="0.2 0.1 0.05"/>
      <body name="pole" pos="0.05 0 0.1">
        <joint name="swing" type="slide" axis="0 0 1" pos="0 0 0.2"/>
        <joint name="tilt" axis="0 1 0"/>
        <geom type="capsule" fromto="0 0 0 0 0 0.6" size="0.03"/>
      </body>
    </body>
  </worldbody>
</mujoco>
