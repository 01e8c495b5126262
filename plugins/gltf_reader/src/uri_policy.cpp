#include "uri_policy.h"

#include <filesystem>

namespace rigcook::gltf {
namespace {

int HexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

}  // namespace

bool IsDataUri(const std::string& uri) { return uri.rfind("data:", 0) == 0; }

StatusOr<std::string> PercentDecode(const std::string& uri) {
  std::string decoded;
  decoded.reserve(uri.size());
  for (size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] != '%') {
      decoded += uri[i];
      continue;
    }
    if (i + 2 >= uri.size() || HexValue(uri[i + 1]) < 0 || HexValue(uri[i + 2]) < 0) {
      return InvalidArgument("malformed percent escape");
    }
    const char c = static_cast<char>(HexValue(uri[i + 1]) * 16 + HexValue(uri[i + 2]));
    if (c == '\0') return InvalidArgument("escaped NUL character");
    decoded += c;
    i += 2;
  }
  return decoded;
}

StatusOr<std::string> ResolveExternalUri(const std::string& uri, const std::string& asset_folder,
                                         const std::string& file, const std::string& object) {
  auto refuse = [&](const std::string& why) {
    return InvalidInput(file, object, "uri '" + uri + "' " + why);
  };
  if (uri.empty()) return refuse("is empty");
  StatusOr<std::string> decoded = PercentDecode(uri);
  if (!decoded.ok()) return refuse("has a " + decoded.status().message());
  const std::string& path = *decoded;
  if (path.find('\0') != std::string::npos) return refuse("contains a NUL character");
  if (path.front() == '/' || path.front() == '\\') return refuse("is an absolute path");
  if (path.find('\\') != std::string::npos) return refuse("contains a backslash");
  const size_t colon = path.find(':');
  if (colon != std::string::npos && path.find('/') > colon) {
    return refuse("has a scheme other than data: (only relative file paths are allowed)");
  }
  for (const auto& part : std::filesystem::path(path)) {
    if (part == "..") return refuse("escapes the asset's folder ('..')");
  }
  const std::string resolved = (std::filesystem::path(asset_folder) / path).string();
  if (!IsInsideFolder(resolved, asset_folder)) {
    return refuse("resolves outside the asset's folder (through a symbolic link?)");
  }
  return resolved;
}

}  // namespace rigcook::gltf
