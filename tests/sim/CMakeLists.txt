set(MOP_SIM_INHAND_TESTS inhand_kinematics_test.cpp inhand_viewpoint_test.cpp)
mop_add_test(sim
  SOURCES ${MOP_SIM_INHAND_TESTS}
  DEPENDS mop::sim)
target_include_directories(test_sim PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
