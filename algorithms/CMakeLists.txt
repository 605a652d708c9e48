# Algorithms see only the device layer: no target here may link MuJoCo (checked by a test).
tb_hot_code()
foreach(sub perception relations grasping haptics surfaces objectbirth)
  add_subdirectory(${sub})
endforeach()
