#include "hdr_stereo/ros/frame_memory.h"

#include <cstdlib>  // defines __GLIBC__ on glibc

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace hdr_stereo_ros {

void keepFrameBuffersMapped() {
#if defined(__GLIBC__)
  // Blocks of every size come from the heap, not their own mmap: the
  // threshold (at most 32 MB in glibc) alone would leave a 1280x960 cloud
  // (39 MB, and its serialised copy) to mmap, so no block is mmapped at all.
  // The heap grows 64 MB at a time and keeps up to 256 MB free at its top
  // instead of trimming it after each frame.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_MMAP_MAX, 0);
  mallopt(M_TOP_PAD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
#endif
}

}  // namespace hdr_stereo_ros
