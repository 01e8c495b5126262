// Gathers every byte a glTF document refers to (data URIs, external files,
// the GLB BIN chunk) into one binary chunk, and rewrites the document to use
// it: one buffer, bufferViews moved to their new offsets, and images that had a
// URI turned into bufferView images.
//
// The reader then hands tinygltf a self-contained GLB: tinygltf never touches
// the file system, every external file is opened here under the URI policy,
// and base64 is decoded once, here, with a table lookup per character.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "rigcook/glb_container.h"
#include "rigcook/status.h"

namespace rigcook::gltf {

// json: the document, rewritten in place. glb: the container's chunks when the
// file is a GLB, else nullptr. folder: where relative URIs start. Every piece is
// bounded by max_bytes.
StatusOr<std::vector<uint8_t>> BundleResources(nlohmann::json* json, const GlbChunks* glb,
                                               const std::string& folder, const std::string& file,
                                               uint64_t max_bytes);

// Decodes standard base64 (padding optional, no whitespace inside).
StatusOr<std::vector<uint8_t>> DecodeBase64(const char* text, size_t size);

}  // namespace rigcook::gltf
