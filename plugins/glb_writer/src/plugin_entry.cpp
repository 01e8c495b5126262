// The GLB writer plugin: Draco-compressed, skinned, animated binary glTF.
#include "write_glb.h"

RIGCOOK_PLUGIN(nullptr, nullptr, rigcook::glb::WriteGlb)
