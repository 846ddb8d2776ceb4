find_package(GTest REQUIRED)
include(GoogleTest)
foreach(m IN LISTS MOP_MODULES ITEMS cli install)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${m}/CMakeLists.txt)
    add_subdirectory(${m})
  endif()
endforeach()

# The tree's formatting (docs/architecture.md): clang-format is installed by scripts/setup.sh.
find_program(MOP_CLANG_FORMAT NAMES clang-format clang-format-14)
if(MOP_CLANG_FORMAT)
  add_test(NAME format.check
           COMMAND ${CMAKE_COMMAND} -DCLANG_FORMAT=${MOP_CLANG_FORMAT}
                   -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${PROJECT_SOURCE_DIR}/cmake/CheckFormat.cmake)
else()
  message(WARNING "clang-format not found: the format.check test is not built (scripts/setup.sh "
                  "installs it)")
endif()
