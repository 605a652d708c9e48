<!-- Held-out scene "bowl": A ceramic bowl (held out: no default was chosen on it). -->
<mujoco model="bowl">
  <include file="../common/world.xml"/>
  <include file="../gripper/gripper.xml"/>
  <worldbody>
    <body name="bowl" pos="0.0 0.03 0.0005" euler="0 0 0.6">
      <freejoint name="bowl_free"/>
      <include file="../objects/bowl/bowl.xml"/>
    </body>
  </worldbody>
</mujoco>
