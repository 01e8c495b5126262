// File size at equal error: rigcook's writer beside Debian's draco_transcoder,
// gltf-transform's Draco and gltfpack, on the same inputs, in one run.
//
//   build/bin/rigcook_bench_size [--sample-dir build/sample_project/cooked] [--runs 20]
//   build/bin/rigcook_bench_size --runs 200 --load a.glb b.glb ...   # load times only, in turn
//
// For each input (CesiumMan, arnaud, and each of the sample's cooked variants)
// and each encoder, prints the bytes of the file, of its geometry (the Draco or
// mesh buffer views) and of its clips (the animation buffer views); the shape
// error (symmetric Hausdorff distance between the input's and the output's
// skinned vertices at 25 % and 75 % of the first clip, or at rest, over the
// input's bounding-box diagonal); the clip error (the largest displacement of a
// vertex or joint of the input posed by the output's clip rather than its own, at every
// key time of the input, over the diagonal); and the runtime loader's time for
// the file (the fastest of --runs). Quantization is the same everywhere:
// position 14, normal 10, texcoord 12, weights 12 bits. Encoders that are not
// installed are reported and skipped (scripts/setup.sh --bench installs them);
// files rigcook cannot read (gltfpack's meshopt) get bytes only.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <nanoflann.hpp>
#include <nlohmann/json.hpp>

#include "bench_support.h"
#include "rigcook/glb_container.h"
#include "rigcook/pipeline.h"
#include "rigcook/runtime/runtime.h"
#include "rigcook/scene_evaluation.h"

namespace fs = std::filesystem;
using Json = nlohmann::json;

namespace rigcook::bench {
namespace {

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Runs argv quietly; true on exit status 0.
bool Run(const std::vector<std::string>& argv) {
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = fork();
  if (pid == 0) {
    std::freopen("/dev/null", "w", stdout);
    std::freopen("/dev/null", "w", stderr);
    std::vector<char*> args;
    for (const std::string& arg : argv) args.push_back(const_cast<char*>(arg.c_str()));
    args.push_back(nullptr);
    execvp(args[0], args.data());
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

// A tool: the environment variable, the repository's tools/encoders, or PATH.
std::optional<std::string> FindTool(const char* name, const char* variable) {
  if (const char* given = std::getenv(variable)) return std::string(given);
  const fs::path local = fs::path(RIGCOOK_BENCH_REPO_DIR) / "tools/encoders/node_modules/.bin" / name;
  if (fs::exists(local)) return local.string();
  if (const char* path = std::getenv("PATH")) {
    std::string folders = path;
    size_t start = 0;
    while (start <= folders.size()) {
      const size_t end = std::min(folders.find(':', start), folders.size());
      const fs::path candidate = fs::path(folders.substr(start, end - start)) / name;
      if (!candidate.empty() && fs::exists(candidate)) return candidate.string();
      start = end + 1;
    }
  }
  return std::nullopt;
}

struct Bytes {
  size_t total = 0, geometry = 0, clips = 0;
};

// Where a GLB's bytes go, from its JSON: geometry is the Draco views (or the
// views of the primitives' accessors), clips the animation samplers' views.
std::optional<Bytes> CountBytes(const std::string& path) {
  const std::string data = ReadBytes(path);
  StatusOr<GlbChunks> chunks = ParseGlb(reinterpret_cast<const uint8_t*>(data.data()), data.size(), path);
  if (!chunks.ok()) return std::nullopt;
  const Json gltf = Json::parse(std::string(reinterpret_cast<const char*>(chunks->json), chunks->json_size), nullptr, false);
  if (gltf.is_discarded()) return std::nullopt;
  const Json views = gltf.value("bufferViews", Json::array());
  const Json accessors = gltf.value("accessors", Json::array());
  std::set<size_t> geometry, clips;
  auto view_of = [&](const Json& accessor_index, std::set<size_t>* into) {
    if (!accessor_index.is_number_integer()) return;
    const Json& accessor = accessors.at(accessor_index.get<size_t>());
    if (accessor.contains("bufferView")) into->insert(accessor["bufferView"].get<size_t>());
  };
  for (const Json& mesh : gltf.value("meshes", Json::array())) {
    for (const Json& primitive : mesh["primitives"]) {
      const Json extensions = primitive.value("extensions", Json::object());
      if (extensions.contains("KHR_draco_mesh_compression")) {
        geometry.insert(extensions["KHR_draco_mesh_compression"]["bufferView"].get<size_t>());
        continue;
      }
      for (const auto& [name, accessor] : primitive["attributes"].items()) view_of(accessor, &geometry);
      if (primitive.contains("indices")) view_of(primitive["indices"], &geometry);
    }
  }
  for (const Json& animation : gltf.value("animations", Json::array())) {
    for (const Json& sampler : animation["samplers"]) {
      view_of(sampler["input"], &clips);
      view_of(sampler["output"], &clips);
    }
  }
  Bytes bytes;
  bytes.total = data.size();
  // A meshopt-compressed view stores its bytes in the extension's buffer range.
  auto stored = [&](size_t v) {
    const Json& view = views.at(v);
    const Json extensions = view.value("extensions", Json::object());
    if (extensions.contains("EXT_meshopt_compression")) return extensions["EXT_meshopt_compression"].value("byteLength", size_t{0});
    return view.value("byteLength", size_t{0});
  };
  for (size_t v : geometry) bytes.geometry += stored(v);
  for (size_t v : clips) bytes.clips += stored(v);
  return bytes;
}

struct Cloud {
  const std::vector<Float3>& points;
  size_t kdtree_get_point_count() const { return points.size(); }
  float kdtree_get_pt(size_t i, size_t d) const { return points[i][d]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const { return false; }
};
using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, Cloud>, Cloud, 3, unsigned>;

// The largest distance from a point of `from` to its nearest point of `to`.
double OneSidedHausdorff(const std::vector<Float3>& from, const std::vector<Float3>& to) {
  Cloud cloud{to};
  Tree tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  tree.buildIndex();
  double largest = 0.0;
  for (const Float3& p : from) {
    unsigned index = 0;
    float squared = 0.0f;
    tree.knnSearch(p.data(), 1, &index, &squared);
    largest = std::max(largest, std::sqrt(static_cast<double>(squared)));
  }
  return largest;
}

std::vector<float> ShapeTimes(const Scene& scene) {
  if (scene.animations.empty()) return {};
  const float duration = scene.animations[0].duration_s();
  return {0.25f * duration, 0.75f * duration};
}

// Symmetric Hausdorff distance of the posed vertices at ShapeTimes (or at
// rest), over the input's rest diagonal.
double ShapeError(const Scene& input, const Scene& output) {
  const double diagonal = BoundsDiagonal(PosedVertices(input, PoseWorldMatrices(input, nullptr, 0.0f)));
  std::vector<float> times = ShapeTimes(input);
  double largest = 0.0;
  const bool animated = !times.empty() && !output.animations.empty();
  if (!animated) times = {0.0f};
  for (float t : times) {
    const std::vector<Float3> a = PosedVertices(input, PoseWorldMatrices(input, animated ? &input.animations[0] : nullptr, t));
    const std::vector<Float3> b = PosedVertices(output, PoseWorldMatrices(output, animated ? &output.animations[0] : nullptr, t));
    if (a.empty() || b.empty()) return std::numeric_limits<double>::quiet_NaN();
    largest = std::max({largest, OneSidedHausdorff(a, b), OneSidedHausdorff(b, a)});
  }
  return largest / diagonal;
}

// The input posed by the output's clips against its own, at every input key
// time (NaN when the node lists differ, so clips cannot be swapped).
double ClipError(const Scene& input, const Scene& output) {
  if (input.animations.empty()) return 0.0;
  if (input.nodes.size() != output.nodes.size() || input.animations.size() != output.animations.size()) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  for (size_t n = 0; n < input.nodes.size(); ++n) {
    if (input.nodes[n].name != output.nodes[n].name || input.nodes[n].parent != output.nodes[n].parent) {
      return std::numeric_limits<double>::quiet_NaN();
    }
  }
  const double diagonal = BoundsDiagonal(PosedVertices(input, PoseWorldMatrices(input, nullptr, 0.0f)));
  double largest = 0.0;
  for (size_t a = 0; a < input.animations.size(); ++a) {
    largest = std::max(largest, LargestDisplacement(input, input.animations[a], output.animations[a],
                                                    KeyTimes(input.animations[a])));
  }
  return largest / diagonal;
}

// The runtime loader's fastest time for the file, in milliseconds (NaN when the
// runtime does not take it: no skin or no clip, or an extension it lacks).
double LoadMilliseconds(const std::string& path, int runs) {
  const std::string data = ReadBytes(path);
  double best = std::numeric_limits<double>::infinity();
  for (int r = 0; r < runs; ++r) {
    runtime::Character character;
    const auto start = std::chrono::steady_clock::now();
    const runtime::LoadResult loaded = runtime::LoadCharacter(
        runtime::Span<const uint8_t>(reinterpret_cast<const uint8_t*>(data.data()), data.size()), &character);
    const auto stop = std::chrono::steady_clock::now();
    if (!loaded.ok()) return std::numeric_limits<double>::quiet_NaN();
    best = std::min(best, std::chrono::duration<double, std::milli>(stop - start).count());
  }
  return best;
}

struct Encoder {
  std::string name;
  // Fills argv to encode input into output; false when not available.
  std::function<bool(const std::string& input, const std::string& output, std::vector<std::string>* argv)> command;
};

struct Row {
  std::string input, encoder;
  std::optional<Bytes> bytes;
  double shape = NAN, clip = NAN, load_ms = NAN;
  std::string note;
};

std::string Number(double value, int digits, bool scientific) {
  if (std::isnan(value)) return "-";
  char text[32];
  if (scientific) {
    std::snprintf(text, sizeof(text), "%.*e", digits, value);
  } else {
    std::snprintf(text, sizeof(text), "%.*f", digits, value);
  }
  return text;
}

void PrintRow(const Row& row) {
  if (!row.bytes) {
    std::printf("| %-14s | %-26s | %s |\n", row.input.c_str(), row.encoder.c_str(), row.note.c_str());
    return;
  }
  std::printf("| %-14s | %-26s | %9zu | %9zu | %7zu | %9s | %9s | %6s |%s\n", row.input.c_str(), row.encoder.c_str(),
              row.bytes->total, row.bytes->geometry, row.bytes->clips, Number(row.shape, 2, true).c_str(),
              Number(row.clip, 2, true).c_str(), Number(row.load_ms, 2, false).c_str(),
              row.note.empty() ? "" : (" " + row.note).c_str());
}

// --load FILE...: the runtime loader's fastest time per file, the files taken in
// turn (so that the machine's load drifts over all of them alike).
int CompareLoads(const std::vector<std::string>& files, int runs) {
  std::vector<std::string> data;
  for (const std::string& file : files) data.push_back(ReadBytes(file));
  std::vector<double> best(files.size(), std::numeric_limits<double>::infinity());
  for (int r = 0; r < runs; ++r) {
    for (size_t f = 0; f < files.size(); ++f) {
      runtime::Character character;
      const auto start = std::chrono::steady_clock::now();
      const runtime::LoadResult loaded = runtime::LoadCharacter(
          runtime::Span<const uint8_t>(reinterpret_cast<const uint8_t*>(data[f].data()), data[f].size()), &character);
      const auto stop = std::chrono::steady_clock::now();
      if (!loaded.ok()) {
        std::fprintf(stderr, "%s: %s\n", files[f].c_str(), loaded.message.c_str());
        return 1;
      }
      best[f] = std::min(best[f], std::chrono::duration<double, std::milli>(stop - start).count());
    }
  }
  for (size_t f = 0; f < files.size(); ++f) {
    std::printf("%8.3f ms  %7zu B  %s\n", best[f], data[f].size(), files[f].c_str());
  }
  return 0;
}

int Main(int argc, char** argv) {
  std::string sample_dir = std::string(RIGCOOK_BENCH_REPO_DIR) + "/build/sample_project/cooked";
  int runs = 20;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--sample-dir" && i + 1 < argc) {
      sample_dir = argv[++i];
    } else if (arg == "--runs" && i + 1 < argc) {
      runs = std::max(1, std::atoi(argv[++i]));
    } else if (arg == "--load") {
      return CompareLoads(std::vector<std::string>(argv + i + 1, argv + argc), runs);
    } else {
      std::fprintf(stderr, "usage: %s [--sample-dir DIR] [--runs N] [--load FILE.glb...]\n", argv[0]);
      return 2;
    }
  }
  const std::string cli = RIGCOOK_BENCH_CLI;
  const std::optional<std::string> transcoder = FindTool("draco_transcoder", "RIGCOOK_DRACO_TRANSCODER");
  const std::optional<std::string> gltfpack = FindTool("gltfpack", "RIGCOOK_GLTFPACK");
  const std::optional<std::string> transform = FindTool("gltf-transform", "RIGCOOK_GLTF_TRANSFORM");
  std::printf("tools: rigcook %s\n       draco_transcoder %s\n       gltfpack %s\n       gltf-transform %s\n", cli.c_str(),
              transcoder.value_or("(not found)").c_str(), gltfpack.value_or("(not found)").c_str(),
              transform.value_or("(not found)").c_str());

  std::vector<std::pair<std::string, std::string>> inputs;
  const std::string shared = RIGCOOK_BENCH_SHARED_DIR;
  if (fs::exists(shared + "/assets/khronos/cesium_man.gltf")) inputs.push_back({"CesiumMan", shared + "/assets/khronos/cesium_man.gltf"});
  if (fs::exists(shared + "/assets/pab/arnaud.glb")) inputs.push_back({"arnaud", shared + "/assets/pab/arnaud.glb"});
  if (inputs.empty()) std::printf("../shared/assets is absent: CesiumMan and arnaud skipped\n");
  std::vector<std::string> variants;
  if (fs::is_directory(sample_dir)) {
    for (const auto& entry : fs::directory_iterator(sample_dir)) {
      if (entry.path().extension() == ".glb") variants.push_back(entry.path().string());
    }
  }
  std::sort(variants.begin(), variants.end());
  if (variants.empty()) std::printf("no cooked sample variants in %s (build the sample first)\n", sample_dir.c_str());
  for (const std::string& variant : variants) inputs.push_back({fs::path(variant).stem().string(), variant});

  const std::string scratch = Scratch("size");
  fs::create_directories(scratch);
  // Readers that take .gltf with outside files do not all work from it: a
  // self-contained GLB copy (gltf-transform copy) is what the others read.
  auto plain_glb = [&](const std::string& name, const std::string& input) -> std::string {
    if (fs::path(input).extension() == ".glb" || !transform) return input;
    const std::string out = scratch + "/" + name + ".plain.glb";
    return Run({*transform, "copy", input, out}) ? out : input;
  };
  const std::vector<Encoder> encoders = {
      {"rigcook convert", [&](const std::string& in, const std::string& out, std::vector<std::string>* a) {
         *a = {cli, "-q", "convert", in, out};
         return true;
       }},
      {"rigcook --clip-error 0", [&](const std::string& in, const std::string& out, std::vector<std::string>* a) {
         *a = {cli, "-q", "convert", in, out, "--clip-error", "0"};
         return true;
       }},
      {"draco_transcoder", [&](const std::string& in, const std::string& out, std::vector<std::string>* a) {
         if (!transcoder) return false;
         *a = {*transcoder, "-i", in, "-o", out, "-qp", "14", "-qn", "10", "-qt", "12", "-qw", "12", "-qg", "12"};
         return true;
       }},
      {"gltf-transform draco", [&](const std::string& in, const std::string& out, std::vector<std::string>* a) {
         if (!transform) return false;
         *a = {*transform, "draco", in, out, "--quantize-position", "14", "--quantize-normal", "10",
               "--quantize-texcoord", "12", "--quantize-generic", "12"};
         return true;
       }},
      {"gltf-transform draco spd0", [&](const std::string& in, const std::string& out, std::vector<std::string>* a) {
         if (!transform) return false;
         *a = {*transform, "draco", in, out, "--quantize-position", "14", "--quantize-normal", "10",
               "--quantize-texcoord", "12", "--quantize-generic", "12", "--encode-speed", "0", "--decode-speed", "0"};
         return true;
       }},
      {"gltfpack -cc", [&](const std::string& in, const std::string& out, std::vector<std::string>* a) {
         if (!gltfpack) return false;
         *a = {*gltfpack, "-i", in, "-o", out, "-cc"};
         return true;
       }},
  };

  std::printf("\nbytes: whole file, geometry views, clip views; errors over the bounding-box diagonal; load: runtime,"
              " fastest of %d (ms; machine is shared, compare within one run)\n\n", runs);
  std::printf("| %-14s | %-26s | %9s | %9s | %7s | %9s | %9s | %6s |\n", "input", "encoder", "file B", "geometry", "clips",
              "shape err", "clip err", "load");
  std::printf("|----------------|----------------------------|-----------|-----------|---------|-----------|-----------|--------|\n");
  std::map<std::string, size_t> sample_total, sample_files;
  for (const auto& [name, input] : inputs) {
    Reporter quiet([](Severity, const std::string&, const std::string&, const std::string&) {});
    StatusOr<Scene> source = ReadScene(Registry(), input, {}, quiet);
    if (!source.ok()) {
      std::printf("| %-14s | cannot read: %s |\n", name.c_str(), source.status().message().c_str());
      continue;
    }
    const bool is_variant = std::find(variants.begin(), variants.end(), input) != variants.end();
    if (is_variant) {
      Row row;
      row.input = name, row.encoder = "as cooked", row.bytes = CountBytes(input);
      row.shape = 0.0, row.clip = 0.0, row.load_ms = LoadMilliseconds(input, runs);
      PrintRow(row);
      sample_total["as cooked"] += row.bytes ? row.bytes->total : 0;
      ++sample_files["as cooked"];
    }
    for (const Encoder& encoder : encoders) {
      const std::string output = scratch + "/" + name + "." + std::to_string(&encoder - encoders.data()) + ".glb";
      std::vector<std::string> command;
      const std::string source_file = encoder.name.rfind("rigcook", 0) == 0 ? input : plain_glb(name, input);
      Row row;
      row.input = name, row.encoder = encoder.name;
      if (!encoder.command(source_file, output, &command)) {
        row.note = "not installed";
        PrintRow(row);
        continue;
      }
      fs::remove(output);
      if (!Run(command) || !fs::exists(output)) {
        row.note = "failed";
        PrintRow(row);
        continue;
      }
      row.bytes = CountBytes(output);
      StatusOr<Scene> decoded = ReadScene(Registry(), output, {}, quiet);
      if (decoded.ok()) {
        row.shape = ShapeError(*source, *decoded);
        row.clip = ClipError(*source, *decoded);
      } else {
        row.note = "(rigcook cannot read it: errors not measured)";
      }
      row.load_ms = LoadMilliseconds(output, runs);
      PrintRow(row);
      if (is_variant && row.bytes) {
        sample_total[encoder.name] += row.bytes->total;
        ++sample_files[encoder.name];
      }
    }
  }
  if (!sample_total.empty()) {
    std::printf("\nsample variants, total file bytes:\n");
    for (const auto& [encoder, total] : sample_total) {
      std::printf("  %-26s %9zu B over %zu files\n", encoder.c_str(), total, sample_files[encoder]);
    }
  }
  return 0;
}

}  // namespace
}  // namespace rigcook::bench

int main(int argc, char** argv) { return rigcook::bench::Main(argc, argv); }
