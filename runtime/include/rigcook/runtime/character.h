// rigcook/runtime/character.h: a cooked character as the runtime plays it,
// and the loader that builds one from a cooked .glb.
//
// Everything here is immutable once loaded: the skeleton (joints in
// depth-first order, parents before children), the clips (keys per track,
// contiguous, sampled forward with a cursor), and the skinned mesh (one
// compact vertex stream for all primitives). Jobs (jobs.h, skinning_job.h)
// read them; instances own only their per-frame buffers.
//
// The loader accepts what SPEC.md's output contract describes: a GLB with one
// skin, every primitive of the skinned mesh Draco-compressed with POSITION,
// NORMAL, JOINTS_0 and WEIGHTS_0, clips of float keys on the skin's joints. It
// refuses anything else with a LoadStatus and a message naming the object,
// and never crashes on malformed bytes: every count, offset and index is
// checked against the buffers before use.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "rigcook/runtime/math.h"
#include "rigcook/runtime/span.h"

namespace rigcook::runtime {

// ------------------------------------------------------------------ skeleton

class Skeleton {
 public:
  int joint_count() const { return static_cast<int>(parents_.size()); }
  // Parent joint of each joint, -1 for a root; parents come before children.
  Span<const int16_t> parents() const { return parents_; }
  Span<const std::string> names() const { return names_; }
  Span<const Transform> rest_pose() const { return rest_pose_; }
  // For a root joint: the world matrix of the scene nodes above it, at rest.
  // Identity for other joints.
  Span<const Float4x4> root_parents() const { return root_parents_; }
  // Index of the joint with this name, or -1.
  int Find(const std::string& name) const;

 private:
  friend class CharacterLoader;
  std::vector<int16_t> parents_;
  std::vector<std::string> names_;
  std::vector<Transform> rest_pose_;
  std::vector<Float4x4> root_parents_;
};

// ------------------------------------------------------------------ animation

enum class Interpolation : uint8_t { kStep, kLinear, kCubicSpline };
enum class TrackPath : uint8_t { kTranslation, kRotation, kScale };

// One animated property of one joint. Keys: `key_count` times (ascending)
// from times()[time_offset]; values from values()[value_offset], 3 or 4 floats
// per key, and for kCubicSpline three such groups per key (in-tangent, value,
// out-tangent), as glTF stores them.
struct Track {
  int16_t joint = 0;
  TrackPath path = TrackPath::kTranslation;
  Interpolation interpolation = Interpolation::kLinear;
  uint32_t key_count = 0;
  uint32_t time_offset = 0;
  uint32_t value_offset = 0;
};

class Animation {
 public:
  const std::string& name() const { return name_; }
  // Time of the last key; clips are sampled over [0, duration_s].
  float duration_s() const { return duration_s_; }
  Span<const Track> tracks() const { return tracks_; }
  Span<const float> times() const { return times_; }
  Span<const float> values() const { return values_; }
  // Joints of the skeleton it was loaded for (tracks never name others).
  int joint_count() const { return joint_count_; }

 private:
  friend class CharacterLoader;
  std::string name_;
  float duration_s_ = 0;
  int joint_count_ = 0;
  std::vector<Track> tracks_;
  std::vector<float> times_;
  std::vector<float> values_;
};

// ---------------------------------------------------------------- skinned mesh

// A vertex as the skinning job reads it: 32 bytes, so a cache line holds two.
// The normal is packed 10:10:10 (PackNormal); joints index the skeleton (at
// most 256 joints); weights are fractions of 65535 and sum to exactly 65535.
struct SkinVertex {
  float position[3];
  uint32_t normal;
  uint8_t joints[4];
  uint16_t weights[4];
  uint32_t reserved;
};
static_assert(sizeof(SkinVertex) == 32, "SkinVertex is 32 bytes");

// A vertex as the skinning job writes it: 16 bytes, the position and the packed
// normal, ready for a GPU vertex buffer (the normal as GL_INT_2_10_10_10_REV).
struct alignas(16) SkinnedVertex {
  float position[3];
  uint32_t normal;
};
static_assert(sizeof(SkinnedVertex) == 16, "SkinnedVertex is 16 bytes");

// A range of the index stream drawn with one material colour.
struct MeshPart {
  uint32_t first_index = 0;
  uint32_t index_count = 0;
  float base_color[4] = {1, 1, 1, 1};
};

class SkinnedMesh {
 public:
  Span<const SkinVertex> vertices() const { return vertices_; }
  Span<const uint32_t> indices() const { return indices_; }  // 3 per triangle
  Span<const MeshPart> parts() const { return parts_; }
  // One per skeleton joint (skeleton order); identity for joints outside the skin.
  Span<const Float4x4> inverse_bind_matrices() const { return inverse_bind_matrices_; }
  // The bind pose's bounding box.
  const Float3& bounds_min() const { return bounds_min_; }
  const Float3& bounds_max() const { return bounds_max_; }

 private:
  friend class CharacterLoader;
  std::vector<SkinVertex> vertices_;
  std::vector<uint32_t> indices_;
  std::vector<MeshPart> parts_;
  std::vector<Float4x4> inverse_bind_matrices_;
  Float3 bounds_min_, bounds_max_;
};

// --------------------------------------------------------------------- loading

struct Character {
  Skeleton skeleton;
  std::vector<Animation> animations;
  SkinnedMesh mesh;
};

enum class LoadStatus {
  kOk,
  kNotGlb,          // bad magic, version or chunk layout
  kTruncated,       // a length or offset points past the end of the bytes
  kBadJson,         // the JSON chunk does not parse or has the wrong types
  kOutsideContract, // valid glTF, but not what rigcook cooks (no skin, no Draco...)
  kBadData,         // an accessor, index or Draco stream is inconsistent
  kTooLarge,        // counts beyond the runtime's limits
};

const char* ToString(LoadStatus status);

struct LoadResult {
  LoadStatus status = LoadStatus::kOk;
  std::string message;  // what failed and where; empty on success
  bool ok() const { return status == LoadStatus::kOk; }
};

// Builds *character from the bytes of a cooked .glb. On failure *character is
// left empty. Cost: Draco decoding dominates (a few ms for 10k vertices).
LoadResult LoadCharacter(Span<const uint8_t> glb, Character* character);

// Reads the file and loads it; the message names the file.
LoadResult LoadCharacterFile(const std::string& path, Character* character);

}  // namespace rigcook::runtime
