mop_add_module(scene
  SOURCES mean_shift.cpp supporting_plane.cpp table_top.cpp segmentation_eval.cpp peers.cpp
          candidate_view.cpp convex_merge.cpp refine.cpp evaluate_segmentation.cpp footprint_split.cpp
          table_top_parameters.cpp
  PUBLIC_DEPENDS mop::core opencv_core
  PRIVATE_DEPENDS mop::io opencv_imgproc opencv_imgcodecs)
