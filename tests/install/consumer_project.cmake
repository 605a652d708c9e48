# cmake -P script behind the ctest case install.consumer_project (tests/install/CMakeLists.txt).
# Every step must succeed, else the script stops with FATAL_ERROR (non-zero exit) and the step's output.
#   1. cmake --install BUILD_DIR --prefix SCRATCH/prefix (a fresh prefix each run)
#   2. the installed targets files name no MuJoCo target
#   3. the installed bin/testbed starts (--version), if this tree has one
#   4. configure consumer/ with CMAKE_PREFIX_PATH=SCRATCH/prefix; graspbed must be found there
#   5. build the consumer, 6. run it (it checks its results against closed forms, exits non-zero otherwise)
foreach(var BUILD_DIR CONSUMER_DIR SCRATCH GENERATOR CXX_COMPILER)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "consumer_project.cmake: -D${var}=... is required")
  endif()
endforeach()

string(TIMESTAMP t0 "%s")
macro(step name)
  string(TIMESTAMP t "%s")
  math(EXPR dt "${t} - ${t0}")
  message(STATUS "[${dt} s] ${name}")
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc STREQUAL "0")
    message(FATAL_ERROR "${name}: failed (${rc}):\n${out}")
  endif()
endmacro()

set(prefix ${SCRATCH}/prefix)
set(build ${SCRATCH}/build)
file(REMOVE_RECURSE ${SCRATCH})
file(MAKE_DIRECTORY ${SCRATCH})

step("install ${BUILD_DIR} into ${prefix}" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})

file(GLOB_RECURSE package_files ${prefix}/graspbedTargets*.cmake)
if(NOT package_files)
  message(FATAL_ERROR "no graspbedTargets*.cmake installed under ${prefix}:\n${out}")
endif()
foreach(f ${package_files})
  file(STRINGS ${f} mujoco_lines REGEX "[Mm]u[Jj]o[Cc]o::|mujoco")
  if(mujoco_lines)
    message(FATAL_ERROR "${f} names MuJoCo; installed libraries must not need it:\n${mujoco_lines}")
  endif()
endforeach()

if(TESTBED)
  step("run the installed testbed --version" ${prefix}/bin/testbed --version)
endif()

set(configure_args -S ${CONSUMER_DIR} -B ${build} -G "${GENERATOR}" -DCMAKE_PREFIX_PATH=${prefix}
                   -DCMAKE_CXX_COMPILER=${CXX_COMPILER} -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
if(BUILD_TYPE)
  list(APPEND configure_args -DCMAKE_BUILD_TYPE=${BUILD_TYPE})
endif()
step("configure the consumer project" ${CMAKE_COMMAND} ${configure_args})

# The package found must be the one just installed, not another copy on the machine.
file(STRINGS ${build}/CMakeCache.txt found_dir REGEX "^graspbed_DIR:")
string(REGEX REPLACE "^[^=]*=" "" found_dir "${found_dir}")
file(REAL_PATH "${found_dir}" found_dir)
file(REAL_PATH "${prefix}" real_prefix)
string(FIND "${found_dir}/" "${real_prefix}/" at)
if(NOT at EQUAL 0)
  message(FATAL_ERROR "graspbed was found in '${found_dir}', not under the fresh prefix ${real_prefix}")
endif()

step("build the consumer project" ${CMAKE_COMMAND} --build ${build})
step("run the consumer" ${build}/graspbed_consumer)
message("${out}")
string(TIMESTAMP t "%s")
math(EXPR dt "${t} - ${t0}")
message(STATUS "[${dt} s] install.consumer_project: ok")
