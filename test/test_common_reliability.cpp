// The reliability helpers every node uses: the per-reason drop log and the
// atomic file write.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

#include "hdr_stereo/common/atomic_file.h"
#include "hdr_stereo/common/drop_log.h"

namespace hdr_stereo {
namespace {

// Issue 14.8: all reasons shared one 5 s throttle, so a second kind of fault
// was hidden behind the first.
TEST(DropLog, EachReasonHasItsOwnThrottle) {
  DropLog log(5.0);
  EXPECT_TRUE(log.count("image", 0.0));
  EXPECT_FALSE(log.count("image", 1.0));
  EXPECT_TRUE(log.count("camera_info", 1.5)) << "a new reason is logged at once";
  EXPECT_FALSE(log.count("image", 2.0));
  EXPECT_EQ(log.unlogged("image"), 2u);
  EXPECT_FALSE(log.count("camera_info", 3.0));
  EXPECT_TRUE(log.count("image", 5.0)) << "once per period per reason";
  EXPECT_EQ(log.unlogged("image"), 0u);
  EXPECT_TRUE(log.count("camera_info", 6.5));
  EXPECT_EQ(log.count("image"), 4u);
  EXPECT_EQ(log.count("camera_info"), 3u);
  EXPECT_EQ(log.count("never"), 0u);
  EXPECT_EQ(log.total(), 7u);
  const auto counts = log.counts();
  ASSERT_EQ(counts.size(), 2u);
  EXPECT_EQ(counts.at("image"), 4u);
  log.reset();
  EXPECT_EQ(log.total(), 0u);
  EXPECT_TRUE(log.count("image", 7.0)) << "after a reset a reason is new again";
}

std::string readFile(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << file.rdbuf();
  return bytes.str();
}

TEST(AtomicFile, ReplacesTheFileAndKeepsItsMode) {
  const std::string path = "/tmp/hdr_stereo_atomic_" + std::to_string(::getpid());
  writeFileAtomically(path, "first");
  ASSERT_EQ(::chmod(path.c_str(), 0640), 0);
  writeFileAtomically(path, std::string(100000, 'x'));
  EXPECT_EQ(readFile(path), std::string(100000, 'x'));
  struct stat info;
  ASSERT_EQ(::stat(path.c_str(), &info), 0);
  EXPECT_EQ(info.st_mode & 0777, 0640u);
  std::remove(path.c_str());
}

TEST(AtomicFile, RefusesDevicesFoldersAndMissingFolders) {
  EXPECT_THROW(writeFileAtomically("/dev/full", "x"), AtomicFileError);
  EXPECT_THROW(writeFileAtomically("/tmp", "x"), AtomicFileError);
  try {
    writeFileAtomically("/nonexistent/dir/file", "x");
    FAIL();
  } catch (const AtomicFileError& error) {
    EXPECT_NE(std::string(error.what()).find("/nonexistent/dir/file"), std::string::npos);
    EXPECT_NE(std::string(error.what()).find("No such file"), std::string::npos) << error.what();
  }
  EXPECT_THROW(writeFileAtomically("", "x"), AtomicFileError);
}

}  // namespace
}  // namespace hdr_stereo
