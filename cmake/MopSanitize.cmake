# Sanitizer and fuzzing builds (docs/reliability.md).
#   -DMOP_SANITIZE=ON  every target with AddressSanitizer + UndefinedBehaviorSanitizer
#                      (-DMOP_SANITIZE=thread: ThreadSanitizer instead)
#   -DMOP_FUZZ=ON      clang only: the libFuzzer targets fuzz/fuzz_<reader>; every library is
#                      compiled with -fsanitize=fuzzer-no-link,address,undefined
set(MOP_SANITIZE OFF CACHE STRING "OFF, ON (address+undefined) or thread")
option(MOP_FUZZ "Build the libFuzzer targets (clang)" OFF)

set(_mop_san_flags)
if(MOP_SANITIZE STREQUAL "thread")
  set(_mop_san_flags -fsanitize=thread)
elseif(MOP_SANITIZE OR MOP_FUZZ)
  set(_mop_san_flags -fsanitize=address,undefined -fno-sanitize-recover=undefined)
endif()
if(MOP_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "MOP_FUZZ=ON needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++ "
                        "-DCMAKE_C_COMPILER=clang")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
# Sanitised code runs several times slower (the quick demo: about 4 min in Release, over 15 min
# under ASan on a loaded 2-core machine): tests' own time limits are scaled by this factor.
if(_mop_san_flags)
  set(MOP_TEST_TIMEOUT_SCALE 4)
else()
  set(MOP_TEST_TIMEOUT_SCALE 1)
endif()
#! mop_test_timeout(OUT SECONDS): OUT = SECONDS × MOP_TEST_TIMEOUT_SCALE.
function(mop_test_timeout out seconds)
  math(EXPR _t "${seconds} * ${MOP_TEST_TIMEOUT_SCALE}")
  set(${out} ${_t} PARENT_SCOPE)
endfunction()
if(_mop_san_flags)
  add_compile_options(${_mop_san_flags} -fno-omit-frame-pointer -g)
  add_link_options(${_mop_san_flags})
endif()
# Under -fsanitize=address Eigen stops trusting malloc's 16-byte alignment and stores the raw
# pointer before each block ("handmade" aligned malloc); PCL, built without it, uses plain
# malloc/free. A vector that PCL's library code sizes and mop's code frees (RANSAC's
# optimizeModelCoefficients output, say) is then freed the wrong way: heap-buffer-overflow in
# handmade_aligned_free (the first ASan run of the suite, docs/reliability.md). mop's code
# follows PCL's choice; the malloc in the same process serves both.
if(MOP_FUZZ OR (MOP_SANITIZE AND NOT MOP_SANITIZE STREQUAL "thread"))
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()
# For the tests that reach mop from outside: a consumer project linking the installed libraries
# needs the same runtime (MOP_SANITIZER_LINK_FLAGS), and Python, itself not sanitised, must load
# the runtime first to import the sanitised module (MOP_SANITIZER_PRELOAD for LD_PRELOAD; leak
# checking off there, as the interpreter keeps its objects to the end, and PCL's C++14/C++17
# new/delete pairs allowed, as in the suite's own ASAN_OPTIONS: docs/reliability.md).
string(REPLACE ";" " " MOP_SANITIZER_LINK_FLAGS "${_mop_san_flags}")
set(MOP_SANITIZER_PRELOAD "")
if(_mop_san_flags AND NOT MOP_FUZZ AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  if(MOP_SANITIZE STREQUAL "thread")
    set(_mop_rt libtsan.so)
  else()
    set(_mop_rt libasan.so)
  endif()
  # GCC links its runtimes as shared libraries, so the module needs them preloaded (clang's
  # static runtimes would need -shared-libasan: not supported here).
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=${_mop_rt}
                  OUTPUT_VARIABLE _mop_rt_path OUTPUT_STRIP_TRAILING_WHITESPACE)
  # libstdc++ right after the runtime: Python does not link it, and without it loaded at start
  # ASan's __cxa_throw interceptor finds no real __cxa_throw and aborts at the module's first
  # exception ("CHECK failed: asan_interceptors.cpp:320").
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so
                  OUTPUT_VARIABLE _mop_stdcxx_path OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(MOP_SANITIZER_PRELOAD
      "LD_PRELOAD=${_mop_rt_path}:${_mop_stdcxx_path};ASAN_OPTIONS=detect_leaks=0:alloc_dealloc_mismatch=0")
endif()

# GCC 12 with -fsanitize=address reports -Wmaybe-uninitialized inside libstdc++'s <regex>
# (std::function in _State, a false positive; -Werror makes it fatal). The files that use
# <regex> call this on themselves; the flags of every other file stay as in the normal build.
function(mop_sanitizer_regex_workaround)
  if(_mop_san_flags AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    set_source_files_properties(${ARGN} PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
  endif()
endfunction()
