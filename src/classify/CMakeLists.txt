mop_add_module(classify
  SOURCES composite.cpp protocol.cpp model_file.cpp model_probe.cpp feature_table.cpp peers.cpp
          view_classifier.cpp scene_labels.cpp train_model.cpp real_mosd.cpp
          scene_document.cpp dataset_views.cpp scene_bench.cpp scene_file.cpp
          categorization_experiment.cpp
  # mop::scene: the table-top pipeline of scene_labels.cpp.
  PUBLIC_DEPENDS mop::learn mop::features mop::scene
  # mop::fusion: ToF + colour datasets (dataset_views.cpp); PCL: the ESF and VFH peers (peers.cpp).
  PRIVATE_DEPENDS mop::fusion OpenMP::OpenMP_CXX pcl_features pcl_filters pcl_search)
