mop_add_module(active
  SOURCES view_sphere.cpp object_memory.cpp view_estimate_map.cpp particle_filter.cpp
          action_planner.cpp appearance_clusters.cpp knn_recognizer.cpp exploration.cpp
          viewpoint_joint_map.cpp view_transition_map.cpp box_world.cpp recognition_trial.cpp experiment.cpp
          sim_environment.cpp world.cpp viz.cpp keyframe_feature.cpp speed.cpp gaussian_sampler.cpp
          memory_database.cpp memory_probe.cpp recognizer_settings.cpp segmentation_source.cpp runs.cpp
  PUBLIC_DEPENDS mop::core mop::sim mop::segment
  PRIVATE_DEPENDS mop::io mop::features OpenMP::OpenMP_CXX
                  SQLite::SQLite3 opencv_imgcodecs)
