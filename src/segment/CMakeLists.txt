# libmaxflow (Debian libmaxflow-dev): Boykov–Kolmogorov max-flow. Linked by path so that the
# exported mop::segment target needs nothing beyond the library file itself.
find_path(MOP_MAXFLOW_INCLUDE_DIR maxflow.h PATH_SUFFIXES maxflow-3.0 REQUIRED)
find_library(MOP_MAXFLOW_LIBRARY maxflow REQUIRED)
mop_add_module(segment
  SOURCES color_gmm.cpp graph_cut.cpp inhand_segmenter.cpp synthetic_scene.cpp inhand_experiment.cpp
  PUBLIC_DEPENDS mop::core opencv_core
  PRIVATE_DEPENDS opencv_imgproc opencv_ml opencv_calib3d ${MOP_MAXFLOW_LIBRARY})
target_include_directories(mop_segment SYSTEM PRIVATE ${MOP_MAXFLOW_INCLUDE_DIR})
