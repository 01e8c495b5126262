// The AVX2 + FMA skinning kernel, called only when the CPU has both: one
// vertex per iteration, the blended matrix's columns two per register,
// (c0 | c1) and (c2 | c3), so blending four influences is eight fused
// multiply-adds. Only this function is compiled for AVX2 (a target attribute,
// not a file-wide flag), so no inline function the file shares with the rest
// of the program can come out in an AVX2 build and be picked by the linker.
#include <immintrin.h>

#include <cstdint>

#include "skinning_kernels.h"

namespace rigcook::runtime::detail {

__attribute__((target("avx2,fma"))) void SkinAvx2(const Float4x4* palette, const SkinVertex* in, SkinnedVertex* out, size_t count) {
  const __m128 weight_scale = _mm_set1_ps(1.0f / 65535.0f);
  const __m128 normal_scale = _mm_set1_ps(1.0f / 511.0f);
  const __m128 pack_scale = _mm_set1_ps(511.0f);
  const __m128 one = _mm_set1_ps(1.0f), minus_one = _mm_set1_ps(-1.0f);
  const __m128i ten_bits = _mm_set1_epi32(0x3ff);
  const __m128i unpack_left = _mm_set_epi32(0, 2, 12, 22);  // shift each field to the top
  const __m128i pack_left = _mm_set_epi32(0, 20, 10, 0);
  const __m256i first_pair = _mm256_set_epi32(1, 1, 1, 1, 0, 0, 0, 0);   // (x | y)
  const __m256i second_pair = _mm256_set_epi32(3, 3, 3, 3, 2, 2, 2, 2);  // (z | w)
  const __m256 ones_high = _mm256_set_ps(1, 1, 1, 1, 0, 0, 0, 0);
  for (size_t i = 0; i < count; ++i) {
    const SkinVertex& v = in[i];
    const __m128i weights16 = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(v.weights));
    const __m128 weights = _mm_mul_ps(_mm_cvtepi32_ps(_mm_cvtepu16_epi32(weights16)), weight_scale);
    const __m256 w0 = _mm256_broadcastss_ps(weights);
    const __m256 w1 = _mm256_broadcastss_ps(_mm_permute_ps(weights, _MM_SHUFFLE(1, 1, 1, 1)));
    const __m256 w2 = _mm256_broadcastss_ps(_mm_permute_ps(weights, _MM_SHUFFLE(2, 2, 2, 2)));
    const __m256 w3 = _mm256_broadcastss_ps(_mm_permute_ps(weights, _MM_SHUFFLE(3, 3, 3, 3)));
    const float* m0 = palette[v.joints[0]].m;
    const float* m1 = palette[v.joints[1]].m;
    const float* m2 = palette[v.joints[2]].m;
    const float* m3 = palette[v.joints[3]].m;
    __m256 c01 = _mm256_mul_ps(w0, _mm256_load_ps(m0));
    __m256 c23 = _mm256_mul_ps(w0, _mm256_load_ps(m0 + 8));
    c01 = _mm256_fmadd_ps(w1, _mm256_load_ps(m1), c01);
    c23 = _mm256_fmadd_ps(w1, _mm256_load_ps(m1 + 8), c23);
    c01 = _mm256_fmadd_ps(w2, _mm256_load_ps(m2), c01);
    c23 = _mm256_fmadd_ps(w2, _mm256_load_ps(m2 + 8), c23);
    c01 = _mm256_fmadd_ps(w3, _mm256_load_ps(m3), c01);
    c23 = _mm256_fmadd_ps(w3, _mm256_load_ps(m3 + 8), c23);

    // Position: (c0 | c1) * (x | y) + (c2 | c3) * (z | 1), then the halves summed.
    const __m256 p = _mm256_castps128_ps256(_mm_loadu_ps(v.position));
    const __m256 pz1 = _mm256_blend_ps(_mm256_permutevar8x32_ps(p, second_pair), ones_high, 0xf0);
    const __m256 sum = _mm256_fmadd_ps(c01, _mm256_permutevar8x32_ps(p, first_pair), _mm256_mul_ps(c23, pz1));
    const __m128 position = _mm_add_ps(_mm256_castps256_ps128(sum), _mm256_extractf128_ps(sum, 1));

    // Normal: the 10-bit fields shifted to the top and back (sign-extending).
    const __m128i fields = _mm_srai_epi32(_mm_sllv_epi32(_mm_set1_epi32(static_cast<int32_t>(v.normal)), unpack_left), 22);
    const __m128 n = _mm_max_ps(_mm_mul_ps(_mm_cvtepi32_ps(fields), normal_scale), minus_one);  // x, y, z, 0
    const __m256 n256 = _mm256_castps128_ps256(n);
    const __m256 nz0 = _mm256_blend_ps(_mm256_permutevar8x32_ps(n256, second_pair), _mm256_setzero_ps(), 0xf0);
    const __m256 normal_sum = _mm256_fmadd_ps(c01, _mm256_permutevar8x32_ps(n256, first_pair), _mm256_mul_ps(c23, nz0));
    __m128 normal = _mm_add_ps(_mm256_castps256_ps128(normal_sum), _mm256_extractf128_ps(normal_sum, 1));
    const __m128 length_squared = _mm_dp_ps(normal, normal, 0x7f);
    const __m128 inverse = _mm_and_ps(_mm_rsqrt_ps(length_squared), _mm_cmpgt_ps(length_squared, _mm_setzero_ps()));
    normal = _mm_min_ps(_mm_max_ps(_mm_mul_ps(normal, inverse), minus_one), one);
    __m128i q = _mm_sllv_epi32(_mm_and_si128(_mm_cvtps_epi32(_mm_mul_ps(normal, pack_scale)), ten_bits), pack_left);
    q = _mm_and_si128(q, _mm_set_epi32(0, -1, -1, -1));
    q = _mm_or_si128(q, _mm_shuffle_epi32(q, _MM_SHUFFLE(1, 0, 3, 2)));
    q = _mm_or_si128(q, _mm_shuffle_epi32(q, _MM_SHUFFLE(2, 3, 0, 1)));  // every lane: x | y | z
    _mm_store_ps(out[i].position, _mm_blend_ps(position, _mm_castsi128_ps(q), 0x8));
  }
}

}  // namespace rigcook::runtime::detail
