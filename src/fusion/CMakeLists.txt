mop_add_module(fusion
  SOURCES tof_to_color.cpp fused_view_file.cpp
  PUBLIC_DEPENDS mop::io mop::core opencv_core
  PRIVATE_DEPENDS opencv_imgproc)
