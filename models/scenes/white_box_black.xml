<!-- Surface-verification scene of the tactile deliverable: a closed white box on a black surface,
     turned 0.5 rad so the cameras see three of its faces (top, front, right side). -->
<mujoco model="white_box_black">
  <include file="../common/world_black.xml"/>
  <include file="../gripper/gripper.xml"/>
  <worldbody>
    <body name="white_box" pos="0 0.02 0.0005" euler="0 0 0.5">
      <freejoint name="white_box_free"/>
      <include file="../objects/white_box/white_box.xml"/>
    </body>
  </worldbody>
</mujoco>
