# mop_add_module(NAME SOURCES ... DEPENDS ...): one library target per module, mop::<name>.
function(mop_add_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPENDS;PRIVATE_DEPENDS" ${ARGN})
  add_library(mop_${name} ${ARG_SOURCES})
  add_library(mop::${name} ALIAS mop_${name})
  set_target_properties(mop_${name} PROPERTIES OUTPUT_NAME mop_${name} EXPORT_NAME ${name})
  target_include_directories(mop_${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(mop_${name} PUBLIC ${ARG_PUBLIC_DEPENDS} PRIVATE ${ARG_PRIVATE_DEPENDS})
  mop_strict_warnings(mop_${name})
  install(TARGETS mop_${name} EXPORT mopTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()

# Our own targets compile with -Wall -Wextra -Werror; third-party headers are system includes.
function(mop_strict_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Werror)
endfunction()

# mop_add_test(NAME SOURCES ... DEPENDS ...): one GoogleTest executable per module, run by ctest.
function(mop_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS" ${ARGN})
  add_executable(test_${name} ${ARG_SOURCES})
  target_link_libraries(test_${name} PRIVATE ${ARG_DEPENDS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(test_${name} PRIVATE
    MOP_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
    MOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    MOP_CLI_PATH="$<TARGET_FILE:mop>")
  mop_strict_warnings(test_${name})
  if(MOP_SANITIZE STREQUAL "thread")
    target_sources(test_${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support/tsan_suppressions.cpp)
  endif()
  gtest_discover_tests(test_${name} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "MOP_TEST_TMP=${PROJECT_BINARY_DIR}/test_tmp")
endfunction()
