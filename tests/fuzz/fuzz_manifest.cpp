// Cook manifests on arbitrary text: parsed or refused, never a crash; names
// of accepted variants are safe file names.
#include "fuzz_support.h"
#include "rigcook/cook.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = rigcook::fuzz::WriteInput(data, size, "manifest.json");
  rigcook::Reporter reporter;
  rigcook::StatusOr<rigcook::Manifest> manifest = rigcook::ReadManifest(path, reporter);
  if (!manifest.ok()) return 0;
  for (const rigcook::ManifestVariant& variant : manifest->variants) {
    if (variant.name.find('/') != std::string::npos || variant.name == "..") __builtin_trap();
  }
  return 0;
}
