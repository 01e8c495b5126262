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

// Joints by how much weight they carry, heaviest first (ties: lower index).
std::vector<int> JointsByWeight(const std::vector<double>& total) {
  std::vector<int> order(total.size());
  for (size_t j = 0; j < order.size(); ++j) order[j] = static_cast<int>(j);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return total[a] > total[b]; });
  return order;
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

void ArrangeInfluenceSlots(const std::vector<Joints4>& joints, const std::vector<Float4>& weights,
                           std::vector<Joints4>* arranged_joints,
                           std::vector<Float4>* arranged_weights) {
  const size_t points = joints.size();
  arranged_joints->assign(points, Joints4{0, 0, 0, 0});
  arranged_weights->assign(points, Float4{0, 0, 0, 0});
  size_t joint_count = 0;
  for (size_t v = 0; v < points; ++v) {
    for (int k = 0; k < 4; ++k) {
      if (weights[v][k] > 0.0f) joint_count = std::max<size_t>(joint_count, joints[v][k] + size_t{1});
    }
  }
  // How strongly each pair of joints shares vertices (the smaller weight of the
  // two, summed), as sorted adjacency lists.
  struct Pair {
    uint32_t a, b;
    double weight;
  };
  std::vector<Pair> pairs;
  std::vector<double> total(joint_count, 0.0);
  for (size_t v = 0; v < points; ++v) {
    for (int a = 0; a < 4; ++a) {
      if (!(weights[v][a] > 0.0f)) continue;
      total[joints[v][a]] += weights[v][a];
      for (int b = 0; b < 4; ++b) {
        if (b == a || !(weights[v][b] > 0.0f) || joints[v][b] == joints[v][a]) continue;
        pairs.push_back({joints[v][a], joints[v][b], std::min(weights[v][a], weights[v][b])});
      }
    }
  }
  std::stable_sort(pairs.begin(), pairs.end(),
                   [](const Pair& x, const Pair& y) { return x.a != y.a ? x.a < y.a : x.b < y.b; });
  std::vector<std::vector<std::pair<uint32_t, double>>> shared(joint_count);
  for (size_t i = 0; i < pairs.size(); ++i) {
    auto& list = shared[pairs[i].a];
    if (!list.empty() && list.back().first == pairs[i].b) {
      list.back().second += pairs[i].weight;
    } else {
      list.emplace_back(pairs[i].b, pairs[i].weight);
    }
  }
  // Each joint's home slot: greedily, heaviest joint first, the slot where it
  // shares the least weight with the joints already placed there.
  std::vector<int> slot(joint_count, -1);
  for (int j : JointsByWeight(total)) {
    double cost[4] = {0, 0, 0, 0};
    for (const auto& [other, weight] : shared[j]) {
      if (slot[other] >= 0) cost[slot[other]] += weight;
    }
    slot[j] = static_cast<int>(std::min_element(cost, cost + 4) - cost);
  }
  // The joint an empty slot names: the home joint of that slot that shares the
  // most weight with the vertex's strongest joint (itself when there is none), so
  // neighbouring vertices name the same joints in the same slots.
  std::vector<std::array<uint16_t, 4>> filler(joint_count);
  for (size_t j = 0; j < joint_count; ++j) {
    double best[4] = {0, 0, 0, 0};
    for (int s = 0; s < 4; ++s) filler[j][s] = static_cast<uint16_t>(j);
    for (const auto& [other, weight] : shared[j]) {
      const int s = slot[other];
      if (weight > best[s]) best[s] = weight, filler[j][s] = static_cast<uint16_t>(other);
    }
  }
  for (size_t v = 0; v < points; ++v) {
    std::array<int, 4> order = {0, 1, 2, 3};
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return weights[v][a] > weights[v][b]; });
    Joints4& out_joints = (*arranged_joints)[v];
    Float4& out_weights = (*arranged_weights)[v];
    bool used[4] = {false, false, false, false};
    int displaced[4], displaced_count = 0;
    for (int k : order) {
      if (!(weights[v][k] > 0.0f)) continue;
      const int s = slot[joints[v][k]];
      if (used[s]) {
        displaced[displaced_count++] = k;
        continue;
      }
      used[s] = true, out_joints[s] = joints[v][k], out_weights[s] = weights[v][k];
    }
    for (int i = 0; i < displaced_count; ++i) {
      const int s = static_cast<int>(std::find(used, used + 4, false) - used);
      used[s] = true, out_joints[s] = joints[v][displaced[i]], out_weights[s] = weights[v][displaced[i]];
    }
    if (!(weights[v][order[0]] > 0.0f)) continue;  // no influence at all: left to the validator
    const uint16_t strongest = joints[v][order[0]];
    for (int s = 0; s < 4; ++s) {
      if (!used[s]) out_joints[s] = filler[strongest][s];
    }
  }
}

StatusOr<EncodedPrimitive> EncodePrimitive(const Primitive& primitive, size_t joint_count,
                                           const QuantizationBits& bits,
                                           const DracoSpeed& speed, const std::string& object) {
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
    std::vector<Joints4> joints;
    std::vector<Float4> weights;
    ArrangeInfluenceSlots(primitive.joints, primitive.weights, &joints, &weights);
    attribute_ids["JOINTS_0"] = AddAttribute(&mesh, draco::GeometryAttribute::GENERIC, 4,
                                             draco::DT_UINT16, joints.front().data(), points);
    std::vector<float> snapped(points * 4);
    for (size_t v = 0; v < points; ++v) {
      const std::array<uint32_t, 4> q = QuantizeWeights(weights[v], weight_grid);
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

  // Points that share a value (a position on a texture seam) share it in the
  // encoded mesh too, so the connectivity stays whole across seams and each
  // value is predicted and stored once.
  mesh.DeduplicateAttributeValues();
  mesh.DeduplicatePointIds();

  draco::ExpertEncoder encoder(mesh);
  encoder.SetEncodingMethod(draco::MESH_EDGEBREAKER_ENCODING);
  encoder.SetSpeedOptions(speed.encoding, speed.decoding);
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
