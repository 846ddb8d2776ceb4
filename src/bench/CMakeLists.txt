# mop::bench — the speed harnesses behind `mop bench features|render` and bench/: each runs mop's
# code and its peers (OpenCV, PCL) on the same input in one process. Kept out of mop::features and
# mop::sim so that those modules link neither the peers (PCL's 3DSC/ESF, OpenCV's ORB/HOG) nor
# mop::fusion. The functions keep the namespaces of what they measure (mop::features, mop::sim).
mop_add_module(bench
  SOURCES feature_benchmark.cpp render_bench.cpp
  PUBLIC_DEPENDS mop::features mop::sim
  PRIVATE_DEPENDS mop::fusion mop::io OpenMP::OpenMP_CXX opencv_features2d opencv_objdetect
                  opencv_imgproc pcl_features)
# feature_benchmark.cpp samples surface points with mop::features' internal helper.
target_include_directories(mop_bench PRIVATE ${PROJECT_SOURCE_DIR}/src/features)
