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
if(_mop_san_flags)
  add_compile_options(${_mop_san_flags} -fno-omit-frame-pointer -g)
  add_link_options(${_mop_san_flags})
endif()
