// End-to-end cost of `rigcook clone` (read both files, clone, Draco-write):
// CesiumMan cloned onto itself, and CesiumMan cloned onto a real-like body of
// about 100k vertices with separate eyes (real_body.h), both with 27
// anatomical landmarks and SPEC.md's 6-anchor loop on the large one.
//
//   build/bin/rigcook_bench_clone [--benchmark_repetitions=5]
//
// Per-stage seconds of the last run are printed as counters (from the report).
#include <benchmark/benchmark.h>

#include <filesystem>
#include <optional>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "clone_rig.h"
#include "rigcook/file_io.h"
#include "bench_support.h"
#include "real_body.h"
#include "rigcook/pipeline.h"

namespace {

using rigcook::bench::CesiumMan;
using rigcook::bench::Registry;
using rigcook::bench::Scratch;

// Silhouette landmarks found from CesiumMan's geometry (Z up, facing +X).
rigcook::clone::LandmarkSet Landmarks(const rigcook::Primitive& body, const rigcook::Matrix4& transform) {
  auto extreme = [&](auto score) {
    size_t best = 0;
    for (size_t v = 1; v < body.vertex_count(); ++v) {
      if (score(body.positions[v]) > score(body.positions[best])) best = v;
    }
    const rigcook::Float3 p = rigcook::TransformPoint(transform, body.positions[best]);
    return Eigen::Vector3d(p[0], p[1], p[2]);
  };
  using P = rigcook::Float3;
  rigcook::clone::LandmarkSet set;
  set.file = "cesium.landmarks.json";
  set.landmarks = {
      {"head_top", extreme([](const P& p) { return p[2]; })},
      {"l_hand_tip", extreme([](const P& p) { return p[1]; })},
      {"r_hand_tip", extreme([](const P& p) { return -p[1]; })},
      {"l_toe", extreme([](const P& p) { return p[1] > 0 && p[2] < 0.1f ? p[0] : -1e9f; })},
      {"r_toe", extreme([](const P& p) { return p[1] < 0 && p[2] < 0.1f ? p[0] : -1e9f; })},
      {"crotch", extreme([](const P& p) { return std::fabs(p[1]) < 0.02f && p[2] > 0.2f && p[2] < 0.9f ? -p[2] : -1e9f; })}};
  return set;
}

std::string WriteLandmarks(const rigcook::clone::LandmarkSet& set, const std::string& path) {
  std::string error;
  rigcook::bench::WriteLandmarksFile(set, path, &error);
  return path;
}

// Clones as `rigcook clone` does on every iteration and puts the last run's
// stage seconds into the counters; the report, or nullopt after a failure.
std::optional<nlohmann::json> RunClone(benchmark::State& state, const rigcook::CloneRequest& request) {
  rigcook::Reporter reporter;
  for (auto _ : state) {
    const rigcook::Status status = rigcook::Clone(Registry(), request, reporter);
    if (!status.ok()) {
      state.SkipWithError(status.message().c_str());
      return std::nullopt;
    }
  }
  std::vector<uint8_t> bytes = *rigcook::ReadFileBytes(request.report);
  nlohmann::json report = nlohmann::json::parse(bytes.begin(), bytes.end());
  for (const auto& [stage, seconds] : report["seconds"].items()) state.counters[stage + "_ms"] = seconds.get<double>() * 1e3;
  return report;
}

void CloneEndToEnd(benchmark::State& state) {
  if (!std::filesystem::exists(CesiumMan())) {
    state.SkipWithError("../shared/assets/khronos/cesium_man.gltf is absent");
    return;
  }
  rigcook::Reporter reporter;
  rigcook::StatusOr<rigcook::Scene> scene = rigcook::ReadScene(Registry(), CesiumMan(), {}, reporter);
  const rigcook::Primitive& body = scene->meshes[0].primitives[0];
  rigcook::CloneRequest request;
  request.reference = request.target = CesiumMan();
  request.reference_landmarks = WriteLandmarks(Landmarks(body, rigcook::kIdentityMatrix), Scratch("ref.landmarks.json"));
  request.target_landmarks = WriteLandmarks(Landmarks(body, rigcook::ComputeWorldMatrices(*scene)[1]), Scratch("target.landmarks.json"));
  request.output = Scratch("clone.glb");
  request.report = Scratch("clone.report.json");
  RunClone(state, request);
}

BENCHMARK(CloneEndToEnd)->Unit(benchmark::kMillisecond)->MinTime(2.0);

void CloneRealBody100k(benchmark::State& state) {
  static std::string error;
  static const std::optional<rigcook::bench::RealBody> body = rigcook::bench::WriteRealBody(Scratch(""), &error);
  static const bool reference_marked = rigcook::bench::WriteCesiumLandmarks(Scratch("cesium.anatomical.landmarks.json"), &error);
  if (!body || !reference_marked) {
    state.SkipWithError(("the real-like body could not be written: " + error).c_str());
    return;
  }
  rigcook::CloneRequest request;
  request.reference = CesiumMan();
  request.target = body->obj_path;
  request.reference_landmarks = Scratch("cesium.anatomical.landmarks.json");
  request.target_landmarks = body->landmarks_path;
  request.output = Scratch("arnaud_100k.glb");
  request.report = Scratch("arnaud_100k.report.json");
  const std::optional<nlohmann::json> report = RunClone(state, request);
  if (!report) return;
  state.counters["vertices"] = body->vertices;
  state.counters["foldovers"] = (*report)["foldovers"].get<double>();
}

BENCHMARK(CloneRealBody100k)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
