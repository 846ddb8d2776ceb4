mop_add_test(core
  SOURCES camera_test.cpp files_json_test.cpp rng_progress_test.cpp geometry_test.cpp options_test.cpp
  DEPENDS mop::core opencv_calib3d)
target_include_directories(test_core PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
