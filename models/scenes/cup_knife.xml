<!-- "Cup/Knife" scene of the grasping deliverable: the cup with a knife lying to its right, pointing
     away from the cameras (about 7 cm of table between them). -->
<mujoco model="cup_knife">
  <include file="../common/world.xml"/>
  <include file="../gripper/gripper.xml"/>
  <worldbody>
    <body name="cup" pos="-0.06 0.03 0.0005" euler="0 0 2.8">
      <freejoint name="cup_free"/>
      <include file="../objects/cup/cup.xml"/>
    </body>
    <body name="knife" pos="0.07 0.0 0.0005" euler="0 0 1.45">
      <freejoint name="knife_free"/>
      <include file="../objects/knife/knife.xml"/>
    </body>
  </worldbody>
</mujoco>
