// test_character.cpp: the procedural test character of test_character.h.
//
// The model is assembled in this order, one section each: double-precision math,
// the skeleton's bind pose, the body parts (tubes) with their skin influences, the
// glTF buffer, mesh, nodes, skin and animations, and the OBJ text of the static
// body. All geometry is computed in double and stored as float at the end.
#include "rigcook/procedural/test_character.h"

#include "gltf_buffer_writer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <initializer_list>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace rigcook::procedural {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRadiansPerDegree = kPi / 180.0;

// ------------------------------------------------------------------------- math

struct Vector3 {
  double x = 0, y = 0, z = 0;
};

Vector3 operator+(const Vector3& a, const Vector3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
Vector3 operator-(const Vector3& a, const Vector3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
Vector3 operator*(double s, const Vector3& v) { return {s * v.x, s * v.y, s * v.z}; }
double Dot(const Vector3& a, const Vector3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
Vector3 Cross(const Vector3& a, const Vector3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
Vector3 Normalized(const Vector3& v) { return (1.0 / std::sqrt(Dot(v, v))) * v; }

// x, y, z, w; unit length when it is a rotation.
struct Quaternion {
  double x = 0, y = 0, z = 0, w = 1;
};

Quaternion Multiply(const Quaternion& a, const Quaternion& b) {
  // clang-format off
  return {a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
          a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
          a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w,
          a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z};
  // clang-format on
}
Quaternion Conjugate(const Quaternion& q) { return {-q.x, -q.y, -q.z, q.w}; }

Quaternion AxisAngle(const Vector3& unit_axis, double angle_rad) {
  const double s = std::sin(0.5 * angle_rad);
  return {s * unit_axis.x, s * unit_axis.y, s * unit_axis.z, std::cos(0.5 * angle_rad)};
}

// Time derivative of AxisAngle(unit_axis, angle) while the angle changes at
// angle_rate_rad_per_s (not a unit quaternion).
Quaternion AxisAngleDerivative(const Vector3& unit_axis, double angle_rad,
                               double angle_rate_rad_per_s) {
  const double c = 0.5 * angle_rate_rad_per_s * std::cos(0.5 * angle_rad);
  return {c * unit_axis.x, c * unit_axis.y, c * unit_axis.z,
          -0.5 * angle_rate_rad_per_s * std::sin(0.5 * angle_rad)};
}

Vector3 Rotate(const Quaternion& q, const Vector3& v) {
  const Vector3 u = {q.x, q.y, q.z};
  const Vector3 t = 2.0 * Cross(u, v);
  return v + q.w * t + Cross(u, t);
}

using Matrix4 = std::array<double, 16>;  // column-major

Matrix4 TrsMatrix(const Vector3& t, const Quaternion& r, const Vector3& s) {
  const double xx = r.x * r.x, yy = r.y * r.y, zz = r.z * r.z;
  const double xy = r.x * r.y, xz = r.x * r.z, yz = r.y * r.z;
  const double wx = r.w * r.x, wy = r.w * r.y, wz = r.w * r.z;
  // clang-format off
  return {s.x * (1 - 2 * (yy + zz)), s.x * 2 * (xy + wz),       s.x * 2 * (xz - wy),       0,
          s.y * 2 * (xy - wz),       s.y * (1 - 2 * (xx + zz)), s.y * 2 * (yz + wx),       0,
          s.z * 2 * (xz + wy),       s.z * 2 * (yz - wx),       s.z * (1 - 2 * (xx + yy)), 0,
          t.x,                       t.y,                       t.z,                       1};
  // clang-format on
}

Matrix4 Multiply(const Matrix4& a, const Matrix4& b) {
  Matrix4 product{};
  for (int column = 0; column < 4; ++column) {
    for (int row = 0; row < 4; ++row) {
      double sum = 0;
      for (int k = 0; k < 4; ++k) sum += a[k * 4 + row] * b[column * 4 + k];
      product[column * 4 + row] = sum;
    }
  }
  return product;
}

// Inverse of a matrix whose last row is 0 0 0 1; the result's last row is exact.
Matrix4 AffineInverse(const Matrix4& m) {
  const auto at = [&m](int row, int column) { return m[column * 4 + row]; };
  const double c00 = at(1, 1) * at(2, 2) - at(1, 2) * at(2, 1);
  const double c01 = at(1, 2) * at(2, 0) - at(1, 0) * at(2, 2);
  const double c02 = at(1, 0) * at(2, 1) - at(1, 1) * at(2, 0);
  const double inverse_determinant = 1.0 / (at(0, 0) * c00 + at(0, 1) * c01 + at(0, 2) * c02);
  std::array<double, 9> inverse = {
      // row-major 3 by 3
      c00, at(0, 2) * at(2, 1) - at(0, 1) * at(2, 2), at(0, 1) * at(1, 2) - at(0, 2) * at(1, 1),
      c01, at(0, 0) * at(2, 2) - at(0, 2) * at(2, 0), at(0, 2) * at(1, 0) - at(0, 0) * at(1, 2),
      c02, at(0, 1) * at(2, 0) - at(0, 0) * at(2, 1), at(0, 0) * at(1, 1) - at(0, 1) * at(1, 0)};
  for (double& value : inverse) value *= inverse_determinant;
  Matrix4 result{};
  for (int row = 0; row < 3; ++row) {
    double translation = 0;
    for (int column = 0; column < 3; ++column) {
      result[column * 4 + row] = inverse[row * 3 + column];
      translation -= inverse[row * 3 + column] * m[12 + column];
    }
    result[12 + row] = translation;
  }
  result[15] = 1;
  return result;
}

// --------------------------------------------------------------------- skeleton

// Skin joint indices; node index = kFirstJointNode + joint.
enum Joint : int {
  kHips,
  kSpine,
  kChest,
  kNeck,
  kHead,
  kLeftShoulder,
  kLeftElbow,
  kLeftWrist,
  kRightShoulder,
  kRightElbow,
  kRightWrist,
  kLeftHip,
  kLeftKnee,
  kLeftAnkle,
  kRightHip,
  kRightKnee,
  kRightAnkle,
  kJointCount
};

constexpr int kCharacterRootNode = 0;
constexpr int kFirstJointNode = 1;
constexpr int kMeshNode = kFirstJointNode + kJointCount;

struct JointBindPose {
  const char* name;
  int parent;  // a Joint listed earlier, or -1 for hips (the child of character_root)
  Vector3 world_position_m;
  Quaternion world_rotation;
};
using Skeleton = std::array<JointBindPose, kJointCount>;

// The bind (T) pose in world space; character_root is the identity, so world
// space is also the mesh space.
Skeleton MakeSkeleton() {
  const Quaternion identity;
  const Quaternion spine_lean = AxisAngle({1, 0, 0}, 5 * kRadiansPerDegree);
  const Quaternion left_arm = AxisAngle({0, 0, 1}, -90 * kRadiansPerDegree);  // +Y to +X
  const Quaternion right_arm = AxisAngle({0, 0, 1}, 90 * kRadiansPerDegree);  // +Y to -X
  const Quaternion leg = AxisAngle({0, 0, 1}, 180 * kRadiansPerDegree);       // +Y to -Y
  return {{
      {"hips", -1, {0, 1.00, 0}, identity},
      {"spine", kHips, {0, 1.12, 0}, spine_lean},
      {"chest", kSpine, {0, 1.28, 0}, identity},
      {"neck", kChest, {0, 1.46, 0}, identity},
      {"head", kNeck, {0, 1.56, 0}, identity},
      {"l_shoulder", kChest, {0.17, 1.42, 0}, left_arm},
      {"l_elbow", kLeftShoulder, {0.44, 1.42, 0}, left_arm},
      {"l_wrist", kLeftElbow, {0.69, 1.42, 0}, left_arm},
      {"r_shoulder", kChest, {-0.17, 1.42, 0}, right_arm},
      {"r_elbow", kRightShoulder, {-0.44, 1.42, 0}, right_arm},
      {"r_wrist", kRightElbow, {-0.69, 1.42, 0}, right_arm},
      {"l_hip", kHips, {0.10, 0.94, 0}, leg},
      {"l_knee", kLeftHip, {0.10, 0.52, 0}, leg},
      {"l_ankle", kLeftKnee, {0.10, 0.09, 0}, leg},
      {"r_hip", kHips, {-0.10, 0.94, 0}, leg},
      {"r_knee", kRightHip, {-0.10, 0.52, 0}, leg},
      {"r_ankle", kRightKnee, {-0.10, 0.09, 0}, leg},
  }};
}

Quaternion ParentWorldRotation(const Skeleton& skeleton, int joint) {
  const int parent = skeleton[joint].parent;
  return parent < 0 ? Quaternion{} : skeleton[parent].world_rotation;
}
Vector3 ParentWorldPosition(const Skeleton& skeleton, int joint) {
  const int parent = skeleton[joint].parent;
  return parent < 0 ? Vector3{} : skeleton[parent].world_position_m;
}

Quaternion RestLocalRotation(const Skeleton& skeleton, int joint) {
  return Multiply(Conjugate(ParentWorldRotation(skeleton, joint)), skeleton[joint].world_rotation);
}
Vector3 RestLocalTranslation(const Skeleton& skeleton, int joint) {
  return Rotate(Conjugate(ParentWorldRotation(skeleton, joint)),
                skeleton[joint].world_position_m - ParentWorldPosition(skeleton, joint));
}

// The local rotation of `joint` once its bind-pose world rotation is turned by
// angle_rad about world_axis, its parent being in the bind pose; under a moving
// parent the turn follows the parent.
Quaternion TurnedLocalRotation(const Skeleton& skeleton, int joint, const Vector3& world_axis,
                               double angle_rad) {
  return Multiply(
      Multiply(Conjugate(ParentWorldRotation(skeleton, joint)), AxisAngle(world_axis, angle_rad)),
      skeleton[joint].world_rotation);
}
// Its time derivative while the angle changes at angle_rate_rad_per_s.
Quaternion TurnedLocalRotationDerivative(const Skeleton& skeleton, int joint,
                                         const Vector3& world_axis, double angle_rad,
                                         double angle_rate_rad_per_s) {
  return Multiply(Multiply(Conjugate(ParentWorldRotation(skeleton, joint)),
                           AxisAngleDerivative(world_axis, angle_rad, angle_rate_rad_per_s)),
                  skeleton[joint].world_rotation);
}

// ------------------------------------------------------------------- body parts

struct ProfileStation {
  double s_m;  // distance along the part's axis from its origin
  double radius_first_m;
  double radius_second_m;
};

// A straight tube: ring_count rings evenly spaced from the first station to the
// last, elliptical with radii interpolated linearly between stations, closed by a
// pole vertex beyond each end. Its vertices are weighted to the joints of `chain`.
struct BodyPart {
  int primitive;  // 0 body, 1 head
  Vector3 origin_m;
  Vector3 axis;                          // unit, from the first station to the last
  Vector3 first_direction;               // unit, perpendicular to axis; the second is axis x first
  std::vector<ProfileStation> stations;  // increasing s_m, at least 2
  int ring_count;                        // at least 2
  std::vector<int> chain;                // Joints, in increasing order along the axis
  double blend_half_width_m;             // of the linear weight blend around each joint
};

constexpr int kPrimitiveCount = 2;
constexpr std::array<const char*, kPrimitiveCount> kPrimitiveNames = {"body", "head"};

// Torso, left arm, right arm, left leg, right leg (primitive 0), head (primitive 1),
// every radius multiplied by radius_scale.
std::vector<BodyPart> MakeBodyParts(double radius_scale) {
  const Vector3 x = {1, 0, 0}, y = {0, 1, 0};
  const Vector3 minus_x = {-1, 0, 0}, minus_y = {0, -1, 0};
  // clang-format off
  const std::vector<ProfileStation> arm = {{0.00, 0.050, 0.050}, {0.06, 0.055, 0.055},
                                           {0.30, 0.042, 0.042}, {0.52, 0.032, 0.034},
                                           {0.57, 0.022, 0.042}, {0.66, 0.018, 0.038},
                                           {0.69, 0.010, 0.020}};
  const std::vector<ProfileStation> leg = {{0.00, 0.070, 0.075}, {0.08, 0.075, 0.080},
                                           {0.40, 0.050, 0.055}, {0.50, 0.048, 0.055},
                                           {0.62, 0.050, 0.058}, {0.86, 0.035, 0.040},
                                           {0.95, 0.040, 0.050}};
  std::vector<BodyPart> parts = {
      {0, {0, 0.88, 0}, y, x,
       {{0.00, 0.13, 0.090}, {0.07, 0.16, 0.100}, {0.20, 0.14, 0.090}, {0.32, 0.15, 0.095},
        {0.45, 0.18, 0.105}, {0.54, 0.19, 0.100}, {0.60, 0.12, 0.070}},
       16, {kHips, kSpine, kChest, kNeck}, 0.05},
      {0, {0.13, 1.42, 0}, x, y, arm, 18, {kChest, kLeftShoulder, kLeftElbow, kLeftWrist}, 0.05},
      {0, {-0.13, 1.42, 0}, minus_x, y, arm, 18,
       {kChest, kRightShoulder, kRightElbow, kRightWrist}, 0.05},
      {0, {0.10, 0.97, 0}, minus_y, x, leg, 24, {kHips, kLeftHip, kLeftKnee, kLeftAnkle}, 0.05},
      {0, {-0.10, 0.97, 0}, minus_y, x, leg, 24, {kHips, kRightHip, kRightKnee, kRightAnkle},
       0.05},
      // The head's blend zones are wide enough to overlap around the neck, where
      // vertices get three influences.
      {1, {0, 1.40, 0}, y, x,
       {{0.00, 0.045, 0.045}, {0.10, 0.045, 0.045}, {0.12, 0.070, 0.075}, {0.16, 0.090, 0.100},
        {0.22, 0.095, 0.105}, {0.27, 0.085, 0.095}, {0.31, 0.050, 0.055}, {0.32, 0.030, 0.030}},
       12, {kChest, kNeck, kHead}, 0.06},
  };
  // clang-format on
  for (BodyPart& part : parts) {
    for (ProfileStation& station : part.stations) {
      station.radius_first_m *= radius_scale;
      station.radius_second_m *= radius_scale;
    }
  }
  return parts;
}

ProfileStation InterpolateProfile(const std::vector<ProfileStation>& stations, double s_m) {
  size_t upper = 1;
  while (upper + 1 < stations.size() && stations[upper].s_m < s_m) ++upper;
  const ProfileStation& a = stations[upper - 1];
  const ProfileStation& b = stations[upper];
  const double t = std::clamp((s_m - a.s_m) / (b.s_m - a.s_m), 0.0, 1.0);
  return {s_m, a.radius_first_m + t * (b.radius_first_m - a.radius_first_m),
          a.radius_second_m + t * (b.radius_second_m - a.radius_second_m)};
}

struct Influence {
  int joint;
  double weight;
};

// Orders by decreasing weight, then increasing joint (a total order, so sorting is
// deterministic).
bool HeavierFirst(const Influence& a, const Influence& b) {
  return a.weight != b.weight ? a.weight > b.weight : a.joint < b.joint;
}

double Ramp(double s, double begin, double end) {
  return std::clamp((s - begin) / (end - begin), 0.0, 1.0);
}

// Skin influences at distance s_m along a part. Joint i of the chain owns the bone
// from its position to the next joint's; around every joint but the first the
// weight moves linearly from the previous owner to the next over
// +-blend_half_width_m. Returns at most 3 influences summing to 1, heaviest first.
std::vector<Influence> ChainInfluences(const BodyPart& part, const std::vector<double>& joint_s_m,
                                       double s_m) {
  const size_t last = part.chain.size() - 1;
  const double h = part.blend_half_width_m;
  std::vector<Influence> influences;
  double total = 0;
  for (size_t i = 0; i <= last; ++i) {
    const double rise = i == 0 ? 1.0 : Ramp(s_m, joint_s_m[i] - h, joint_s_m[i] + h);
    const double fall =
        i == last ? 1.0 : 1.0 - Ramp(s_m, joint_s_m[i + 1] - h, joint_s_m[i + 1] + h);
    const double weight = std::min(rise, fall);
    if (weight > 1e-6) {
      influences.push_back({part.chain[i], weight});
      total += weight;
    }
  }
  for (Influence& influence : influences) influence.weight /= total;
  std::sort(influences.begin(), influences.end(), HeavierFirst);
  return influences;
}

struct PrimitiveGeometry {
  std::vector<Vector3> positions_m;                // V
  std::vector<std::array<double, 2>> texcoords;    // V
  std::vector<std::vector<Influence>> influences;  // V, each heaviest first
  std::vector<uint32_t> indices;                   // 3T, counter-clockwise from outside
};

void AppendVertex(const Vector3& position_m, double u, double v, std::vector<Influence> influences,
                  PrimitiveGeometry& geometry) {
  geometry.positions_m.push_back(position_m);
  geometry.texcoords.push_back({u, v});
  geometry.influences.push_back(std::move(influences));
}

void AppendTriangle(uint32_t a, uint32_t b, uint32_t c, PrimitiveGeometry& geometry) {
  geometry.indices.insert(geometry.indices.end(), {a, b, c});
}

// Appends ring_count * ring_segments ring vertices (ring-major), then the pole
// before the first ring and the pole after the last, and their triangles.
void AppendBodyPart(const BodyPart& part, int ring_segments, const Skeleton& skeleton,
                    PrimitiveGeometry& geometry) {
  const Vector3 second_direction = Cross(part.axis, part.first_direction);
  const ProfileStation& first_station = part.stations.front();
  const ProfileStation& last_station = part.stations.back();
  const double s_first_pole_m = first_station.s_m - 0.5 * std::min(first_station.radius_first_m,
                                                                   first_station.radius_second_m);
  const double s_last_pole_m =
      last_station.s_m + 0.5 * std::min(last_station.radius_first_m, last_station.radius_second_m);
  std::vector<double> joint_s_m;
  for (int joint : part.chain) {
    joint_s_m.push_back(Dot(skeleton[joint].world_position_m - part.origin_m, part.axis));
  }
  const auto v_of = [&](double s_m) {
    return (s_m - s_first_pole_m) / (s_last_pole_m - s_first_pole_m);
  };

  const uint32_t first = static_cast<uint32_t>(geometry.positions_m.size());
  for (int ring = 0; ring < part.ring_count; ++ring) {
    const double s_m =
        first_station.s_m + (last_station.s_m - first_station.s_m) * ring / (part.ring_count - 1);
    const ProfileStation radii = InterpolateProfile(part.stations, s_m);
    const Vector3 center = part.origin_m + s_m * part.axis;
    for (int segment = 0; segment < ring_segments; ++segment) {
      const double fraction = static_cast<double>(segment) / ring_segments;
      const double angle_rad = 2 * kPi * fraction;
      const Vector3 position = center +
                               (radii.radius_first_m * std::cos(angle_rad)) * part.first_direction +
                               (radii.radius_second_m * std::sin(angle_rad)) * second_direction;
      AppendVertex(position, 1.0 - std::abs(1.0 - 2.0 * fraction), v_of(s_m),
                   ChainInfluences(part, joint_s_m, s_m), geometry);
    }
  }
  const uint32_t first_pole = first + static_cast<uint32_t>(part.ring_count * ring_segments);
  const uint32_t last_pole = first_pole + 1;
  for (double s_m : {s_first_pole_m, s_last_pole_m}) {
    AppendVertex(part.origin_m + s_m * part.axis, 0.5, v_of(s_m),
                 ChainInfluences(part, joint_s_m, s_m), geometry);
  }

  const auto ring_vertex = [&](int ring, int segment) {
    return first + static_cast<uint32_t>(ring * ring_segments + segment % ring_segments);
  };
  for (int ring = 0; ring + 1 < part.ring_count; ++ring) {
    for (int segment = 0; segment < ring_segments; ++segment) {
      const uint32_t a = ring_vertex(ring, segment), b = ring_vertex(ring, segment + 1);
      const uint32_t c = ring_vertex(ring + 1, segment + 1), d = ring_vertex(ring + 1, segment);
      AppendTriangle(a, b, c, geometry);
      AppendTriangle(a, c, d, geometry);
    }
  }
  const int last_ring = part.ring_count - 1;
  for (int segment = 0; segment < ring_segments; ++segment) {
    AppendTriangle(ring_vertex(0, segment + 1), ring_vertex(0, segment), first_pole, geometry);
    AppendTriangle(ring_vertex(last_ring, segment), ring_vertex(last_ring, segment + 1), last_pole,
                   geometry);
  }
}

std::array<PrimitiveGeometry, kPrimitiveCount> BuildPrimitives(double radius_scale,
                                                               int ring_segments,
                                                               const Skeleton& skeleton) {
  std::array<PrimitiveGeometry, kPrimitiveCount> primitives;
  for (const BodyPart& part : MakeBodyParts(radius_scale)) {
    AppendBodyPart(part, ring_segments, skeleton, primitives[part.primitive]);
  }
  return primitives;
}

// Area-weighted average of the incident triangles' normals, unit length (V).
std::vector<Vector3> VertexNormals(const PrimitiveGeometry& geometry) {
  std::vector<Vector3> normals(geometry.positions_m.size());
  for (size_t i = 0; i < geometry.indices.size(); i += 3) {
    const uint32_t a = geometry.indices[i], b = geometry.indices[i + 1],
                   c = geometry.indices[i + 2];
    const Vector3& pa = geometry.positions_m[a];
    const Vector3 twice_area_normal =
        Cross(geometry.positions_m[b] - pa, geometry.positions_m[c] - pa);
    for (uint32_t vertex : {a, b, c}) normals[vertex] = normals[vertex] + twice_area_normal;
  }
  for (Vector3& normal : normals) normal = Normalized(normal);
  return normals;
}

int ClampRingSegments(int ring_segments) {
  return std::clamp(ring_segments, kMinRingSegments, kMaxRingSegments);
}

// ------------------------------------------------------------------ glTF buffer


// -------------------------------------------------------------------- glTF mesh

struct EncodedInfluences {
  std::vector<uint8_t> joints_0;   // 4V
  std::vector<float> weights_0;    // 4V
  std::vector<uint16_t> joints_1;  // 4V when eight influences, else empty
  std::vector<float> weights_1;
};

constexpr double kExtraInfluenceWeight = 0.004;

// Eight influences for one vertex: its chain influences scaled down, plus
// kExtraInfluenceWeight on each of the first unused joints from a vertex-dependent
// start, heaviest first.
std::vector<Influence> WithExtraInfluences(const std::vector<Influence>& chain, size_t vertex) {
  const size_t extra_count = 8 - chain.size();
  std::vector<Influence> influences = chain;
  for (Influence& influence : influences)
    influence.weight *= 1.0 - kExtraInfluenceWeight * extra_count;
  for (int step = 0; influences.size() < 8; ++step) {
    const int joint = static_cast<int>((vertex * 5 + step) % kJointCount);
    const bool used = std::any_of(influences.begin(), influences.end(),
                                  [joint](const Influence& i) { return i.joint == joint; });
    if (!used) influences.push_back({joint, kExtraInfluenceWeight});
  }
  std::sort(influences.begin(), influences.end(), HeavierFirst);
  return influences;
}

EncodedInfluences EncodeInfluences(const std::vector<std::vector<Influence>>& per_vertex,
                                   const TestCharacterOptions& options) {
  EncodedInfluences encoded;
  const size_t slot_count = options.eight_influences ? 8 : 4;
  for (size_t vertex = 0; vertex < per_vertex.size(); ++vertex) {
    std::vector<Influence> slots = options.eight_influences
                                       ? WithExtraInfluences(per_vertex[vertex], vertex)
                                       : per_vertex[vertex];
    if (options.eight_influences && vertex % 2 == 1) std::reverse(slots.begin(), slots.end());
    slots.resize(slot_count, Influence{0, 0.0});
    const double target_sum = options.unnormalized_weights && vertex % 2 == 0 ? 0.8 : 1.0;
    std::vector<float> weights(slot_count);
    size_t heaviest = 0;
    double others_sum = 0;
    for (size_t slot = 0; slot < slot_count; ++slot) {
      weights[slot] = static_cast<float>(slots[slot].weight * target_sum);
      if (slots[slot].weight > slots[heaviest].weight) heaviest = slot;
    }
    for (size_t slot = 0; slot < slot_count; ++slot) {
      if (slot != heaviest) others_sum += weights[slot];
    }
    weights[heaviest] = static_cast<float>(target_sum - others_sum);
    for (size_t slot = 0; slot < slot_count; ++slot) {
      if (slot < 4) {
        encoded.joints_0.push_back(static_cast<uint8_t>(slots[slot].joint));
        encoded.weights_0.push_back(weights[slot]);
      } else {
        encoded.joints_1.push_back(static_cast<uint16_t>(slots[slot].joint));
        encoded.weights_1.push_back(weights[slot]);
      }
    }
  }
  return encoded;
}

std::vector<float> ToFloats(const std::vector<Vector3>& vectors) {
  std::vector<float> floats;
  floats.reserve(vectors.size() * 3);
  for (const Vector3& v : vectors) {
    floats.insert(floats.end(),
                  {static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z)});
  }
  return floats;
}

int AddIndices(const std::vector<uint32_t>& indices, size_t vertex_count, BufferWriter& buffer) {
  if (vertex_count <= 0xFFFF) {
    const std::vector<uint16_t> narrow(indices.begin(), indices.end());
    return buffer.AddAccessor(narrow, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_SCALAR,
                              TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
  }
  return buffer.AddAccessor(indices, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR,
                            TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
}

tinygltf::Primitive MakePrimitive(const PrimitiveGeometry& geometry, int material,
                                  const TestCharacterOptions& options, BufferWriter& buffer) {
  tinygltf::Primitive primitive;
  primitive.mode = TINYGLTF_MODE_TRIANGLES;
  primitive.material = material;
  std::map<std::string, int>& attributes = primitive.attributes;
  attributes["POSITION"] = buffer.AddFloats(ToFloats(geometry.positions_m), TINYGLTF_TYPE_VEC3,
                                            TINYGLTF_TARGET_ARRAY_BUFFER, true);
  if (options.with_normals) {
    attributes["NORMAL"] = buffer.AddFloats(ToFloats(VertexNormals(geometry)), TINYGLTF_TYPE_VEC3,
                                            TINYGLTF_TARGET_ARRAY_BUFFER, false);
  }
  std::vector<float> texcoords;
  for (const std::array<double, 2>& uv : geometry.texcoords) {
    texcoords.insert(texcoords.end(), {static_cast<float>(uv[0]), static_cast<float>(uv[1])});
  }
  attributes["TEXCOORD_0"] =
      buffer.AddFloats(texcoords, TINYGLTF_TYPE_VEC2, TINYGLTF_TARGET_ARRAY_BUFFER, false);
  const EncodedInfluences influences = EncodeInfluences(geometry.influences, options);
  attributes["JOINTS_0"] =
      buffer.AddAccessor(influences.joints_0, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                         TINYGLTF_TYPE_VEC4, TINYGLTF_TARGET_ARRAY_BUFFER);
  attributes["WEIGHTS_0"] = buffer.AddFloats(influences.weights_0, TINYGLTF_TYPE_VEC4,
                                             TINYGLTF_TARGET_ARRAY_BUFFER, false);
  if (options.eight_influences) {
    attributes["JOINTS_1"] =
        buffer.AddAccessor(influences.joints_1, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                           TINYGLTF_TYPE_VEC4, TINYGLTF_TARGET_ARRAY_BUFFER);
    attributes["WEIGHTS_1"] = buffer.AddFloats(influences.weights_1, TINYGLTF_TYPE_VEC4,
                                               TINYGLTF_TARGET_ARRAY_BUFFER, false);
  }
  primitive.indices = AddIndices(geometry.indices, geometry.positions_m.size(), buffer);
  return primitive;
}

tinygltf::Material MakeMaterial(const char* name, std::vector<double> base_color,
                                double roughness) {
  tinygltf::Material material;
  material.name = name;
  material.pbrMetallicRoughness.baseColorFactor = std::move(base_color);
  material.pbrMetallicRoughness.metallicFactor = 0.0;
  material.pbrMetallicRoughness.roughnessFactor = roughness;
  return material;
}

void AddMesh(const Skeleton& skeleton, const TestCharacterOptions& options, BufferWriter& buffer,
             tinygltf::Model& model) {
  model.materials.push_back(MakeMaterial("body_cloth", {0.24, 0.34, 0.62, 1.0}, 0.8));
  model.materials.push_back(MakeMaterial("head_skin", {0.86, 0.68, 0.56, 1.0}, 0.6));
  const std::array<PrimitiveGeometry, kPrimitiveCount> geometries =
      BuildPrimitives(1.0, ClampRingSegments(options.ring_segments), skeleton);
  tinygltf::Mesh mesh;
  mesh.name = "character";
  for (int primitive = 0; primitive < kPrimitiveCount; ++primitive) {
    mesh.primitives.push_back(MakePrimitive(geometries[primitive], primitive, options, buffer));
  }
  model.meshes.push_back(std::move(mesh));
}

// ------------------------------------------------------------- nodes and skin

std::vector<double> ToDoubles(const Vector3& v) { return {v.x, v.y, v.z}; }
std::vector<double> ToDoubles(const Quaternion& q) { return {q.x, q.y, q.z, q.w}; }

void AddNodes(const Skeleton& skeleton, const TestCharacterOptions& options,
              tinygltf::Model& model) {
  model.nodes.resize(kMeshNode + 1);
  tinygltf::Node& root = model.nodes[kCharacterRootNode];
  root.name = "character_root";
  root.translation = {0, 0, 0};
  root.rotation = {0, 0, 0, 1};
  root.scale = {1, 1, 1};
  for (int joint = 0; joint < kJointCount; ++joint) {
    tinygltf::Node& node = model.nodes[kFirstJointNode + joint];
    node.name = skeleton[joint].name;
    node.translation = ToDoubles(RestLocalTranslation(skeleton, joint));
    node.rotation = ToDoubles(RestLocalRotation(skeleton, joint));
    const int parent = skeleton[joint].parent;
    model.nodes[parent < 0 ? kCharacterRootNode : kFirstJointNode + parent].children.push_back(
        kFirstJointNode + joint);
  }
  tinygltf::Node& mesh_node = model.nodes[kMeshNode];
  mesh_node.name = "character_mesh";
  mesh_node.mesh = 0;
  mesh_node.skin = 0;

  tinygltf::Scene scene;
  scene.name = "character";
  scene.nodes.push_back(kCharacterRootNode);
  if (options.non_root_skinned_node) {
    root.children.push_back(kMeshNode);
  } else {
    scene.nodes.push_back(kMeshNode);
  }
  model.scenes.push_back(std::move(scene));
  model.defaultScene = 0;
}

Matrix4 LocalMatrix(const tinygltf::Node& node) {
  const std::vector<double>& t = node.translation;
  const std::vector<double>& r = node.rotation;
  const std::vector<double>& s = node.scale;
  return TrsMatrix(t.empty() ? Vector3{} : Vector3{t[0], t[1], t[2]},
                   r.empty() ? Quaternion{} : Quaternion{r[0], r[1], r[2], r[3]},
                   s.empty() ? Vector3{1, 1, 1} : Vector3{s[0], s[1], s[2]});
}

void AccumulateWorldMatrices(const tinygltf::Model& model, int node, const Matrix4& parent_world,
                             std::vector<Matrix4>& world) {
  world[node] = Multiply(parent_world, LocalMatrix(model.nodes[node]));
  for (int child : model.nodes[node].children)
    AccumulateWorldMatrices(model, child, world[node], world);
}

// Inverse bind matrices from the world matrices of the joint nodes as written, so
// that a reader composing the same TRS values gets the identity at rest.
void AddSkin(BufferWriter& buffer, tinygltf::Model& model) {
  std::vector<Matrix4> world(model.nodes.size());
  const Matrix4 identity = TrsMatrix({}, {}, {1, 1, 1});
  for (int root : model.scenes[0].nodes) AccumulateWorldMatrices(model, root, identity, world);
  tinygltf::Skin skin;
  skin.name = "character_skin";
  skin.skeleton = kFirstJointNode + kHips;
  std::vector<float> inverse_bind_matrices;
  for (int joint = 0; joint < kJointCount; ++joint) {
    skin.joints.push_back(kFirstJointNode + joint);
    for (double value : AffineInverse(world[kFirstJointNode + joint])) {
      inverse_bind_matrices.push_back(static_cast<float>(value));
    }
  }
  skin.inverseBindMatrices = buffer.AddFloats(inverse_bind_matrices, TINYGLTF_TYPE_MAT4, 0, false);
  model.skins.push_back(std::move(skin));
}

// ------------------------------------------------------------------- animations

void AppendValue(const Vector3& v, std::vector<float>& values) {
  values.insert(values.end(),
                {static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z)});
}
void AppendValue(const Quaternion& q, std::vector<float>& values) {
  values.insert(values.end(), {static_cast<float>(q.x), static_cast<float>(q.y),
                               static_cast<float>(q.z), static_cast<float>(q.w)});
}

// Shapes over one cycle, phase in [0, 1): a sine; a bend 0 -> 1 -> 0; the same bend
// half a cycle later (1 -> 0 -> 1).
double Cycle(double phase) { return std::sin(2 * kPi * phase); }
double Bend(double phase) { return 0.5 - 0.5 * std::cos(2 * kPi * phase); }
double BendLate(double phase) { return 0.5 + 0.5 * std::cos(2 * kPi * phase); }

// A joint turning about a world axis by amplitude_rad * shape(phase).
struct Swing {
  int joint;
  Vector3 world_axis;
  double amplitude_rad;
  double (*shape)(double phase);
};

// "walk": one 1 s cycle, 9 LINEAR keys, the last equal to the first.
std::vector<ChannelKeys> WalkChannels(const Skeleton& skeleton) {
  constexpr int kIntervals = 8;
  constexpr double kDuration_s = 1.0;
  constexpr double kDegree = kRadiansPerDegree;
  const Vector3 x = {1, 0, 0}, y = {0, 1, 0};
  const std::vector<Swing> swings = {
      {kHips, y, 4 * kDegree, Cycle},           {kLeftHip, x, -25 * kDegree, Cycle},
      {kRightHip, x, 25 * kDegree, Cycle},      {kLeftKnee, x, 30 * kDegree, Bend},
      {kRightKnee, x, 30 * kDegree, BendLate},  {kLeftShoulder, y, 20 * kDegree, Cycle},
      {kRightShoulder, y, 20 * kDegree, Cycle},
  };
  std::vector<ChannelKeys> channels;
  ChannelKeys bob{kHips, "translation", "LINEAR", {}, {}};
  const Vector3 hips_rest = RestLocalTranslation(skeleton, kHips);
  for (int key = 0; key <= kIntervals; ++key) {
    const double phase = static_cast<double>(key % kIntervals) / kIntervals;
    bob.times_s.push_back(static_cast<float>(kDuration_s * key / kIntervals));
    AppendValue(hips_rest + Vector3{0, 0.015 * std::cos(4 * kPi * phase), 0}, bob.values);
  }
  channels.push_back(std::move(bob));
  for (const Swing& swing : swings) {
    ChannelKeys keys{swing.joint, "rotation", "LINEAR", {}, {}};
    for (int key = 0; key <= kIntervals; ++key) {
      const double phase = static_cast<double>(key % kIntervals) / kIntervals;
      keys.times_s.push_back(static_cast<float>(kDuration_s * key / kIntervals));
      AppendValue(TurnedLocalRotation(skeleton, swing.joint, swing.world_axis,
                                      swing.amplitude_rad * swing.shape(phase)),
                  keys.values);
    }
    channels.push_back(std::move(keys));
  }
  return channels;
}

// "wave": 2 s; the right arm steps up (STEP), the forearm waves (CUBICSPLINE with
// exact derivatives as tangents), the head swells (LINEAR non-uniform scale).
std::vector<ChannelKeys> WaveChannels(const Skeleton& skeleton) {
  const Vector3 forward = {0, 0, 1};
  ChannelKeys raise{kRightShoulder, "rotation", "STEP", {0.0f, 0.25f, 1.0f, 1.75f, 2.0f}, {}};
  for (double angle_deg : {0.0, -60.0, -75.0, -60.0, 0.0}) {
    AppendValue(
        TurnedLocalRotation(skeleton, kRightShoulder, forward, angle_deg * kRadiansPerDegree),
        raise.values);
  }

  ChannelKeys wave{kRightElbow, "rotation", "CUBICSPLINE", {0.0f, 0.4f, 0.9f, 1.3f, 2.0f}, {}};
  for (float time_s : wave.times_s) {
    const double phase_rad = 2 * kPi * time_s;  // one wave per second
    const double angle_rad = -(30 + 25 * std::sin(phase_rad)) * kRadiansPerDegree;
    const double rate_rad_per_s = -25 * kRadiansPerDegree * 2 * kPi * std::cos(phase_rad);
    const Quaternion tangent =
        TurnedLocalRotationDerivative(skeleton, kRightElbow, forward, angle_rad, rate_rad_per_s);
    AppendValue(tangent, wave.values);
    AppendValue(TurnedLocalRotation(skeleton, kRightElbow, forward, angle_rad), wave.values);
    AppendValue(tangent, wave.values);
  }

  ChannelKeys swell{kHead, "scale", "LINEAR", {0.0f, 1.0f, 2.0f}, {}};
  for (const Vector3& scale : {Vector3{1, 1, 1}, Vector3{1.1, 1.2, 1.1}, Vector3{1, 1, 1}}) {
    AppendValue(scale, swell.values);
  }
  return {raise, wave, swell};
}

// ------------------------------------------------------------------ OBJ output

void AppendObjLine(const char* keyword, std::initializer_list<double> numbers, std::string& text) {
  text += keyword;
  for (double value : numbers) {
    char number[32];
    std::snprintf(number, sizeof(number), " %.6f", value);
    text += number;
  }
  text += '\n';
}

}  // namespace

tinygltf::Model MakeTestCharacter(const TestCharacterOptions& options) {
  const Skeleton skeleton = MakeSkeleton();
  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "rigcook procedural test character";
  BufferWriter buffer(model);
  AddNodes(skeleton, options, model);
  AddMesh(skeleton, options, buffer, model);
  AddSkin(buffer, model);
  AddAnimation("walk", WalkChannels(skeleton), kFirstJointNode, buffer, model);
  AddAnimation("wave", WaveChannels(skeleton), kFirstJointNode, buffer, model);
  return model;
}

bool WriteTestCharacter(const TestCharacterOptions& options, const std::string& path,
                        std::string* error) {
  const auto fail = [error](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  if (options.ring_segments < kMinRingSegments || options.ring_segments > kMaxRingSegments) {
    return fail("test character: ring_segments is " + std::to_string(options.ring_segments) +
                "; use a value from " + std::to_string(kMinRingSegments) + " to " +
                std::to_string(kMaxRingSegments));
  }
  if (path.empty()) return fail("test character: the output path is empty");
  if (path.size() >= 4 && path.compare(path.size() - 4, 4, ".glb") == 0) {
    return fail("test character: '" + path +
                "' names a .glb file, but the character is written as glTF JSON; use a .gltf path");
  }
  const tinygltf::Model model = MakeTestCharacter(options);
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToFile(&model, path, /*embedImages=*/true, /*embedBuffers=*/true,
                                   /*prettyPrint=*/true, /*writeBinary=*/false)) {
    return fail("test character: cannot write '" + path +
                "' (tinygltf could not open it; check that its folder exists and is writable)");
  }
  return true;
}

std::string MakeStaticBodyObj(int ring_segments) {
  const std::array<PrimitiveGeometry, kPrimitiveCount> geometries =
      BuildPrimitives(1.1, ClampRingSegments(ring_segments), MakeSkeleton());
  std::string text =
      "# rigcook procedural static body: the test character's parts 10% thicker, unskinned.\n"
      "# Metres, Y up, facing +Z, counter-clockwise faces.\n";
  size_t first_vertex = 1;
  for (int primitive = 0; primitive < kPrimitiveCount; ++primitive) {
    const PrimitiveGeometry& geometry = geometries[primitive];
    text += std::string("o ") + kPrimitiveNames[primitive] + "\n";
    for (const Vector3& p : geometry.positions_m) AppendObjLine("v", {p.x, p.y, p.z}, text);
    for (const std::array<double, 2>& uv : geometry.texcoords)
      AppendObjLine("vt", {uv[0], uv[1]}, text);
    for (const Vector3& n : VertexNormals(geometry)) AppendObjLine("vn", {n.x, n.y, n.z}, text);
    for (size_t i = 0; i < geometry.indices.size(); i += 3) {
      text += "f";
      for (size_t corner = 0; corner < 3; ++corner) {
        const std::string index = std::to_string(first_vertex + geometry.indices[i + corner]);
        text += " " + index + "/" + index + "/" + index;
      }
      text += "\n";
    }
    first_vertex += geometry.positions_m.size();
  }
  return text;
}

}  // namespace rigcook::procedural
