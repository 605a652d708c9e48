# Pairwise and contour-level relations between edge primitives (co-planarity, collinearity,
# co-colority, parallelism). Plain types only: Eigen and OpenCV core.
tb_add_library(tb_relations
  SOURCES primitive_relations.cc
  DEPS Eigen3::Eigen opencv_core
  EXPORT)
