// Cooked files for the runtime tests: the procedural humanoid reference (two
// clips: LINEAR, CUBICSPLINE and STEP tracks) and, when ../shared is there,
// CesiumMan, each written by the importer's Draco GLB writer.
#pragma once

#include <optional>
#include <string>

namespace rigcook::testing {

// Path of the cooked humanoid (built once per test binary); empty and a
// failure recorded when it cannot be made.
const std::string& CookedHumanoid();
// Path of cooked CesiumMan, or nullopt when ../shared is absent.
std::optional<std::string> CookedCesiumMan();
// The procedural humanoid's source (.gltf), and the same two characters written
// with --compression none (plain accessors).
const std::string& HumanoidSource();
const std::string& UncompressedHumanoid();
std::optional<std::string> UncompressedCesiumMan();

}  // namespace rigcook::testing
