// The glTF reader plugin: .gltf and .glb, Draco-compressed or not.
#include "read_gltf.h"

RIGCOOK_PLUGIN(rigcook::gltf::ReadGltf, nullptr, nullptr)
