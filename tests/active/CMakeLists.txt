mop_add_test(active
  SOURCES view_sphere_test.cpp memory_vtm_test.cpp particle_filter_test.cpp planning_test.cpp experiment_test.cpp
          sim_environment_test.cpp memory_database_test.cpp segmentation_source_test.cpp world_test.cpp summary_text_test.cpp runs_test.cpp
  DEPENDS mop::active SQLite::SQLite3)
target_include_directories(test_active PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
