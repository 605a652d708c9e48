# Warnings, sanitizers and the one helper every library and test uses.
include(GNUInstallDirs)

add_library(tb_warnings INTERFACE)
target_compile_options(tb_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast -Wcast-align
  -Woverloaded-virtual -Wnull-dereference -Wformat=2 -Wimplicit-fallthrough
  $<$<BOOL:${TB_WERROR}>:-Werror>)

option(TB_FUZZ "Build the libFuzzer targets in fuzz/ (clang; implies ASan + UBSan)" OFF)
# -fno-sanitize-recover: a UBSan finding fails the test that triggers it instead of only printing.
if(TB_SANITIZE OR TB_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined)
endif()

# The sanitizer build's time is mostly compilation, and CI must stay well under 30 minutes on 2 cores:
# scripts/test_sanitize.sh compiles at -O0 -g1 and gives the code whose speed the sanitized tests
# feel (devices/, algorithms/, sim/) TB_HOT_FLAGS (-O1). Each of those folders calls tb_hot_code().
set(TB_HOT_FLAGS "" CACHE STRING "Extra compile options for the hot folders (devices, algorithms, sim)")
macro(tb_hot_code)
  if(TB_HOT_FLAGS)
    separate_arguments(_tb_hot UNIX_COMMAND "${TB_HOT_FLAGS}")
    add_compile_options(${_tb_hot})
  endif()
endmacro()

# TB_FUZZ (clang only): every library gets libFuzzer's coverage instrumentation, and fuzz/ builds the
# fuzz_<name> binaries beside the replay ones (scripts/fuzz.sh configures build-fuzz/ this way).
if(TB_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "TB_FUZZ needs clang (CXX=clang++-14), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# tb_add_library(name SOURCES ... DEPS ... [PRIVATE_DEPS ...] [EXPORT]): a static library rooted at
# the repo top, warnings on. EXPORT: also installed (cmake --install) with the headers of its folder and
# exported as graspbed::<name without tb_> (cmake/InstallPackage.cmake; docs/developing.md "Using the
# libraries from another project"). Only MuJoCo-free libraries (algorithms/, devices/) may be exported:
# cmake/CheckLayering.cmake checks every one. tb_warnings is build-only, never part of what is installed.
function(tb_add_library name)
  cmake_parse_arguments(ARG "EXPORT" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
  target_link_libraries(${name} PUBLIC ${ARG_DEPS} PRIVATE $<BUILD_INTERFACE:tb_warnings> ${ARG_PRIVATE_DEPS})
  if(ARG_EXPORT)
    tb_export_library(${name})
  endif()
endfunction()

# tb_export_library(name): install rules for one exported library, called by tb_add_library(... EXPORT)
# in the library's folder. The headers of that folder (not its subfolders) go to
# include/graspbed/<folder>/, so installed code includes them as in the tree ("algorithms/grasping/ega.h")
# once include/graspbed is on the include path, which the exported target sets.
function(tb_export_library name)
  string(REGEX REPLACE "^tb_" "" short ${name})
  set_target_properties(${name} PROPERTIES EXPORT_NAME ${short})
  add_library(graspbed::${short} ALIAS ${name})
  set_property(GLOBAL APPEND PROPERTY TB_EXPORTED_LIBRARIES ${name})
  # A sanitized build's libraries need the sanitizer runtimes in whatever links them.
  if(TB_SANITIZE OR TB_FUZZ)
    target_link_options(${name} INTERFACE $<INSTALL_INTERFACE:-fsanitize=address>
                                                $<INSTALL_INTERFACE:-fsanitize=undefined>)
  endif()
  install(TARGETS ${name} EXPORT graspbedTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/graspbed)
  file(RELATIVE_PATH folder ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  get_property(installed GLOBAL PROPERTY TB_EXPORTED_HEADER_DIRS)
  if(NOT folder IN_LIST installed)  # algorithms/surfaces holds three libraries
    set_property(GLOBAL APPEND PROPERTY TB_EXPORTED_HEADER_DIRS ${folder})
    file(GLOB headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
    install(FILES ${headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/graspbed/${folder})
  endif()
endfunction()

# tb_add_test(name SOURCES ... DEPS ... [LABELS ...]): one Catch2 executable, its cases discovered by ctest.
function(tb_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} Catch2::Catch2WithMain tb_warnings)
  target_compile_definitions(${name} PRIVATE TB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             TB_BINARY_DIR="${CMAKE_BINARY_DIR}")
  set(labels ${ARG_LABELS})
  # -w NoTests: a CTest entry that matches no test case fails instead of passing with nothing run
  # (catch_discover_tests splits a test case's name at ';', and each half then matched nothing).
  catch_discover_tests(${name} WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
                       EXTRA_ARGS -w NoTests
                       PROPERTIES LABELS "${labels}" TIMEOUT 600)
endfunction()
