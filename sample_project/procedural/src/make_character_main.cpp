// rigcook-make-character: writes the procedural test character as one glTF file
// (buffer embedded as a base64 data URI) and, on request, the static body as OBJ.
//
//   rigcook-make-character OUT.gltf [--segments N] [--no-normals] [--static OUT.obj]
//
// Exit status 0 on success; otherwise one error line on stderr and status 1.
#include <charconv>
#include <cstdio>
#include <fstream>
#include <optional>
#include <string>

#include "rigcook/procedural/test_character.h"

namespace {

constexpr const char* kUsage =
    "usage: rigcook-make-character OUT.gltf [--segments N] [--no-normals] [--static OUT.obj]\n"
    "  --segments N      vertices around each limb ring, 3 to 256 (default 12)\n"
    "  --no-normals      omit the NORMAL attribute\n"
    "  --static OUT.obj  also write the static (unskinned) body as OBJ\n";

struct Arguments {
  std::string gltf_path;
  std::string static_obj_path;  // empty: none
  rigcook::procedural::TestCharacterOptions options;
  bool help = false;
};

std::optional<int> ParseInteger(const std::string& text) {
  int value = 0;
  const char* end = text.data() + text.size();
  const auto [stop, error] = std::from_chars(text.data(), end, value);
  if (error != std::errc() || stop != end) return std::nullopt;
  return value;
}

// Fills `arguments`; on a usage error returns false with the reason in *error.
bool ParseArguments(int argc, char** argv, Arguments& arguments, std::string* error) {
  for (int i = 1; i < argc; ++i) {
    const std::string argument = argv[i];
    const bool has_value = i + 1 < argc;
    if (argument == "--help" || argument == "-h") {
      arguments.help = true;
    } else if (argument == "--no-normals") {
      arguments.options.with_normals = false;
    } else if (argument == "--segments" || argument == "--static") {
      if (!has_value) {
        *error = argument + " needs a value";
        return false;
      }
      const std::string value = argv[++i];
      if (argument == "--static") {
        arguments.static_obj_path = value;
        continue;
      }
      const std::optional<int> segments = ParseInteger(value);
      if (!segments || *segments < rigcook::procedural::kMinRingSegments ||
          *segments > rigcook::procedural::kMaxRingSegments) {
        *error = "--segments needs an integer from " +
                 std::to_string(rigcook::procedural::kMinRingSegments) + " to " +
                 std::to_string(rigcook::procedural::kMaxRingSegments) + ", got '" + value + "'";
        return false;
      }
      arguments.options.ring_segments = *segments;
    } else if (!argument.empty() && argument[0] == '-') {
      *error = "unknown option '" + argument + "'";
      return false;
    } else if (arguments.gltf_path.empty()) {
      arguments.gltf_path = argument;
    } else {
      *error = "one output path expected, got '" + arguments.gltf_path + "' and '" + argument + "'";
      return false;
    }
  }
  if (!arguments.help && arguments.gltf_path.empty()) {
    *error = "missing the output path OUT.gltf";
    return false;
  }
  return true;
}

bool WriteText(const std::string& path, const std::string& text, std::string* error) {
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  file.write(text.data(), static_cast<std::streamsize>(text.size()));
  file.close();
  if (!file) {
    *error = "cannot write '" + path + "' (check that its folder exists and is writable)";
    return false;
  }
  return true;
}

int Fail(const std::string& message) {
  std::fprintf(stderr, "rigcook-make-character: error: %s (run with --help for usage)\n",
               message.c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  Arguments arguments;
  std::string error;
  if (!ParseArguments(argc, argv, arguments, &error)) return Fail(error);
  if (arguments.help) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  if (!rigcook::procedural::WriteTestCharacter(arguments.options, arguments.gltf_path, &error)) {
    return Fail(error);
  }
  std::printf("wrote %s\n", arguments.gltf_path.c_str());
  if (!arguments.static_obj_path.empty()) {
    const std::string obj = rigcook::procedural::MakeStaticBodyObj(arguments.options.ring_segments);
    if (!WriteText(arguments.static_obj_path, obj, &error)) return Fail(error);
    std::printf("wrote %s\n", arguments.static_obj_path.c_str());
  }
  return 0;
}
