// SkinningJob: validation, dispatch, and the scalar reference kernel.
#include "rigcook/runtime/skinning_job.h"

#include <cmath>

#include "skinning_kernels.h"

namespace rigcook::runtime {
namespace detail {

void SkinScalar(const Float4x4* palette, const SkinVertex* in, SkinnedVertex* out, size_t count) {
  constexpr float kWeightScale = 1.0f / 65535.0f;
  for (size_t i = 0; i < count; ++i) {
    const SkinVertex& v = in[i];
    float m[12] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};  // columns 0..3, xyz each
    for (int k = 0; k < 4; ++k) {
      const float w = static_cast<float>(v.weights[k]) * kWeightScale;
      const float* joint = palette[v.joints[k]].m;
      for (int c = 0; c < 4; ++c) {
        for (int r = 0; r < 3; ++r) m[3 * c + r] += w * joint[4 * c + r];
      }
    }
    const float px = v.position[0], py = v.position[1], pz = v.position[2];
    const Float3 n = UnpackNormal(v.normal);
    float skinned_normal[3];
    for (int r = 0; r < 3; ++r) {
      out[i].position[r] = m[r] * px + m[3 + r] * py + m[6 + r] * pz + m[9 + r];
      skinned_normal[r] = m[r] * n.x + m[3 + r] * n.y + m[6 + r] * n.z;
    }
    const float length = std::sqrt(skinned_normal[0] * skinned_normal[0] + skinned_normal[1] * skinned_normal[1] +
                                   skinned_normal[2] * skinned_normal[2]);
    const float inverse = length > 0 ? 1.0f / length : 0.0f;
    out[i].normal = PackNormal(skinned_normal[0] * inverse, skinned_normal[1] * inverse, skinned_normal[2] * inverse);
  }
}

}  // namespace detail

namespace {

bool CpuHasAvx2() {
#if defined(__x86_64__) || defined(__i386__)
  static const bool has = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return has;
#else
  return false;
#endif
}

bool PathAvailable(SkinningPath path) {
  switch (path) {
    case SkinningPath::kAuto:
    case SkinningPath::kScalar:
      return true;
    case SkinningPath::kSse2:
#if defined(__x86_64__) || defined(__SSE2__)
      return true;
#else
      return false;
#endif
    case SkinningPath::kAvx2:
      return CpuHasAvx2();
  }
  return false;
}

}  // namespace

SkinningPath BestSkinningPath() {
  if (CpuHasAvx2()) return SkinningPath::kAvx2;
  if (PathAvailable(SkinningPath::kSse2)) return SkinningPath::kSse2;
  return SkinningPath::kScalar;
}

const char* ToString(SkinningPath path) {
  switch (path) {
    case SkinningPath::kAuto: return "auto";
    case SkinningPath::kScalar: return "scalar";
    case SkinningPath::kSse2: return "sse2";
    case SkinningPath::kAvx2: return "avx2";
  }
  return "unknown";
}

bool SkinningJob::Validate() const {
  if (palette.empty() || palette.size() > 256 || output.size() != vertices.size() || !PathAvailable(path)) return false;
  if (vertices.empty()) return true;
  // The output must not overlap the input.
  const auto* in_begin = reinterpret_cast<const unsigned char*>(vertices.data());
  const auto* in_end = reinterpret_cast<const unsigned char*>(vertices.data() + vertices.size());
  const auto* out_begin = reinterpret_cast<const unsigned char*>(output.data());
  const auto* out_end = reinterpret_cast<const unsigned char*>(output.data() + output.size());
  return out_end <= in_begin || in_end <= out_begin;
}

bool SkinningJob::Run() const {
  if (!Validate()) return false;
  const SkinningPath chosen = path == SkinningPath::kAuto ? BestSkinningPath() : path;
  switch (chosen) {
    case SkinningPath::kAvx2:
      detail::SkinAvx2(palette.data(), vertices.data(), output.data(), vertices.size());
      break;
    case SkinningPath::kSse2:
      detail::SkinSse2(palette.data(), vertices.data(), output.data(), vertices.size());
      break;
    default:
      detail::SkinScalar(palette.data(), vertices.data(), output.data(), vertices.size());
      break;
  }
  return true;
}

bool ValidateJointIndices(Span<const SkinVertex> vertices, size_t joint_count) {
  for (const SkinVertex& v : vertices) {
    for (int k = 0; k < 4; ++k) {
      if (v.joints[k] >= joint_count) return false;
    }
  }
  return true;
}

}  // namespace rigcook::runtime
