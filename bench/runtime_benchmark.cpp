// The runtime's speed: skinning throughput on many distinct instances (cold
// caches) beside a STREAM-like bandwidth measure, sampling plus local-to-model
// per character, and a whole crowd frame.
//
//   build/bin/rigcook_bench_runtime [--benchmark_filter=...]
//
// Figures to compare, all in one run (these machines are shared and noisy):
//   Stream/copy, Stream/read      bytes_per_second of one core
//   Skinning/<path>               items_per_second = vertices skinned per second
//                                 on one core; bytes_per_second = the 48 bytes
//                                 per vertex the kernel reads and writes
//   SampleAndLocalToModel/<joints> time per character
//   CrowdFrame/<instances>        wall time per frame on 2 threads
// The characters are synthetic (bench/synthetic_character.h): CesiumMan's size
// (about 2.6k vertices, 19 joints) with 4 influences on every vertex.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <numeric>
#include <vector>

#include "rigcook/runtime/character.h"
#include "rigcook/runtime/crowd.h"
#include "rigcook/runtime/jobs.h"
#include "rigcook/runtime/skinning_job.h"
#include "synthetic_character.h"

namespace rigcook::bench {
namespace {

namespace rt = rigcook::runtime;

constexpr int kCesiumVertices = 2600;
constexpr int kCesiumJoints = 19;
constexpr size_t kColdInstances = 2000;

const rt::Character& LoadedCharacter(int joints, int vertices, uint32_t seed) {
  static std::vector<std::unique_ptr<rt::Character>> cache;
  static std::vector<std::array<uint32_t, 3>> keys;
  for (size_t i = 0; i < keys.size(); ++i) {
    if (keys[i] == std::array<uint32_t, 3>{static_cast<uint32_t>(joints), static_cast<uint32_t>(vertices), seed}) return *cache[i];
  }
  auto character = std::make_unique<rt::Character>();
  const std::string path = CookSyntheticCharacter(joints, vertices, seed);
  const rt::LoadResult loaded = rt::LoadCharacterFile(path, character.get());
  if (!loaded.ok()) {
    std::fprintf(stderr, "runtime bench: %s\n", loaded.message.c_str());
    std::exit(1);
  }
  keys.push_back({static_cast<uint32_t>(joints), static_cast<uint32_t>(vertices), seed});
  cache.push_back(std::move(character));
  return *cache.back();
}

// The joints' model matrices of a character at time t of a clip.
void SampleToModel(const rt::Character& character, const rt::Animation& clip, float t, std::vector<uint32_t>& cursors,
                   std::vector<rt::Transform>& locals, std::vector<rt::Float4x4>& models) {
  rt::SamplingJob sampling{&clip, character.skeleton.rest_pose(), {cursors}, t, locals};
  sampling.Run();
  rt::LocalToModelJob local_to_model;
  local_to_model.skeleton = &character.skeleton;
  local_to_model.locals = locals;
  local_to_model.models = models;
  local_to_model.Run();
}

// ---------------------------------------------------------------- bandwidth

// 256 MiB per array: far beyond any cache.
constexpr size_t kStreamFloats = size_t{64} << 20;

std::vector<float>& StreamSource() {
  static std::vector<float> source(kStreamFloats, 1.0f);
  return source;
}

void BM_StreamCopy(benchmark::State& state) {
  std::vector<float>& source = StreamSource();
  static std::vector<float> destination(kStreamFloats, 0.0f);
  for (auto _ : state) {
    std::memcpy(destination.data(), source.data(), kStreamFloats * sizeof(float));
    benchmark::ClobberMemory();
  }
  // Read once and written once (the write allocates its lines: counted once).
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) * 2 * static_cast<int64_t>(kStreamFloats * sizeof(float)));
}
BENCHMARK(BM_StreamCopy)->Name("Stream/copy")->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_StreamRead(benchmark::State& state) {
  const std::vector<float>& source = StreamSource();
  for (auto _ : state) {
    float sums[8] = {0, 0, 0, 0, 0, 0, 0, 0};
    for (size_t i = 0; i < kStreamFloats; i += 8) {
      for (int k = 0; k < 8; ++k) sums[k] += source[i + static_cast<size_t>(k)];
    }
    benchmark::DoNotOptimize(sums);
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(kStreamFloats * sizeof(float)));
}
BENCHMARK(BM_StreamRead)->Name("Stream/read")->Unit(benchmark::kMillisecond)->UseRealTime();

// ---------------------------------------------------------------- skinning

// kColdInstances distinct copies of a CesiumMan-size vertex stream, each with
// its own palette and output: 250 MB in all, so every instance comes cold.
struct ColdInstances {
  std::vector<rt::SkinVertex> vertices;
  std::vector<rt::SkinnedVertex> output;
  std::vector<rt::Float4x4> palettes;
  size_t vertices_per_instance = 0, joints = 0;
};

const ColdInstances& Cold() {
  static const ColdInstances cold = [] {
    ColdInstances instances;
    const rt::Character& character = LoadedCharacter(kCesiumJoints, kCesiumVertices, 1);
    const rt::Span<const rt::SkinVertex> source = character.mesh.vertices();
    instances.vertices_per_instance = source.size();
    instances.joints = static_cast<size_t>(character.skeleton.joint_count());
    instances.vertices.reserve(source.size() * kColdInstances);
    for (size_t i = 0; i < kColdInstances; ++i) instances.vertices.insert(instances.vertices.end(), source.begin(), source.end());
    instances.output.resize(instances.vertices.size());
    // Each instance posed at its own time.
    const rt::Animation& clip = character.animations[0];
    std::vector<rt::Transform> locals(instances.joints);
    std::vector<rt::Float4x4> models(instances.joints);
    std::vector<uint32_t> cursors(clip.tracks().size(), 0);
    instances.palettes.resize(instances.joints * kColdInstances);
    for (size_t i = 0; i < kColdInstances; ++i) {
      SampleToModel(character, clip, clip.duration_s() * static_cast<float>(i % 97) / 97.0f, cursors, locals, models);
      rt::SkinningPaletteJob palette{models, character.mesh.inverse_bind_matrices(),
                                     rt::Span<rt::Float4x4>(instances.palettes.data() + i * instances.joints, instances.joints)};
      palette.Run();
    }
    return instances;
  }();
  return cold;
}

void BM_Skinning(benchmark::State& state, rt::SkinningPath path) {
  if (path == rt::SkinningPath::kAvx2 && rt::BestSkinningPath() != rt::SkinningPath::kAvx2) {
    state.SkipWithError("this CPU has no AVX2 + FMA");
    return;
  }
  const ColdInstances& cold = Cold();
  ColdInstances& writable = const_cast<ColdInstances&>(cold);
  const size_t per_instance = cold.vertices_per_instance;
  for (auto _ : state) {
    for (size_t i = 0; i < kColdInstances; ++i) {
      rt::SkinningJob job;
      job.palette = rt::Span<const rt::Float4x4>(cold.palettes.data() + i * cold.joints, cold.joints);
      job.vertices = rt::Span<const rt::SkinVertex>(cold.vertices.data() + i * per_instance, per_instance);
      job.output = rt::Span<rt::SkinnedVertex>(writable.output.data() + i * per_instance, per_instance);
      job.path = path;
      if (!job.Run()) state.SkipWithError("SkinningJob refused its input");
    }
    benchmark::ClobberMemory();
  }
  const int64_t vertices = static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(kColdInstances * per_instance);
  state.SetItemsProcessed(vertices);
  state.SetBytesProcessed(vertices * static_cast<int64_t>(sizeof(rt::SkinVertex) + sizeof(rt::SkinnedVertex)));
  state.counters["instances"] = static_cast<double>(kColdInstances);
  state.counters["vertices_per_instance"] = static_cast<double>(per_instance);
}
BENCHMARK_CAPTURE(BM_Skinning, scalar, rt::SkinningPath::kScalar)->Name("Skinning/scalar")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Skinning, sse2, rt::SkinningPath::kSse2)->Name("Skinning/sse2")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Skinning, avx2, rt::SkinningPath::kAvx2)->Name("Skinning/avx2")->Unit(benchmark::kMillisecond)->UseRealTime();

// ------------------------------------------------------ sampling, local-to-model

void BM_SampleAndLocalToModel(benchmark::State& state) {
  const int joints = static_cast<int>(state.range(0));
  const rt::Character& character = LoadedCharacter(joints, 256, 2);
  const rt::Animation& clip = character.animations[0];
  std::vector<rt::Transform> locals(static_cast<size_t>(joints));
  std::vector<rt::Float4x4> models(static_cast<size_t>(joints));
  std::vector<uint32_t> cursors(clip.tracks().size(), 0);
  float t = 0;
  for (auto _ : state) {
    t += 1.0f / 60.0f;
    if (t > clip.duration_s()) t -= clip.duration_s();
    SampleToModel(character, clip, t, cursors, locals, models);
    benchmark::DoNotOptimize(models.data());
  }
  state.counters["joints"] = joints;
  state.counters["tracks"] = static_cast<double>(clip.tracks().size());
}
BENCHMARK(BM_SampleAndLocalToModel)->Name("SampleAndLocalToModel")->Arg(19)->Arg(53)->Unit(benchmark::kMicrosecond);

// ---------------------------------------------------------------- the crowd

void BM_CrowdFrame(benchmark::State& state) {
  const int count = static_cast<int>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  // Eight variants of CesiumMan's size, as a crowd of body variants would be.
  std::vector<const rt::Character*> characters;
  for (uint32_t seed = 10; seed < 18; ++seed) characters.push_back(&LoadedCharacter(kCesiumJoints, kCesiumVertices, seed));
  std::vector<rt::CrowdInstance> instances(static_cast<size_t>(count));
  for (int i = 0; i < count; ++i) {
    rt::CrowdInstance& instance = instances[static_cast<size_t>(i)];
    instance.character = i % static_cast<int>(characters.size());
    instance.time_offset_s = 0.013f * static_cast<float>(i);
    instance.speed = 0.8f + 0.4f * static_cast<float>(i % 7) / 6.0f;
    instance.placement.m[12] = static_cast<float>(i % 40);
    instance.placement.m[14] = static_cast<float>(i / 40);
  }
  rt::Crowd crowd(rt::Span<const rt::Character* const>(characters.data(), characters.size()), instances);
  rt::WorkerPool pool(threads);
  float time_s = 0;
  double animation_ms = 0, skinning_ms = 0;
  for (auto _ : state) {
    time_s += 1.0f / 60.0f;
    if (!crowd.Update(time_s, pool)) state.SkipWithError("a job refused its input");
    animation_ms += crowd.animation_ms();
    skinning_ms += crowd.skinning_ms();
  }
  const double frames = static_cast<double>(state.iterations());
  state.counters["animation_ms"] = animation_ms / frames;
  state.counters["skinning_ms"] = skinning_ms / frames;
  state.counters["vertices"] = static_cast<double>(crowd.total_vertices());
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(crowd.total_vertices()));
}
BENCHMARK(BM_CrowdFrame)->Name("CrowdFrame")->Args({1000, 2})->Args({1000, 1})->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace rigcook::bench

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  std::printf("skinning path chosen on this CPU: %s\n", rigcook::runtime::ToString(rigcook::runtime::BestSkinningPath()));
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
