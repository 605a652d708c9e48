<!-- The standard world: options, room, table with a wood top, cameras. Include at top level of a scene:
       <include file="../common/world.xml"/>
     MuJoCo 2.2.2 resolves every include path (nested ones too) relative to the directory of the MAIN
     model file, so the paths below assume the main file lives one level below models/ (models/scenes/,
     models/gripper/, models/objects/<name>/ would need "../../": don't put main files there). -->
<mujoco>
  <include file="../common/options.xml"/>
  <include file="../common/table_wood.xml"/>
  <include file="../common/table.xml"/>
  <include file="../common/room.xml"/>
  <include file="../common/cameras.xml"/>
</mujoco>
