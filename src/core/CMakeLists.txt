configure_file(${PROJECT_SOURCE_DIR}/include/mop/core/version.hpp.in
               ${PROJECT_BINARY_DIR}/include/mop/core/version.hpp @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/include/mop/core/version.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/mop/core)
mop_add_module(core
  SOURCES camera.cpp rgbd_frame.cpp progress.cpp files.cpp json.cpp geometry.cpp viewpoint.cpp
  PUBLIC_DEPENDS Eigen3::Eigen opencv_core nlohmann_json::nlohmann_json Threads::Threads)
