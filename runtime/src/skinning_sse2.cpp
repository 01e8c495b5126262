// The SSE2 skinning kernel (x86-64 baseline): one vertex per iteration, the
// four blended matrix columns in four registers.
#include <emmintrin.h>

#include <cstdint>

#include "skinning_kernels.h"

namespace rigcook::runtime::detail {
namespace {

template <int kLane>
inline __m128 Broadcast(__m128 v) {
  return _mm_shuffle_ps(v, v, _MM_SHUFFLE(kLane, kLane, kLane, kLane));
}

// x * x + y * y + z * z in every lane (w ignored).
inline __m128 Dot3(__m128 v) {
  const __m128 squared = _mm_mul_ps(v, v);
  const __m128 yxwz = _mm_shuffle_ps(squared, squared, _MM_SHUFFLE(2, 3, 0, 1));
  const __m128 sum_xy = _mm_add_ps(squared, yxwz);  // x+y, x+y, z+w, z+w
  const __m128 z = _mm_shuffle_ps(squared, squared, _MM_SHUFFLE(2, 2, 2, 2));
  return _mm_add_ps(Broadcast<0>(sum_xy), z);
}

}  // namespace

void SkinSse2(const Float4x4* palette, const SkinVertex* in, SkinnedVertex* out, size_t count) {
  const __m128 weight_scale = _mm_set1_ps(1.0f / 65535.0f);
  const __m128 normal_scale = _mm_set1_ps(1.0f / 511.0f);
  const __m128 pack_scale = _mm_set1_ps(511.0f);
  const __m128 one = _mm_set1_ps(1.0f), minus_one = _mm_set1_ps(-1.0f);
  const __m128i zero = _mm_setzero_si128();
  const __m128i ten_bits = _mm_set1_epi32(0x3ff);
  for (size_t i = 0; i < count; ++i) {
    const SkinVertex& v = in[i];
    const __m128i weights16 = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(v.weights));
    const __m128 weights = _mm_mul_ps(_mm_cvtepi32_ps(_mm_unpacklo_epi16(weights16, zero)), weight_scale);
    const float* m0 = palette[v.joints[0]].m;
    const float* m1 = palette[v.joints[1]].m;
    const float* m2 = palette[v.joints[2]].m;
    const float* m3 = palette[v.joints[3]].m;
    const __m128 w0 = Broadcast<0>(weights), w1 = Broadcast<1>(weights), w2 = Broadcast<2>(weights), w3 = Broadcast<3>(weights);
    __m128 c[4];
    for (int column = 0; column < 4; ++column) {
      __m128 sum = _mm_mul_ps(w0, _mm_load_ps(m0 + 4 * column));
      sum = _mm_add_ps(sum, _mm_mul_ps(w1, _mm_load_ps(m1 + 4 * column)));
      sum = _mm_add_ps(sum, _mm_mul_ps(w2, _mm_load_ps(m2 + 4 * column)));
      c[column] = _mm_add_ps(sum, _mm_mul_ps(w3, _mm_load_ps(m3 + 4 * column)));
    }
    // Position: c0 x + c1 y + c2 z + c3.
    const __m128 p = _mm_loadu_ps(v.position);  // x, y, z, normal bits
    __m128 position = _mm_add_ps(_mm_mul_ps(c[0], Broadcast<0>(p)), _mm_mul_ps(c[1], Broadcast<1>(p)));
    position = _mm_add_ps(position, _mm_add_ps(_mm_mul_ps(c[2], Broadcast<2>(p)), c[3]));
    // Normal: unpack the three signed 10-bit fields, transform, renormalize.
    const uint32_t packed = v.normal;
    const __m128i fields = _mm_set_epi32(0, static_cast<int32_t>(packed << 2) >> 22, static_cast<int32_t>(packed << 12) >> 22,
                                         static_cast<int32_t>(packed << 22) >> 22);
    const __m128 n = _mm_max_ps(_mm_mul_ps(_mm_cvtepi32_ps(fields), normal_scale), minus_one);
    __m128 normal = _mm_add_ps(_mm_mul_ps(c[0], Broadcast<0>(n)), _mm_mul_ps(c[1], Broadcast<1>(n)));
    normal = _mm_add_ps(normal, _mm_mul_ps(c[2], Broadcast<2>(n)));
    const __m128 length_squared = Dot3(normal);
    // rsqrt's 12 bits are more than the 10-bit output needs; a zero normal stays zero.
    const __m128 inverse = _mm_and_ps(_mm_rsqrt_ps(length_squared), _mm_cmpgt_ps(length_squared, _mm_setzero_ps()));
    normal = _mm_min_ps(_mm_max_ps(_mm_mul_ps(normal, inverse), minus_one), one);
    const __m128i q = _mm_and_si128(_mm_cvtps_epi32(_mm_mul_ps(normal, pack_scale)), ten_bits);
    const uint32_t x = static_cast<uint32_t>(_mm_cvtsi128_si32(q));
    const uint32_t y = static_cast<uint32_t>(_mm_cvtsi128_si32(_mm_shuffle_epi32(q, _MM_SHUFFLE(1, 1, 1, 1))));
    const uint32_t z = static_cast<uint32_t>(_mm_cvtsi128_si32(_mm_shuffle_epi32(q, _MM_SHUFFLE(2, 2, 2, 2))));
    const __m128 bits = _mm_castsi128_ps(_mm_cvtsi32_si128(static_cast<int32_t>(x | (y << 10) | (z << 20))));
    // (x, y, z, bits) in one aligned store.
    const __m128 z_bits = _mm_shuffle_ps(position, bits, _MM_SHUFFLE(0, 0, 2, 2));
    _mm_store_ps(out[i].position, _mm_shuffle_ps(position, z_bits, _MM_SHUFFLE(2, 0, 1, 0)));
  }
}

}  // namespace rigcook::runtime::detail
