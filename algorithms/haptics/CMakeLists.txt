# Haptics: the host-side inverse of the fingertip sensors (readout, calibration, force/normal estimates)
# and the tactile / multi-sensorial primitives. Eigen only; no simulator code.
tb_add_library(tb_haptics
  SOURCES quadrant_readout.cc tip_response.cc calibration.cc tactile_primitive.cc multisensorial_primitive.cc
          touch_readout.cc
  DEPS Eigen3::Eigen tb_devices
  EXPORT)
