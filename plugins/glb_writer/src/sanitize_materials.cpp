#include "sanitize_materials.h"

#include <cmath>
#include <algorithm>
#include <map>

namespace rigcook::glb {
namespace {

using Json = nlohmann::json;

bool IsIndex(const Json& value, size_t count) {
  return value.is_number_integer() && value.get<int64_t>() >= 0 && static_cast<uint64_t>(value.get<int64_t>()) < count;
}

bool IsNumberIn(const Json& value, double low, double high) {
  return value.is_number() && std::isfinite(value.get<double>()) && value.get<double>() >= low &&
         value.get<double>() <= high;
}

bool IsNumbersIn(const Json& value, size_t count, double low, double high) {
  if (!value.is_array() || value.size() != count) return false;
  for (const Json& v : value) {
    if (!IsNumberIn(v, low, high)) return false;
  }
  return true;
}

// Any "index" member at any depth: a texture reference.
bool NamesATexture(const Json& json) {
  if (json.is_object()) {
    for (const auto& [key, value] : json.items()) {
      if (key == "index" || key == "texCoord" || NamesATexture(value)) return true;
    }
  } else if (json.is_array()) {
    for (const Json& value : json) {
      if (NamesATexture(value)) return true;
    }
  }
  return false;
}

class MaterialCleaner {
 public:
  MaterialCleaner(size_t textures, std::vector<std::pair<std::string, std::string>>* repairs) : textures_(textures), repairs_(repairs) {}

  // The material's valid part.
  Json Clean(const Json& in, const std::string& object) {
    object_ = object;
    Json out = Json::object();
    if (!in.is_object()) {
      Repair("is not an object; replaced by the default material");
      return out;
    }
    for (const auto& [key, value] : in.items()) {
      if (key == "name") {
        if (value.is_string()) out[key] = value;
        else Repair("name is not a string; dropped");
      } else if (key == "pbrMetallicRoughness") {
        if (!value.is_object()) {
          Repair("pbrMetallicRoughness is not an object; dropped");
          continue;
        }
        Json pbr = Json::object();
        for (const auto& [pkey, pvalue] : value.items()) {
          if (pkey == "baseColorFactor") {
            Keep(&pbr, pkey, pvalue, IsNumbersIn(pvalue, 4, 0, 1), "is not 4 numbers from 0 to 1");
          } else if (pkey == "metallicFactor" || pkey == "roughnessFactor") {
            Keep(&pbr, pkey, pvalue, IsNumberIn(pvalue, 0, 1), "is not a number from 0 to 1");
          } else if (pkey == "baseColorTexture" || pkey == "metallicRoughnessTexture") {
            KeepTexture(&pbr, pkey, pvalue, nullptr);
          } else if (pkey == "extensions" || pkey == "extras") {
            KeepExtensions(&pbr, pkey, pvalue);
          } else {
            Repair("pbrMetallicRoughness." + pkey + " is not a glTF property; dropped");
          }
        }
        out[key] = std::move(pbr);
      } else if (key == "normalTexture") {
        KeepTexture(&out, key, value, "scale");
      } else if (key == "occlusionTexture") {
        KeepTexture(&out, key, value, "strength");
      } else if (key == "emissiveTexture") {
        KeepTexture(&out, key, value, nullptr);
      } else if (key == "emissiveFactor") {
        Keep(&out, key, value, IsNumbersIn(value, 3, 0, 1), "is not 3 numbers from 0 to 1");
      } else if (key == "alphaMode") {
        Keep(&out, key, value, value == "OPAQUE" || value == "MASK" || value == "BLEND", "is not OPAQUE, MASK or BLEND");
      } else if (key == "alphaCutoff") {
        Keep(&out, key, value, IsNumberIn(value, 0, 1e30), "is not a non-negative number");
      } else if (key == "doubleSided") {
        Keep(&out, key, value, value.is_boolean(), "is not true or false");
      } else if (key == "extensions" || key == "extras") {
        KeepExtensions(&out, key, value);
      } else {
        Repair(key + " is not a glTF material property; dropped");
      }
    }
    if (out.contains("alphaCutoff") && out.value("alphaMode", std::string("OPAQUE")) != "MASK") out.erase("alphaCutoff");
    return out;
  }

 private:
  void Repair(const std::string& what) {
    repairs_->emplace_back(object_, what);
  }

  void Keep(Json* out, const std::string& key, const Json& value, bool valid, const std::string& problem) {
    if (valid) (*out)[key] = value;
    else Repair(key + " " + problem + "; dropped");
  }

  // A textureInfo: index in range, TEXCOORD_0, an optional number member.
  void KeepTexture(Json* out, const std::string& key, const Json& value, const char* number) {
    if (!value.is_object() || !value.contains("index") || !IsIndex(value["index"], textures_)) {
      Repair(key + " names no texture; dropped");
      return;
    }
    if (value.contains("texCoord") && value["texCoord"] != 0) {
      Repair(key + " reads TEXCOORD_" + value["texCoord"].dump() + ", which is not written; dropped");
      return;
    }
    Json info = {{"index", value["index"]}};
    if (number != nullptr && value.contains(number)) {
      const double high = std::string(number) == "strength" ? 1.0 : 1e30;
      const double low = std::string(number) == "strength" ? 0.0 : -1e30;
      Keep(&info, number, value[number], IsNumberIn(value[number], low, high), "is not a valid number");
    }
    if (value.contains("extensions") && value["extensions"].is_object()) {
      const Json& transform = value["extensions"].value("KHR_texture_transform", Json());
      if (transform.is_object() && !transform.contains("texCoord") &&
          (!transform.contains("offset") || IsNumbersIn(transform["offset"], 2, -1e30, 1e30)) &&
          (!transform.contains("scale") || IsNumbersIn(transform["scale"], 2, -1e30, 1e30)) &&
          (!transform.contains("rotation") || IsNumberIn(transform["rotation"], -1e30, 1e30))) {
        info["extensions"] = {{"KHR_texture_transform", transform}};
      } else if (!value["extensions"].empty()) {
        Repair(key + ".extensions are not a valid KHR_texture_transform; dropped");
      }
    }
    (*out)[key] = std::move(info);
  }

  void KeepExtensions(Json* out, const std::string& key, const Json& value) {
    if (key == "extras") {
      (*out)[key] = value;
      return;
    }
    if (!value.is_object()) {
      Repair("extensions is not an object; dropped");
      return;
    }
    Json kept = Json::object();
    for (const auto& [name, extension] : value.items()) {
      if (extension.is_object() && !NamesATexture(extension)) kept[name] = extension;
      else Repair("extension " + name + " is not an object or names a texture; dropped");
    }
    if (!kept.empty()) (*out)[key] = std::move(kept);
  }

  const size_t textures_;
  std::vector<std::pair<std::string, std::string>>* repairs_;
  std::string object_;
};

// The texture references a material may hold, top level and in
// pbrMetallicRoughness (extensions that name textures are not kept).
constexpr const char* kTextures[] = {"normalTexture", "occlusionTexture", "emissiveTexture"};
constexpr const char* kPbrTextures[] = {"baseColorTexture", "metallicRoughnessTexture"};

// The cleaned material without its textures; false when it had none.
bool WithoutTextures(const Json& material, Json* stripped) {
  *stripped = material;
  size_t removed = 0;
  for (const char* key : kTextures) removed += stripped->erase(key);
  if (stripped->contains("pbrMetallicRoughness")) {
    for (const char* key : kPbrTextures) removed += (*stripped)["pbrMetallicRoughness"].erase(key);
  }
  return removed > 0;
}

}  // namespace

SanitizedMaterials SanitizeMaterials(const Scene& scene) {
  SanitizedMaterials out;
  // Samplers: filters and wraps from glTF's enumerations.
  for (size_t i = 0; i < scene.samplers.size(); ++i) {
    const std::string object = "samplers " + std::to_string(i);
    Json in = Json::parse(scene.samplers[i].json, nullptr, false);
    Json sampler = Json::object();
    if (!in.is_object()) {
      out.repairs.emplace_back(object, "is not an object; replaced by the default sampler");
      in = Json::object();
    }
    const std::map<std::string, std::vector<int>> allowed = {
        {"magFilter", {9728, 9729}},
        {"minFilter", {9728, 9729, 9984, 9985, 9986, 9987}},
        {"wrapS", {33071, 33648, 10497}},
        {"wrapT", {33071, 33648, 10497}}};
    for (const auto& [key, value] : in.items()) {
      const auto found = allowed.find(key);
      if (found != allowed.end() && value.is_number_integer() &&
          std::find(found->second.begin(), found->second.end(), value.get<int64_t>()) != found->second.end()) {
        sampler[key] = value;
      } else if (key == "name" && value.is_string()) {
        sampler[key] = value;
      } else {
        out.repairs.emplace_back(object, key + " is not a valid sampler property; dropped");
      }
    }
    out.samplers.push_back(std::move(sampler));
  }
  // Textures: source and sampler in range.
  for (size_t i = 0; i < scene.textures.size(); ++i) {
    const std::string object = "textures " + std::to_string(i);
    const Json in = Json::parse(scene.textures[i].json, nullptr, false);
    Json texture = Json::object();
    if (in.is_object()) {
      for (const auto& [key, value] : in.items()) {
        if ((key == "source" && IsIndex(value, scene.images.size())) ||
            (key == "sampler" && IsIndex(value, scene.samplers.size())) || (key == "name" && value.is_string())) {
          texture[key] = value;
        } else if (key == "extensions" && value.is_object() && value.empty()) {
          continue;
        } else {
          out.repairs.emplace_back(object, key + " is not valid here; dropped");
        }
      }
    } else {
      out.repairs.emplace_back(object, "is not an object; replaced by an empty texture");
    }
    out.textures.push_back(std::move(texture));
  }
  MaterialCleaner cleaner(scene.textures.size(), &out.repairs);
  for (size_t i = 0; i < scene.materials.size(); ++i) {
    const Json in = Json::parse(scene.materials[i].json, nullptr, false);
    out.materials.push_back(cleaner.Clean(in, "materials " + std::to_string(i)));
  }
  // Copies without textures for the primitives that lack TEXCOORD_0.
  out.untextured.resize(scene.materials.size());
  for (size_t i = 0; i < scene.materials.size(); ++i) out.untextured[i] = static_cast<int>(i);
  std::vector<bool> needed(scene.materials.size(), false);
  for (const Mesh& mesh : scene.meshes) {
    for (const Primitive& primitive : mesh.primitives) {
      if (primitive.material >= 0 && primitive.texcoords.empty()) needed[static_cast<size_t>(primitive.material)] = true;
    }
  }
  for (size_t i = 0; i < scene.materials.size(); ++i) {
    Json stripped;
    if (!needed[i] || !WithoutTextures(out.materials[i], &stripped)) continue;
    out.untextured[i] = static_cast<int>(out.materials.size());
    out.materials.push_back(std::move(stripped));
    out.repairs.emplace_back("materials " + std::to_string(i),
                             "used by a primitive without texture coordinates; that primitive gets a copy without textures");
  }
  return out;
}

}  // namespace rigcook::glb
