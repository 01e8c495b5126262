// The Assimp reader plugin: rigcook::assimp::ReadAssimp behind the plugin C ABI.
#include "read_assimp.h"
#include "rigcook/plugin_sdk.h"

RIGCOOK_PLUGIN(rigcook::assimp::ReadAssimp, nullptr, nullptr)
