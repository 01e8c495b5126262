#include "rigcook/scene_evaluation.h"

#include <algorithm>
#include <cmath>

namespace rigcook {
namespace {

void Normalize4(float* q) {
  const float length = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (length > 0) {
    for (int k = 0; k < 4; ++k) q[k] /= length;
  }
}

void Slerp(const float* a, const float* b, float t, float* out) {
  float dot = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
  float sign = 1.0f;
  if (dot < 0) {  // the short way round
    dot = -dot;
    sign = -1.0f;
  }
  float wa = 1 - t, wb = t;
  if (dot < 0.9995f) {
    const float angle = std::acos(std::min(dot, 1.0f));
    const float s = std::sin(angle);
    wa = std::sin((1 - t) * angle) / s;
    wb = std::sin(t * angle) / s;
  }
  for (int k = 0; k < 4; ++k) out[k] = wa * a[k] + sign * wb * b[k];
  Normalize4(out);
}

}  // namespace

void SampleChannel(const Channel& channel, float time_s, float* out) {
  const int n = ComponentCount(channel.path);
  const size_t keys = channel.key_count();
  const bool cubic = channel.interpolation == Interpolation::kCubicSpline;
  // The value of key k (the middle of the tangent triple for cubic splines).
  auto value = [&](size_t k) { return channel.values.data() + (cubic ? (3 * k + 1) : k) * n; };
  if (keys == 0) return;
  if (keys == 1 || time_s <= channel.times.front()) {
    std::copy_n(value(0), n, out);
    return;
  }
  if (time_s >= channel.times.back()) {
    std::copy_n(value(keys - 1), n, out);
    return;
  }
  const size_t next = static_cast<size_t>(std::upper_bound(channel.times.begin(), channel.times.end(), time_s) -
                                          channel.times.begin());
  const size_t k = next - 1;
  const float t0 = channel.times[k], t1 = channel.times[next];
  const float dt = t1 - t0;
  const float t = (time_s - t0) / dt;
  switch (channel.interpolation) {
    case Interpolation::kStep:
      std::copy_n(value(k), n, out);
      return;
    case Interpolation::kLinear:
      if (channel.path == AnimationPath::kRotation) {
        Slerp(value(k), value(next), t, out);
      } else {
        for (int c = 0; c < n; ++c) out[c] = value(k)[c] + t * (value(next)[c] - value(k)[c]);
      }
      return;
    case Interpolation::kCubicSpline: {
      const float* p0 = value(k);
      const float* m0 = channel.values.data() + (3 * k + 2) * n;     // out-tangent of k
      const float* p1 = value(next);
      const float* m1 = channel.values.data() + (3 * next + 0) * n;  // in-tangent of next
      const float t2 = t * t, t3 = t2 * t;
      for (int c = 0; c < n; ++c) {
        out[c] = (2 * t3 - 3 * t2 + 1) * p0[c] + (t3 - 2 * t2 + t) * dt * m0[c] + (-2 * t3 + 3 * t2) * p1[c] +
                 (t3 - t2) * dt * m1[c];
      }
      if (channel.path == AnimationPath::kRotation) Normalize4(out);
      return;
    }
  }
}

std::vector<Matrix4> PoseWorldMatrices(const Scene& scene, const Animation* animation, float time_s) {
  if (animation == nullptr) return ComputeWorldMatrices(scene);
  Scene posed;
  posed.nodes = scene.nodes;
  for (const Channel& channel : animation->channels) {
    Node& node = posed.nodes[channel.node];
    if (node.matrix) node.matrix.reset();
    float value[4];
    SampleChannel(channel, time_s, value);
    switch (channel.path) {
      case AnimationPath::kTranslation: std::copy_n(value, 3, node.translation.begin()); break;
      case AnimationPath::kRotation: std::copy_n(value, 4, node.rotation.begin()); break;
      case AnimationPath::kScale: std::copy_n(value, 3, node.scale.begin()); break;
    }
  }
  return ComputeWorldMatrices(posed);
}

std::vector<Float3> SkinPositions(const Scene& scene, int node, int primitive,
                                  const std::vector<Matrix4>& world) {
  const Node& owner = scene.nodes[node];
  const Primitive& source = scene.meshes[owner.mesh].primitives[primitive];
  std::vector<Float3> out(source.vertex_count());
  if (owner.skin < 0 || !source.skinned()) {
    for (size_t v = 0; v < out.size(); ++v) out[v] = TransformPoint(world[node], source.positions[v]);
    return out;
  }
  const Skin& skin = scene.skins[owner.skin];
  std::vector<Matrix4> palette(skin.joints.size());
  for (size_t j = 0; j < skin.joints.size(); ++j) palette[j] = Multiply(world[skin.joints[j]], skin.inverse_bind_matrices[j]);
  for (size_t v = 0; v < out.size(); ++v) {
    Float3 sum = {0, 0, 0};
    for (int k = 0; k < kMaxInfluences; ++k) {
      const float w = source.weights[v][k];
      if (w == 0) continue;
      const Float3 p = TransformPoint(palette[source.joints[v][k]], source.positions[v]);
      for (int c = 0; c < 3; ++c) sum[c] += w * p[c];
    }
    out[v] = sum;
  }
  return out;
}

std::vector<Float3> PosedVertices(const Scene& scene, const std::vector<Matrix4>& world) {
  std::vector<Float3> points;
  for (size_t n = 0; n < scene.nodes.size(); ++n) {
    const int mesh = scene.nodes[n].mesh;
    if (mesh < 0) continue;
    for (size_t p = 0; p < scene.meshes[static_cast<size_t>(mesh)].primitives.size(); ++p) {
      const std::vector<Float3> posed = SkinPositions(scene, static_cast<int>(n), static_cast<int>(p), world);
      points.insert(points.end(), posed.begin(), posed.end());
    }
  }
  return points;
}

std::vector<Float3> PosedPoints(const Scene& scene, const std::vector<Matrix4>& world) {
  std::vector<Float3> points;
  points.reserve(world.size());
  for (const Matrix4& m : world) points.push_back({m[12], m[13], m[14]});
  const std::vector<Float3> vertices = PosedVertices(scene, world);
  points.insert(points.end(), vertices.begin(), vertices.end());
  return points;
}

namespace {

double Distance(const Float3& a, const Float3& b) {
  const double x = double(a[0]) - b[0], y = double(a[1]) - b[1], z = double(a[2]) - b[2];
  return std::sqrt(x * x + y * y + z * z);
}

}  // namespace

double BoundsDiagonal(const std::vector<Float3>& points) {
  if (points.empty()) return 0.0;
  Float3 low = points[0], high = points[0];
  for (const Float3& p : points) {
    for (int c = 0; c < 3; ++c) low[c] = std::min(low[c], p[c]), high[c] = std::max(high[c], p[c]);
  }
  return Distance(low, high);
}

std::vector<float> KeyTimes(const Animation& animation) {
  std::vector<float> times;
  for (const Channel& channel : animation.channels) times.insert(times.end(), channel.times.begin(), channel.times.end());
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  return times;
}

double LargestDisplacement(const Scene& scene, const Animation& a, const Animation& b, const std::vector<float>& times) {
  double largest = 0.0;
  for (float t : times) {
    const std::vector<Float3> x = PosedPoints(scene, PoseWorldMatrices(scene, &a, t));
    const std::vector<Float3> y = PosedPoints(scene, PoseWorldMatrices(scene, &b, t));
    for (size_t i = 0; i < x.size() && i < y.size(); ++i) largest = std::max(largest, Distance(x[i], y[i]));
  }
  return largest;
}

}  // namespace rigcook
