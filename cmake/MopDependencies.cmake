# Third-party dependencies of mop (Debian bookworm packages, see scripts/setup.sh).
# Included by the build and by the installed mopConfig.cmake, so consumers get the same targets.
include(CMakeFindDependencyMacro)
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs features2d calib3d ml rgbd objdetect)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(PCL 1.12 QUIET REQUIRED COMPONENTS common io kdtree search features filters
             sample_consensus segmentation)
# PCL's config adds global definitions/flags; keep them off our targets and use the target lists.
if(NOT TARGET mop_pcl)
  add_library(mop_pcl INTERFACE IMPORTED)
  set_target_properties(mop_pcl PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${PCL_INCLUDE_DIRS}"
    INTERFACE_LINK_LIBRARIES "${PCL_LIBRARIES}")
endif()
# mop::sim: offscreen OpenGL through EGL, mesh import.
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
find_package(assimp REQUIRED)
# mop::active: the object memory database.
find_package(SQLite3 REQUIRED)
