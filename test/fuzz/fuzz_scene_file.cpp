// libFuzzer target: scene files (sim::parseScene). Any input must either parse
// (within the memory budget) or be refused with a SceneError; anything else,
// a crash or a sanitizer report, is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "hdr_stereo/sim/scene_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    // No base folder: relative texture images are not found (refused).
    hdr_stereo::sim::parseScene(text, "fuzz.yaml", "/nonexistent");
  } catch (const hdr_stereo::sim::SceneError&) {
  }
  return 0;
}
