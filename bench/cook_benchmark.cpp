// rigcook cook at scale: the sample's six body variants multiplied up to N
// (default 100), each copy meshed on its own shifted grid (a different seed,
// so a different topology), cooked with `rigcook cook --jobs J`, then cooked
// again with nothing changed (every variant skipped), then into a second
// output folder from a shared cache.
//
//   build/bin/rigcook_bench_cook [--variants N] [--jobs J] [--out DIR]
//
// Prints wall times of the whole commands as a user runs them. These machines
// are shared and noisy: compare the figures within one run.
#include <sys/wait.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "rigcook/procedural/humanoid.h"

namespace {

namespace fs = std::filesystem;
namespace hp = rigcook::procedural;
using Clock = std::chrono::steady_clock;

std::string Argument(int argc, char** argv, const std::string& flag, const std::string& fallback) {
  for (int i = 1; i + 1 < argc; ++i) {
    if (argv[i] == flag) return argv[i + 1];
  }
  return fallback;
}

std::string Quote(const std::string& text) {
  std::string quoted = "'";
  for (char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

// Runs a command, returns its wall time in seconds (negative when it failed).
double Timed(const std::string& command) {
  const auto start = Clock::now();
  const int status = std::system(command.c_str());
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  if (status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::fprintf(stderr, "cook bench: '%s' failed\n", command.c_str());
    return -1;
  }
  return seconds;
}

}  // namespace

int main(int argc, char** argv) {
  const int count = std::stoi(Argument(argc, argv, "--variants", "100"));
  const int jobs = std::stoi(Argument(argc, argv, "--jobs", "2"));
  const std::string out = Argument(argc, argv, "--out", (fs::temp_directory_path() / "rigcook-bench-cook").string());
  const std::string cli = RIGCOOK_BENCH_CLI;
  fs::remove_all(out);
  fs::create_directories(out);

  // The sample's assets: its reference and, per copy, one preset at the
  // sample's cell size on a grid shifted by the copy's seed.
  const std::vector<std::string> presets = {"remesh", "tall_thin", "heavy", "child", "long_arms", "short_legs"};
  const std::vector<double> cells = {0.030, 0.028, 0.032, 0.026, 0.029, 0.034};
  const auto generation_start = Clock::now();
  std::string error;
  hp::HumanoidFilesOptions reference_files;
  reference_files.reference_meshing.cell_size_m = 0.025;
  reference_files.variants = {};
  if (!hp::WriteHumanoidFiles(reference_files, out + "/assets", &error)) {
    std::fprintf(stderr, "cook bench: %s\n", error.c_str());
    return 1;
  }
  nlohmann::json variants = nlohmann::json::array();
  size_t vertices = 0;
  for (int i = 0; i < count; ++i) {
    const size_t preset = static_cast<size_t>(i) % presets.size();
    const int seed = i / static_cast<int>(presets.size());
    hp::HumanoidFilesOptions files;
    files.write_reference = false;
    files.variants = {presets[preset]};
    files.variant_meshing.cell_size_m = cells[preset];
    files.variant_meshing.grid_offset_m =
        hp::kDefaultVariantGridOffset_m + cells[preset] * Eigen::Vector3d(std::fmod(0.37 * seed, 1.0), std::fmod(0.61 * seed, 1.0),
                                                                          std::fmod(0.23 * seed, 1.0));
    const std::string folder = out + "/assets/" + presets[preset] + "_" + std::to_string(seed);
    if (!hp::WriteHumanoidFiles(files, folder, &error)) {
      std::fprintf(stderr, "cook bench: %s\n", error.c_str());
      return 1;
    }
    vertices += static_cast<size_t>(hp::MakeHumanoidVariant(*hp::MakeBodyWarp(presets[preset]), files.variant_meshing).mesh.V.rows());
    variants.push_back({{"name", presets[preset] + "_" + std::to_string(seed)},
                        {"asset", folder + "/" + presets[preset] + ".obj"}});
  }
  const double generation = std::chrono::duration<double>(Clock::now() - generation_start).count();
  auto write_manifest = [&](const std::string& path, const std::string& output_dir) {
    const nlohmann::json manifest = {
        {"reference", {{"asset", out + "/assets/reference.gltf"}, {"landmarks", out + "/assets/reference.landmarks.json"}}},
        {"variants", variants},
        {"output_dir", output_dir}};
    FILE* file = std::fopen(path.c_str(), "w");
    if (!file) return false;
    const std::string text = manifest.dump(2);
    const bool ok = std::fwrite(text.data(), 1, text.size(), file) == text.size();
    return std::fclose(file) == 0 && ok;
  };
  if (!write_manifest(out + "/manifest.json", out + "/cooked") || !write_manifest(out + "/second.json", out + "/cooked_second")) {
    std::fprintf(stderr, "cook bench: cannot write the manifests in %s\n", out.c_str());
    return 1;
  }
  std::printf("cook bench: %d variants (%zu vertices in all, %.0f on average) generated in %.1f s into %s\n", count, vertices,
              static_cast<double>(vertices) / count, generation, out.c_str());

  const std::string jobs_flag = " --jobs " + std::to_string(jobs);
  const std::string cache = " --cache " + Quote(out + "/cache");
  const double full = Timed(Quote(cli) + " -q cook " + Quote(out + "/manifest.json") + jobs_flag + cache);
  double noop_best = 1e9;
  for (int repeat = 0; repeat < 3; ++repeat) {
    noop_best = std::min(noop_best, Timed(Quote(cli) + " -q cook " + Quote(out + "/manifest.json") + jobs_flag + cache));
  }
  const double from_cache = Timed(Quote(cli) + " -q cook " + Quote(out + "/second.json") + jobs_flag + cache);
  if (full < 0 || noop_best < 0 || from_cache < 0) return 1;
  std::printf("full cook, %d jobs:            %6.2f s  (%.3f s per variant)\n", jobs, full, full / count);
  std::printf("no-op re-cook (best of 3):     %6.3f s\n", noop_best);
  std::printf("another output folder, cache:  %6.3f s\n", from_cache);
  return 0;
}
