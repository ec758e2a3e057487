# Build time (the test command builds everything cold on a fresh CI machine):
# gold, part of binutils on Debian 12 and Ubuntu 20.04, links the ~70
# executables and 4 libraries against OpenCV and ROS faster than GNU ld. Checked, so that a
# toolchain without it links with the default as before;
# -DHDR_STEREO_LINKER=default keeps the default, =lld picks lld where installed.
# The sanitizer build keeps the default: gold floods its shared-library links
# with "Cannot export local symbol '__asan_check_...'" warnings.
include(CheckCXXSourceCompiles)
set(hdr_stereo_linker_default gold)
if(HDR_STEREO_SANITIZE OR HDR_STEREO_FUZZ)
  set(hdr_stereo_linker_default default)
endif()
set(HDR_STEREO_LINKER ${hdr_stereo_linker_default} CACHE STRING
  "Linker for -fuse-ld= (gold, lld, default)")
if(NOT HDR_STEREO_LINKER STREQUAL "default")
  set(CMAKE_REQUIRED_FLAGS "-fuse-ld=${HDR_STEREO_LINKER}")
  check_cxx_source_compiles("int main() { return 0; }"
    HDR_STEREO_HAVE_LINKER_${HDR_STEREO_LINKER})
  unset(CMAKE_REQUIRED_FLAGS)
  if(HDR_STEREO_HAVE_LINKER_${HDR_STEREO_LINKER})
    foreach(kind EXE SHARED MODULE)
      set(CMAKE_${kind}_LINKER_FLAGS "${CMAKE_${kind}_LINKER_FLAGS} -fuse-ld=${HDR_STEREO_LINKER}")
    endforeach()
  else()
    message(STATUS "hdr_stereo: no ${HDR_STEREO_LINKER} linker, linking with the default")
  endif()
endif()
