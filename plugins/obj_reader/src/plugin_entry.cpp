// The OBJ reader plugin: rigcook::obj::ReadObj behind the plugin C ABI.
#include "read_obj.h"
#include "rigcook/plugin_sdk.h"

RIGCOOK_PLUGIN(rigcook::obj::ReadObj, nullptr, nullptr)
