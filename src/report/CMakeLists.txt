# The plotting script is embedded into the library (plot_script.inc, a raw string literal) so
# that an installed mop needs no data files; editing plot.py re-runs CMake.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/plot.py MOP_REPORT_PLOT_PY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/plot.py)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/plot_script.inc.in
               ${CMAKE_CURRENT_BINARY_DIR}/plot_script.inc @ONLY)
mop_add_module(report
  SOURCES report.cpp sources_categorization.cpp sources_other.cpp sources_trial.cpp html.cpp
          plotter.cpp runs.cpp
  PUBLIC_DEPENDS mop::core
  PRIVATE_DEPENDS mop::active mop::classify mop::scene mop::segment opencv_imgproc opencv_imgcodecs)
target_include_directories(mop_report PRIVATE ${CMAKE_CURRENT_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
