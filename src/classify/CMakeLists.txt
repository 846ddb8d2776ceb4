mop_add_module(classify
  SOURCES composite.cpp protocol.cpp model_file.cpp feature_table.cpp peers.cpp
          view_classifier.cpp scene_labels.cpp train_model.cpp
  PUBLIC_DEPENDS mop::learn mop::features mop::scene
  PRIVATE_DEPENDS OpenMP::OpenMP_CXX)
