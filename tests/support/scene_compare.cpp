#include "support/scene_compare.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "rigcook/scene_evaluation.h"

namespace rigcook::testing {
namespace {

template <size_t N>
float Range(const std::vector<std::array<float, N>>& values) {
  float range = 0;
  for (size_t c = 0; c < N; ++c) {
    float lo = std::numeric_limits<float>::max(), hi = -lo;
    for (const auto& v : values) {
      lo = std::min(lo, v[c]);
      hi = std::max(hi, v[c]);
    }
    if (!values.empty()) range = std::max(range, hi - lo);
  }
  return range;
}

float AngleDegrees(const Float3& a, const Float3& b) {
  const double dot = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  const double la = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
  const double lb = std::sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
  return static_cast<float>(std::acos(std::clamp(dot / (la * lb), -1.0, 1.0)) * 180.0 / M_PI);
}

std::map<uint16_t, float> Influences(const Primitive& p, size_t v) {
  std::map<uint16_t, float> out;
  for (int k = 0; k < 4; ++k) {
    if (p.weights[v][k] > 0) out[p.joints[v][k]] += p.weights[v][k];
  }
  return out;
}

float WeightError(const Primitive& a, size_t va, const Primitive& b, size_t vb) {
  std::map<uint16_t, float> wa = Influences(a, va), wb = Influences(b, vb);
  float error = 0;
  for (const auto& [joint, weight] : wa) {
    error = std::max(error, std::fabs(weight - (wb.count(joint) ? wb[joint] : 0.0f)));
  }
  for (const auto& [joint, weight] : wb) {
    if (!wa.count(joint)) error = std::max(error, weight);
  }
  return error;
}

std::array<uint32_t, 3> Canonical(uint32_t a, uint32_t b, uint32_t c) {
  // Rotate so the smallest comes first; winding is kept.
  if (b < a && b < c) return {b, c, a};
  if (c < a && c < b) return {c, a, b};
  return {a, b, c};
}

}  // namespace

PrimitiveTolerance DracoTolerance(const Primitive& input, int position_bits, int texcoord_bits,
                                  int generic_bits, float normal_degrees) {
  PrimitiveTolerance tolerance;
  tolerance.position = 0.5f * Range(input.positions) / static_cast<float>((1 << position_bits) - 1) * 1.001f + 1e-7f;
  tolerance.texcoord = 0.5f * Range(input.texcoords) / static_cast<float>((1 << texcoord_bits) - 1) * 1.001f + 1e-7f;
  tolerance.weight = 1.0f / static_cast<float>(1 << generic_bits);
  tolerance.normal_degrees = normal_degrees;
  return tolerance;
}

PrimitiveComparison ComparePrimitives(const Primitive& input, const Primitive& output,
                                      const PrimitiveTolerance& tolerance) {
  PrimitiveComparison result;
  const bool compare_normals = !input.normals.empty() && !output.normals.empty();
  const bool compare_uv = !input.texcoords.empty() && !output.texcoords.empty();
  const bool compare_skin = input.skinned() && output.skinned();
  if (input.normals.empty() != output.normals.empty() ||
      input.texcoords.empty() != output.texcoords.empty() || input.skinned() != output.skinned()) {
    result.first_problem = "attribute sets differ";
    ++result.attribute_mismatches;
  }
  // Input vertices sorted by x, for a window search.
  std::vector<uint32_t> by_x(input.vertex_count());
  for (uint32_t i = 0; i < by_x.size(); ++i) by_x[i] = i;
  std::sort(by_x.begin(), by_x.end(), [&](uint32_t a, uint32_t b) {
    return input.positions[a][0] < input.positions[b][0];
  });
  std::vector<uint32_t> match(output.vertex_count(), UINT32_MAX);
  for (size_t v = 0; v < output.vertex_count(); ++v) {
    const Float3& p = output.positions[v];
    auto first = std::lower_bound(by_x.begin(), by_x.end(), p[0] - tolerance.position,
                                  [&](uint32_t i, float x) { return input.positions[i][0] < x; });
    float best_score = std::numeric_limits<float>::max();
    for (auto it = first; it != by_x.end() && input.positions[*it][0] <= p[0] + tolerance.position; ++it) {
      const Float3& q = input.positions[*it];
      float error = 0;
      for (int k = 0; k < 3; ++k) error = std::max(error, std::fabs(p[k] - q[k]));
      if (error > tolerance.position) continue;
      // Among coincident input vertices (seams), prefer the one whose other
      // attributes agree best.
      float score = error;
      if (compare_normals) score += AngleDegrees(output.normals[v], input.normals[*it]);
      if (compare_uv) {
        score += std::fabs(output.texcoords[v][0] - input.texcoords[*it][0]) +
                 std::fabs(output.texcoords[v][1] - input.texcoords[*it][1]);
      }
      if (compare_skin) score += WeightError(input, *it, output, v);
      if (score < best_score) {
        best_score = score;
        match[v] = *it;
      }
    }
    if (match[v] == UINT32_MAX) {
      if (result.unmatched_vertices++ == 0 && result.first_problem.empty()) {
        result.first_problem = "output vertex " + std::to_string(v) + " has no input vertex nearby";
      }
      continue;
    }
    const uint32_t u = match[v];
    float position_error = 0;
    for (int k = 0; k < 3; ++k) position_error = std::max(position_error, std::fabs(p[k] - input.positions[u][k]));
    result.max_position_error = std::max(result.max_position_error, position_error);
    bool bad = false;
    if (compare_normals) {
      const float angle = AngleDegrees(output.normals[v], input.normals[u]);
      result.max_normal_error_degrees = std::max(result.max_normal_error_degrees, angle);
      bad |= angle > tolerance.normal_degrees;
    }
    if (compare_uv) {
      for (int k = 0; k < 2; ++k) {
        const float error = std::fabs(output.texcoords[v][k] - input.texcoords[u][k]);
        result.max_texcoord_error = std::max(result.max_texcoord_error, error);
        bad |= error > tolerance.texcoord;
      }
    }
    if (compare_skin) {
      const float error = WeightError(input, u, output, v);
      result.max_weight_error = std::max(result.max_weight_error, error);
      bad |= error > tolerance.weight;
    }
    if (bad && result.attribute_mismatches++ == 0 && result.first_problem.empty()) {
      result.first_problem = "output vertex " + std::to_string(v) + " differs from input vertex " +
                             std::to_string(u) + " beyond tolerance";
    }
  }
  // Triangles, compared by the positions of their corners (coincident input
  // vertices are interchangeable).
  auto key = [](const Primitive& p, uint32_t a, uint32_t b, uint32_t c) {
    std::array<std::array<float, 3>, 3> corners = {p.positions[a], p.positions[b], p.positions[c]};
    return corners;
  };
  std::multiset<std::array<std::array<float, 3>, 3>> input_triangles;
  for (size_t t = 0; t < input.triangle_count(); ++t) {
    const auto c = Canonical(input.indices[3 * t], input.indices[3 * t + 1], input.indices[3 * t + 2]);
    auto corners = key(input, c[0], c[1], c[2]);
    // Rotate by position order so the key does not depend on vertex ids.
    std::rotate(corners.begin(), std::min_element(corners.begin(), corners.end()), corners.end());
    input_triangles.insert(corners);
  }
  for (size_t t = 0; t < output.triangle_count(); ++t) {
    std::array<uint32_t, 3> corners_in;
    bool ok = true;
    for (int k = 0; k < 3; ++k) {
      corners_in[k] = match[output.indices[3 * t + k]];
      ok &= corners_in[k] != UINT32_MAX;
    }
    if (!ok) {
      ++result.unmatched_triangles;
      continue;
    }
    auto corners = key(input, corners_in[0], corners_in[1], corners_in[2]);
    std::rotate(corners.begin(), std::min_element(corners.begin(), corners.end()), corners.end());
    auto found = input_triangles.find(corners);
    if (found == input_triangles.end()) {
      if (result.unmatched_triangles++ == 0 && result.first_problem.empty()) {
        result.first_problem = "output triangle " + std::to_string(t) + " is not an input triangle";
      }
    } else {
      input_triangles.erase(found);
    }
  }
  result.unmatched_triangles += input_triangles.size();
  return result;
}

std::string CompareExactParts(const Scene& input, const Scene& output) {
  if (input.nodes.size() != output.nodes.size()) return "node counts differ";
  for (size_t i = 0; i < input.nodes.size(); ++i) {
    const Node& a = input.nodes[i];
    const Node& b = output.nodes[i];
    const std::string at = "node " + std::to_string(i) + ": ";
    if (a.name != b.name) return at + "name";
    if (a.parent != b.parent) return at + "parent";
    if (a.mesh != b.mesh || a.skin != b.skin) return at + "mesh or skin";
    if (a.matrix.has_value() != b.matrix.has_value()) return at + "matrix presence";
    if (a.matrix && *a.matrix != *b.matrix) return at + "matrix";
    if (!a.matrix && (a.translation != b.translation || a.rotation != b.rotation || a.scale != b.scale)) {
      return at + "translation, rotation or scale";
    }
  }
  if (input.roots != output.roots) return "scene roots";
  if (input.skins.size() != output.skins.size()) return "skin counts differ";
  for (size_t s = 0; s < input.skins.size(); ++s) {
    if (input.skins[s].joints != output.skins[s].joints) return "skin " + std::to_string(s) + " joints";
    if (input.skins[s].inverse_bind_matrices != output.skins[s].inverse_bind_matrices) {
      return "skin " + std::to_string(s) + " inverse bind matrices";
    }
    if (input.skins[s].skeleton != output.skins[s].skeleton) return "skin " + std::to_string(s) + " skeleton";
  }
  if (input.animations.size() != output.animations.size()) return "animation counts differ";
  for (size_t a = 0; a < input.animations.size(); ++a) {
    const Animation& x = input.animations[a];
    const Animation& y = output.animations[a];
    const std::string at = "animation " + std::to_string(a) + ": ";
    if (x.name != y.name) return at + "name";
  }
  if (input.materials.size() != output.materials.size()) return "material counts";
  for (size_t m = 0; m < input.materials.size(); ++m) {
    if (input.materials[m].json != output.materials[m].json) return "material " + std::to_string(m);
  }
  if (input.textures.size() != output.textures.size()) return "texture counts";
  for (size_t t = 0; t < input.textures.size(); ++t) {
    if (input.textures[t].json != output.textures[t].json) return "texture " + std::to_string(t);
  }
  if (input.samplers.size() != output.samplers.size()) return "sampler counts";
  if (input.images.size() != output.images.size()) return "image counts";
  for (size_t i = 0; i < input.images.size(); ++i) {
    if (input.images[i].bytes != output.images[i].bytes) return "image " + std::to_string(i) + " bytes";
    if (input.images[i].mime_type != output.images[i].mime_type) return "image " + std::to_string(i) + " type";
  }
  return "";
}

double LargestClipError(const Scene& input, const Scene& output) {
  const double diagonal = BoundsDiagonal(PosedPoints(input, PoseWorldMatrices(input, nullptr, 0.0f)));
  double largest = 0.0;
  for (size_t a = 0; a < input.animations.size() && a < output.animations.size(); ++a) {
    largest = std::max(largest, LargestDisplacement(input, input.animations[a], output.animations[a],
                                                    KeyTimes(input.animations[a])));
  }
  return diagonal > 0.0 ? largest / diagonal : 0.0;
}

}  // namespace rigcook::testing
