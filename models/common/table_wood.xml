<!-- Table top look: plain light oak, matte (no texture, so it adds no edges of its own). -->
<mujoco>
  <asset>
    <material name="world_table_top" rgba="0.62 0.50 0.36 1" specular="0.15" shininess="0.2"/>
  </asset>
</mujoco>
