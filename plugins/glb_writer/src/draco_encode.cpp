#include "draco_encode.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <draco/compression/decode.h>
#include <draco/compression/expert_encode.h>
#include <draco/mesh/mesh.h>

namespace rigcook::glb {
namespace {

// Adds an attribute with one value per point, copied from values.
template <typename T>
int AddAttribute(draco::Mesh* mesh, draco::GeometryAttribute::Type type, int components,
                 draco::DataType data_type, const T* values, size_t point_count) {
  draco::GeometryAttribute attribute;
  attribute.Init(type, nullptr, static_cast<uint8_t>(components), data_type, false,
                 static_cast<int64_t>(sizeof(T) * components), 0);
  const int id = mesh->AddAttribute(attribute, true, static_cast<uint32_t>(point_count));
  draco::PointAttribute* added = mesh->attribute(id);
  for (size_t i = 0; i < point_count; ++i) {
    added->SetAttributeValue(draco::AttributeValueIndex(static_cast<uint32_t>(i)),
                             values + i * components);
  }
  return id;
}

Status Verify(const draco::Mesh& decoded, const std::map<std::string, int>& ids,
              size_t joint_count, const std::string& object, EncodedPrimitive* out) {
  out->point_count = decoded.num_points();
  out->index_count = static_cast<size_t>(decoded.num_faces()) * 3;
  if (out->point_count == 0 || out->index_count == 0) {
    return InvalidInput("", object, "Draco encoding left no triangles (all degenerate?)");
  }
  const draco::PointAttribute* positions = decoded.GetAttributeByUniqueId(ids.at("POSITION"));
  out->position_min = {std::numeric_limits<float>::max(), std::numeric_limits<float>::max(),
                       std::numeric_limits<float>::max()};
  out->position_max = {-std::numeric_limits<float>::max(), -std::numeric_limits<float>::max(),
                       -std::numeric_limits<float>::max()};
  for (draco::PointIndex p(0); p < decoded.num_points(); ++p) {
    float value[3];
    positions->ConvertValue<float>(positions->mapped_index(p), 3, value);
    for (int k = 0; k < 3; ++k) {
      out->position_min[k] = std::min(out->position_min[k], value[k]);
      out->position_max[k] = std::max(out->position_max[k], value[k]);
    }
  }
  auto joints_id = ids.find("JOINTS_0");
  if (joints_id == ids.end()) return Status::Ok();
  const draco::PointAttribute* joints = decoded.GetAttributeByUniqueId(joints_id->second);
  const draco::PointAttribute* weights = decoded.GetAttributeByUniqueId(ids.at("WEIGHTS_0"));
  for (draco::PointIndex p(0); p < decoded.num_points(); ++p) {
    uint16_t joint[4];
    float weight[4];
    joints->ConvertValue<uint16_t>(joints->mapped_index(p), 4, joint);
    weights->ConvertValue<float>(weights->mapped_index(p), 4, weight);
    float sum = 0.0f;
    for (int k = 0; k < 4; ++k) {
      if (!std::isfinite(weight[k]) || weight[k] < 0.0f || joint[k] >= joint_count) {
        return Internal(object + ": Draco round trip produced an invalid influence at point " +
                        std::to_string(p.value()));
      }
      sum += weight[k];
    }
    if (std::fabs(sum - 1.0f) > 1e-5f) {
      return Internal(object + ": Draco round trip weights sum to " + std::to_string(sum));
    }
  }
  return Status::Ok();
}

}  // namespace

std::array<uint32_t, 4> QuantizeWeights(const Float4& weights, uint32_t max_quantized) {
  std::array<uint32_t, 4> quantized{};
  std::array<double, 4> remainder{};
  uint32_t sum = 0;
  double total = 0.0;
  for (float weight : weights) total += std::max(0.0f, weight);
  if (!(total > 0.0)) return {max_quantized, 0, 0, 0};
  for (int k = 0; k < 4; ++k) {
    const double scaled = std::max(0.0f, weights[k]) / total * max_quantized;
    quantized[k] = static_cast<uint32_t>(std::floor(scaled));
    remainder[k] = scaled - quantized[k];
    sum += quantized[k];
  }
  while (sum < max_quantized) {
    int best = 0;
    for (int k = 1; k < 4; ++k) {
      if (remainder[k] > remainder[best]) best = k;
    }
    ++quantized[best];
    remainder[best] = -1.0;
    ++sum;
  }
  return quantized;
}

StatusOr<EncodedPrimitive> EncodePrimitive(const Primitive& primitive, size_t joint_count,
                                           const QuantizationBits& bits,
                                           const std::string& object) {
  const size_t points = primitive.vertex_count();
  draco::Mesh mesh;
  mesh.set_num_points(static_cast<uint32_t>(points));
  for (size_t t = 0; t < primitive.triangle_count(); ++t) {
    mesh.AddFace({draco::PointIndex(primitive.indices[3 * t]),
                  draco::PointIndex(primitive.indices[3 * t + 1]),
                  draco::PointIndex(primitive.indices[3 * t + 2])});
  }
  std::map<std::string, int> attribute_ids;
  const int position_id = AddAttribute(&mesh, draco::GeometryAttribute::POSITION, 3,
                                       draco::DT_FLOAT32, primitive.positions.front().data(), points);
  attribute_ids["POSITION"] = position_id;
  int normal_id = -1, texcoord_id = -1, weights_id = -1;
  if (!primitive.normals.empty()) {
    normal_id = AddAttribute(&mesh, draco::GeometryAttribute::NORMAL, 3, draco::DT_FLOAT32,
                             primitive.normals.front().data(), points);
    attribute_ids["NORMAL"] = normal_id;
  }
  if (!primitive.texcoords.empty()) {
    texcoord_id = AddAttribute(&mesh, draco::GeometryAttribute::TEX_COORD, 2, draco::DT_FLOAT32,
                               primitive.texcoords.front().data(), points);
    attribute_ids["TEXCOORD_0"] = texcoord_id;
  }
  const uint32_t weight_grid = (1u << bits.generic) - 1u;
  if (primitive.skinned()) {
    attribute_ids["JOINTS_0"] = AddAttribute(&mesh, draco::GeometryAttribute::GENERIC, 4,
                                             draco::DT_UINT16, primitive.joints.front().data(), points);
    std::vector<float> snapped(points * 4);
    for (size_t v = 0; v < points; ++v) {
      const std::array<uint32_t, 4> q = QuantizeWeights(primitive.weights[v], weight_grid);
      for (int k = 0; k < 4; ++k) {
        snapped[v * 4 + k] = static_cast<float>(q[k]) / static_cast<float>(weight_grid);
      }
    }
    weights_id = AddAttribute(&mesh, draco::GeometryAttribute::GENERIC, 4, draco::DT_FLOAT32,
                              snapped.data(), points);
    attribute_ids["WEIGHTS_0"] = weights_id;
  }
  // The extension names attributes by unique id; AddAttribute gives id == index,
  // but read it back rather than assume.
  for (auto& [semantic, id] : attribute_ids) id = static_cast<int>(mesh.attribute(id)->unique_id());

  draco::ExpertEncoder encoder(mesh);
  encoder.SetEncodingMethod(draco::MESH_EDGEBREAKER_ENCODING);
  encoder.SetAttributeQuantization(position_id, bits.position);
  if (normal_id >= 0) encoder.SetAttributeQuantization(normal_id, bits.normal);
  if (texcoord_id >= 0) encoder.SetAttributeQuantization(texcoord_id, bits.texcoord);
  if (weights_id >= 0) {
    const float origin[4] = {0, 0, 0, 0};
    encoder.SetAttributeExplicitQuantization(weights_id, bits.generic, 4, origin, 1.0f);
  }
  draco::EncoderBuffer buffer;
  const draco::Status encoded = encoder.EncodeToBuffer(&buffer);
  if (!encoded.ok()) {
    return Internal(object + ": Draco encoding failed: " + encoded.error_msg_string());
  }
  EncodedPrimitive result;
  result.bytes.assign(buffer.data(), buffer.data() + buffer.size());
  result.attribute_ids = attribute_ids;

  draco::DecoderBuffer decode_buffer;
  decode_buffer.Init(buffer.data(), buffer.size());
  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&decode_buffer);
  if (!decoded.ok()) {
    return Internal(object + ": Draco data does not decode: " + decoded.status().error_msg_string());
  }
  RIGCOOK_RETURN_IF_ERROR(Verify(*decoded.value(), attribute_ids, joint_count, object, &result));
  return result;
}

}  // namespace rigcook::glb
