// libFuzzer target: the text header of a map file (mapping::parseMap's
// header, what a hostile ~map_file controls most cheaply). The input is the
// header up to (not including) its "data" line; a fixed body follows: one .ot
// root leaf (log-odds 0, no children). Whatever loads must have a resolution
// within OccupancyParams' range, and the map derived from it for the mapper's
// projected_map must be bounded (ProjectedMapTooLarge) or consistent.
#include <cstddef>
#include <cstdint>
#include <string>

#include "hdr_stereo/mapping/map_file.h"
#include "hdr_stereo/mapping/mapper_params.h"
#include "hdr_stereo/mapping/projected_map.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string bytes(reinterpret_cast<const char*>(data), size);
  bytes += "data\n";
  bytes.append(5, '\0');  // float 0.0f, then a child byte of 0
  try {
    const auto tree =
        hdr_stereo::mapping::parseMap(bytes, hdr_stereo::mapping::MapFormat::kFull, "fuzz.ot");
    hdr_stereo::mapping::OccupancyParams params;
    params.resolution = tree->getResolution();
    if (!params.validate().empty()) __builtin_trap();  // an out-of-range resolution loaded
    try {
      const auto grid = hdr_stereo::mapping::projectMap(*tree, -1e9, 1e9);
      if (grid.cells.size() != static_cast<std::size_t>(grid.width) * grid.height) {
        __builtin_trap();
      }
    } catch (const hdr_stereo::mapping::ProjectedMapTooLarge&) {
    }
  } catch (const hdr_stereo::mapping::MapFileError&) {
  }
  return 0;
}
