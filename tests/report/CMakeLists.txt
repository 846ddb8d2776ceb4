# mop::active, mop::classify, mop::scene, mop::segment: the fixtures are written by the
# experiments' own result types (the trial by viz.hpp).
mop_add_test(report SOURCES report_test.cpp runs_test.cpp DEPENDS mop::report mop::active mop::classify
  mop::scene mop::segment opencv_imgcodecs opencv_imgproc)
target_include_directories(test_report PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
# The quick demo, end to end (fixture), and its report opened in headless Chromium as a person
# would open it: no missing image, no broken link, no console error; the screenshot is kept in
# build/test_tmp/demo-quick/report-screenshot.png.
set(_demo ${PROJECT_BINARY_DIR}/test_tmp/demo-quick)
add_test(NAME report.demo_quick
  COMMAND ${CMAKE_COMMAND} -DMOP=$<TARGET_FILE:mop> -DOUT=${_demo}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/demo_quick.cmake)
mop_test_timeout(_mop_timeout_900 900)
set_tests_properties(report.demo_quick PROPERTIES TIMEOUT ${_mop_timeout_900} FIXTURES_SETUP demo_quick
  ENVIRONMENT "MOP_DATA=${PROJECT_SOURCE_DIR}/../shared/data")
add_test(NAME report.browser
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/browser_check.py
          ${_demo}/report.html ${_demo}/report-screenshot.png)
mop_test_timeout(_mop_timeout_300 300)
set_tests_properties(report.browser PROPERTIES TIMEOUT ${_mop_timeout_300} FIXTURES_REQUIRED demo_quick)
