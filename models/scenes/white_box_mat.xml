<!-- The surface-verification experiment of the tactile deliverable: a closed white box on a black
     surface. The black surface is a 2 mm mat (360 x 340 mm, reaching 200 mm behind the box) on the wooden table, turned 0.5 rad like
     the box so that the box's far top edge and the mat's far edge are parallel 3D lines: vision then
     predicts a (false) surface between them. The gripper carries the probe of gripper_probe.xml. -->
<mujoco model="white_box_mat">
  <include file="../common/world.xml"/>
  <include file="../gripper/gripper_probe.xml"/>
  <asset>
    <material name="black_mat" rgba="0.03 0.03 0.03 1" specular="0.05" shininess="0.1"/>
  </asset>
  <worldbody>
    <geom name="black_mat" type="box" pos="-0.0138 0.0836 0.001" euler="0 0 0.5" size="0.18 0.17 0.001"
          material="black_mat" friction="0.6 0.005 0.0001"/>
    <body name="white_box" pos="0 0.0 0.0025" euler="0 0 0.5">
      <freejoint name="white_box_free"/>
      <include file="../objects/white_box/white_box.xml"/>
    </body>
  </worldbody>
</mujoco>
