# Third-party dependencies of mop (Debian bookworm packages, see scripts/setup.sh).
# Included by the build and by the installed mopConfig.cmake, so consumers get the same targets.
# C++ only: nothing here needs the C language (a consumer's project(x CXX) is enough).
include(CMakeFindDependencyMacro)
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs features2d calib3d ml rgbd objdetect)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
# PCL: only the components mop's modules use, each module linking its own (docs/architecture.md).
# PCL's `io` component is not requested from PCL's config: that would look for VTK (and VTK for
# MPI, which needs the C language) and hand every target VTK's libraries. mop reads and writes
# PCD files only, through libpcl_io itself (mop_pcl_io below); libpcl_io's own dependencies
# are its business at run time.
# PCL's `features` needs its header-only `2d`, whose optional VTK would still be looked for and
# hang VTK (VTK::mpi → MPI::MPI_C) on pcl_features: VTK is kept out of this one search.
set(_mop_disable_vtk "${CMAKE_DISABLE_FIND_PACKAGE_VTK}")
set(CMAKE_DISABLE_FIND_PACKAGE_VTK TRUE)
find_package(PCL 1.12 QUIET REQUIRED COMPONENTS common kdtree search sample_consensus filters
             octree features)
set(CMAKE_DISABLE_FIND_PACKAGE_VTK "${_mop_disable_vtk}")
unset(_mop_disable_vtk)
if(NOT TARGET mop_pcl_io)
  find_library(MOP_PCL_IO_LIBRARY NAMES pcl_io
               HINTS ${PCL_LIBRARY_DIRS} PATHS /usr/lib/x86_64-linux-gnu REQUIRED)
  add_library(mop_pcl_io SHARED IMPORTED)
  set_target_properties(mop_pcl_io PROPERTIES
    IMPORTED_LOCATION ${MOP_PCL_IO_LIBRARY}
    INTERFACE_LINK_LIBRARIES pcl_common)
endif()
# libsvm, linked statically as a whole archive by mop::learn (src/learn/CMakeLists.txt says why);
# defined here so that the installed mop::learn finds it too.
if(NOT TARGET mop_libsvm)
  find_path(LIBSVM_INCLUDE_DIR libsvm/svm.h REQUIRED)
  find_library(LIBSVM_STATIC_LIBRARY NAMES libsvm.a REQUIRED)
  add_library(mop_libsvm STATIC IMPORTED)
  set_target_properties(mop_libsvm PROPERTIES
    IMPORTED_LOCATION ${LIBSVM_STATIC_LIBRARY}
    INTERFACE_INCLUDE_DIRECTORIES ${LIBSVM_INCLUDE_DIR})
endif()
# mop::sim: offscreen OpenGL through EGL, mesh import.
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
find_package(assimp REQUIRED)
# mop::active: the object memory database.
find_package(SQLite3 REQUIRED)
