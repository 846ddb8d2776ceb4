mop_add_module(scene
  SOURCES mean_shift.cpp supporting_plane.cpp table_top.cpp segmentation_eval.cpp peers.cpp
          candidate_view.cpp convex_merge.cpp refine.cpp evaluate_segmentation.cpp footprint_split.cpp
          table_top_parameters.cpp
  # mop::io: the cloud types in the public headers. PCL: RANSAC (supporting_plane.cpp) and the
  # peers of peers.cpp (voxel grid, k-d tree, Euclidean clusters, LCCP, supervoxels). The peers'
  # segmentation templates are compiled in peers.cpp: no libpcl_segmentation, hence no
  # libpcl_ml (its libsvm copy clashes with mop::learn's).
  PUBLIC_DEPENDS mop::core mop::io opencv_core
  PRIVATE_DEPENDS opencv_imgproc opencv_imgcodecs pcl_sample_consensus pcl_filters pcl_search
                  pcl_kdtree pcl_octree)
mop_sanitizer_regex_workaround(segmentation_eval.cpp evaluate_segmentation.cpp)
