# Birth of an object (docs/objectbirth.md): Bayes confidence, accumulation under the robot's own
# motion, gripper elimination, and the motion routine. Device layer and perception only: no MuJoCo.
tb_add_library(tb_objectbirth
  SOURCES bayes_confidence.cc accumulator.cc object_birth.cc hand_eye.cc model_alignment.cc
  DEPS tb_devices tb_perception opencv_imgproc
  EXPORT)
