// rigcook/runtime/math.h: the few value types the runtime plays animation
// with. Plain structs, float precision, no SIMD types in the interface.
//
// Matrices are column-major, 16 floats, as glTF stores them: element (row r,
// column c) is m[4 * c + r]; a point p maps to M * (p, 1).
#pragma once

#include <cmath>
#include <cstdint>

namespace rigcook::runtime {

struct Float3 {
  float x = 0, y = 0, z = 0;
};

// A unit quaternion (x, y, z, w); the identity is (0, 0, 0, 1).
struct Quaternion {
  float x = 0, y = 0, z = 0, w = 1;
};

// A joint's local transform: scale, then rotation, then translation.
struct Transform {
  Float3 translation;
  Quaternion rotation;
  Float3 scale = {1, 1, 1};
};

// 64-byte aligned: one matrix is one cache line, and the skinning job loads
// its columns two at a time.
struct alignas(64) Float4x4 {
  float m[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
};

inline Float3 Lerp(const Float3& a, const Float3& b, float t) {
  return {a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t, a.z + (b.z - a.z) * t};
}

inline float Dot(const Quaternion& a, const Quaternion& b) { return a.x * b.x + a.y * b.y + a.z * b.z + a.w * b.w; }

inline Quaternion Normalized(const Quaternion& q) {
  const float length_squared = Dot(q, q);
  if (!(length_squared > 0)) return {};
  const float inverse = 1.0f / std::sqrt(length_squared);
  return {q.x * inverse, q.y * inverse, q.z * inverse, q.w * inverse};
}

// Normalized linear interpolation the short way round (b negated when the two
// lie in opposite hemispheres). Within 0.1 degree of slerp for keys up to 30
// degrees apart, which is what sampled clips hold.
inline Quaternion Nlerp(const Quaternion& a, const Quaternion& b, float t) {
  const float sign = Dot(a, b) < 0 ? -1.0f : 1.0f;
  const Quaternion q = {a.x + (sign * b.x - a.x) * t, a.y + (sign * b.y - a.y) * t, a.z + (sign * b.z - a.z) * t,
                        a.w + (sign * b.w - a.w) * t};
  return Normalized(q);
}

// Spherical linear interpolation the short way round (glTF's LINEAR rotation).
inline Quaternion Slerp(const Quaternion& a, const Quaternion& b, float t) {
  float cosine = Dot(a, b);
  const float sign = cosine < 0 ? -1.0f : 1.0f;
  cosine *= sign;
  if (cosine > 0.9995f) return Nlerp(a, b, t);
  const float angle = std::acos(cosine);
  const float inverse_sine = 1.0f / std::sin(angle);
  const float wa = std::sin((1 - t) * angle) * inverse_sine;
  const float wb = sign * std::sin(t * angle) * inverse_sine;
  return {wa * a.x + wb * b.x, wa * a.y + wb * b.y, wa * a.z + wb * b.z, wa * a.w + wb * b.w};
}

// The matrix of a transform.
inline Float4x4 ToMatrix(const Transform& t) {
  const Quaternion& q = t.rotation;
  const float xx = q.x * q.x, yy = q.y * q.y, zz = q.z * q.z;
  const float xy = q.x * q.y, xz = q.x * q.z, yz = q.y * q.z;
  const float wx = q.w * q.x, wy = q.w * q.y, wz = q.w * q.z;
  Float4x4 m;
  m.m[0] = (1 - 2 * (yy + zz)) * t.scale.x;
  m.m[1] = 2 * (xy + wz) * t.scale.x;
  m.m[2] = 2 * (xz - wy) * t.scale.x;
  m.m[3] = 0;
  m.m[4] = 2 * (xy - wz) * t.scale.y;
  m.m[5] = (1 - 2 * (xx + zz)) * t.scale.y;
  m.m[6] = 2 * (yz + wx) * t.scale.y;
  m.m[7] = 0;
  m.m[8] = 2 * (xz + wy) * t.scale.z;
  m.m[9] = 2 * (yz - wx) * t.scale.z;
  m.m[10] = (1 - 2 * (xx + yy)) * t.scale.z;
  m.m[11] = 0;
  m.m[12] = t.translation.x;
  m.m[13] = t.translation.y;
  m.m[14] = t.translation.z;
  m.m[15] = 1;
  return m;
}

// a * b for affine matrices (the last rows are (0, 0, 0, 1)).
inline Float4x4 MultiplyAffine(const Float4x4& a, const Float4x4& b) {
  Float4x4 r;
  for (int c = 0; c < 4; ++c) {
    for (int row = 0; row < 3; ++row) {
      r.m[4 * c + row] = a.m[row] * b.m[4 * c] + a.m[4 + row] * b.m[4 * c + 1] + a.m[8 + row] * b.m[4 * c + 2] +
                         (c == 3 ? a.m[12 + row] : 0.0f);
    }
    r.m[4 * c + 3] = c == 3 ? 1.0f : 0.0f;
  }
  return r;
}

inline Float3 TransformPoint(const Float4x4& m, const Float3& p) {
  return {m.m[0] * p.x + m.m[4] * p.y + m.m[8] * p.z + m.m[12], m.m[1] * p.x + m.m[5] * p.y + m.m[9] * p.z + m.m[13],
          m.m[2] * p.x + m.m[6] * p.y + m.m[10] * p.z + m.m[14]};
}

// A unit normal packed as three signed 10-bit components (x in the lowest
// bits), the layout of OpenGL's GL_INT_2_10_10_10_REV with normalization.
inline uint32_t PackNormal(float x, float y, float z) {
  auto component = [](float v) {
    const float clamped = v < -1.0f ? -1.0f : (v > 1.0f ? 1.0f : v);
    return static_cast<uint32_t>(static_cast<int32_t>(std::lrint(clamped * 511.0f)) & 0x3ff);
  };
  return component(x) | (component(y) << 10) | (component(z) << 20);
}

inline Float3 UnpackNormal(uint32_t packed) {
  auto component = [](uint32_t bits) {
    const int32_t value = static_cast<int32_t>(bits << 22) >> 22;
    const float v = static_cast<float>(value) / 511.0f;
    return v < -1.0f ? -1.0f : v;
  };
  return {component(packed), component(packed >> 10), component(packed >> 20)};
}

}  // namespace rigcook::runtime
