#include "rigcook/scene.h"

#include <algorithm>
#include <cmath>

namespace rigcook {

int ComponentCount(AnimationPath path) { return path == AnimationPath::kRotation ? 4 : 3; }

const char* AnimationPathName(AnimationPath path) {
  switch (path) {
    case AnimationPath::kTranslation: return "translation";
    case AnimationPath::kRotation: return "rotation";
    case AnimationPath::kScale: return "scale";
  }
  return "unknown";
}

const char* InterpolationName(Interpolation interpolation) {
  switch (interpolation) {
    case Interpolation::kLinear: return "LINEAR";
    case Interpolation::kStep: return "STEP";
    case Interpolation::kCubicSpline: return "CUBICSPLINE";
  }
  return "unknown";
}

float Animation::duration_s() const {
  float duration = 0.0f;
  for (const Channel& channel : channels) {
    if (!channel.times.empty()) duration = std::max(duration, channel.times.back());
  }
  return duration;
}

Matrix4 Multiply(const Matrix4& a, const Matrix4& b) {
  Matrix4 result{};
  for (int column = 0; column < 4; ++column) {
    for (int row = 0; row < 4; ++row) {
      float sum = 0.0f;
      for (int k = 0; k < 4; ++k) sum += a[k * 4 + row] * b[column * 4 + k];
      result[column * 4 + row] = sum;
    }
  }
  return result;
}

Float3 TransformPoint(const Matrix4& m, const Float3& p) {
  return {m[0] * p[0] + m[4] * p[1] + m[8] * p[2] + m[12],
          m[1] * p[0] + m[5] * p[1] + m[9] * p[2] + m[13],
          m[2] * p[0] + m[6] * p[1] + m[10] * p[2] + m[14]};
}

Matrix4 LocalMatrix(const Node& node) {
  if (node.matrix) return *node.matrix;
  const float x = node.rotation[0], y = node.rotation[1], z = node.rotation[2],
              w = node.rotation[3];
  const float sx = node.scale[0], sy = node.scale[1], sz = node.scale[2];
  Matrix4 m{};
  m[0] = (1 - 2 * (y * y + z * z)) * sx;
  m[1] = (2 * (x * y + z * w)) * sx;
  m[2] = (2 * (x * z - y * w)) * sx;
  m[4] = (2 * (x * y - z * w)) * sy;
  m[5] = (1 - 2 * (x * x + z * z)) * sy;
  m[6] = (2 * (y * z + x * w)) * sy;
  m[8] = (2 * (x * z + y * w)) * sz;
  m[9] = (2 * (y * z - x * w)) * sz;
  m[10] = (1 - 2 * (x * x + y * y)) * sz;
  m[12] = node.translation[0];
  m[13] = node.translation[1];
  m[14] = node.translation[2];
  m[15] = 1.0f;
  return m;
}

std::vector<Matrix4> ComputeWorldMatrices(const Scene& scene) {
  const size_t count = scene.nodes.size();
  std::vector<Matrix4> world(count);
  std::vector<uint8_t> done(count, 0);
  std::vector<int32_t> chain;
  for (size_t start = 0; start < count; ++start) {
    // Walk up to the first node already computed, then come back down.
    chain.clear();
    for (int32_t node = static_cast<int32_t>(start); node >= 0 && !done[node];
         node = scene.nodes[node].parent) {
      chain.push_back(node);
      if (chain.size() > count) break;  // a cycle; Validate() reports it
    }
    for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
      const Node& node = scene.nodes[*it];
      const Matrix4 local = LocalMatrix(node);
      world[*it] = (node.parent >= 0 && done[node.parent]) ? Multiply(world[node.parent], local)
                                                           : local;
      done[*it] = 1;
    }
  }
  return world;
}

SceneStatistics ComputeStatistics(const Scene& scene) {
  SceneStatistics statistics;
  statistics.meshes = scene.meshes.size();
  for (const Mesh& mesh : scene.meshes) {
    statistics.primitives += mesh.primitives.size();
    for (const Primitive& primitive : mesh.primitives) {
      statistics.vertices += primitive.vertex_count();
      statistics.triangles += primitive.triangle_count();
    }
  }
  for (const Skin& skin : scene.skins) statistics.joints += skin.joints.size();
  return statistics;
}

}  // namespace rigcook
