<!-- A hinge, a ball and a slide on one body, each with its own anchor: a chain of three. (MuJoCo
     refuses a rotation after a ball, so the ball's frame is the body's final orientation.) -->
<mujoco model="hinge_ball_slide">
  <worldbody>
    <body name="base" pos="0 0 1">
      <geom type="sphere" size="0.1"/>
      <body name="arm" pos="0.1 0 0" euler="0 30 0">
        <joint name="swing" axis="0 0 1" pos="0.01 0 0" ref="5"/>
        <joint name="shoulder" type="ball" pos="0.02 0.01 0" damping="1"/>
        <joint name="reach" type="slide" axis="1 0 0" pos="0.05 0 0" ref="0.1"/>
        <geom type="capsule" fromto="0 0 0 0.3 0 0" size="0.04"/>
        <body name="hand" pos="0.35 0 0">
          <joint name="wrist" axis="0 1 0"/>
          <geom type="sphere" size="0.03"/>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
