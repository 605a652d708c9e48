<!-- The table: a 1.2 m x 0.8 m x 40 mm top whose upper surface is the plane z = 0 (the world origin is
     the centre of the top surface), on four 50 mm square legs down to the floor at z = -0.75.
     Leg names: front (f) = the camera side, -y; left (l) = -x as seen from the cameras.
     The top's look comes from the material "world_table_top", defined by table_wood.xml or
     table_black.xml (include exactly one of them). Include at top level, once. -->
<mujoco>
  <asset>
    <material name="world_table_leg" rgba="0.22 0.22 0.24 1" specular="0.4" shininess="0.5"/>
  </asset>
  <worldbody>
    <!-- lacquered wood on ceramic/card/plastic: sliding friction 0.5 (MuJoCo takes the larger of the two) -->
    <geom name="table_top" type="box" pos="0 0 -0.02" size="0.6 0.4 0.02" material="world_table_top"
          friction="0.5 0.005 0.0001"/>
    <geom name="table_leg_fl" type="box" pos="-0.54 -0.34 -0.395" size="0.025 0.025 0.355"
          material="world_table_leg"/>
    <geom name="table_leg_fr" type="box" pos=" 0.54 -0.34 -0.395" size="0.025 0.025 0.355"
          material="world_table_leg"/>
    <geom name="table_leg_bl" type="box" pos="-0.54  0.34 -0.395" size="0.025 0.025 0.355"
          material="world_table_leg"/>
    <geom name="table_leg_br" type="box" pos=" 0.54  0.34 -0.395" size="0.025 0.025 0.355"
          material="world_table_leg"/>
  </worldbody>
</mujoco>
