# Fuzz targets, one per reader of outside data (docs/reliability.md). With MOP_FUZZ=ON (clang)
# they are libFuzzer executables; in every other build the same sources link regress_main.cpp
# and ctest replays fuzz/regressions/<target> (inputs that once crashed) and fuzz/seeds/<target>.
set(MOP_FUZZ_TARGETS
  pcd=mop_io
  kinect=mop_io
  calibration=mop_io
  dataset=mop_io
  washington=mop_io
  object_set=mop_sim
  feature_file=mop_features
  model=mop_classify
  object_memory=mop_active
  report=mop_report)
set(MOP_FUZZ_MUTATE_SECONDS 8 CACHE STRING "Seconds of each fuzz_mutate_<target> test")
foreach(entry IN LISTS MOP_FUZZ_TARGETS)
  string(REPLACE "=" ";" parts "${entry}")
  list(GET parts 0 name)
  list(GET parts 1 lib)
  if(NOT TARGET ${lib})
    continue()
  endif()
  if(MOP_FUZZ)
    add_executable(fuzz_${name} fuzz_${name}.cpp)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(fuzz_${name} fuzz_${name}.cpp regress_main.cpp)
  endif()
  target_link_libraries(fuzz_${name} PRIVATE ${lib})
  mop_strict_warnings(fuzz_${name})
  if(MOP_BUILD_TESTS)
    add_test(NAME fuzz_regress_${name}
             COMMAND fuzz_${name} ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name}
                     ${CMAKE_CURRENT_SOURCE_DIR}/seeds/${name})
    set_tests_properties(fuzz_regress_${name} PROPERTIES TIMEOUT 300
                         ENVIRONMENT "OPENCV_LOG_LEVEL=ERROR")
    if(NOT MOP_FUZZ)
      # A short blind mutation run (regress_main.cpp --mutate) where libFuzzer is not built.
      add_test(NAME fuzz_mutate_${name}
               COMMAND fuzz_${name} --mutate ${MOP_FUZZ_MUTATE_SECONDS} --seed 1
                       ${CMAKE_CURRENT_SOURCE_DIR}/seeds/${name}
                       ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name}
               WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
      set_tests_properties(fuzz_mutate_${name} PROPERTIES TIMEOUT 300
                           ENVIRONMENT "OPENCV_LOG_LEVEL=ERROR")
    endif()
  endif()
endforeach()
