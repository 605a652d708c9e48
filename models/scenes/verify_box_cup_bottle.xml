<!-- box_cup_bottle.xml with the probe gripper (surface verification campaign). "3 objects" scene of the grasping deliverable: box, cup and bottle in a staggered row along x,
     at least 4.5 cm apart so a jaw fits between any two. The cup's handle points at the cameras. -->
<mujoco model="verify_box_cup_bottle">
  <include file="../common/world.xml"/>
  <include file="../gripper/gripper_probe.xml"/>
  <worldbody>
    <body name="box" pos="-0.115 0.03 0.0005">
      <freejoint name="box_free"/>
      <include file="../objects/box/box.xml"/>
    </body>
    <body name="cup" pos="0 -0.03 0.0005" euler="0 0 -1.5708">
      <freejoint name="cup_free"/>
      <include file="../objects/cup/cup.xml"/>
    </body>
    <body name="bottle" pos="0.115 0.03 0.0005">
      <freejoint name="bottle_free"/>
      <include file="../objects/bottle/bottle.xml"/>
    </body>
  </worldbody>
</mujoco>
