// rigcook/glb_container.h: the GLB binary container (glTF 2.0, section 4.4):
// a 12-byte header, a JSON chunk and an optional BIN chunk.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "rigcook/status.h"

namespace rigcook {

inline constexpr uint32_t kGlbMagic = 0x46546C67;      // "glTF"
inline constexpr uint32_t kGlbChunkJson = 0x4E4F534A;  // "JSON"
inline constexpr uint32_t kGlbChunkBin = 0x004E4942;   // "BIN\0"

// True when the bytes start with the GLB magic.
bool LooksLikeGlb(const uint8_t* data, size_t size);

// Views into a GLB held elsewhere; valid while those bytes are.
struct GlbChunks {
  const uint8_t* json = nullptr;
  size_t json_size = 0;
  const uint8_t* bin = nullptr;  // nullptr when there is no BIN chunk
  size_t bin_size = 0;
};

// Splits a GLB, checking the version, every declared length against the real
// size, 4-byte chunk alignment and the chunk order. file names the input in
// messages.
StatusOr<GlbChunks> ParseGlb(const uint8_t* data, size_t size, const std::string& file);

// Builds a GLB: the JSON padded with spaces, the BIN chunk (if any) with zeros.
std::vector<uint8_t> AssembleGlb(const std::string& json, const std::vector<uint8_t>& bin);

}  // namespace rigcook
