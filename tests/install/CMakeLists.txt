# find_package(mop) works after cmake --install: install into a scratch prefix, then configure,
# build and run the examples against it as an outside project would.
set(_prefix ${PROJECT_BINARY_DIR}/install_test/prefix)
set(_build ${PROJECT_BINARY_DIR}/install_test/examples)
add_test(NAME install.find_package
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR} -DPREFIX=${_prefix} -DEXAMPLES_BUILD=${_build}
    -DEXAMPLES_SRC=${PROJECT_SOURCE_DIR}/examples
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
set_tests_properties(install.find_package PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
