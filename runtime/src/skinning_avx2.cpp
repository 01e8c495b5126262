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

namespace {

// (x x x x | y y y y), by two broadcast loads.
__attribute__((target("avx2,fma"))) inline __m256 Pair(const float* x, const float* y) {
  return _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_broadcast_ss(x)), _mm_broadcast_ss(y), 1);
}

// A vertex's four palette matrices blended by its weights (already floats,
// weights[0..3]), as column pairs (c0 | c1) and (c2 | c3).
__attribute__((target("avx2,fma"))) inline void BlendColumns(const Float4x4* palette, const SkinVertex& v, const float* weights,
                                                             __m256* c01, __m256* c23) {
  const float* m0 = palette[v.joints[0]].m;
  const float* m1 = palette[v.joints[1]].m;
  const float* m2 = palette[v.joints[2]].m;
  const float* m3 = palette[v.joints[3]].m;
  const __m256 w0 = _mm256_broadcast_ss(weights + 0), w1 = _mm256_broadcast_ss(weights + 1);
  const __m256 w2 = _mm256_broadcast_ss(weights + 2), w3 = _mm256_broadcast_ss(weights + 3);
  *c01 = _mm256_fmadd_ps(w3, _mm256_load_ps(m3), _mm256_fmadd_ps(w2, _mm256_load_ps(m2),
         _mm256_fmadd_ps(w1, _mm256_load_ps(m1), _mm256_mul_ps(w0, _mm256_load_ps(m0)))));
  *c23 = _mm256_fmadd_ps(w3, _mm256_load_ps(m3 + 8), _mm256_fmadd_ps(w2, _mm256_load_ps(m2 + 8),
         _mm256_fmadd_ps(w1, _mm256_load_ps(m1 + 8), _mm256_mul_ps(w0, _mm256_load_ps(m0 + 8)))));
}

// One vertex at a time: the columns blended two per register.
__attribute__((target("avx2,fma"))) void SkinAvx2Single(const Float4x4* palette, const SkinVertex* in, SkinnedVertex* out,
                                                         size_t count) {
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

}  // namespace

// Two vertices at a time. Each vertex's four influences are blended as above,
// then the two blended matrices are regrouped column by column, (A.c0 | B.c0)
// and so on, so that the transform, the renormalization and the packing run
// once for both, eight lanes wide. Weights, positions and normal bits reach
// all lanes by broadcast loads rather than shuffles, to keep the shuffle port
// free.
__attribute__((target("avx2,fma"))) void SkinAvx2(const Float4x4* palette, const SkinVertex* in, SkinnedVertex* out,
                                                   size_t count) {
  const __m256 weight_scale = _mm256_set1_ps(1.0f / 65535.0f);
  const __m256 normal_scale = _mm256_set1_ps(1.0f / 511.0f);
  const __m256 pack_scale = _mm256_set1_ps(511.0f);
  const __m256 one = _mm256_set1_ps(1.0f), minus_one = _mm256_set1_ps(-1.0f), zero = _mm256_setzero_ps();
  const __m256i ten_bits = _mm256_set1_epi32(0x3ff);
  const __m256i unpack_left = _mm256_set_epi32(0, 2, 12, 22, 0, 2, 12, 22);
  const __m256i pack_left = _mm256_set_epi32(0, 20, 10, 0, 0, 20, 10, 0);
  alignas(32) float weights[8];
  size_t i = 0;
  for (; i + 2 <= count; i += 2) {
    const SkinVertex& a = in[i];
    const SkinVertex& b = in[i + 1];
    const __m128i weights16 = _mm_unpacklo_epi64(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(a.weights)),
                                                 _mm_loadl_epi64(reinterpret_cast<const __m128i*>(b.weights)));
    _mm256_store_ps(weights, _mm256_mul_ps(_mm256_cvtepi32_ps(_mm256_cvtepu16_epi32(weights16)), weight_scale));
    __m256 a01, a23, b01, b23;
    BlendColumns(palette, a, weights, &a01, &a23);
    BlendColumns(palette, b, weights + 4, &b01, &b23);
    const __m256 c0 = _mm256_permute2f128_ps(a01, b01, 0x20);  // (A.c0 | B.c0)
    const __m256 c1 = _mm256_permute2f128_ps(a01, b01, 0x31);
    const __m256 c2 = _mm256_permute2f128_ps(a23, b23, 0x20);
    const __m256 c3 = _mm256_permute2f128_ps(a23, b23, 0x31);

    const __m256 position = _mm256_fmadd_ps(
        c2, Pair(a.position + 2, b.position + 2),
        _mm256_fmadd_ps(c1, Pair(a.position + 1, b.position + 1), _mm256_fmadd_ps(c0, Pair(a.position, b.position), c3)));

    const __m256i bits = _mm256_inserti128_si256(_mm256_castsi128_si256(_mm_set1_epi32(static_cast<int32_t>(a.normal))),
                                                 _mm_set1_epi32(static_cast<int32_t>(b.normal)), 1);
    const __m256i fields = _mm256_srai_epi32(_mm256_sllv_epi32(bits, unpack_left), 22);
    const __m256 n = _mm256_max_ps(_mm256_mul_ps(_mm256_cvtepi32_ps(fields), normal_scale), minus_one);
    __m256 normal = _mm256_fmadd_ps(c2, _mm256_permute_ps(n, 0xaa),
                                    _mm256_fmadd_ps(c1, _mm256_permute_ps(n, 0x55), _mm256_mul_ps(c0, _mm256_permute_ps(n, 0x00))));
    __m256 length_squared = _mm256_mul_ps(normal, normal);  // w lanes are 0
    length_squared = _mm256_add_ps(length_squared, _mm256_permute_ps(length_squared, 0xb1));
    length_squared = _mm256_add_ps(length_squared, _mm256_permute_ps(length_squared, 0x4e));
    const __m256 inverse = _mm256_and_ps(_mm256_rsqrt_ps(length_squared), _mm256_cmp_ps(length_squared, zero, _CMP_GT_OQ));
    normal = _mm256_min_ps(_mm256_max_ps(_mm256_mul_ps(normal, inverse), minus_one), one);
    __m256i q = _mm256_sllv_epi32(_mm256_and_si256(_mm256_cvtps_epi32(_mm256_mul_ps(normal, pack_scale)), ten_bits), pack_left);
    q = _mm256_or_si256(q, _mm256_shuffle_epi32(q, _MM_SHUFFLE(1, 0, 3, 2)));
    q = _mm256_or_si256(q, _mm256_shuffle_epi32(q, _MM_SHUFFLE(2, 3, 0, 1)));
    _mm256_storeu_ps(out[i].position, _mm256_blend_ps(position, _mm256_castsi256_ps(q), 0x88));
  }
  if (i < count) SkinAvx2Single(palette, in + i, out + i, count - i);
}

}  // namespace rigcook::runtime::detail
