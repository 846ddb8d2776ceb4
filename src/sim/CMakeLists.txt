# mop::sim — renderer, object library, turntable rig, in-hand rig.
set(MOP_SIM_RENDER_SOURCES mesh.cpp model.cpp texture.cpp mesh_io.cpp object_set.cpp renderer.cpp tof_model.cpp kinect_model.cpp tabletop.cpp
  household.cpp turntable.cpp turntable_set.cpp)
set(MOP_SIM_INHAND_SOURCES icub_kinematics.cpp inhand_viewpoint.cpp inhand_geometry.cpp inhand_presets.cpp inhand_rig.cpp inhand_dataset.cpp)
mop_add_module(sim
  SOURCES ${MOP_SIM_RENDER_SOURCES} ${MOP_SIM_INHAND_SOURCES}
  PUBLIC_DEPENDS mop::core mop::io opencv_core
  PRIVATE_DEPENDS opencv_imgproc opencv_imgcodecs OpenGL::OpenGL OpenGL::EGL assimp::assimp)
