mop_add_module(io
  SOURCES image.cpp calibration.cpp dataset.cpp pcd.cpp point_cloud.cpp kinect.cpp kinect_paths.cpp dataset_probe.cpp
          describe.cpp describe_frames.cpp
          scene_input.cpp
          washington.cpp washington_frame.cpp
  # pcl_common: the cloud types of point_cloud.hpp and pcd.hpp; libpcl_io: PCD files only.
  PUBLIC_DEPENDS mop::core opencv_core pcl_common
  PRIVATE_DEPENDS opencv_imgcodecs opencv_imgproc mop_pcl_io)
