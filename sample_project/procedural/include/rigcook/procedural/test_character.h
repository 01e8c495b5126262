// rigcook/procedural/test_character.h: a small skinned, animated humanoid built
// in code, for tests and the demo.
//
// The character is assembled as a tinygltf::Model and written with tinygltf's own
// writer, so that it reaches rigcook's readers by a path independent of rigcook's
// writers. Everything is deterministic: the same options give the same bytes.
//
// Shape: about 1.73 m tall, Y up, facing +Z, in a T-pose, the character's left on
// +X. Six tubes of rings of `ring_segments` vertices, each closed by a pole vertex
// at both ends, so every part is a closed, consistently wound (counter-clockwise
// seen from outside) triangle surface; parts overlap where they meet rather than
// being welded. The mesh has two primitives with their own materials:
//   0 "body": torso, two arms, two legs (5 parts)
//   1 "head": neck and head (1 part)
// Each part has a fixed number of rings, so a primitive of P parts and R rings has
// R * ring_segments + 2 * P vertices and 2 * R * ring_segments triangles
// (T = 2V - 4P: every part is a topological sphere). At the default 12 segments:
// 1356 vertices, 2688 triangles, 17 joints.
//
// Attributes: POSITION (with min/max), NORMAL (optional; area-weighted smooth),
// TEXCOORD_0 (cylindrical: u runs 0 -> 1 -> 0 around each ring so that no seam
// vertices are needed, v runs along the part), JOINTS_0 as UNSIGNED_BYTE,
// WEIGHTS_0 as FLOAT, and optionally JOINTS_1 as UNSIGNED_SHORT / WEIGHTS_1.
// Each vertex is weighted to at most three joints of its part's chain, blended
// linearly across a zone of about 5 cm around each joint; unused slots hold
// joint 0 with weight 0.
//
// Nodes: 0 "character_root" (identity TRS, written explicitly), 1..17 the joints
// in skin order (hips, spine, chest, neck, head, l_shoulder, l_elbow, l_wrist,
// r_shoulder, r_elbow, r_wrist, l_hip, l_knee, l_ankle, r_hip, r_knee, r_ankle;
// hips is the child of character_root), 18 "character_mesh" (the skinned mesh
// node, no TRS). Joint scales are 1; the spine leans 5 degrees forward, the arm
// joints point their +Y down the arm and the leg joints point theirs down the leg,
// so several rest rotations are not identity. The skin's inverse bind matrices are
// the inverses of the joints' world bind matrices, its skeleton is hips.
//
// Animations (joint-local TRS keys):
//   "walk", 1 s, LINEAR: hips translation (bob) and rotation, l_hip/r_hip,
//          l_knee/r_knee and l_shoulder/r_shoulder rotations; last key = first key.
//   "wave", 2 s: r_shoulder rotation with STEP keys, r_elbow rotation with
//          CUBICSPLINE keys (in-tangent, unit value, out-tangent), head LINEAR
//          non-uniform scale.
//
// Usage:
//   rigcook::procedural::TestCharacterOptions options;
//   options.with_normals = false;  // the reader must compute them
//   std::string error;
//   if (!rigcook::procedural::WriteTestCharacter(options, "character.gltf", &error)) {
//     std::fprintf(stderr, "%s\n", error.c_str());
//   }
#pragma once

#include <tiny_gltf.h>

#include <string>

namespace rigcook::procedural {

inline constexpr int kMinRingSegments = 3;
inline constexpr int kMaxRingSegments = 256;

struct TestCharacterOptions {
  // Vertices around each ring, in [kMinRingSegments, kMaxRingSegments].
  int ring_segments = 12;
  // false: omit NORMAL (tests readers that must compute them).
  bool with_normals = true;
  // true: weights of every even-numbered vertex of each primitive are scaled by
  // 0.8, so they sum to 0.8 (tests renormalization; such a file is not valid glTF).
  bool unnormalized_weights = false;
  // true: also write JOINTS_1/WEIGHTS_1 (tests the keep-4-largest path). Every
  // vertex then has 8 influences: its chain weights scaled by 1 - 0.004 * extras
  // plus 0.004 on each of (8 - chain influences) other joints. Even-numbered
  // vertices list them by decreasing weight, odd-numbered ones by increasing
  // weight, so the largest four sit in JOINTS_0 or in JOINTS_1 respectively.
  bool eight_influences = false;
  // true: the skinned mesh node is a child of character_root, as real exports do
  // (the validator warns NODE_SKINNED_MESH_NON_ROOT); false: it is a scene root.
  bool non_root_skinned_node = true;
};

// Builds the character. ring_segments outside [kMinRingSegments, kMaxRingSegments]
// is clamped into that range. The model has one buffer (no uri) and one scene.
tinygltf::Model MakeTestCharacter(const TestCharacterOptions& options);

// Writes MakeTestCharacter(options) to `path` as glTF JSON with the buffer embedded
// as a base64 data URI (one self-contained file). Returns false and sets *error
// (when error is not null) for ring_segments out of range, a .glb path, or a file
// that cannot be written.
bool WriteTestCharacter(const TestCharacterOptions& options, const std::string& path,
                        std::string* error);

// A static (unskinned) body of the same layout as OBJ text: the character's parts
// with every radius 10% larger (a stockier build, so that rig cloning onto it is
// not an identity), objects "body" and "head", with v, vt, vn and v/vt/vn faces,
// counter-clockwise seen from outside. ring_segments is clamped as above.
std::string MakeStaticBodyObj(int ring_segments);

}  // namespace rigcook::procedural
