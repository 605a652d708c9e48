<!-- Held-out scene "mug": A tall mug with a big handle, unlike the cup (held out: no default was chosen on it). -->
<mujoco model="mug">
  <include file="../common/world.xml"/>
  <include file="../gripper/gripper.xml"/>
  <worldbody>
    <body name="mug" pos="0.02 0.03 0.0005" euler="0 0 0.6">
      <freejoint name="mug_free"/>
      <include file="../objects/mug/mug.xml"/>
    </body>
  </worldbody>
</mujoco>
