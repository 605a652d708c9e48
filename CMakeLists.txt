cmake_minimum_required(VERSION 3.22)
project(graspbed VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(TB_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TB_WERROR "Treat warnings as errors" OFF)
option(TB_BUILD_BENCHMARKS "Build the benchmarks in bench/ (they measure, they assert nothing)" ON)
set(TB_GL_BACKEND "osmesa" CACHE STRING "Default off-screen GL back-end (osmesa or egl)")

include(cmake/TestbedOptions.cmake)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d video videoio)
find_package(mujoco 2.2 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SQLITE3 REQUIRED IMPORTED_TARGET sqlite3)
find_package(CLI11 2 CONFIG REQUIRED)  # the command-line parser of apps/testbed
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)

# The code version stamped into every campaign (git describe at configure time, "+dirty" if modified).
include(cmake/CodeVersion.cmake)

foreach(dir reporting devices algorithms sim campaign experiments evaluation apps examples fuzz)
  add_subdirectory(${dir})
endforeach()
if(TB_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

include(CTest)
if(BUILD_TESTING)
  find_package(Catch2 2 REQUIRED)
  include(Catch)
  add_subdirectory(tests)
endif()

include(cmake/CheckLayering.cmake)
tb_check_layering()

# cmake --install: the exported libraries (tb_add_library ... EXPORT) and their CMake package.
include(cmake/InstallPackage.cmake)
tb_install_package()
