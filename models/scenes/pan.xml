<!-- Held-out scene "pan": A small frying pan with its handle (held out: no default was chosen on it). -->
<mujoco model="pan">
  <include file="../common/world.xml"/>
  <include file="../gripper/gripper.xml"/>
  <worldbody>
    <body name="pan" pos="-0.02 0.03 0.0005" euler="0 0 0.3">
      <freejoint name="pan_free"/>
      <include file="../objects/pan/pan.xml"/>
    </body>
  </worldbody>
</mujoco>
