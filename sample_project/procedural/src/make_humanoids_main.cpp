// rigcook-make-humanoids: writes the procedural reference humanoid (skinned,
// animated glTF and landmarks) and its body variants (OBJ, landmarks, ground
// truth) into one folder.
//
//   rigcook-make-humanoids OUT_DIR [--reference-cell-size M] [--variants a,b,c]
//                          [--variant-cell-size M] [--no-reference]
//
// Exit status 0 on success; otherwise one error line on stderr and status 1.
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

#include "rigcook/procedural/humanoid.h"

namespace {

namespace hp = rigcook::procedural;

std::string Usage() {
  std::string presets;
  for (const std::string& name : hp::BodyWarpNames())
    presets += (presets.empty() ? "" : ",") + name;
  char text[1500];
  std::snprintf(
      text, sizeof(text),
      "usage: rigcook-make-humanoids OUT_DIR [--reference-cell-size M] [--variants a,b,c]\n"
      "                              [--variant-cell-size M] [--no-reference]\n"
      "  --reference-cell-size M  surface-nets cell of the reference, metres (default %g)\n"
      "  --variants a,b,c         body variants to write (default all; an empty list\n"
      "                           writes none), from: %s\n"
      "  --variant-cell-size M    surface-nets cell of the variants, metres (default %g)\n"
      "  --no-reference           write the variants only\n"
      "Cell sizes range from %g m (about 140k vertices) to %g m (about 900); the\n"
      "meshes are closed genus-0 manifolds up to 4 cm (reference) and 3.5 cm (variants).\n"
      "Writes OUT_DIR/reference.gltf, reference.landmarks.json and per variant\n"
      "NAME.obj, NAME.landmarks.json, NAME.truth.json.\n",
      hp::kDefaultReferenceCellSize_m, presets.c_str(), hp::kDefaultVariantCellSize_m,
      hp::kMinCellSize_m, hp::kMaxCellSize_m);
  return text;
}

struct Arguments {
  std::string out_dir;
  hp::HumanoidFilesOptions options;
  bool help = false;
};

std::optional<double> ParseNumber(const std::string& text) {
  if (text.empty()) return std::nullopt;
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size()) return std::nullopt;
  return value;
}

std::vector<std::string> SplitList(const std::string& text) {
  std::vector<std::string> items;
  size_t start = 0;
  while (start <= text.size() && !text.empty()) {
    const size_t comma = text.find(',', start);
    const size_t end = comma == std::string::npos ? text.size() : comma;
    if (end > start) items.push_back(text.substr(start, end - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return items;
}

// Fills `arguments`; on a usage error returns false with the reason in *error.
bool ParseArguments(int argc, char** argv, Arguments& arguments, std::string* error) {
  for (int i = 1; i < argc; ++i) {
    const std::string argument = argv[i];
    if (argument == "--help" || argument == "-h") {
      arguments.help = true;
      continue;
    }
    if (argument == "--no-reference") {
      arguments.options.write_reference = false;
      continue;
    }
    if (argument == "--reference-cell-size" || argument == "--variant-cell-size" ||
        argument == "--variants") {
      if (i + 1 >= argc) {
        *error = argument + " needs a value";
        return false;
      }
      const std::string value = argv[++i];
      if (argument == "--variants") {
        arguments.options.variants = SplitList(value);
        continue;
      }
      const std::optional<double> cell_size_m = ParseNumber(value);
      if (!cell_size_m ||
          !(*cell_size_m >= hp::kMinCellSize_m && *cell_size_m <= hp::kMaxCellSize_m)) {
        *error = argument + " needs a number of metres from " + std::to_string(hp::kMinCellSize_m) +
                 " to " + std::to_string(hp::kMaxCellSize_m) + ", got '" + value + "'";
        return false;
      }
      (argument == "--reference-cell-size" ? arguments.options.reference_meshing
                                           : arguments.options.variant_meshing)
          .cell_size_m = *cell_size_m;
    } else if (!argument.empty() && argument[0] == '-') {
      *error = "unknown option '" + argument + "'";
      return false;
    } else if (arguments.out_dir.empty()) {
      arguments.out_dir = argument;
    } else {
      *error = "one output folder expected, got '" + arguments.out_dir + "' and '" + argument + "'";
      return false;
    }
  }
  if (!arguments.help && arguments.out_dir.empty()) {
    *error = "missing the output folder OUT_DIR";
    return false;
  }
  return true;
}

int Fail(const std::string& message) {
  std::fprintf(stderr, "rigcook-make-humanoids: error: %s (run with --help for usage)\n",
               message.c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  Arguments arguments;
  std::string error;
  if (!ParseArguments(argc, argv, arguments, &error)) return Fail(error);
  if (arguments.help) {
    std::fputs(Usage().c_str(), stdout);
    return 0;
  }
  if (!hp::WriteHumanoidFiles(arguments.options, arguments.out_dir, &error)) return Fail(error);
  if (arguments.options.write_reference) {
    std::printf("wrote %s/reference.gltf and reference.landmarks.json\n", arguments.out_dir.c_str());
  }
  for (const std::string& name : arguments.options.variants) {
    std::printf("wrote %s/%s.obj, .landmarks.json and .truth.json\n", arguments.out_dir.c_str(),
                name.c_str());
  }
  return 0;
}
