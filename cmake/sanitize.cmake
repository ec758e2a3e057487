# Sanitizers: -DHDR_STEREO_SANITIZE=ON instruments every target (core, ROS
# adapters, nodes, tests) with AddressSanitizer and UndefinedBehaviorSanitizer;
# any report aborts the program, so a test that triggers one fails.
# scripts/run_tests --sanitize builds this in its own folder, with clang, and
# runs every gtest under it. -DHDR_STEREO_FUZZ=ON adds libFuzzer's coverage
# instrumentation (clang only) for the targets in cmake/fuzz.cmake.
if(HDR_STEREO_SANITIZE OR HDR_STEREO_FUZZ)
  set(HDR_STEREO_SANITIZE_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer)
  # Line numbers in the reports at little cost (clang; GCC takes -g1).
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    list(APPEND HDR_STEREO_SANITIZE_FLAGS -gline-tables-only)
  else()
    list(APPEND HDR_STEREO_SANITIZE_FLAGS -g1)
  endif()
  # vptr checks need RTTI of every library the tests load; ROS's are not instrumented.
  list(APPEND HDR_STEREO_SANITIZE_FLAGS -fno-sanitize=vptr)
  add_compile_options(${HDR_STEREO_SANITIZE_FLAGS})
  string(REPLACE ";" " " sanitize_link "${HDR_STEREO_SANITIZE_FLAGS}")
  set(CMAKE_EXE_LINKER_FLAGS "${CMAKE_EXE_LINKER_FLAGS} ${sanitize_link}")
  set(CMAKE_SHARED_LINKER_FLAGS "${CMAKE_SHARED_LINKER_FLAGS} ${sanitize_link}")
endif()
if(HDR_STEREO_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "HDR_STEREO_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
