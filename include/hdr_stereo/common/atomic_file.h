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
// (".<name>.tmp.XXXXXX" made by mkstemp, so that rename stays within one file
// system and the name can neither collide nor be predicted; <name> cut to
// keep it within NAME_MAX), every write checked, fsync, rename onto the
// target, fsync of the folder. A symlink at `path` is followed to an existing
// file, which is replaced; a dangling link is refused (its target is never
// created); a target that exists and is not a regular file (a device such as
// /dev/full, a folder) is refused, since rename would replace the device node
// itself. Callers that must not replace an arbitrary file through a link
// check the target first (mapping::saveMap). Throws
// AtomicFileError naming the path and the failed call (with strerror);
// the temporary file is removed on failure and the old file is untouched.
void writeFileAtomically(const std::string& path, const std::string& contents);

// The file writeFileAtomically(path, ...) would replace: `path`, or the
// existing file its symlink chain resolves to. Throws AtomicFileError for a
// dangling link.
std::string atomicWriteTarget(const std::string& path);

// The prefix of the temporary files writeFileAtomically makes for `path`
// (a file name in the same folder), e.g. for tests that watch a save.
std::string atomicTemporaryPrefix(const std::string& path);

}  // namespace hdr_stereo
