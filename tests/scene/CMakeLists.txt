mop_add_test(scene
  SOURCES mean_shift_test.cpp table_top_test.cpp segmentation_eval_test.cpp evaluate_segmentation_test.cpp footprint_split_test.cpp scene_data_test.cpp sim_scene_test.cpp
          scene_model_test.cpp cloud_index_test.cpp
  DEPENDS mop::scene mop::classify mop::features mop::sim mop_pcl_io)
target_include_directories(test_scene PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
