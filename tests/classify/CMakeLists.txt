mop_add_test(classify
  SOURCES split_test.cpp composite_test.cpp peers_test.cpp curve_test.cpp real_mosd_test.cpp
          scene_document_test.cpp dataset_views_test.cpp scene_bench_test.cpp scene_file_test.cpp
          categorization_experiment_test.cpp result_json_test.cpp
  DEPENDS mop::classify)
target_include_directories(test_classify PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
