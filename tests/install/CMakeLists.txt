# The installed package works for another project (docs/developing.md "Using the libraries from another
# project"): install this build tree into a fresh prefix, then configure, build and run consumer/ (a
# separate CMake project that only does find_package(graspbed)) against it; the installed testbed
# must start too. Needs everything installed built, as it is after a full build.
add_test(NAME install.consumer_project
         COMMAND ${CMAKE_COMMAND}
                 -DBUILD_DIR=${CMAKE_BINARY_DIR}
                 -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                 -DSCRATCH=${CMAKE_BINARY_DIR}/test_scratch/install.consumer_project
                 -DGENERATOR=${CMAKE_GENERATOR}
                 -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
                 -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
                 -DTESTBED=$<TARGET_EXISTS:testbed>
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer_project.cmake)
set_tests_properties(install.consumer_project PROPERTIES LABELS install TIMEOUT 300)
