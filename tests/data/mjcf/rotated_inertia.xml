<!-- Explicit inertial frames away from the body origin and rotated, on a hinge with an anchor. -->
<mujoco model="rotated_inertia">
  <worldbody>
    <body name="root" pos="0 0 1">
      <freejoint name="root"/>
      <inertial pos="0.05 -0.02 0.1" quat="0.8 0.3 -0.2 0.4" mass="3" diaginertia="0.3 0.2 0.15"/>
      <body name="link" pos="0.2 0 0" quat="0.6 0 0 0.8">
        <joint name="j" axis="0.3 0.4 1" pos="0.03 0.02 -0.01"/>
        <inertial pos="0.1 0.05 0" mass="1.5" fullinertia="0.02 0.03 0.04 0.003 -0.002 0.001"/>
      </body>
    </body>
  </worldbody>
</mujoco>
