#include "rigcook/glb_container.h"

#include <cstring>

namespace rigcook {
namespace {

uint32_t ReadU32(const uint8_t* p) {
  return static_cast<uint32_t>(p[0]) | static_cast<uint32_t>(p[1]) << 8 |
         static_cast<uint32_t>(p[2]) << 16 | static_cast<uint32_t>(p[3]) << 24;
}

void AppendU32(std::vector<uint8_t>* out, uint32_t value) {
  for (int shift = 0; shift < 32; shift += 8) out->push_back(static_cast<uint8_t>(value >> shift));
}

size_t Padded4(size_t size) { return (size + 3) & ~size_t{3}; }

}  // namespace

bool LooksLikeGlb(const uint8_t* data, size_t size) {
  return size >= 4 && ReadU32(data) == kGlbMagic;
}

StatusOr<GlbChunks> ParseGlb(const uint8_t* data, size_t size, const std::string& file) {
  if (size < 20) {
    return InvalidInput(file, "GLB header", "file is " + std::to_string(size) +
                                                " bytes, too short for a GLB header and JSON chunk");
  }
  if (ReadU32(data) != kGlbMagic) return InvalidInput(file, "GLB header", "bad magic");
  const uint32_t version = ReadU32(data + 4);
  if (version != 2) {
    return Unsupported(file, "GLB header", "container version " + std::to_string(version) +
                                               " (only 2 is supported)");
  }
  const uint32_t declared = ReadU32(data + 8);
  if (declared > size) {
    return InvalidInput(file, "GLB header", "declares " + std::to_string(declared) +
                                                " bytes but the file has " + std::to_string(size) +
                                                " (truncated?)");
  }
  if (declared < 20) return InvalidInput(file, "GLB header", "declared length is too small");

  GlbChunks chunks;
  size_t offset = 12;
  int chunk_index = 0;
  while (offset < declared) {
    if (declared - offset < 8) {
      return InvalidInput(file, "GLB chunk " + std::to_string(chunk_index), "truncated chunk header");
    }
    const uint32_t length = ReadU32(data + offset);
    const uint32_t type = ReadU32(data + offset + 4);
    offset += 8;
    if (length > declared - offset) {
      return InvalidInput(file, "GLB chunk " + std::to_string(chunk_index),
                          "declares " + std::to_string(length) + " bytes but only " +
                              std::to_string(declared - offset) + " remain (truncated?)");
    }
    if (chunk_index == 0) {
      if (type != kGlbChunkJson) return InvalidInput(file, "GLB chunk 0", "is not the JSON chunk");
      chunks.json = data + offset;
      chunks.json_size = length;
    } else if (chunk_index == 1 && type == kGlbChunkBin) {
      chunks.bin = data + offset;
      chunks.bin_size = length;
    } else if (type == kGlbChunkJson || type == kGlbChunkBin) {
      return InvalidInput(file, "GLB chunk " + std::to_string(chunk_index),
                          "a JSON or BIN chunk out of order");
    }
    // Other chunk types are skipped, as the specification asks.
    offset += length;
    const size_t aligned = Padded4(offset);
    if (aligned > declared && offset != declared) {
      return InvalidInput(file, "GLB chunk " + std::to_string(chunk_index), "is not 4-byte aligned");
    }
    offset = aligned;
    ++chunk_index;
  }
  if (chunks.json == nullptr || chunks.json_size == 0) {
    return InvalidInput(file, "GLB", "has no JSON chunk");
  }
  return chunks;
}

std::vector<uint8_t> AssembleGlb(const std::string& json, const std::vector<uint8_t>& bin) {
  const size_t json_padded = Padded4(json.size());
  const size_t bin_padded = Padded4(bin.size());
  const size_t total = 12 + 8 + json_padded + (bin.empty() ? 0 : 8 + bin_padded);
  std::vector<uint8_t> out;
  out.reserve(total);
  AppendU32(&out, kGlbMagic);
  AppendU32(&out, 2);
  AppendU32(&out, static_cast<uint32_t>(total));
  AppendU32(&out, static_cast<uint32_t>(json_padded));
  AppendU32(&out, kGlbChunkJson);
  out.insert(out.end(), json.begin(), json.end());
  out.resize(out.size() + (json_padded - json.size()), ' ');
  if (!bin.empty()) {
    AppendU32(&out, static_cast<uint32_t>(bin_padded));
    AppendU32(&out, kGlbChunkBin);
    out.insert(out.end(), bin.begin(), bin.end());
    out.resize(out.size() + (bin_padded - bin.size()), 0);
  }
  return out;
}

}  // namespace rigcook
