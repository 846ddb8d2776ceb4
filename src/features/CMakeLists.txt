# mop::features: the descriptors of sec. 2.4 and the bag of words.
# One list per half so each can be extended independently: shared infrastructure and the 2D
# descriptors (features-2d), the 3D descriptors (features-3d).
set(MOP_FEATURES_SOURCES_COMMON
  registry.cpp
  bag_of_words.cpp
  feature_file.cpp
  extraction.cpp
)
set(MOP_FEATURES_SOURCES_2D
  registry_2d.cpp
  object_image.cpp
  color_histogram.cpp
  surf.cpp
  phog.cpp
  self_similarity.cpp
)
# The dense inner loops of SURF and self-similarity vectorise at -O3.
set_source_files_properties(surf.cpp self_similarity.cpp PROPERTIES COMPILE_OPTIONS "-O3")
set(MOP_FEATURES_SOURCES_3D
  # 3D descriptors (features-3d)
  registry_3d.cpp
  surface_points.cpp d2_shape_distribution.cpp shape_index_histogram.cpp
  shape_context_3d.cpp depth_buffer.cpp synthetic_view.cpp
)

mop_add_module(features
  SOURCES ${MOP_FEATURES_SOURCES_COMMON} ${MOP_FEATURES_SOURCES_2D} ${MOP_FEATURES_SOURCES_3D}
  PUBLIC_DEPENDS mop::core opencv_core opencv_imgproc
  PRIVATE_DEPENDS OpenMP::OpenMP_CXX opencv_features2d opencv_objdetect)
