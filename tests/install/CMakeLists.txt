# find_package(mop) works after cmake --install: install into a scratch prefix, then configure,
# build and run, as outside projects (`project(x CXX)`, no C language), the examples and one
# program per public target (consumer/use_<module>.cpp, each linking only mop::<module>).
set(_prefix ${PROJECT_BINARY_DIR}/install_test/prefix)
set(_build ${PROJECT_BINARY_DIR}/install_test)
set(_targets)
foreach(m IN LISTS MOP_MODULES)
  if(TARGET mop_${m})
    list(APPEND _targets ${m})
  endif()
endforeach()
string(REPLACE ";" "," _targets "${_targets}")
add_test(NAME install.find_package
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR} -DPREFIX=${_prefix} -DWORK=${_build}
    -DEXAMPLES_SRC=${PROJECT_SOURCE_DIR}/examples
    -DCONSUMER_SRC=${CMAKE_CURRENT_SOURCE_DIR}/consumer -DTARGETS=${_targets}
    "-DLINK_FLAGS=${MOP_SANITIZER_LINK_FLAGS}"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
mop_test_timeout(_mop_timeout_900 900)
set_tests_properties(install.find_package PROPERTIES TIMEOUT ${_mop_timeout_900} RUN_SERIAL TRUE)
