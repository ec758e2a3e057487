// The reliability helpers every node uses: the per-reason drop log and the
// atomic file write.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <fstream>
#include <functional>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include <chrono>
#include <cstdio>
#include <vector>

#include "error_message.h"
#include "hdr_stereo/common/atomic_file.h"
#include "hdr_stereo/common/drop_log.h"
#include "hdr_stereo/common/image_header.h"
#include "hdr_stereo/common/regular_file.h"
#include "hdr_stereo/common/save_directory.h"

namespace hdr_stereo {
namespace {

// All reasons once shared one 5 s throttle, so a second kind of fault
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

// A drop expected in a normal run is counted without a line of its own; the
// first one that is not is logged at once and carries the count.
TEST(DropLog, QuietDropsAreCountedNotLogged) {
  DropLog log(5.0);
  log.countQuietly("unpaired");
  log.countQuietly("unpaired");
  EXPECT_EQ(log.count("unpaired"), 2u);
  EXPECT_EQ(log.unlogged("unpaired"), 2u);
  EXPECT_EQ(log.total(), 2u);
  EXPECT_TRUE(log.count("unpaired", 1.0)) << "the first loud drop of a reason is logged at once";
  EXPECT_EQ(log.count("unpaired"), 3u);
  EXPECT_FALSE(log.count("unpaired", 2.0));
  log.countQuietly("unpaired");
  EXPECT_EQ(log.unlogged("unpaired"), 2u);
  EXPECT_TRUE(log.count("unpaired", 6.0));
  EXPECT_EQ(log.total(), 6u);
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

std::string tempName(const std::string& suffix) {
  return "/tmp/hdr_stereo_reliability_" + std::to_string(::getpid()) + suffix;
}

using hdr_stereo::test::errorOf;

// A FIFO blocked open() (deaf to SIGINT), a device was read for gigabytes, a
// folder gave a misleading message: each is refused at once, by name.
TEST(RegularFile, RefusesFifosDevicesAndFoldersByNameWithoutBlocking) {
  const std::string fifo = tempName("_fifo");
  std::remove(fifo.c_str());
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const auto start = std::chrono::steady_clock::now();
  std::string error = errorOf([&] { readRegularFile(fifo, 1000, "map file"); });
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
  EXPECT_EQ(error, "map file '" + fifo + "': it is a FIFO, not a regular file");
  std::remove(fifo.c_str());
  error = errorOf([&] { readRegularFile("/dev/zero", 1000, "map file"); });
  EXPECT_EQ(error, "map file '/dev/zero': it is a character device, not a regular file");
  error = errorOf([&] { readRegularFile("/tmp", 1000, "map file"); });
  EXPECT_EQ(error, "map file '/tmp': it is a folder, not a regular file");
  error = errorOf([&] { readRegularFile("/no/such/file", 1000, "map file"); });
  EXPECT_NE(error.find("'/no/such/file': cannot open it: No such file"), std::string::npos)
      << error;
}

TEST(RegularFile, ReadsUpToTheBoundAndRefusesMoreBeforeReading) {
  const std::string path = tempName("_bound");
  std::ofstream(path) << std::string(1000, 'x');
  EXPECT_EQ(readRegularFile(path, 1000, "map file"), std::string(1000, 'x'));
  const std::string error = errorOf([&] { readRegularFile(path, 999, "map file"); });
  EXPECT_EQ(error,
            "map file '" + path + "': it has 1000 bytes, more than the 999 a map file may have");
  std::remove(path.c_str());
}

// A legal name of 250 characters was refused as "File name too long": the
// temporary name added 12 to it.
TEST(AtomicFile, ALegalLongNameIsWritten) {
  const std::string path = "/tmp/" + std::string(250 - 4, 'n') + ".bin";
  ASSERT_EQ(path.size() - 5, 250u);
  writeFileAtomically(path, "long");
  EXPECT_EQ(readFile(path), "long");
  writeFileAtomically(path, "again");
  EXPECT_EQ(readFile(path), "again");
  EXPECT_LE(atomicTemporaryPrefix(path).size() + 6, 255u);
  std::remove(path.c_str());
}

// A dangling link's target was created by a save; now refused, nothing made.
TEST(AtomicFile, NeverCreatesADanglingLinksTarget) {
  const std::string link = tempName("_dangling");
  const std::string target = tempName("_never_made");
  std::remove(link.c_str());
  std::remove(target.c_str());
  ASSERT_EQ(::symlink(target.c_str(), link.c_str()), 0);
  const std::string error = errorOf([&] { writeFileAtomically(link, "x"); });
  EXPECT_NE(error.find(link), std::string::npos) << error;
  EXPECT_NE(error.find("a link's target is never created"), std::string::npos) << error;
  struct stat info;
  EXPECT_NE(::lstat(target.c_str(), &info), 0) << target << " was created";
  std::remove(link.c_str());
}

// save_map took any path the node's user can write: now only inside the save
// folder, links included.
TEST(SaveDirectory, SavesResolveInsideTheFolderOrAreRefusedNamingIt) {
  const std::string dir = tempName("_saves");
  const std::string outside = tempName("_outside.bt");
  ::rmdir((dir + "/sub").c_str());
  std::remove((dir + "/escape.bt").c_str());
  std::remove((dir + "/up").c_str());
  std::remove((dir + "/dangling.bt").c_str());
  ::rmdir(dir.c_str());
  const std::string real = prepareSaveDirectory(dir, "~save_directory");  // made when missing
  EXPECT_EQ(real, dir);
  ASSERT_EQ(::mkdir((dir + "/sub").c_str(), 0775), 0);
  EXPECT_EQ(resolveSavePath(dir + "/map.bt", real, "~save_directory"), dir + "/map.bt");
  EXPECT_EQ(resolveSavePath(dir + "/sub/../sub/map.bt", real, "~save_directory"),
            dir + "/sub/map.bt");
  const auto refusal = [&](const std::string& path) {
    return errorOf([&] { resolveSavePath(path, real, "~save_directory"); });
  };
  std::string error = refusal(outside);
  EXPECT_NE(error.find("path '" + outside + "' is outside ~save_directory '" + dir + "'"),
            std::string::npos)
      << error;
  error = refusal(dir + "/../escape.bt");
  EXPECT_NE(error.find("is outside ~save_directory"), std::string::npos) << error;
  std::ofstream(outside) << "precious";
  ASSERT_EQ(::symlink(outside.c_str(), (dir + "/escape.bt").c_str()), 0);
  error = refusal(dir + "/escape.bt");
  EXPECT_NE(error.find("is a symbolic link to '" + outside + "', outside ~save_directory"),
            std::string::npos)
      << error;
  ASSERT_EQ(::symlink("/tmp", (dir + "/up").c_str()), 0);
  error = refusal(dir + "/up/map.bt");
  EXPECT_NE(error.find("its folder resolves to '/tmp'"), std::string::npos) << error;
  ASSERT_EQ(::symlink((dir + "/none.bt").c_str(), (dir + "/dangling.bt").c_str()), 0);
  error = refusal(dir + "/dangling.bt");
  EXPECT_NE(error.find("which does not exist; a link's target is never created"), std::string::npos)
      << error;
  error = refusal("map.bt");
  EXPECT_NE(error.find("is not absolute"), std::string::npos) << error;
  error = errorOf([&] { prepareSaveDirectory(outside, "~save_directory"); });
  EXPECT_EQ(error, "~save_directory '" + outside + "': is not a folder");
  EXPECT_EQ(readFile(outside), "precious");
  for (const char* name : {"/escape.bt", "/up", "/dangling.bt"}) std::remove((dir + name).c_str());
  ::rmdir((dir + "/sub").c_str());
  ::rmdir(dir.c_str());
  std::remove(outside.c_str());
}

std::string encoded(const char* extension, int width, int height) {
  std::vector<unsigned char> bytes;
  EXPECT_TRUE(cv::imencode(extension, cv::Mat(height, width, CV_8U, cv::Scalar(90)), bytes));
  return std::string(bytes.begin(), bytes.end());
}

// The header's size is the decoded size, for PNG and JPEG as OpenCV writes them.
TEST(ImageHeader, GivesTheSizeTheImageDecodesTo) {
  for (const auto& [width, height] : {std::pair<int, int>{1, 1}, {640, 480}, {17, 3001}}) {
    const ImageHeader png = readImageHeader(encoded(".png", width, height), "a.png");
    EXPECT_EQ(png.format, ImageHeader::Format::kPng);
    EXPECT_EQ(png.width, static_cast<std::uint32_t>(width));
    EXPECT_EQ(png.height, static_cast<std::uint32_t>(height));
    const ImageHeader jpeg = readImageHeader(encoded(".jpg", width, height), "a.jpg");
    EXPECT_EQ(jpeg.format, ImageHeader::Format::kJpeg);
    EXPECT_EQ(jpeg.width, static_cast<std::uint32_t>(width));
    EXPECT_EQ(jpeg.height, static_cast<std::uint32_t>(height));
  }
}

TEST(ImageHeader, RefusesOtherFormatsCutHeadersAndEmptySizes) {
  const std::string png = encoded(".png", 8, 8);
  const std::string jpeg = encoded(".jpg", 8, 8);
  for (std::size_t cut = 0; cut < 24; ++cut) {
    EXPECT_THROW(readImageHeader(png.substr(0, cut), "a.png"), ImageHeaderError) << cut;
  }
  std::size_t sof = jpeg.find("\xff\xc0");
  ASSERT_NE(sof, std::string::npos);
  for (std::size_t cut = 0; cut < sof + 9; ++cut) {
    EXPECT_THROW(readImageHeader(jpeg.substr(0, cut), "a.jpg"), ImageHeaderError) << cut;
  }
  std::string zero = png;
  zero[16] = zero[17] = zero[18] = zero[19] = 0;  // width 0
  std::string error = errorOf([&] { readImageHeader(zero, "z.png"); });
  EXPECT_EQ(error,
            "z.png: its header gives the size 0 x 8 pixels (each side must be in [1, 2147483647])");
  error = errorOf([&] { readImageHeader(encoded(".bmp", 8, 8), "a.bmp"); });
  EXPECT_EQ(error, "a.bmp: not a PNG or JPEG image (the only formats read)");
}

}  // namespace
}  // namespace hdr_stereo
