<!-- Table top look: matte black (the "black surface" of the white-box scene). -->
<mujoco>
  <asset>
    <material name="world_table_top" rgba="0.03 0.03 0.03 1" specular="0.05" shininess="0.1"/>
  </asset>
</mujoco>
