#include "draco_primitive.h"

#include <draco/compression/decode.h>
#include <draco/mesh/mesh.h>

namespace rigcook::gltf {

StatusOr<DecodedPrimitive> DecodeDracoPrimitive(const uint8_t* bytes, size_t size,
                                                const std::map<std::string, int>& attribute_ids,
                                                const std::map<std::string, int>& components,
                                                const std::string& file,
                                                const std::string& object) {
  draco::DecoderBuffer buffer;
  buffer.Init(reinterpret_cast<const char*>(bytes), size);
  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
  if (!decoded.ok()) {
    return InvalidInput(file, object, std::string("Draco data does not decode: ") +
                                          decoded.status().error_msg_string());
  }
  const std::unique_ptr<draco::Mesh>& mesh = decoded.value();
  DecodedPrimitive result;
  result.point_count = mesh->num_points();
  if (mesh->num_faces() == 0 || result.point_count == 0) {
    return InvalidInput(file, object, "Draco mesh has no faces");
  }
  result.indices.reserve(static_cast<size_t>(mesh->num_faces()) * 3);
  for (draco::FaceIndex f(0); f < mesh->num_faces(); ++f) {
    const draco::Mesh::Face& face = mesh->face(f);
    for (int k = 0; k < 3; ++k) {
      if (face[k].value() >= result.point_count) {
        return InvalidInput(file, object, "Draco face " + std::to_string(f.value()) +
                                              " names a point out of range");
      }
      result.indices.push_back(face[k].value());
    }
  }
  for (const auto& [semantic, unique_id] : attribute_ids) {
    const draco::PointAttribute* attribute = mesh->GetAttributeByUniqueId(unique_id);
    if (attribute == nullptr) {
      return InvalidInput(file, object, semantic + ": Draco attribute id " +
                                            std::to_string(unique_id) + " is not in the data");
    }
    auto expected = components.find(semantic);
    const int count = expected != components.end() ? expected->second : attribute->num_components();
    if (count <= 0 || count > 16 || attribute->num_components() != count) {
      return InvalidInput(file, object, semantic + ": Draco attribute has " +
                                            std::to_string(attribute->num_components()) +
                                            " components, the accessor says " +
                                            std::to_string(count));
    }
    DecodedAttribute out;
    out.components = count;
    out.values.resize(result.point_count * count);
    for (draco::PointIndex p(0); p < mesh->num_points(); ++p) {
      if (attribute->mapped_index(p).value() >= attribute->size() ||
          !attribute->ConvertValue<float>(attribute->mapped_index(p), static_cast<int8_t>(count),
                                          &out.values[static_cast<size_t>(p.value()) * count])) {
        return InvalidInput(file, object, semantic + ": Draco attribute value does not convert");
      }
    }
    result.attributes.emplace(semantic, std::move(out));
  }
  return result;
}

}  // namespace rigcook::gltf
