<!-- As world.xml, but the table top is matte black (the white-box scene). Include at top level:
       <include file="../common/world_black.xml"/>
     Include paths are relative to the main model file's directory (see world.xml). -->
<mujoco>
  <include file="../common/options.xml"/>
  <include file="../common/table_black.xml"/>
  <include file="../common/table.xml"/>
  <include file="../common/room.xml"/>
  <include file="../common/cameras.xml"/>
</mujoco>
