#include "bundle_resources.h"

#include <array>

#include "rigcook/file_io.h"
#include "uri_policy.h"

namespace rigcook::gltf {
namespace {

using Json = nlohmann::json;

const std::array<int8_t, 256>& Base64Table() {
  static const std::array<int8_t, 256> table = [] {
    std::array<int8_t, 256> t{};
    t.fill(-1);
    const char* alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    for (int i = 0; i < 64; ++i) t[static_cast<unsigned char>(alphabet[i])] = static_cast<int8_t>(i);
    return t;
  }();
  return table;
}

// The payload of a data URI ("data:<type>;base64,<payload>"), and its media type.
StatusOr<std::vector<uint8_t>> DecodeDataUri(const std::string& uri, std::string* media_type) {
  const size_t comma = uri.find(',');
  if (comma == std::string::npos) return InvalidArgument("data URI without ','");
  const std::string header = uri.substr(5, comma - 5);
  const size_t base64 = header.rfind(";base64");
  if (base64 == std::string::npos || base64 + 7 != header.size()) {
    return InvalidArgument("data URI is not base64");
  }
  *media_type = header.substr(0, base64);
  return DecodeBase64(uri.data() + comma + 1, uri.size() - comma - 1);
}

void Align4(std::vector<uint8_t>* bin) {
  while (bin->size() % 4 != 0) bin->push_back(0);
}

}  // namespace

StatusOr<std::vector<uint8_t>> DecodeBase64(const char* text, size_t size) {
  while (size > 0 && text[size - 1] == '=') --size;
  if (size % 4 == 1) return InvalidArgument("base64 data has a bad length");
  const auto& table = Base64Table();
  std::vector<uint8_t> out;
  out.reserve(size / 4 * 3 + 2);
  uint32_t accumulator = 0;
  int bits = 0;
  for (size_t i = 0; i < size; ++i) {
    const int8_t value = table[static_cast<unsigned char>(text[i])];
    if (value < 0) return InvalidArgument("base64 data has an invalid character");
    accumulator = (accumulator << 6) | static_cast<uint32_t>(value);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<uint8_t>(accumulator >> bits));
    }
  }
  return out;
}

StatusOr<std::vector<uint8_t>> BundleResources(Json* json, const GlbChunks* glb, const std::string& folder,
                                               const std::string& file, uint64_t max_bytes) {
  std::vector<uint8_t> bin;
  auto load = [&](const Json& entry, const std::string& object, bool allow_glb_chunk,
                  std::string* media_type) -> StatusOr<std::vector<uint8_t>> {
    const auto uri = entry.find("uri");
    if (uri == entry.end()) {
      if (allow_glb_chunk && glb != nullptr && glb->bin != nullptr) {
        return std::vector<uint8_t>(glb->bin, glb->bin + glb->bin_size);
      }
      return InvalidInput(file, object, "has no uri and there is no GLB BIN chunk to use");
    }
    if (!uri->is_string()) return InvalidInput(file, object, "uri is not a string");
    const std::string text = uri->get<std::string>();
    if (IsDataUri(text)) {
      if (text.size() / 4 * 3 > max_bytes) return InvalidInput(file, object, "data URI is over the size limit");
      StatusOr<std::vector<uint8_t>> bytes = DecodeDataUri(text, media_type);
      if (!bytes.ok()) return InvalidInput(file, object, bytes.status().message());
      return bytes;
    }
    RIGCOOK_ASSIGN_OR_RETURN(std::string path, ResolveExternalUri(text, folder, file, object));
    StatusOr<std::vector<uint8_t>> bytes = ReadFileBytes(path, max_bytes);
    if (!bytes.ok()) return InvalidInput(file, object, "uri '" + text + "': " + bytes.status().message());
    return bytes;
  };

  std::vector<uint64_t> base;
  if (const auto buffers = json->find("buffers"); buffers != json->end()) {
    if (!buffers->is_array()) return InvalidInput(file, "buffers", "is not an array");
    for (size_t i = 0; i < buffers->size(); ++i) {
      const Json& entry = (*buffers)[i];
      const std::string object = "buffer " + std::to_string(i);
      if (!entry.is_object()) return InvalidInput(file, object, "is not an object");
      const auto length = entry.find("byteLength");
      if (length == entry.end() || !length->is_number_unsigned()) {
        return InvalidInput(file, object, "byteLength is missing or not a non-negative integer");
      }
      std::string media_type;
      RIGCOOK_ASSIGN_OR_RETURN(std::vector<uint8_t> bytes, load(entry, object, i == 0, &media_type));
      if (length->get<uint64_t>() > bytes.size()) {
        return InvalidInput(file, object, "declares " + std::to_string(length->get<uint64_t>()) +
                                              " bytes but holds " + std::to_string(bytes.size()) +
                                              " (truncated?)");
      }
      Align4(&bin);
      base.push_back(bin.size());
      bin.insert(bin.end(), bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(length->get<uint64_t>()));
    }
  }
  Json& views = (*json)["bufferViews"];
  if (views.is_null()) views = Json::array();
  if (!views.is_array()) return InvalidInput(file, "bufferViews", "is not an array");
  for (size_t i = 0; i < views.size(); ++i) {
    Json& view = views[i];
    const std::string object = "bufferView " + std::to_string(i);
    if (!view.is_object()) return InvalidInput(file, object, "is not an object");
    const auto buffer = view.find("buffer");
    if (buffer == view.end() || !buffer->is_number_unsigned() || buffer->get<uint64_t>() >= base.size()) {
      return InvalidInput(file, object, "names a buffer that does not exist");
    }
    const uint64_t offset = view.value("byteOffset", uint64_t{0});
    view["byteOffset"] = base[buffer->get<size_t>()] + offset;
    view["buffer"] = 0;
  }
  if (const auto images = json->find("images"); images != json->end() && images->is_array()) {
    for (size_t i = 0; i < images->size(); ++i) {
      Json& image = (*images)[i];
      if (!image.is_object() || !image.contains("uri")) continue;
      std::string media_type;
      RIGCOOK_ASSIGN_OR_RETURN(std::vector<uint8_t> bytes, load(image, "image " + std::to_string(i), false, &media_type));
      Align4(&bin);
      views.push_back({{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", bytes.size()}});
      bin.insert(bin.end(), bytes.begin(), bytes.end());
      image.erase("uri");
      image["bufferView"] = views.size() - 1;
      if (!image.contains("mimeType")) image["mimeType"] = media_type.empty() ? "image/png" : media_type;
    }
  }
  (*json)["buffers"] = Json::array();
  if (!bin.empty() || !views.empty()) (*json)["buffers"].push_back({{"byteLength", bin.size()}});
  return bin;
}

}  // namespace rigcook::gltf
