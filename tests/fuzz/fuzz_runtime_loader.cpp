// The runtime's cooked-file loader on arbitrary bytes; an accepted character
// is consistent enough to skin: indices, joints and weights in range.
#include <cstdint>

#include "rigcook/runtime/character.h"
#include "rigcook/runtime/skinning_job.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  rigcook::runtime::Character character;
  const rigcook::runtime::LoadResult result =
      rigcook::runtime::LoadCharacter(rigcook::runtime::Span<const uint8_t>(data, size), &character);
  if (!result.ok()) return 0;
  const auto& mesh = character.mesh;
  for (uint32_t index : mesh.indices()) {
    if (index >= mesh.vertices().size()) __builtin_trap();
  }
  if (!rigcook::runtime::ValidateJointIndices(mesh.vertices(), static_cast<size_t>(character.skeleton.joint_count()))) {
    __builtin_trap();
  }
  for (const auto& parent : character.skeleton.parents()) {
    if (parent >= character.skeleton.joint_count()) __builtin_trap();
  }
  return 0;
}
