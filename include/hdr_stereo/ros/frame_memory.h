#pragma once

namespace hdr_stereo_ros {

// Keeps the memory of freed per-frame buffers (images, point clouds of 10 MB
// at 640x480 and 39 MB at 1280x960, and their serialised copies) in the
// process for the next frame. glibc otherwise hands buffers this large back to
// the kernel on free (mmap threshold, heap trim), so that every frame writes to
// fresh pages: about 2400 page faults per 10 MB buffer, which on a virtual
// machine cost more CPU than matching the pair.
// Call once at the start of a node's main; the resident memory then stays at
// the high-water mark of a few frames' buffers.
void keepFrameBuffersMapped();

}  // namespace hdr_stereo_ros
