// The procedural humanoid's files for tests (rigcook-make-humanoids' output:
// reference.gltf and reference.landmarks.json, and per variant NAME.obj,
// NAME.landmarks.json, NAME.truth.json).
#pragma once

#include <string>

#include "rigcook/procedural/humanoid.h"

namespace rigcook::testing {

// Writes them with `options` into the scratch folder `scratch_name`, once per
// name in a test binary (later calls return the same folder). Returns the
// folder, or an empty string after recording a test failure when they cannot
// be written.
const std::string& HumanoidFiles(const std::string& scratch_name, const procedural::HumanoidFilesOptions& options);

}  // namespace rigcook::testing
