#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <dirent.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "hdr_stereo/common/atomic_file.h"
#include "hdr_stereo/mapping/map_file.h"
#include "hdr_stereo/mapping/map_statistics.h"
#include "hdr_stereo/mapping/occupancy_map.h"
#include "hdr_stereo/mapping/occupied_voxels.h"
#include "hdr_stereo/mapping/projected_map.h"
#include "mapping_test_util.h"
#include "middlebury_cloud.h"

namespace hdr_stereo::mapping {
namespace {

std::string tempPath(const std::string& extension) {
  return "/tmp/hdr_stereo_test_map_" + std::to_string(::getpid()) + extension;
}

std::unique_ptr<OccupancyMap> mappedScene(const char* scene = "Art") {
  auto map = std::make_unique<OccupancyMap>(OccupancyParams(), IntegrationParams());
  const auto pose = test::worldFromCamera();
  map->integrate(transformCloud(test::middleburyCloud(HDR_STEREO_DATA_DIR, scene), pose),
                 pose.translation().cast<float>());
  return map;
}

TEST(MapFile, OtReloadsIdentically) {
  const auto map = mappedScene();
  const std::string path = tempPath(".ot");
  map->save(path);
  const auto loaded = loadMap(path);
  std::remove(path.c_str());
  ASSERT_GT(map->tree().size(), 1000u);
  EXPECT_EQ(loaded->getResolution(), map->tree().getResolution());
  EXPECT_EQ(test::allNodes(*loaded), test::allNodes(map->tree()));
}

// .bt keeps occupancy only: every voxel reloads with the same occupied/free state.
TEST(MapFile, BtReloadsOccupancyIdentically) {
  const auto map = mappedScene();
  const std::string path = tempPath(".bt");
  const auto before = test::allNodes(map->tree());
  map->save(path);
  EXPECT_EQ(test::allNodes(map->tree()), before) << "saving must not change the live map";
  const auto loaded = loadMap(path);
  std::remove(path.c_str());
  const auto ours = test::voxelLogOdds(map->tree());
  const auto theirs = test::voxelLogOdds(*loaded);
  ASSERT_EQ(ours.size(), theirs.size());
  EXPECT_EQ(test::voxelsWhere(ours, map->tree(), true), test::voxelsWhere(theirs, *loaded, true));
  EXPECT_EQ(test::voxelsWhere(ours, map->tree(), false), test::voxelsWhere(theirs, *loaded, false));
}

// .bt is what OctoMap's own writeBinary (max likelihood, pruned) writes, byte
// for byte, as octomap_server saves it; fewer nodes than the live tree.
TEST(MapFile, BtIsPrunedAsOctoMapsWriteBinaryWritesIt) {
  // Two clouds, so that voxels hold different log-odds (one cloud's tree is
  // already as pruned as it gets).
  const auto map = mappedScene();
  Eigen::Isometry3d pose = test::worldFromCamera();
  pose.translation() += Eigen::Vector3d(0.3, 0.2, 0.0);
  map->integrate(transformCloud(test::middleburyCloud(HDR_STEREO_DATA_DIR, "Books"), pose),
                 pose.translation().cast<float>());
  const std::string path = tempPath(".bt");
  map->save(path);
  std::ifstream file(path, std::ios::binary);
  const std::string ours((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  const auto loaded = loadMap(path);
  std::remove(path.c_str());
  octomap::OcTree copy(map->tree());
  std::ostringstream theirs(std::ios::out | std::ios::binary);
  ASSERT_TRUE(copy.writeBinary(theirs));  // non-const: collapses and prunes the copy
  EXPECT_EQ(ours, theirs.str());
  EXPECT_EQ(loaded->calcNumNodes(), copy.calcNumNodes());
  EXPECT_LT(loaded->calcNumNodes(), map->tree().calcNumNodes());
  // Pruned: no inner node with eight leaf children of one state is left.
  std::size_t prunable = 0;
  for (auto it = loaded->begin_tree(), end = loaded->end_tree(); it != end; ++it) {
    if (it.isLeaf() || !loaded->isNodeCollapsible(&*it)) continue;
    ++prunable;
  }
  EXPECT_EQ(prunable, 0u);
}

TEST(MapFile, RejectsOtherExtensionsAndMissingFiles) {
  octomap::OcTree tree(0.25);
  EXPECT_THROW(saveMap(tree, tempPath(".pcd")), MapFileError);
  EXPECT_THROW(loadMap("/nonexistent/map.bt"), MapFileError);
  EXPECT_THROW(saveMap(tree, "/nonexistent/dir/map.bt"), MapFileError);
}

std::string readFile(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << file.rdbuf();
  return bytes.str();
}

void writeFile(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

// A truncated .ot once loaded as a valid, nearly empty map. Every
// truncation of a real map, in either format, must be refused, naming the file.
TEST(MapFile, RefusesEveryTruncation) {
  const auto map = mappedScene();
  for (const std::string extension : {".ot", ".bt"}) {
    const std::string path = tempPath(extension);
    map->save(path);
    const std::string whole = readFile(path);
    ASSERT_GT(whole.size(), 2000u);
    // Cuts in the header, at the start of the data and all through it.
    std::vector<std::size_t> cuts = {0, 10, 40, whole.find("data\n") + 5, whole.size() - 1};
    for (std::size_t cut = 100; cut < whole.size(); cut += whole.size() / 37) cuts.push_back(cut);
    for (const std::size_t cut : cuts) {
      writeFile(path, whole.substr(0, cut));
      try {
        loadMap(path);
        ADD_FAILURE() << extension << " cut at " << cut << " of " << whole.size() << " loaded";
      } catch (const MapFileError& error) {
        EXPECT_NE(std::string(error.what()).find(path), std::string::npos) << error.what();
      }
    }
    writeFile(path, whole);
    EXPECT_NO_THROW(loadMap(path));
    std::remove(path.c_str());
  }
}

// Garbage after a valid header (random bytes, all-ones child bits that would
// recurse past the tree depth, NaN log-odds, bytes after the last node).
TEST(MapFile, RefusesGarbageData) {
  const std::string ot_header = "# Octomap OcTree file\nid OcTree\nsize 3\nres 0.25\ndata\n";
  const std::string bt_header = "# Octomap OcTree binary file\nid OcTree\nsize 3\nres 0.25\ndata\n";
  std::mt19937 random(14);
  std::string noise(5000, '\0');
  for (char& c : noise) c = static_cast<char>(random());
  const std::string deep_ot = [] {
    std::string s;
    for (int i = 0; i < 100; ++i) s += std::string("\0\0\0\0\x01", 5);
    return s;
  }();
  const float nan = std::nanf("");
  std::string nan_node(reinterpret_cast<const char*>(&nan), 4);
  nan_node += '\0';
  const std::vector<std::pair<std::string, std::string>> cases = {
      {".ot", ot_header + noise},
      {".bt", bt_header + noise},
      {".ot", ot_header + deep_ot},
      {".bt", bt_header + std::string(200, '\xff')},
      {".ot", "# Octomap OcTree file\nid OcTree\nsize 1\nres 0.25\ndata\n" + nan_node},
      {".ot",
       "# Octomap OcTree file\nid OcTree\nsize 1\nres 0.25\ndata\n" + std::string(5, '\0') + "x"},
      {".ot", "# Octomap OcTree file\nid ColorOcTree\nsize 0\nres 0.25\ndata\n"},
      {".bt", "# Octomap OcTree binary file\nid OcTree\nsize 0\nres abc\ndata\n"},
      {".bt", "# Octomap OcTree binary file\nid OcTree\nsize 0\nres -1\ndata\n"},
      {".bt", "PK\x03\x04 not a map at all"},
  };
  for (const auto& [extension, bytes] : cases) {
    const std::string path = tempPath(extension);
    writeFile(path, bytes);
    EXPECT_THROW(loadMap(path), MapFileError) << bytes.substr(0, 80);
    std::remove(path.c_str());
  }
}

// A save to a full disk once answered success. /dev/full is refused
// (rename would replace the device); a write that fails (here: beyond the
// file size limit, EFBIG, as ENOSPC would) is an error and leaves the old file.
TEST(MapFile, FailedWritesAreErrorsAndKeepTheOldFile) {
  const auto map = mappedScene();
  octomap::OcTree small(0.25);
  small.updateNode(octomap::point3d(1, 2, 3), true);
  const std::string path = tempPath(".bt");
  saveMap(small, path);
  const std::string old_bytes = readFile(path);

  const std::string link = tempPath("_full.bt");
  std::remove(link.c_str());
  ASSERT_EQ(::symlink("/dev/full", link.c_str()), 0);
  EXPECT_THROW(saveMap(small, link), MapFileError);
  std::remove(link.c_str());

  struct rlimit old_limit;
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old_limit), 0);
  struct rlimit limit = old_limit;
  limit.rlim_cur = old_bytes.size() + 100;  // the big map does not fit
  auto* old_handler = std::signal(SIGXFSZ, SIG_IGN);
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &limit), 0);
  try {
    map->save(path);
    ADD_FAILURE() << "a write beyond RLIMIT_FSIZE reported success";
  } catch (const MapFileError& error) {
    EXPECT_NE(std::string(error.what()).find("write"), std::string::npos) << error.what();
  }
  ::setrlimit(RLIMIT_FSIZE, &old_limit);
  std::signal(SIGXFSZ, old_handler);
  EXPECT_EQ(readFile(path), old_bytes);
  // No temporary file is left behind.
  const std::string prefix = hdr_stereo::atomicTemporaryPrefix(path);
  DIR* folder = ::opendir("/tmp");
  ASSERT_NE(folder, nullptr);
  while (const dirent* entry = ::readdir(folder)) {
    EXPECT_NE(std::string(entry->d_name).rfind(prefix, 0), 0u) << entry->d_name;
  }
  ::closedir(folder);
  std::remove(path.c_str());
}

// A symlink to a map is followed: the file it points to is replaced, the link stays.
TEST(MapFile, SaveThroughASymlinkReplacesItsTarget) {
  octomap::OcTree tree(0.25);
  tree.updateNode(octomap::point3d(1, 2, 3), true);
  const std::string target = tempPath("_target.ot");
  const std::string link = tempPath("_link.ot");
  std::remove(link.c_str());
  saveMap(octomap::OcTree(0.5), target);  // an older map
  ASSERT_EQ(::symlink(target.c_str(), link.c_str()), 0);
  saveMap(tree, link);
  struct stat info;
  ASSERT_EQ(::lstat(link.c_str(), &info), 0);
  EXPECT_TRUE(S_ISLNK(info.st_mode));
  EXPECT_EQ(loadMap(target)->size(), tree.size());
  std::remove(link.c_str());
  std::remove(target.c_str());
}

// A save through a link replaced whatever it pointed to (the extension check
// looked at the link's name only) and created a dangling link's target; an
// existing file that is not a map was overwritten. Each is refused now, and
// the file is left byte for byte.
TEST(MapFile, ASaveNeverReplacesAFileThatIsNotAMap) {
  octomap::OcTree tree(0.25);
  tree.updateNode(octomap::point3d(1, 2, 3), true);
  const std::string precious_txt = tempPath("_precious.txt");
  const std::string precious_bt = tempPath("_precious.bt");
  writeFile(precious_txt, "not a map\n");
  writeFile(precious_bt, "not a map either\n");
  const std::string link = tempPath("_link.bt");
  const auto refusal = [&](const std::string& path) {
    try {
      saveMap(tree, path);
    } catch (const MapFileError& error) {
      return std::string(error.what());
    }
    return std::string();
  };
  std::remove(link.c_str());
  ASSERT_EQ(::symlink(precious_txt.c_str(), link.c_str()), 0);
  std::string error = refusal(link);
  EXPECT_NE(error.find("is a symbolic link to '" + precious_txt + "', not a .bt file"),
            std::string::npos)
      << error;
  std::remove(link.c_str());
  ASSERT_EQ(::symlink(precious_bt.c_str(), link.c_str()), 0);
  error = refusal(link);
  EXPECT_NE(error.find("'" + precious_bt + "' (where it links) exists and is not an OctoMap file"),
            std::string::npos)
      << error;
  error = refusal(precious_bt);
  EXPECT_NE(error.find("it exists and is not an OctoMap file; a save replaces only a map"),
            std::string::npos)
      << error;
  std::remove(link.c_str());
  const std::string never = tempPath("_never.bt");
  std::remove(never.c_str());
  ASSERT_EQ(::symlink(never.c_str(), link.c_str()), 0);
  error = refusal(link);
  EXPECT_NE(error.find("a link's target is never created"), std::string::npos) << error;
  struct stat info;
  EXPECT_NE(::stat(never.c_str(), &info), 0) << never << " was created";
  EXPECT_EQ(readFile(precious_txt), "not a map\n");
  EXPECT_EQ(readFile(precious_bt), "not a map either\n");
  for (const std::string& path : {link, precious_txt, precious_bt}) std::remove(path.c_str());
}

// A map file that is a FIFO hung mapper_node in open(); a link to a device
// was read for gigabytes; a folder gave a misleading message.
TEST(MapFile, FifosDevicesAndFoldersAreRefusedByNameAtOnce) {
  const std::string fifo = tempPath("_fifo.bt");
  std::remove(fifo.c_str());
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string device = tempPath("_zero.ot");
  std::remove(device.c_str());
  ASSERT_EQ(::symlink("/dev/zero", device.c_str()), 0);
  const std::string folder = tempPath("_folder.bt");
  ::rmdir(folder.c_str());
  ASSERT_EQ(::mkdir(folder.c_str(), 0700), 0);
  for (const auto& [path, kind] : {std::pair<std::string, std::string>{fifo, "a FIFO"},
                                   {device, "a character device"},
                                   {folder, "a folder"}}) {
    const auto start = std::chrono::steady_clock::now();
    try {
      loadMap(path);
      ADD_FAILURE() << path << " loaded";
    } catch (const MapFileError& error) {
      EXPECT_EQ(std::string(error.what()),
                "map file '" + path + "': it is " + kind + ", not a regular file");
    }
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5)) << path;
  }
  std::remove(fifo.c_str());
  std::remove(device.c_str());
  ::rmdir(folder.c_str());
}

// A header resolution that parses but lies outside the range a map may have
// (1e-5 m, 1e300 m) was loaded, and clouds were then integrated into nothing.
TEST(MapFile, AResolutionOutsideItsRangeIsRefused) {
  octomap::OcTree tree(0.25);
  tree.updateNode(octomap::point3d(1, 2, 3), true);
  for (const char* extension : {".bt", ".ot"}) {
    const std::string path = tempPath(extension);
    saveMap(tree, path);
    const std::string bytes = readFile(path);
    const std::size_t res = bytes.find("\nres ");
    ASSERT_NE(res, std::string::npos);
    const std::size_t end = bytes.find('\n', res + 1);
    for (const char* value : {"1e-05", "1e+300", "0.0001", "1000"}) {
      const std::string bad = bytes.substr(0, res) + "\nres " + value + bytes.substr(end);
      try {
        parseMap(bad, mapFormatOf(path), path);
        ADD_FAILURE() << "res " << value << " loaded";
      } catch (const MapFileError& error) {
        EXPECT_NE(std::string(error.what()).find(path), std::string::npos) << error.what();
        EXPECT_NE(std::string(error.what()).find("resolution = "), std::string::npos)
            << error.what();
        EXPECT_NE(std::string(error.what()).find("is outside ["), std::string::npos)
            << error.what();
      }
    }
    std::remove(path.c_str());
  }
}

// Two voxels at opposite corners of the key space (a small crafted file)
// made projectMap allocate 65536 x 65536 cells: std::bad_alloc aborted the
// mapper. The grid is refused before allocating, naming its size.
TEST(ProjectedMap, AGridBeyondItsBoundIsRefusedBeforeAllocating) {
  octomap::OcTree tree(0.25);
  const double corner = 0.25 * 32768 - 0.125;
  tree.updateNode(octomap::point3d(-corner, -corner, 0.1f), true);
  tree.updateNode(octomap::point3d(corner, corner, 0.1f), true);
  try {
    projectMap(tree, -1.0, 1.0);
    FAIL() << "a 65536 x 65536 grid was made";
  } catch (const ProjectedMapTooLarge& error) {
    EXPECT_NE(std::string(error.what()).find("65536 x 65536 cells"), std::string::npos)
        << error.what();
  }
}

// projectMap against the obvious oracle: every voxel of the key box looked up
// with search(), the cell occupied if an occupied voxel in the band lies above
// it, else free if a free one does, else unknown. On a real (pruned) map and
// on a band that cuts through it.
TEST(ProjectedMap, IsTheVoxelwiseProjectionOfTheBand) {
  const auto map = mappedScene();
  octomap::OcTree tree(map->tree());
  tree.toMaxLikelihood();
  tree.prune();  // big leaves too
  double x0, y0, z0, x1, y1, z1;
  tree.getMetricMin(x0, y0, z0);
  tree.getMetricMax(x1, y1, z1);
  const double res = tree.getResolution();
  for (const auto& band : {std::pair<double, double>(-1e9, 1e9),
                           std::pair<double, double>(z0 + 0.4 * (z1 - z0), z0 + 0.6 * (z1 - z0))}) {
    const ProjectedMap grid = projectMap(tree, band.first, band.second);
    const octomap::OcTreeKey min = tree.coordToKey(x0 + res / 2, y0 + res / 2, z0 + res / 2);
    const octomap::OcTreeKey max = tree.coordToKey(x1 - res / 2, y1 - res / 2, z1 - res / 2);
    ASSERT_EQ(grid.width, max[0] - min[0] + 1);
    ASSERT_EQ(grid.height, max[1] - min[1] + 1);
    EXPECT_NEAR(grid.origin_x, x0, 1e-9);
    EXPECT_NEAR(grid.origin_y, y0, 1e-9);
    EXPECT_EQ(grid.resolution, res);
    std::size_t occupied = 0, free = 0, mismatches = 0;
    for (int gy = 0; gy < grid.height; ++gy) {
      for (int gx = 0; gx < grid.width; ++gx) {
        std::int8_t expected = ProjectedMap::kUnknown;
        for (unsigned kz = min[2]; kz <= max[2]; ++kz) {
          const double z = tree.keyToCoord(static_cast<octomap::key_type>(kz));
          if (!(z > band.first && z < band.second)) continue;
          const octomap::OcTreeNode* node = tree.search(octomap::OcTreeKey(
              static_cast<octomap::key_type>(min[0] + gx),
              static_cast<octomap::key_type>(min[1] + gy), static_cast<octomap::key_type>(kz)));
          if (!node) continue;
          if (tree.isNodeOccupied(node)) {
            expected = ProjectedMap::kOccupied;
            break;
          }
          expected = ProjectedMap::kFree;
        }
        mismatches += grid.at(gx, gy) != expected;
        occupied += expected == ProjectedMap::kOccupied;
        free += expected == ProjectedMap::kFree;
      }
    }
    EXPECT_EQ(mismatches, 0u);
    EXPECT_GT(occupied, 50u);
    EXPECT_GT(free, 50u);
  }
  EXPECT_EQ(projectMap(octomap::OcTree(0.25), -1.0, 1.0).cells.size(), 0u);
}

TEST(OccupancyMap, LoadReplacesTheMapAndResetEmptiesIt) {
  auto map = mappedScene();
  const std::string path = tempPath(".ot");
  map->save(path);
  OccupancyMap other{OccupancyParams(), IntegrationParams()};
  other.load(path);
  std::remove(path.c_str());
  EXPECT_EQ(test::allNodes(other.tree()), test::allNodes(map->tree()));
  EXPECT_EQ(other.statistics().occupied_voxels, map->statistics().occupied_voxels);
  map->reset();
  const MapStatistics stats = map->statistics();
  EXPECT_EQ(stats.occupied_voxels + stats.free_voxels, 0u);
  EXPECT_EQ(stats.clouds_integrated, 0u);
}

// octomap_server's clear_bbx: the leaves in the box are free at the clamping
// minimum, those clear of it keep their log-odds, and the tree's inner nodes
// follow (a search in the box finds no occupied node).
TEST(OccupancyMap, ClearBoxFreesTheBoxAndKeepsTheRest) {
  auto map = mappedScene();
  const auto before = test::voxelLogOdds(map->tree());
  const auto& tree = map->tree();
  // The lower half (in x) of the occupied voxels' extent, and all of y and z.
  double lo = 1e9, hi = -1e9;
  for (const auto& key : occupiedVoxelKeys(tree)) {
    const double x = tree.keyToCoord(unpackKey(key)).x();
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  }
  ASSERT_LT(lo, hi);
  const Eigen::Vector3d min(lo - 1.0, -100.0, -100.0), max(0.5 * (lo + hi), 100.0, 100.0);
  double largest_leaf = 0.0;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    largest_leaf = std::max(largest_leaf, it.getSize());
  }
  const std::size_t cleared = map->clearBox(min, max);
  EXPECT_GT(cleared, 0u);
  const float free_log_odds = octomap::logodds(OccupancyParams().clamp_min);
  std::size_t inside = 0, outside = 0;
  for (const auto& [packed, log_odds] : before) {
    const octomap::point3d c = tree.keyToCoord(unpackKey(packed));
    const bool in = c.x() >= min.x() && c.x() <= max.x();
    const bool clear_of_it = c.x() > max.x() + largest_leaf;
    octomap::OcTreeNode* node = tree.search(c);
    ASSERT_NE(node, nullptr);
    if (in) {
      ++inside;
      EXPECT_FLOAT_EQ(node->getLogOdds(), free_log_odds) << c;
      EXPECT_FALSE(tree.isNodeOccupied(node));
    } else if (clear_of_it) {
      ++outside;
      EXPECT_FLOAT_EQ(node->getLogOdds(), log_odds) << c;
    }
  }
  EXPECT_GT(inside, 0u);
  EXPECT_GT(outside, 0u);
  // Inner nodes: the maximum of their children, as updateInnerOccupancy leaves them.
  for (auto it = tree.begin_tree(), end = tree.end_tree(); it != end; ++it) {
    if (!tree.nodeHasChildren(&*it)) continue;
    float max_child = -1e9f;
    for (unsigned i = 0; i < 8; ++i) {
      if (tree.nodeChildExists(&*it, i)) {
        max_child = std::max(max_child, tree.getNodeChild(&*it, i)->getLogOdds());
      }
    }
    EXPECT_FLOAT_EQ(it->getLogOdds(), max_child);
  }
}

TEST(MapStatistics, CountsVoxelsAtMapResolutionAndTheIntegratedClouds) {
  const auto map = mappedScene();
  const MapStatistics stats = map->statistics();
  EXPECT_EQ(stats.resolution_m, 0.25);
  EXPECT_EQ(stats.clouds_integrated, 1u);
  EXPECT_GT(stats.points_integrated, 100000u);
  EXPECT_EQ(stats.occupied_voxels, occupiedVoxelKeys(map->tree()).size());
  EXPECT_EQ(stats.occupied_voxels + stats.free_voxels, test::voxelLogOdds(map->tree()).size());
  EXPECT_GT(stats.hit_voxels_last_cloud, 0u);
  EXPECT_GT(stats.memory_bytes, 0u);
  EXPECT_GT(stats.insertion_time_s, 0.0);
}

TEST(MapStatistics, PrunedLeavesCountAsTheVoxelsTheyCover) {
  octomap::OcTree tree(0.5);
  for (int x = 0; x < 2; ++x)
    for (int y = 0; y < 2; ++y)
      for (int z = 0; z < 2; ++z)
        tree.updateNode(0.25 + 0.5 * x, 0.25 + 0.5 * y, 0.25 + 0.5 * z, true);
  ASSERT_EQ(tree.getNumLeafNodes(), 1u);  // pruned into one 1 m leaf
  EXPECT_EQ(treeStatistics(tree).occupied_voxels, 8u);
  EXPECT_EQ(occupiedVoxelKeys(tree).size(), 8u);
}

TEST(HeightColour, RunsFromRedThroughTheHueWheel) {
  const Eigen::Vector3f low = heightColour(0.0, 0.0, 10.0);
  const Eigen::Vector3f high = heightColour(10.0, 0.0, 10.0);
  EXPECT_NE(low, high);
  EXPECT_EQ(high, Eigen::Vector3f(1.0f, 0.0f, 0.0f));  // h = 0: red, as octomap_server
  EXPECT_EQ(heightColour(-5.0, 0.0, 10.0), low);       // clamped below
}

}  // namespace
}  // namespace hdr_stereo::mapping
