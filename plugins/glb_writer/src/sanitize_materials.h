// Valid glTF materials, textures and samplers from the JSON readers pass
// through, so that no output fails the validator for what a source got wrong.
//
// Each material keeps its core glTF properties when they have the right type
// and range (name, pbrMetallicRoughness with its factors and textures, normal,
// occlusion and emissive textures and factors, alphaMode, alphaCutoff,
// doubleSided); anything else is dropped and reported. A texture reference is
// kept when its index names a texture and it reads TEXCOORD_0 (the only set
// the writer carries). Material extensions are kept when they are objects
// naming no texture (a texture in an extension may need a tangent space or a
// texture-coordinate set the output lacks); a texture reference's
// KHR_texture_transform is kept when it is an object without its own texCoord.
// Primitives without TEXCOORD_0 whose material has textures get a copy of the
// material without them, appended after the others.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "rigcook/scene.h"

namespace rigcook::glb {

struct SanitizedMaterials {
  nlohmann::json materials = nlohmann::json::array();
  nlohmann::json textures = nlohmann::json::array();
  nlohmann::json samplers = nlohmann::json::array();
  // Per source material: the index of its copy without textures, for
  // primitives without TEXCOORD_0 (the material's own index when it has none).
  std::vector<int> untextured;
  // (object, what was done): ("materials 2", "baseColorFactor is not 4 numbers from 0 to 1; dropped")
  std::vector<std::pair<std::string, std::string>> repairs;
};

SanitizedMaterials SanitizeMaterials(const Scene& scene);

}  // namespace rigcook::glb
