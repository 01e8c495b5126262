#include "rigcook/mesh_repair.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace rigcook {

std::vector<Float3> ComputeVertexNormals(const std::vector<Float3>& positions,
                                         const std::vector<uint32_t>& indices) {
  std::vector<Float3> normals(positions.size(), Float3{0, 0, 0});
  for (size_t t = 0; t + 2 < indices.size(); t += 3) {
    const uint32_t a = indices[t], b = indices[t + 1], c = indices[t + 2];
    if (a >= positions.size() || b >= positions.size() || c >= positions.size()) continue;
    const Float3& pa = positions[a];
    const Float3& pb = positions[b];
    const Float3& pc = positions[c];
    const float e1[3] = {pb[0] - pa[0], pb[1] - pa[1], pb[2] - pa[2]};
    const float e2[3] = {pc[0] - pa[0], pc[1] - pa[1], pc[2] - pa[2]};
    // The cross product's length is twice the area: area weighting for free.
    const Float3 n = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                      e1[0] * e2[1] - e1[1] * e2[0]};
    for (uint32_t v : {a, b, c}) {
      for (int k = 0; k < 3; ++k) normals[v][k] += n[k];
    }
  }
  for (Float3& n : normals) {
    const float length = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (length > 0.0f && std::isfinite(length)) {
      for (float& component : n) component /= length;
    } else {
      n = {0, 1, 0};
    }
  }
  return normals;
}

InfluenceRepair ReduceInfluences(const uint32_t* joints, const float* weights, size_t count,
                                 uint16_t fallback_joint, Joints4* out_joints,
                                 Float4* out_weights) {
  // Keep the 4 largest positive weights with a small insertion sort.
  std::array<uint32_t, kMaxInfluences> best_joint{};
  std::array<float, kMaxInfluences> best_weight{};
  int kept = 0;
  size_t positive = 0;
  bool non_finite = false;
  for (size_t i = 0; i < count; ++i) {
    float weight = weights[i];
    if (!std::isfinite(weight)) non_finite = true;
    if (!(weight > 0.0f) || !std::isfinite(weight)) continue;
    ++positive;
    int slot = kept;
    while (slot > 0 && (best_weight[slot - 1] < weight ||
                        (best_weight[slot - 1] == weight && best_joint[slot - 1] > joints[i]))) {
      if (slot < kMaxInfluences) {
        best_weight[slot] = best_weight[slot - 1];
        best_joint[slot] = best_joint[slot - 1];
      }
      --slot;
    }
    if (slot < kMaxInfluences) {
      best_weight[slot] = weight;
      best_joint[slot] = joints[i];
      kept = std::min(kept + 1, kMaxInfluences);
    }
  }
  *out_joints = {0, 0, 0, 0};
  *out_weights = {0, 0, 0, 0};
  if (kept == 0) {
    (*out_joints)[0] = fallback_joint;
    (*out_weights)[0] = 1.0f;
    return InfluenceRepair::kEmpty;
  }
  double sum = 0.0;
  for (int k = 0; k < kept; ++k) sum += best_weight[k];
  for (int k = 0; k < kept; ++k) {
    (*out_joints)[k] = static_cast<uint16_t>(best_joint[k]);
    (*out_weights)[k] = static_cast<float>(best_weight[k] / sum);
  }
  if (positive > static_cast<size_t>(kMaxInfluences)) return InfluenceRepair::kTruncated;
  if (non_finite || std::fabs(sum - 1.0) > 1e-3) return InfluenceRepair::kRenormalized;
  return InfluenceRepair::kNone;
}

std::string RepairNormals(Primitive* primitive) {
  if (primitive->normals.empty()) {
    primitive->normals = ComputeVertexNormals(primitive->positions, primitive->indices);
    return "has no normals; computed area-weighted vertex normals";
  }
  std::vector<Float3> computed;
  size_t repaired = 0;
  for (size_t v = 0; v < primitive->normals.size(); ++v) {
    Float3& n = primitive->normals[v];
    const float length = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (length > 1e-12f && std::isfinite(length)) {
      for (float& c : n) c /= length;
      continue;
    }
    if (computed.empty()) computed = ComputeVertexNormals(primitive->positions, primitive->indices);
    n = computed[v];
    ++repaired;
  }
  return repaired > 0 ? std::to_string(repaired) + " zero or non-finite normals replaced by computed ones" : "";
}

void InfluenceRepairTally::Add(InfluenceRepair repair) {
  switch (repair) {
    case InfluenceRepair::kNone: break;
    case InfluenceRepair::kRenormalized: ++renormalized; break;
    case InfluenceRepair::kTruncated: ++truncated; break;
    case InfluenceRepair::kEmpty: ++empty; break;
  }
}

std::vector<std::string> InfluenceRepairTally::Messages(const std::string& empty_binding) const {
  std::vector<std::string> lines;
  if (renormalized > 0) lines.push_back(std::to_string(renormalized) + " vertices had weights that did not sum to 1; normalized");
  if (truncated > 0) lines.push_back(std::to_string(truncated) + " vertices had more than 4 influences; kept the 4 largest");
  if (empty > 0) lines.push_back(std::to_string(empty) + " vertices had no positive weight; bound to " + empty_binding);
  return lines;
}

}  // namespace rigcook
