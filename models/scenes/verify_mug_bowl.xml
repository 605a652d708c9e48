<!-- Surface verification campaign, HELD OUT (never used to choose a parameter): the mug and the bowl on
     the wooden table, probe gripper. -->
<mujoco model="verify_mug_bowl">
  <include file="../common/world.xml"/>
  <include file="../gripper/gripper_probe.xml"/>
  <worldbody>
    <body name="mug" pos="-0.08 0.02 0.0005" euler="0 0 0.6">
      <freejoint name="mug_free"/>
      <include file="../objects/mug/mug.xml"/>
    </body>
    <body name="bowl" pos="0.09 0.04 0.0005">
      <freejoint name="bowl_free"/>
      <include file="../objects/bowl/bowl.xml"/>
    </body>
  </worldbody>
</mujoco>
