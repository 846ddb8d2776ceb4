mop_add_module(fusion
  SOURCES tof_to_color.cpp
  PUBLIC_DEPENDS mop::io mop::core opencv_core
  PRIVATE_DEPENDS opencv_imgproc)
