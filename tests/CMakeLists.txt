# Tests mirror the source tree: tests/<module>/ tests <module>/; architecture/ (layering, citations) and
# install/ (the installed package, used by another project) test the tree as a whole.
# TB_TEST_DIRS (a ;-list) limits the build to some of them, e.g. -DTB_TEST_DIRS="devices;sim".
set(TB_TEST_DIRS "" CACHE STRING "Test subdirectories to build (empty = all)")
set(all_test_dirs architecture install reporting devices sim algorithms/perception algorithms/relations algorithms/grasping
                  algorithms/haptics algorithms/surfaces algorithms/objectbirth campaign models apps integration evaluation
                  experiments examples slurm fuzz)
if(TB_TEST_DIRS)
  set(all_test_dirs ${TB_TEST_DIRS})
endif()
foreach(sub ${all_test_dirs})
  add_subdirectory(${sub})  # a listed folder that is missing fails the configuration
endforeach()
