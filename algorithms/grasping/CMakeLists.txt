# Grasp planning and execution. Device layer only: never links MuJoCo.
#   grasp_execution: runs one grasp plan through the device layer and judges it.
#   ega, ega_filters: EGA grasp hypotheses from 3D edge primitive pairs and the paper's filter modes
#                     (pure geometry: Eigen and devices/types.h).
#   grasp_groups, reflex: the reflex pipeline (3D primitives -> groups -> filters -> one EGA per pair).
tb_add_library(tb_grasping
  SOURCES grasp_execution.cc ega.cc ega_filters.cc grasp_groups.cc reflex.cc
  DEPS tb_devices tb_perception
  EXPORT)
