// Read and write costs of `rigcook convert`, through the real plugins.
//
//   build/bin/rigcook_bench_convert [--benchmark_repetitions=5]
//
// Cases: CesiumMan from ../shared/assets (skipped when absent), the procedural
// test character at two resolutions, and the larger one as FBX (Assimp's ASCII
// FBX export of it) through the Assimp reader, whose import runs in a helper
// process: its cost is in these figures.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <unistd.h>

#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <assimp/scene.h>

#include "bench_support.h"
#include "rigcook/pipeline.h"
#include "rigcook/procedural/test_character.h"

namespace {

using rigcook::bench::CesiumMan;
using rigcook::bench::Registry;
using rigcook::bench::Scratch;

std::string Character(int segments) {
  const std::string path = Scratch("character_" + std::to_string(segments) + ".gltf");
  if (!std::filesystem::exists(path)) {
    rigcook::procedural::TestCharacterOptions options;
    options.ring_segments = segments;
    std::string error;
    rigcook::procedural::WriteTestCharacter(options, path, &error);
  }
  return path;
}

// The character as ASCII FBX (Assimp 5.2 cannot read back its binary FBX).
std::string CharacterFbx(int segments) {
  const std::string path = Scratch("character_" + std::to_string(segments) + ".fbx");
  if (!std::filesystem::exists(path)) {
    Assimp::Importer importer;
    const aiScene* scene = importer.ReadFile(Character(segments), 0);
    Assimp::Exporter exporter;
    if (scene == nullptr || exporter.Export(scene, "fbxa", path) != aiReturn_SUCCESS) return "";
  }
  return path;
}

void Convert(benchmark::State& state, const std::string& input) {
  if (!std::filesystem::exists(input)) {
    state.SkipWithError(("missing input " + input).c_str());
    return;
  }
  rigcook::Reporter reporter;
  const std::string output = Scratch("out.glb");
  for (auto _ : state) {
    const rigcook::Status status = rigcook::Convert(Registry(), input, output, {}, {}, reporter);
    if (!status.ok()) {
      state.SkipWithError(status.message().c_str());
      return;
    }
  }
  state.counters["input_bytes"] = static_cast<double>(std::filesystem::file_size(input));
  state.counters["output_bytes"] = static_cast<double>(std::filesystem::file_size(output));
  auto scene = rigcook::ReadScene(Registry(), input, {}, reporter);
  if (scene.ok()) state.counters["vertices"] = static_cast<double>(rigcook::ComputeStatistics(*scene).vertices);
}

void Read(benchmark::State& state, const std::string& input) {
  if (!std::filesystem::exists(input)) {
    state.SkipWithError(("missing input " + input).c_str());
    return;
  }
  rigcook::Reporter reporter;
  for (auto _ : state) {
    auto scene = rigcook::ReadScene(Registry(), input, {}, reporter);
    benchmark::DoNotOptimize(scene);
  }
}

BENCHMARK_CAPTURE(Convert, cesium_man, CesiumMan())->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Read, cesium_man, CesiumMan())->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Convert, character_12_segments, Character(12))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Convert, character_96_segments, Character(96))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Read, character_96_segments, Character(96))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Convert, character_96_segments_fbx, CharacterFbx(96))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Read, character_96_segments_fbx, CharacterFbx(96))->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
