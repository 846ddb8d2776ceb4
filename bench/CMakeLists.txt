# Google Benchmark programs: one executable per bench_<name>.cpp, linked against every mop
# module that exists. Run e.g. build/bench/bench_active --benchmark_format=json.
find_package(benchmark REQUIRED)
file(GLOB MOP_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src IN LISTS MOP_BENCH_SOURCES)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE benchmark::benchmark)
  foreach(m IN LISTS MOP_MODULES)
    if(TARGET mop_${m})
      target_link_libraries(${name} PRIVATE mop::${m})
    endif()
  endforeach()
  mop_strict_warnings(${name})
endforeach()
if(TARGET bench_scene)
  target_link_libraries(bench_scene PRIVATE mop_pcl_io)  # writes PCD files with pcl::io
endif()
if(TARGET bench_fusion)
  target_link_libraries(bench_fusion PRIVATE opencv_rgbd)  # peer: cv::rgbd::registerDepth
endif()
