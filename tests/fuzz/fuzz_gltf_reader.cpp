// The glTF/GLB reader on arbitrary bytes: a .glb when they start with the GLB
// magic, a .gltf otherwise. It must return a scene or an error, never crash.
#include "fuzz_support.h"
#include "read_gltf.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const bool binary = size >= 4 && data[0] == 'g' && data[1] == 'l' && data[2] == 'T' && data[3] == 'F';
  const std::string path = rigcook::fuzz::WriteInput(data, size, binary ? "input.glb" : "input.gltf");
  rigcook::plugin::Host host(nullptr);
  const rigcook::plugin::Options options = {{"max_input_bytes", "16777216"}};
  rigcook::StatusOr<rigcook::Scene> scene = rigcook::gltf::ReadGltf(path, options, host);
  if (scene.ok() && !scene->Validate().ok()) __builtin_trap();  // the reader promises a valid scene
  return 0;
}
