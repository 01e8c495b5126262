// The skinning loops behind SkinningJob, one per instruction set. Each skins
// vertices [0, count) of `in` into `out` with `palette`; inputs are trusted
// (SkinningJob::Validate ran).
#pragma once

#include <cstddef>

#include "rigcook/runtime/character.h"
#include "rigcook/runtime/math.h"

namespace rigcook::runtime::detail {

void SkinScalar(const Float4x4* palette, const SkinVertex* in, SkinnedVertex* out, size_t count);
void SkinSse2(const Float4x4* palette, const SkinVertex* in, SkinnedVertex* out, size_t count);
void SkinAvx2(const Float4x4* palette, const SkinVertex* in, SkinnedVertex* out, size_t count);

}  // namespace rigcook::runtime::detail
