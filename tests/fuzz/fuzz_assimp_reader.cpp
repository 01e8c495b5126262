// The Assimp reader on arbitrary bytes, written without a known extension so
// that Assimp picks the format from the content. It must return a valid scene
// or an error, never crash or hang: Assimp runs in a child process (5 s here),
// whose crashes and runaway allocations are errors for the input. scripts/
// fuzz.sh lets that child allocate past libFuzzer's usual limit, for the
// child's own limit to decide.
#include "fuzz_support.h"
#include "read_assimp.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = rigcook::fuzz::WriteInput(data, size, "input.model");
  rigcook::plugin::Host host(nullptr);
  const rigcook::plugin::Options options = {{"max_input_bytes", "16777216"}, {"max_seconds", "5"}};
  rigcook::StatusOr<rigcook::Scene> scene = rigcook::assimp::ReadAssimp(path, options, host);
  if (scene.ok() && !scene->Validate().ok()) __builtin_trap();  // the reader promises a valid scene
  return 0;
}
