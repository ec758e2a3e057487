// libFuzzer target: map files (mapping::parseMap, what loadMap reads). The first
// byte picks the format (.bt or .ot), the rest is the file. Any input must
// load or be refused with a MapFileError.
#include <cstddef>
#include <cstdint>
#include <string>

#include "hdr_stereo/mapping/map_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  using hdr_stereo::mapping::MapFormat;
  const MapFormat format = data[0] & 1 ? MapFormat::kFull : MapFormat::kBinary;
  const std::string bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    const auto tree = hdr_stereo::mapping::parseMap(bytes, format, "fuzz");
    // What the mapper does with a loaded map: count and iterate it.
    std::size_t leaves = 0;
    for (auto it = tree->begin_leafs(), end = tree->end_leafs(); it != end; ++it) ++leaves;
    if (leaves > tree->size()) __builtin_trap();
  } catch (const hdr_stereo::mapping::MapFileError&) {
  }
  return 0;
}
