# Drivers that implement the device layer without a simulator: replay from files, calibration.
# Never links MuJoCo (checked at configure time).
tb_add_library(tb_drivers
  SOURCES stereo_calibration_io.cc file_stereo_camera.cc stereo_calibrate.cc image_file.cc
  DEPS tb_devices opencv_core opencv_imgproc opencv_imgcodecs opencv_calib3d)
