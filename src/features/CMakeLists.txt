# mop::features: the descriptors of sec. 2.4.
mop_add_module(features
  SOURCES
    # 3D descriptors (features-3d)
    surface_points.cpp d2_shape_distribution.cpp shape_index_histogram.cpp
    shape_context_3d.cpp depth_buffer.cpp synthetic_view.cpp
  PUBLIC_DEPENDS mop::core opencv_core opencv_imgproc
  PRIVATE_DEPENDS OpenMP::OpenMP_CXX)
