# CLI integration tests: one executable running the `mop` binary (tests/support runMop()).
# Files are named <area>_*_test.cpp; every module library is linked so tests can build fixtures.
file(GLOB MOP_CLI_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
set(MOP_CLI_TEST_DEPENDS)
foreach(m IN LISTS MOP_MODULES)
  if(TARGET mop_${m})
    list(APPEND MOP_CLI_TEST_DEPENDS mop::${m})
  endif()
endforeach()
mop_add_test(cli SOURCES ${MOP_CLI_TEST_SOURCES}
  DEPENDS ${MOP_CLI_TEST_DEPENDS} opencv_imgcodecs opencv_imgproc mop_pcl_io)
target_include_directories(test_cli PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
add_dependencies(test_cli mop mop-full)
# front_test.cpp compares the front with mop-full.
target_compile_definitions(test_cli PRIVATE MOP_CLI_FULL_PATH="$<TARGET_FILE:mop-full>")
mop_sanitizer_regex_workaround(front_test.cpp)
# options_bind_test.cpp tests apps/mop/bind_options.hpp (header-only) directly.
find_package(CLI11 REQUIRED)
target_link_libraries(test_cli PRIVATE CLI11::CLI11)
target_include_directories(test_cli PRIVATE ${PROJECT_SOURCE_DIR}/apps/mop)
