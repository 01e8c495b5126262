// Which URIs a glTF file may name. Untrusted assets must not read outside their
// own folder: absolute paths, "..", schemes other than data:, and percent-encoded
// tricks ("%2e%2e/") are refused.
#pragma once

#include <string>

#include "rigcook/file_io.h"  // IsInsideFolder
#include "rigcook/status.h"

namespace rigcook::gltf {

bool IsDataUri(const std::string& uri);

// Decodes %XX escapes; fails on a malformed escape or an escaped NUL.
StatusOr<std::string> PercentDecode(const std::string& uri);

// Checks an external (non-data) URI and returns the file path it names,
// inside asset_folder. object names the referrer ("buffer 0") in messages.
StatusOr<std::string> ResolveExternalUri(const std::string& uri, const std::string& asset_folder,
                                         const std::string& file, const std::string& object);

}  // namespace rigcook::gltf
