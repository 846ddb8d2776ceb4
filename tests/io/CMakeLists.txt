file(GLOB MOP_IO_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
mop_add_test(io SOURCES ${MOP_IO_TEST_SOURCES} DEPENDS mop::io opencv_imgcodecs opencv_imgproc mop_pcl_io)
target_include_directories(test_io PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
