# The CMake package of the installed libraries (docs/developing.md "Using the libraries from another
# project"): cmake --install build --prefix P writes P/lib/libtb_*.a, P/include/graspbed/{algorithms,devices}/
# and P/lib/cmake/graspbed/, and another project then does find_package(graspbed 0.1 REQUIRED) and links
# graspbed::grasping etc. Which libraries: those declared with tb_add_library(... EXPORT), the MuJoCo-free
# algorithm and device layers. Called at the end of the top-level CMakeLists.txt, after every target exists.
include(CMakePackageConfigHelpers)

function(tb_install_package)
  set(cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/graspbed)
  install(EXPORT graspbedTargets NAMESPACE graspbed:: DESTINATION ${cmake_dir})
  get_property(exported GLOBAL PROPERTY TB_EXPORTED_LIBRARIES)
  set(TB_EXPORTED_NAMES "")
  foreach(t ${exported})
    get_target_property(short ${t} EXPORT_NAME)
    list(APPEND TB_EXPORTED_NAMES ${short})
  endforeach()
  list(JOIN TB_EXPORTED_NAMES ", " TB_EXPORTED_NAMES)
  configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/graspbedConfig.cmake.in
                                ${CMAKE_BINARY_DIR}/package/graspbedConfig.cmake
                                INSTALL_DESTINATION ${cmake_dir})
  # 0.x: a minor version may change the API, so 0.1 accepts 0.1.* only.
  write_basic_package_version_file(${CMAKE_BINARY_DIR}/package/graspbedConfigVersion.cmake
                                   VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
  install(FILES ${CMAKE_BINARY_DIR}/package/graspbedConfig.cmake
                ${CMAKE_BINARY_DIR}/package/graspbedConfigVersion.cmake
          DESTINATION ${cmake_dir})
endfunction()
