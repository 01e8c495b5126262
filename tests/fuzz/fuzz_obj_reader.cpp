// The OBJ reader on arbitrary text: a scene or an error, never a crash.
#include "fuzz_support.h"
#include "read_obj.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = rigcook::fuzz::WriteInput(data, size, "input.obj");
  rigcook::plugin::Host host(nullptr);
  const rigcook::plugin::Options options = {{"max_input_bytes", "16777216"}};
  rigcook::StatusOr<rigcook::Scene> scene = rigcook::obj::ReadObj(path, options, host);
  if (scene.ok() && !scene->Validate().ok()) __builtin_trap();
  return 0;
}
