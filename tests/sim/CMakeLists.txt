set(MOP_SIM_RENDER_TESTS mesh_test.cpp render_test.cpp object_set_test.cpp tof_test.cpp kinect_test.cpp tabletop_test.cpp household_test.cpp
  turntable_test.cpp turntable_set_test.cpp)
set(MOP_SIM_INHAND_TESTS inhand_kinematics_test.cpp inhand_viewpoint_test.cpp inhand_presets_test.cpp inhand_rig_test.cpp inhand_cli_test.cpp inhand_dataset_test.cpp)
mop_add_test(sim
  SOURCES ${MOP_SIM_RENDER_TESTS} ${MOP_SIM_INHAND_TESTS}
  DEPENDS mop::sim opencv_imgcodecs opencv_imgproc)
target_include_directories(test_sim PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_link_libraries(test_sim PRIVATE mop::io)  # in-hand CLI test reads the dataset back
