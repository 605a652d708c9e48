# Tests of the host-side tactile inverse and primitives. The round-trip tests drive the simulated sensor
# (tb_tactile_model, MuJoCo-free) to produce readings, as a robot would.
tb_add_test(test_haptics
  SOURCES test_quadrant_readout.cc test_tip_response.cc test_calibration.cc test_tilt_sweep.cc
          test_tactile_primitive.cc test_touch_readout.cc
  DEPS tb_haptics tb_tactile_model
  LABELS haptics)

