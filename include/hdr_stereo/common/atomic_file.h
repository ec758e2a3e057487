#pragma once

// Writing a file so that a crash, a kill -9 or a full disk never leaves a
// half-written file at its path: the old file stays whole until the new one is
// complete on disk (temporary file in the same folder, fsync, rename).

#include <stdexcept>
#include <string>

namespace hdr_stereo {

class AtomicFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Writes `contents` to `path` atomically: a temporary file beside the target
// (".<name>.tmp.XXXXXX", so that rename stays within one file system), every
// write checked, fsync, rename onto the target, fsync of the folder. A symlink
// at `path` is followed, so the file it points to is replaced; a target that
// exists and is not a regular file (a device such as /dev/full, a folder) is
// refused, since rename would replace the device node itself. Throws
// AtomicFileError naming the path and the failed call (with strerror);
// the temporary file is removed on failure and the old file is untouched.
void writeFileAtomically(const std::string& path, const std::string& contents);

// The prefix of the temporary files writeFileAtomically makes for `path`
// (a file name in the same folder), e.g. for tests that watch a save.
std::string atomicTemporaryPrefix(const std::string& path);

}  // namespace hdr_stereo
