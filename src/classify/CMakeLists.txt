mop_add_module(classify
  SOURCES composite.cpp protocol.cpp model_file.cpp feature_table.cpp peers.cpp
  PUBLIC_DEPENDS mop::learn mop::features
  # PCL: the ESF and VFH peers (peers.cpp).
  PRIVATE_DEPENDS OpenMP::OpenMP_CXX pcl_features pcl_filters pcl_search)
