mop_add_test(report SOURCES report_test.cpp DEPENDS mop::report opencv_imgcodecs opencv_imgproc)
target_include_directories(test_report PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
