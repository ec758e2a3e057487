// Bad input to the nodes, as a hostile user gives it: start
// parameters of the wrong type or out of range, a map file cut short, a
// kill -9 in the middle of save_map, reconfigure requests that must be
// refused and reverted; and a start with the defaults, which must warn of
// nothing. The nodes are real processes started from here.
#include <dynamic_reconfigure/client.h>
#include <gtest/gtest.h>
#include <hdr_stereo/CameraConfig.h>
#include <hdr_stereo/ExposureInfo.h>
#include <hdr_stereo/SaveMap.h>
#include <hdr_stereo/StereoConfig.h>
#include <octomap/OcTree.h>
#include <ros/ros.h>

#include <dirent.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "child_process.h"
#include "hdr_stereo/common/atomic_file.h"
#include "hdr_stereo/mapping/map_file.h"

extern char** environ;

namespace {

struct NodeRun {
  int exit_code = -1;
  std::string output;
};

// Runs a node to its end (at most 30 s) with the given arguments; its output.
// With `interrupt_after_s`, it gets SIGINT then (Ctrl-C), and exit_code is the
// node's own (0 for a clean shutdown); a node that does not stop on it is
// killed by the 30 s (exit code 137), so a hang fails the test, not the suite.
NodeRun runNode(const std::string& node, const std::string& arguments, int interrupt_after_s = 0) {
  const std::string timeout = interrupt_after_s > 0
                                  ? "timeout --preserve-status -s INT -k " +
                                        std::to_string(30 - interrupt_after_s) + " " +
                                        std::to_string(interrupt_after_s) + " "
                                  : "timeout 30 ";
  const auto [exit_code, output] = hdr_stereo::test::runCaptured(timeout + node + " " + arguments);
  return {exit_code, output};
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

struct BadParameter {
  const char* argument;
  std::vector<std::string> expected;  // parts of the FATAL message
};

// These once made stereo_node exit 1 printing nothing, or were clamped
// silently (and the clamped value written over the user's).
TEST(StereoNodeParameters, EveryBadStartValueIsRefusedWithNameValueAndRange) {
  const std::vector<BadParameter> cases = {
      {"_correlation_window_size:=6", {"~correlation_window_size = 6", "odd", "[5, 21]"}},
      {"_correlation_window_size:=4", {"~correlation_window_size = 4", "[5, 21]"}},
      {"_disparity_range:=17", {"~disparity_range = 17", "multiple of 16", "[16, 256]"}},
      {"_disparity_range:=0", {"~disparity_range = 0", "[16, 256]"}},
      {"_confidence_encoding:=8UC1", {"~confidence_encoding = '8UC1'", "32FC1", "16UC1"}},
      {"_queue_size:=0", {"~queue_size = 0", "[1, 1000]"}},
      {"_max_clipped_fraction:=nan", {"~max_clipped_fraction = nan", "[0, 1]"}},
      {"_max_clipped_fraction:=.nan", {"~max_clipped_fraction = '.nan'", "not a number"}},
      {"_correlation_window_size:=abc", {"~correlation_window_size = 'abc'", "a string", "an int"}},
      {"_rectify:=maybe", {"~rectify = 'maybe'", "a bool"}},
      // An unknown transport aborted the node (as a nodelet: "Failed to load
      // nodelet" with no reason).
      {"_image_transport:=nosuch",
       {"~image_transport = 'nosuch' is not an installed image transport", "installed:", " raw"}},
  };
  ros::NodeHandle nh;
  for (const auto& c : cases) {
    const std::string name = "bad_stereo";
    nh.deleteParam("/" + name);
    const NodeRun run = runNode(HDR_STEREO_STEREO_NODE, "__name:=" + name + " " + c.argument);
    EXPECT_EQ(run.exit_code, 1) << c.argument << "\n" << run.output;
    EXPECT_TRUE(contains(run.output, "FATAL")) << c.argument << "\n" << run.output;
    for (const auto& part : c.expected) {
      EXPECT_TRUE(contains(run.output, part)) << c.argument << ": no '" << part << "' in\n"
                                              << run.output;
    }
  }
  // The user's value stays on the parameter server (the node used to write
  // its clamped value over it).
  nh.deleteParam("/bad_stereo");
  runNode(HDR_STEREO_STEREO_NODE, "__name:=bad_stereo _correlation_window_size:=4");
  int window = 0;
  EXPECT_TRUE(nh.getParam("/bad_stereo/correlation_window_size", window));
  EXPECT_EQ(window, 4);
}

// `_resolution:=abc` once silently used the default.
TEST(MapperNodeParameters, AStringWhereANumberBelongsIsRefused) {
  const NodeRun run = runNode(HDR_STEREO_MAPPER_NODE, "__name:=bad_mapper _resolution:=abc");
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_TRUE(contains(run.output, "~resolution = 'abc' is a string, not a number")) << run.output;
  const NodeRun flag =
      runNode(HDR_STEREO_MAPPER_NODE, "__name:=bad_mapper_flag _clear_beyond_max_range:=2");
  EXPECT_EQ(flag.exit_code, 1) << flag.output;
  EXPECT_TRUE(contains(flag.output, "~clear_beyond_max_range = 2 is an int, not a bool"))
      << flag.output;
}

// dynamic_reconfigure warns of a possible deadlock ("updateConfig() called on
// a dynamic_reconfigure::Server that provides its own mutex") when a node sets
// the server's values without handing it the lock; the mapper did at every start.
TEST(NodeStart, StereoAndMapperStartWithoutADynamicReconfigureWarning) {
  for (const char* node : {HDR_STEREO_STEREO_NODE, HDR_STEREO_MAPPER_NODE}) {
    const NodeRun run = runNode(node, "__name:=quiet_start", 4);
    EXPECT_EQ(run.exit_code, 0) << node << ":\n" << run.output;
    EXPECT_FALSE(contains(run.output, "updateConfig()")) << node << ":\n" << run.output;
    EXPECT_FALSE(contains(run.output, "WARN")) << node << ":\n" << run.output;
  }
}

std::string tempFolder() {
  char name[] = "/tmp/hdr_stereo_faults_XXXXXX";
  return ::mkdtemp(name) ? name : "/tmp";
}

std::string readFile(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << file.rdbuf();
  return bytes.str();
}

// A truncated .ot (as a killed save left it) once loaded as a valid,
// nearly empty map.
TEST(MapperNodeMapFile, ATruncatedMapFileStopsTheNode) {
  octomap::OcTree tree(0.25);
  for (int i = 0; i < 1000; ++i) tree.updateNode(octomap::point3d(i * 0.25f, 0, 0), true);
  const std::string folder = tempFolder();
  const std::string path = folder + "/cut.ot";
  hdr_stereo::mapping::saveMap(tree, path);
  const std::string whole = readFile(path);
  std::ofstream(path, std::ios::binary) << whole.substr(0, whole.size() / 2);
  const NodeRun run = runNode(HDR_STEREO_MAPPER_NODE, "__name:=cut_mapper _map_file:=" + path);
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_TRUE(contains(run.output, "corrupt or truncated")) << run.output;
  EXPECT_TRUE(contains(run.output, path)) << run.output;
  std::remove(path.c_str());
  ::rmdir(folder.c_str());
}

bool temporaryFileIn(const std::string& folder, const std::string& prefix) {
  DIR* dir = ::opendir(folder.c_str());
  if (dir == nullptr) return false;
  bool found = false;
  while (const dirent* entry = ::readdir(dir)) {
    if (std::string(entry->d_name).rfind(prefix, 0) == 0) found = true;
  }
  ::closedir(dir);
  return found;
}

// kill -9 during save_map of a large map once left the previous file
// at that path cut to a fraction. The old file must stay whole.
TEST(MapperNodeSave, KillDuringSaveKeepsThePreviousFile) {
  const std::string folder = tempFolder();
  const std::string path = folder + "/map.ot";
  // The previous map at the path.
  octomap::OcTree old_map(0.25);
  old_map.updateNode(octomap::point3d(1, 2, 3), true);
  hdr_stereo::mapping::saveMap(old_map, path);
  const std::string old_bytes = readFile(path);
  // The map the node holds: large (a dense block of voxels with distinct
  // log-odds, so nothing prunes), so that its save takes a while.
  const std::string big = folder + "/big.ot";
  {
    octomap::OcTree tree(0.05);
    std::mt19937 random(2);
    std::uniform_real_distribution<float> log_odds(-2.0f, 3.5f);
    for (int x = 0; x < 110; ++x) {
      for (int y = 0; y < 110; ++y) {
        for (int z = 0; z < 110; ++z) {
          tree.setNodeValue(octomap::point3d(x * 0.05f, y * 0.05f, z * 0.05f), log_odds(random),
                            true);
        }
      }
    }
    hdr_stereo::mapping::saveMap(tree, big);
  }
  const std::string ns = "/kill_test";
  std::vector<std::string> args = {HDR_STEREO_MAPPER_NODE, "__name:=mapper", "__ns:=" + ns,
                                   "_map_file:=" + big, "_save_directory:=" + folder};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(&a[0]);
  argv.push_back(nullptr);
  pid_t pid = 0;
  ASSERT_EQ(::posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ), 0);
  ASSERT_TRUE(ros::service::waitForService(ns + "/save_map", ros::Duration(60.0)));

  std::atomic<bool> returned{false};
  std::thread caller([&] {
    hdr_stereo::SaveMap save;
    save.request.path = path;
    ros::service::call(ns + "/save_map", save);
    returned = true;
  });
  // Kill as soon as the save is seen on disk: its temporary file, or (as the
  // old code did) the file at the path changing.
  const std::string prefix = hdr_stereo::atomicTemporaryPrefix(path);
  bool seen_temporary = false;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!returned && std::chrono::steady_clock::now() < deadline) {
    struct stat info;
    if (temporaryFileIn(folder, prefix)) {
      seen_temporary = true;
      break;
    }
    if (::stat(path.c_str(), &info) == 0 &&
        static_cast<std::size_t>(info.st_size) != old_bytes.size()) {
      break;
    }
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  const bool returned_before_kill = returned;
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  caller.join();
  EXPECT_TRUE(seen_temporary) << "the save was never seen in progress";
  EXPECT_FALSE(returned_before_kill) << "save_map ended before the kill";
  // The previous file is whole and loads.
  EXPECT_EQ(readFile(path), old_bytes);
  EXPECT_NO_THROW(hdr_stereo::mapping::loadMap(path));
  // Clean up (the killed save's temporary file stays behind, by design).
  DIR* dir = ::opendir(folder.c_str());
  while (const dirent* entry = dir ? ::readdir(dir) : nullptr) {
    const std::string name = entry->d_name;
    if (name != "." && name != "..") std::remove((folder + "/" + name).c_str());
  }
  if (dir) ::closedir(dir);
  ::rmdir(folder.c_str());
}

// ~autosave_period: the map is saved atomically, again and again; bad
// autosave parameters stop the node at start.
TEST(MapperNodeAutosave, SavesALoadableMapPeriodically) {
  const NodeRun no_path =
      runNode(HDR_STEREO_MAPPER_NODE, "__name:=autosave_bad _autosave_period:=5");
  EXPECT_EQ(no_path.exit_code, 1) << no_path.output;
  EXPECT_TRUE(contains(no_path.output, "needs ~autosave_path")) << no_path.output;
  const NodeRun bad_ext =
      runNode(HDR_STEREO_MAPPER_NODE,
              "__name:=autosave_bad _autosave_period:=5 _autosave_path:=/tmp/m.pcd");
  EXPECT_EQ(bad_ext.exit_code, 1) << bad_ext.output;
  EXPECT_TRUE(contains(bad_ext.output, "must end in .bt or .ot")) << bad_ext.output;
  // An autosave outside ~save_directory is refused at start, naming both.
  const NodeRun outside = runNode(HDR_STEREO_MAPPER_NODE,
                                  "__name:=autosave_bad _autosave_period:=5 "
                                  "_autosave_path:=/tmp/outside.bt _save_directory:=/proc");
  EXPECT_EQ(outside.exit_code, 1) << outside.output;
  EXPECT_TRUE(contains(outside.output,
                       "~autosave_path: path '/tmp/outside.bt' is outside "
                       "~save_directory '/proc'"))
      << outside.output;

  const std::string folder = tempFolder();
  const std::string path = folder + "/autosave.bt";
  std::vector<std::string> args = {HDR_STEREO_MAPPER_NODE,    "__name:=autosaver",
                                   "__ns:=/autosave",         "_autosave_period:=0.3",
                                   "_autosave_path:=" + path, "_save_directory:=" + folder};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(&a[0]);
  argv.push_back(nullptr);
  pid_t pid = 0;
  ASSERT_EQ(::posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ), 0);
  // Two saves: the file appears, then is replaced (a new inode each time).
  std::vector<ino_t> inodes;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (inodes.size() < 2 && std::chrono::steady_clock::now() < deadline) {
    struct stat info;
    if (::stat(path.c_str(), &info) == 0 && (inodes.empty() || inodes.back() != info.st_ino)) {
      inodes.push_back(info.st_ino);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ::kill(pid, SIGINT);
  int status = 0;
  ::waitpid(pid, &status, 0);
  EXPECT_EQ(inodes.size(), 2u) << "no periodic save seen at " << path;
  EXPECT_NO_THROW(hdr_stereo::mapping::loadMap(path));
  std::remove(path.c_str());
  ::rmdir(folder.c_str());
}

// A map file of each hostile kind: refused at start, within 5 s, naming the
// file and why (a FIFO hung the node in open(), deaf to SIGINT; /dev/zero was
// read for gigabytes; a folder gave a misleading message; a legal but absurd
// resolution was loaded).
TEST(MapperNodeMapFile, HostileMapFilesAreRefusedAtOnceNamingTheFile) {
  const std::string folder = tempFolder();
  const std::string fifo = folder + "/fifo.bt";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string device = folder + "/zero.ot";
  ASSERT_EQ(::symlink("/dev/zero", device.c_str()), 0);
  const std::string directory = folder + "/folder.bt";
  ASSERT_EQ(::mkdir(directory.c_str(), 0700), 0);
  // A resolution inside the core's range but outside ~resolution's [0.01, 10].
  const std::string fine = folder + "/fine.bt";
  hdr_stereo::mapping::saveMap(octomap::OcTree(0.005), fine);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {fifo, "it is a FIFO, not a regular file"},
      {device, "it is a character device, not a regular file"},
      {directory, "it is a folder, not a regular file"},
      {fine, "outside ~resolution's range"}};
  for (const auto& [path, why] : cases) {
    const auto start = std::chrono::steady_clock::now();
    const NodeRun run = runNode(HDR_STEREO_MAPPER_NODE, "__name:=hostile_map _map_file:=" + path);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_EQ(run.exit_code, 1) << path << "\n" << run.output;
    EXPECT_TRUE(contains(run.output, "FATAL")) << run.output;
    EXPECT_TRUE(contains(run.output, path)) << run.output;
    EXPECT_TRUE(contains(run.output, why)) << run.output;
    EXPECT_LT(seconds, 5.0) << path;
  }
  for (const std::string& path : {fifo, device, fine}) std::remove(path.c_str());
  ::rmdir(directory.c_str());
  ::rmdir(folder.c_str());
}

// A small map file with two voxels at opposite corners of the key space made
// the mapper abort (std::bad_alloc from the 65536 x 65536 projected map): it
// runs on, saying why projected_map is not published.
TEST(MapperNodeMapFile, AMapWhoseProjectionIsTooLargeDoesNotStopTheNode) {
  const std::string folder = tempFolder();
  const std::string path = folder + "/corners.bt";
  octomap::OcTree tree(0.25);
  const float corner = 0.25f * 32768 - 0.125f;
  tree.updateNode(octomap::point3d(-corner, -corner, 0.1f), true);
  tree.updateNode(octomap::point3d(corner, corner, 0.1f), true);
  hdr_stereo::mapping::saveMap(tree, path);
  const NodeRun run =
      runNode(HDR_STEREO_MAPPER_NODE, "__name:=corner_mapper _map_file:=" + path, 4);
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_TRUE(contains(run.output,
                       "projected_map not published: the projected map would be "
                       "65536 x 65536 cells"))
      << run.output;
  std::remove(path.c_str());
  ::rmdir(folder.c_str());
}

// save_map wrote anywhere the node's user could, through links to any file:
// now only into ~save_directory, never replacing a file that is not a map.
TEST(MapperNodeSave, SavesOutsideTheFolderOrThroughLinksToOtherFilesAreRefused) {
  const std::string folder = tempFolder();
  const std::string elsewhere = tempFolder();
  const std::string precious = elsewhere + "/precious.bt";
  std::ofstream(precious) << "not a map\n";
  const std::string notes = folder + "/notes.txt";
  std::ofstream(notes) << "notes\n";
  ASSERT_EQ(::symlink(precious.c_str(), (folder + "/out.bt").c_str()), 0);
  ASSERT_EQ(::symlink(notes.c_str(), (folder + "/notes.bt").c_str()), 0);
  ASSERT_EQ(::symlink((folder + "/none.bt").c_str(), (folder + "/dangling.bt").c_str()), 0);
  const std::string ns = "/save_test";
  std::vector<std::string> args = {HDR_STEREO_MAPPER_NODE, "__name:=mapper", "__ns:=" + ns,
                                   "_save_directory:=" + folder};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(&a[0]);
  argv.push_back(nullptr);
  pid_t pid = 0;
  ASSERT_EQ(::posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ), 0);
  ASSERT_TRUE(ros::service::waitForService(ns + "/save_map", ros::Duration(60.0)));
  const auto save = [&](const std::string& path) {
    hdr_stereo::SaveMap call;
    call.request.path = path;
    EXPECT_TRUE(ros::service::call(ns + "/save_map", call)) << path;
    return call.response;
  };
  const std::vector<std::pair<std::string, std::string>> refused = {
      {elsewhere + "/map.bt", "is outside ~save_directory '" + folder + "'"},
      {folder + "/../map.bt", "is outside ~save_directory"},
      {folder + "/out.bt", "is a symbolic link to '" + precious + "', outside ~save_directory"},
      {folder + "/notes.bt", "is a symbolic link to '" + notes + "', not a .bt file"},
      {folder + "/dangling.bt", "a link's target is never created"},
      {"map.bt", "is not absolute"}};
  for (const auto& [path, why] : refused) {
    const auto response = save(path);
    EXPECT_FALSE(response.success) << path;
    EXPECT_TRUE(contains(response.message, why)) << path << ": " << response.message;
  }
  const auto good = save(folder + "/map.bt");
  EXPECT_TRUE(good.success) << good.message;
  EXPECT_NO_THROW(hdr_stereo::mapping::loadMap(folder + "/map.bt"));
  ::kill(pid, SIGINT);
  int status = 0;
  ::waitpid(pid, &status, 0);
  EXPECT_EQ(readFile(precious), "not a map\n");
  EXPECT_EQ(readFile(notes), "notes\n");
  struct stat info;
  EXPECT_NE(::stat((folder + "/none.bt").c_str(), &info), 0) << "a dangling link's target was made";
  for (const char* name : {"/out.bt", "/notes.bt", "/dangling.bt", "/notes.txt", "/map.bt"}) {
    std::remove((folder + name).c_str());
  }
  std::remove(precious.c_str());
  ::rmdir(folder.c_str());
  ::rmdir(elsewhere.c_str());
}

// camera_node took `_scene:=42` or `_publish_tf:=maybe` silently and used the
// defaults: every start parameter is read with its type checked.
TEST(CameraNodeParameters, EveryStartParameterIsTyped) {
  const std::vector<BadParameter> cases = {
      {"_scene:=42", {"~scene = 42 is an int, not a string"}},
      {"_publish_tf:=maybe", {"~publish_tf = 'maybe' is a string, not a bool"}},
      {"_publish_rect:=1", {"~publish_rect = 1 is an int, not a bool"}},
      {"_frame_id:=3.5", {"~frame_id = 3.5 is a double, not a string"}},
      {"_wait_for_probe_stats:=2", {"~wait_for_probe_stats = 2 is an int, not a bool"}},
      // A calibration file that is a FIFO blocked the start in camera_info_manager.
      {"_backend:=dc1394 _left_guid:=00b09d01deadbeef _right_guid:=00b09d01deadbee0 "
       "_left_camera_info_url:=file:///dev/zero",
       {"~left_camera_info_url = 'file:///dev/zero': calibration file '/dev/zero': it is a "
        "character device, not a regular file"}},
  };
  ros::NodeHandle nh;
  for (const auto& c : cases) {
    nh.deleteParam("/bad_camera");  // the previous case's value stays on the server
    const NodeRun run =
        runNode(HDR_STEREO_CAMERA_NODE, "__name:=bad_camera " + std::string(c.argument));
    EXPECT_EQ(run.exit_code, 1) << c.argument << "\n" << run.output;
    EXPECT_TRUE(contains(run.output, "FATAL")) << c.argument << "\n" << run.output;
    for (const auto& part : c.expected) {
      EXPECT_TRUE(contains(run.output, part)) << c.argument << ": no '" << part << "' in\n"
                                              << run.output;
    }
  }
}

// Once, after `threshold_fraction nan` was rejected (but not reverted),
// every later change was rejected too; `mode foo` was accepted silently.
TEST(CameraNodeReconfigure, RejectedChangesAreRevertedAndLaterOnesWork) {
  using hdr_stereo::CameraConfig;
  dynamic_reconfigure::Client<CameraConfig> client("/faults/camera");
  CameraConfig config;
  ASSERT_TRUE(client.getCurrentConfiguration(config, ros::Duration(30.0)));
  const double good_threshold = config.threshold_fraction;
  ASSERT_EQ(config.mode, "bracket");

  config.threshold_fraction = std::nan("");
  client.setConfiguration(config);
  CameraConfig now;
  ASSERT_TRUE(client.getCurrentConfiguration(now, ros::Duration(10.0)));
  EXPECT_DOUBLE_EQ(now.threshold_fraction, good_threshold) << "a rejected value must be reverted";

  std::atomic<bool> fixed_seen{false};
  ros::NodeHandle nh;
  ros::Subscriber exposures = nh.subscribe<hdr_stereo::ExposureInfo>(
      "/faults/exposure_info", 10, [&](const hdr_stereo::ExposureInfoConstPtr& info) {
        if (info->mode == hdr_stereo::ExposureInfo::MODE_FIXED) fixed_seen = true;
      });
  now.mode = "fixed";
  client.setConfiguration(now);
  ASSERT_TRUE(client.getCurrentConfiguration(now, ros::Duration(10.0)));
  EXPECT_EQ(now.mode, "fixed") << "a good change after a rejected one must work";
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (!fixed_seen && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  EXPECT_TRUE(fixed_seen) << "the camera never ran in fixed mode";

  now.mode = "foo";
  client.setConfiguration(now);
  ASSERT_TRUE(client.getCurrentConfiguration(now, ros::Duration(10.0)));
  EXPECT_EQ(now.mode, "fixed") << "an unknown mode must be refused";
  now.pattern = "bar";
  client.setConfiguration(now);
  ASSERT_TRUE(client.getCurrentConfiguration(now, ros::Duration(10.0)));
  EXPECT_EQ(now.pattern, "ramp") << "an unknown pattern must be refused";
}

// stereo_node: a request the matcher refuses (NaN passes dynamic_reconfigure's
// clamp) is reverted, and the next good change is applied.
TEST(StereoNodeReconfigure, RejectedChangesAreReverted) {
  dynamic_reconfigure::Client<hdr_stereo::StereoConfig> client("/faults/stereo");
  hdr_stereo::StereoConfig config;
  ASSERT_TRUE(client.getCurrentConfiguration(config, ros::Duration(30.0)));
  const double good = config.max_clipped_fraction;
  config.max_clipped_fraction = std::nan("");
  client.setConfiguration(config);
  hdr_stereo::StereoConfig now;
  ASSERT_TRUE(client.getCurrentConfiguration(now, ros::Duration(10.0)));
  EXPECT_DOUBLE_EQ(now.max_clipped_fraction, good) << "a rejected value must be reverted";
  now.correlation_window_size = 9;
  client.setConfiguration(now);
  ASSERT_TRUE(client.getCurrentConfiguration(now, ros::Duration(10.0)));
  EXPECT_EQ(now.correlation_window_size, 9) << "a good change after a rejected one must work";
  EXPECT_DOUBLE_EQ(now.max_clipped_fraction, good);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_node_bad_input");
  ros::NodeHandle nh;
  ros::AsyncSpinner spinner(1);
  spinner.start();
  return RUN_ALL_TESTS();
}
