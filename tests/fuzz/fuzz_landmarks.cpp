// Landmarks files on arbitrary text; every accepted set has finite positions
// and cut loops that name its landmarks.
#include <cmath>
#include <string>

#include "landmarks.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  rigcook::StatusOr<rigcook::clone::LandmarkSet> set = rigcook::clone::ParseLandmarks(text, "fuzz.landmarks.json");
  if (!set.ok()) return 0;
  for (const auto& landmark : set->landmarks) {
    if (!landmark.position.allFinite()) __builtin_trap();
  }
  for (const auto& loop : set->cuts) {
    for (const std::string& name : loop) {
      if (set->IndexOf(name) < 0) __builtin_trap();
    }
  }
  return 0;
}
