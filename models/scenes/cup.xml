<!-- "Cup" scene of the grasping deliverable: a single cup, handle turned to the right and away from
     the cameras. -->
<mujoco model="cup">
  <include file="../common/world.xml"/>
  <include file="../gripper/gripper.xml"/>
  <worldbody>
    <body name="cup" pos="0.02 0.03 0.0005" euler="0 0 0.6">
      <freejoint name="cup_free"/>
      <include file="../objects/cup/cup.xml"/>
    </body>
  </worldbody>
</mujoco>
