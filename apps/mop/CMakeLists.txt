# The command-line tool is two executables (docs/architecture.md, "Links and start-up"):
#  mop-full  every command; links every module.
#  mop       the front users run: --help, --version and `mop info` on the light kinds with the
#            same code (app.cpp, cmd_info.cpp, mop::io), linked --as-needed so that the shared
#            libraries of the modules' other files (OpenCV's codecs, PCL's algorithms, EGL, ...)
#            are not loaded; it executes mop-full for everything else.
# mop-full sits beside mop in the build tree and in ${CMAKE_INSTALL_LIBEXECDIR}/mop after install.
set(MOP_FRONT_SOURCES front.cpp app.cpp cmd_info.cpp)
file(GLOB MOP_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM MOP_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/front.cpp)
find_package(CLI11 REQUIRED)

add_executable(mop-full ${MOP_CLI_SOURCES})
target_link_libraries(mop-full PRIVATE CLI11::CLI11)
foreach(m IN LISTS MOP_MODULES)
  if(TARGET mop_${m})
    target_link_libraries(mop-full PRIVATE mop::${m})
  endif()
endforeach()
mop_strict_warnings(mop-full)
# `mop experiment all` finds the example mesh set of the source tree.
target_compile_definitions(mop-full PRIVATE MOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(mop ${MOP_FRONT_SOURCES})
# mop::classify and mop::active for their file probes only (model_probe.cpp, memory_probe.cpp);
# MOP_LIBSVM_SHARED keeps mop::learn's whole-archive libsvm out (the front calls no SVM).
target_link_libraries(mop PRIVATE CLI11::CLI11 mop::io mop::classify mop::active)
target_link_options(mop PRIVATE LINKER:--as-needed)
set_target_properties(mop PROPERTIES MOP_LIBSVM_SHARED ON)
file(RELATIVE_PATH _mop_full_from_bindir ${CMAKE_INSTALL_FULL_BINDIR}
     ${CMAKE_INSTALL_FULL_LIBEXECDIR}/mop/mop-full)
target_compile_definitions(mop PRIVATE MOP_FULL_FROM_BINDIR="${_mop_full_from_bindir}")
mop_strict_warnings(mop)
add_dependencies(mop mop-full)  # building or testing `mop` gives a working `mop`

install(TARGETS mop RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS mop-full RUNTIME DESTINATION ${CMAKE_INSTALL_LIBEXECDIR}/mop)
# ThreadSanitizer builds: the CLI gets the test executables' TSan defaults (tests run it).
if(MOP_SANITIZE STREQUAL "thread")
  target_sources(mop-full PRIVATE ${PROJECT_SOURCE_DIR}/tests/support/tsan_suppressions.cpp)
  target_sources(mop PRIVATE ${PROJECT_SOURCE_DIR}/tests/support/tsan_suppressions.cpp)
endif()
