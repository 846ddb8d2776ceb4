# ctest's format.check: every C++ source and header of the tree is formatted by the repository's
# .clang-format (clang-format --dry-run -Werror). Run as
#   cmake -DCLANG_FORMAT=... -DSOURCE_DIR=... -P CheckFormat.cmake
# `clang-format -i FILE` (the same version, Debian 12's 14) fixes a reported file.
file(GLOB_RECURSE files LIST_DIRECTORIES false
     RELATIVE ${SOURCE_DIR}
     ${SOURCE_DIR}/apps/*.cpp ${SOURCE_DIR}/apps/*.hpp
     ${SOURCE_DIR}/bench/*.cpp ${SOURCE_DIR}/bench/*.hpp
     ${SOURCE_DIR}/examples/*.cpp ${SOURCE_DIR}/fuzz/*.cpp ${SOURCE_DIR}/fuzz/*.hpp
     ${SOURCE_DIR}/include/*.hpp ${SOURCE_DIR}/src/*.cpp ${SOURCE_DIR}/src/*.hpp
     ${SOURCE_DIR}/python/*.cpp ${SOURCE_DIR}/python/*.hpp
     ${SOURCE_DIR}/ros/*.cpp ${SOURCE_DIR}/ros/*.hpp
     ${SOURCE_DIR}/tests/*.cpp ${SOURCE_DIR}/tests/*.hpp)
list(LENGTH files n)
if(n EQUAL 0)
  message(FATAL_ERROR "format.check: no C++ files found under ${SOURCE_DIR}")
endif()
# One clang-format call for the whole tree; its diagnostics name the files that differ.
execute_process(COMMAND ${CLANG_FORMAT} --dry-run -Werror --style=file ${files}
                WORKING_DIRECTORY ${SOURCE_DIR} RESULT_VARIABLE rc OUTPUT_QUIET
                ERROR_VARIABLE diagnostics)
if(NOT rc EQUAL 0)
  string(REGEX MATCHALL "[^\n:]+:[0-9]+:[0-9]+: (error|warning): code should be clang-formatted"
         hits "${diagnostics}")
  set(bad "")
  foreach(h IN LISTS hits)
    string(REGEX REPLACE ":[0-9]+:[0-9]+: .*" "" f "${h}")
    list(APPEND bad ${f})
  endforeach()
  list(REMOVE_DUPLICATES bad)
  list(LENGTH bad nb)
  string(REPLACE ";" "\n  " listing "${bad}")
  if(nb EQUAL 0)
    message(FATAL_ERROR "format.check: clang-format failed (exit ${rc}):\n${diagnostics}")
  endif()
  message(FATAL_ERROR "format.check: ${nb} of ${n} files are not formatted by .clang-format "
                      "(fix with clang-format -i):\n  ${listing}")
endif()
message(STATUS "format.check: ${n} files formatted")
