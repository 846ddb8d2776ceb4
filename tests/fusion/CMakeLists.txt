mop_add_test(fusion SOURCES tof_to_color_test.cpp fused_view_file_test.cpp
  DEPENDS mop::fusion opencv_calib3d opencv_rgbd opencv_imgproc opencv_imgcodecs)
target_include_directories(test_fusion PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
