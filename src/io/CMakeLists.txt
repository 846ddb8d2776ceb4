mop_add_module(io
  SOURCES image.cpp calibration.cpp dataset.cpp pcd.cpp kinect.cpp washington.cpp
  PUBLIC_DEPENDS mop::core opencv_core
  PRIVATE_DEPENDS opencv_imgcodecs opencv_imgproc)
