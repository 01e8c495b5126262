// The Assimp reader: FBX, Collada, X, Blend, 3DS and the other formats Assimp
// opens, into the scene model, brought to glTF's conventions.
//
// - Meshes become triangle primitives (points and lines are dropped); a node's
//   meshes become one mesh's primitives. Positions, normals (computed when
//   missing), the first texture-coordinate set (v flipped to glTF's top-left
//   origin) and triangles are kept; other attributes are reported and dropped.
// - The node hierarchy is kept, each transform as translation, rotation and
//   scale (a matrix when it has shear and no clip moves it). FBX pivot helper
//   nodes are folded into one transform each.
// - Skins: a mesh's bones are joints (found by name among the nodes), their
//   offset matrices the inverse bind matrices; nodes between two bones join the
//   skin so the joints form whole chains. Weights per vertex are reduced to the
//   4 largest and normalized, with a warning naming how many vertices changed.
//   Meshes of a skinned node without bones go on a static child node.
// - Animations: every node channel, keys as given (ticks converted to seconds,
//   LINEAR), rotations as unit quaternions; clips starting before 0 s are
//   shifted to start at 0. Morph and mesh animations are reported and dropped.
// - Materials: base colour (diffuse colour, opacity) and the diffuse or base
//   colour texture (embedded, or a PNG/JPEG file in the asset's folder) on
//   primitives that have texture coordinates; double-sidedness. Nothing else
//   is passed on, so every material is valid glTF.
// - Units and axes: FBX's UnitScaleFactor (centimetres by default) and its up,
//   front and coordinate axes are applied at the root, so the scene is in
//   metres, +Y up and right-handed after the node transforms; Collada's unit
//   and up axis and X's left-handed frame are converted by Assimp itself.
//
// Files are opened only inside the asset's folder (a referenced texture or
// .mtl outside it is refused), and every file read is bounded by the option
// "max_input_bytes" (default 2 GiB), as is their total. Assimp runs in a child
// process, the helper rigcook_assimp_import (isolated_import.h), with 8 GiB of
// data and "max_seconds" (default 300): a crash, a runaway allocation or a
// hang in it is an error for that file.
#pragma once

#include <string>

#include "rigcook/plugin_sdk.h"
#include "rigcook/scene.h"
#include "rigcook/status.h"

namespace rigcook::assimp {

// Options: "max_input_bytes", "max_seconds", and "helper" (the import
// helper's path; by default rigcook_assimp_import beside the plugin).
StatusOr<Scene> ReadAssimp(const std::string& path, const plugin::Options& options, plugin::Host& host);


}  // namespace rigcook::assimp
