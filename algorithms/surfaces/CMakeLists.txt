# Surfaces from vision: 2D monos at homogeneous patches, the voting model of mono depth and normal with
# the area-based quadric correction, and the haptic verification of the predicted surfaces through the
# device layer (docs/surfaces.md, docs/haptics_surfaces.md).
tb_add_library(tb_surfaces
  SOURCES monos.cc voting.cc
  DEPS Eigen3::Eigen opencv_core opencv_imgproc tb_relations
  EXPORT)
tb_add_library(tb_surfaces_front_end
  SOURCES front_end_adapter.cc
  DEPS tb_surfaces tb_perception
  EXPORT)
tb_add_library(tb_surface_verification
  SOURCES haptic_verification.cc
  DEPS tb_surfaces tb_haptics tb_devices
  EXPORT)
