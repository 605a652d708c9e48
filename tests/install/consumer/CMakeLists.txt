# A project outside the testbed that uses its installed libraries (docs/developing.md "Using the
# libraries from another project"). Configure with -DCMAKE_PREFIX_PATH=<the install prefix>.
cmake_minimum_required(VERSION 3.22)
project(graspbed_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(graspbed 0.1 REQUIRED)

# Every documented target exists (docs/developing.md lists the same names).
foreach(t devices drivers relations perception grasping haptics surfaces surfaces_front_end
          surface_verification objectbirth)
  if(NOT TARGET graspbed::${t})
    message(FATAL_ERROR "graspbed::${t} is not defined by ${graspbed_DIR}")
  endif()
endforeach()

add_executable(graspbed_consumer main.cc)
target_compile_options(graspbed_consumer PRIVATE -Wall -Wextra -Wshadow)
# graspbed::drivers is linked too (main.cc does not need it) so that its whole dependency set
# (OpenCV I/O, yaml-cpp, nlohmann_json, Threads, libmodbus) is resolved from the package config.
target_link_libraries(graspbed_consumer PRIVATE graspbed::grasping graspbed::perception graspbed::drivers)
