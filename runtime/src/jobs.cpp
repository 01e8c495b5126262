// The animation jobs of jobs.h.
#include "rigcook/runtime/jobs.h"

#include <algorithm>
#include <cmath>

namespace rigcook::runtime {
namespace {

// The key interval [cursor, cursor + 1] holding time t (clamped), starting the
// search from the cursor: O(1) when playing forward.
uint32_t FindKey(const float* times, uint32_t count, float t, uint32_t cursor) {
  if (count < 2) return 0;
  if (cursor >= count - 1 || times[cursor] > t) {
    // Backward step or a fresh context: binary search.
    const float* upper = std::upper_bound(times, times + count, t);
    const uint32_t index = upper == times ? 0 : static_cast<uint32_t>(upper - times - 1);
    return std::min(index, count - 2);
  }
  while (cursor + 2 < count && times[cursor + 1] <= t) ++cursor;
  return cursor;
}

// Hermite basis of glTF's CUBICSPLINE: p(s) = h00 v0 + h10 dt b0 + h01 v1 + h11 dt a1.
void Hermite(const float* keys, uint32_t k, int components, float s, float dt, float* out) {
  const int stride = 3 * components;  // in-tangent, value, out-tangent per key
  const float* k0 = keys + static_cast<size_t>(k) * stride;
  const float* k1 = k0 + stride;
  const float s2 = s * s, s3 = s2 * s;
  const float h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
  for (int c = 0; c < components; ++c) {
    out[c] = h00 * k0[components + c] + h10 * dt * k0[2 * components + c] + h01 * k1[components + c] + h11 * dt * k1[c];
  }
}

void SampleTrack(const Animation& animation, const Track& track, float t, uint32_t* cursor, Transform* out) {
  const float* times = animation.times().data() + track.time_offset;
  const float* values = animation.values().data() + track.value_offset;
  const int components = track.path == TrackPath::kRotation ? 4 : 3;
  float result[4];
  const uint32_t k = FindKey(times, track.key_count, t, *cursor);
  *cursor = k;
  const bool cubic = track.interpolation == Interpolation::kCubicSpline;
  const int value_at = cubic ? components : 0;  // offset of the value within a key
  const int stride = cubic ? 3 * components : components;
  if (track.key_count == 1 || t <= times[0] || t >= times[track.key_count - 1]) {
    const uint32_t key = (track.key_count == 1 || t <= times[0]) ? 0 : track.key_count - 1;
    std::copy(values + static_cast<size_t>(key) * stride + value_at, values + static_cast<size_t>(key) * stride + value_at + components, result);
  } else {
    const float t0 = times[k], t1 = times[k + 1];
    const float dt = t1 - t0;
    const float s = dt > 0 ? (t - t0) / dt : 0.0f;
    const float* a = values + static_cast<size_t>(k) * stride + value_at;
    const float* b = values + static_cast<size_t>(k + 1) * stride + value_at;
    switch (track.interpolation) {
      case Interpolation::kStep:
        std::copy(a, a + components, result);
        break;
      case Interpolation::kLinear:
        if (components == 4) {
          const Quaternion q = Slerp({a[0], a[1], a[2], a[3]}, {b[0], b[1], b[2], b[3]}, s);
          result[0] = q.x, result[1] = q.y, result[2] = q.z, result[3] = q.w;
        } else {
          for (int c = 0; c < 3; ++c) result[c] = a[c] + (b[c] - a[c]) * s;
        }
        break;
      case Interpolation::kCubicSpline:
        Hermite(values, k, components, s, dt, result);
        break;
    }
  }
  switch (track.path) {
    case TrackPath::kTranslation: out->translation = {result[0], result[1], result[2]}; break;
    case TrackPath::kScale: out->scale = {result[0], result[1], result[2]}; break;
    case TrackPath::kRotation: out->rotation = Normalized({result[0], result[1], result[2], result[3]}); break;
  }
}

}  // namespace

bool SamplingJob::Validate() const {
  if (animation == nullptr) return false;
  const size_t joints = static_cast<size_t>(animation->joint_count());
  return rest_pose.size() == joints && output.size() == joints && context.cursors.size() == animation->tracks().size() &&
         std::isfinite(time_s);
}

bool SamplingJob::Run() const {
  if (!Validate()) return false;
  std::copy(rest_pose.begin(), rest_pose.end(), output.begin());
  const float t = std::clamp(time_s, 0.0f, animation->duration_s());
  const Span<const Track> tracks = animation->tracks();
  for (size_t i = 0; i < tracks.size(); ++i) {
    SampleTrack(*animation, tracks[i], t, &context.cursors[i], &output[static_cast<size_t>(tracks[i].joint)]);
  }
  return true;
}

bool BlendingJob::Validate() const {
  return a.size() == b.size() && output.size() == a.size() && weight >= 0.0f && weight <= 1.0f;
}

bool BlendingJob::Run() const {
  if (!Validate()) return false;
  for (size_t j = 0; j < output.size(); ++j) {
    const Transform& x = a[j];
    const Transform& y = b[j];
    output[j] = {Lerp(x.translation, y.translation, weight), Nlerp(x.rotation, y.rotation, weight), Lerp(x.scale, y.scale, weight)};
  }
  return true;
}

bool LocalToModelJob::Validate() const {
  if (skeleton == nullptr) return false;
  const size_t joints = static_cast<size_t>(skeleton->joint_count());
  return locals.size() == joints && models.size() == joints;
}

bool LocalToModelJob::Run() const {
  if (!Validate()) return false;
  const Span<const int16_t> parents = skeleton->parents();
  const Span<const Float4x4> root_parents = skeleton->root_parents();
  for (size_t j = 0; j < models.size(); ++j) {
    const Float4x4 local = ToMatrix(locals[j]);
    const int parent = parents[j];
    models[j] = parent < 0 ? MultiplyAffine(MultiplyAffine(root, root_parents[j]), local)
                           : MultiplyAffine(models[static_cast<size_t>(parent)], local);
  }
  return true;
}

bool SkinningPaletteJob::Validate() const {
  return models.size() == inverse_bind_matrices.size() && palette.size() == models.size();
}

bool SkinningPaletteJob::Run() const {
  if (!Validate()) return false;
  for (size_t j = 0; j < palette.size(); ++j) palette[j] = MultiplyAffine(models[j], inverse_bind_matrices[j]);
  return true;
}

}  // namespace rigcook::runtime
