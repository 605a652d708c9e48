# Writes build/generated/tb_version.h with the git description of the source tree.
# Re-evaluated on every build so a campaign never records a stale version.
set(TB_VERSION_HEADER ${CMAKE_BINARY_DIR}/generated/tb_version.h)
add_custom_target(tb_version_header
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${TB_VERSION_HEADER}
          -DFALLBACK=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/WriteVersion.cmake
  BYPRODUCTS ${TB_VERSION_HEADER}
  COMMENT "Stamping code version")
add_library(tb_version INTERFACE)
target_include_directories(tb_version INTERFACE ${CMAKE_BINARY_DIR}/generated)
add_dependencies(tb_version tb_version_header)
