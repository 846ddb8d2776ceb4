mop_add_test(segment
  SOURCES graph_cut_test.cpp color_gmm_test.cpp inhand_segmenter_test.cpp inhand_stages_test.cpp
          inhand_experiment_test.cpp
          cli_segmentation_test.cpp
  DEPENDS mop::segment opencv_imgproc opencv_ml)
target_include_directories(test_segment PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
