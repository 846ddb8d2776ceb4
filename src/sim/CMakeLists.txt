# mop::sim — renderer, object library, turntable rig, in-hand rig.
set(MOP_SIM_INHAND_SOURCES icub_kinematics.cpp inhand_viewpoint.cpp inhand_geometry.cpp)
mop_add_module(sim
  SOURCES ${MOP_SIM_INHAND_SOURCES}
  PUBLIC_DEPENDS mop::core)
