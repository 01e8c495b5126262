// The SSE2 and AVX2 skinning kernels against the scalar reference, and the
// crowd against the job chain run by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "cooked_files.h"
#include "rigcook/runtime/crowd.h"
#include "rigcook/runtime/jobs.h"
#include "rigcook/runtime/skinning_job.h"

namespace rigcook::runtime {
namespace {

// Deterministic pseudo-random numbers in [-1, 1).
struct Random {
  uint32_t state = 2463534242u;
  float Next() {
    state ^= state << 13;
    state ^= state >> 17;
    state ^= state << 5;
    return static_cast<float>(state % 2000001u) / 1000000.0f - 1.0f;
  }
};

Transform RandomTransform(Random& random) {
  Transform t;
  t.translation = {random.Next(), random.Next(), random.Next()};
  t.rotation = Normalized({random.Next(), random.Next(), random.Next(), random.Next()});
  const float s = 0.5f + 0.5f * std::fabs(random.Next());
  t.scale = {s, s, s};
  return t;
}

void ExpectSameSkinning(const std::vector<Float4x4>& palette, const std::vector<SkinVertex>& vertices, SkinningPath path) {
  std::vector<SkinnedVertex> reference(vertices.size()), simd(vertices.size());
  SkinningJob job;
  job.palette = palette;
  job.vertices = vertices;
  job.output = reference;
  job.path = SkinningPath::kScalar;
  ASSERT_TRUE(job.Run());
  job.output = simd;
  job.path = path;
  ASSERT_TRUE(job.Run());
  double worst_position = 0, worst_normal = 0;
  for (size_t v = 0; v < vertices.size(); ++v) {
    for (int k = 0; k < 3; ++k) worst_position = std::max(worst_position, std::fabs(double(reference[v].position[k]) - simd[v].position[k]));
    const Float3 a = UnpackNormal(reference[v].normal), b = UnpackNormal(simd[v].normal);
    worst_normal = std::max({worst_normal, std::fabs(double(a.x) - b.x), std::fabs(double(a.y) - b.y), std::fabs(double(a.z) - b.z)});
  }
  // Positions of magnitude up to ~4 agree to float rounding; normals to one
  // step of their 10-bit packing (rsqrt against an exact square root).
  EXPECT_LT(worst_position, 4e-6) << ToString(path);
  EXPECT_LE(worst_normal, 1.01 / 511.0) << ToString(path);
}

TEST(SkinningJob, SimdMatchesScalarOnRandomRigs) {
  Random random;
  std::vector<Float4x4> palette(37);
  for (Float4x4& m : palette) m = ToMatrix(RandomTransform(random));
  std::vector<SkinVertex> vertices(1003);  // not a multiple of any vector width
  for (SkinVertex& v : vertices) {
    for (float& p : v.position) p = random.Next();
    v.normal = PackNormal(random.Next(), random.Next(), random.Next());
    float w[4];
    float total = 0;
    for (int k = 0; k < 4; ++k) {
      v.joints[k] = static_cast<uint8_t>(static_cast<uint32_t>(std::fabs(random.Next()) * 36.99f));
      w[k] = std::fabs(random.Next()) * (k == 3 ? 0.0f : 1.0f);  // some vertices have 3 influences
      total += w[k];
    }
    uint32_t sum = 0;
    for (int k = 0; k < 3; ++k) {
      v.weights[k] = static_cast<uint16_t>(std::floor(w[k] / total * 65535.0f));
      sum += v.weights[k];
    }
    v.weights[3] = static_cast<uint16_t>(65535 - sum);
    v.reserved = 0;
  }
  ExpectSameSkinning(palette, vertices, SkinningPath::kSse2);
  if (BestSkinningPath() == SkinningPath::kAvx2) {
    ExpectSameSkinning(palette, vertices, SkinningPath::kAvx2);
  } else {
    std::printf("AVX2 + FMA not available on this CPU: only the SSE2 kernel was compared\n");
  }
}

TEST(SkinningJob, IdentityPaletteKeepsTheBindPose) {
  Character character;
  ASSERT_TRUE(LoadCharacterFile(testing::CookedHumanoid(), &character).ok());
  std::vector<Float4x4> palette(static_cast<size_t>(character.skeleton.joint_count()));
  std::vector<SkinnedVertex> out(character.mesh.vertices().size());
  for (const SkinningPath path : {SkinningPath::kScalar, SkinningPath::kSse2, SkinningPath::kAuto}) {
    SkinningJob job;
    job.palette = palette;
    job.vertices = character.mesh.vertices();
    job.output = out;
    job.path = path;
    ASSERT_TRUE(job.Run());
    for (size_t v = 0; v < out.size(); ++v) {
      for (int k = 0; k < 3; ++k) ASSERT_NEAR(out[v].position[k], character.mesh.vertices()[v].position[k], 2e-6f);
      const Float3 a = UnpackNormal(out[v].normal), b = UnpackNormal(character.mesh.vertices()[v].normal);
      ASSERT_NEAR(a.x * b.x + a.y * b.y + a.z * b.z, 1.0f, 5e-3f) << ToString(path);
    }
  }
}

TEST(Crowd, MatchesTheJobChainPerInstance) {
  Character character;
  ASSERT_TRUE(LoadCharacterFile(testing::CookedHumanoid(), &character).ok());
  const Character* characters[] = {&character};
  std::vector<CrowdInstance> instances(5);
  for (size_t i = 0; i < instances.size(); ++i) {
    instances[i].clip = static_cast<int>(i % 2);
    instances[i].time_offset_s = 0.17f * static_cast<float>(i);
    instances[i].speed = 0.8f + 0.1f * static_cast<float>(i);
    instances[i].placement.m[12] = 2.0f * static_cast<float>(i);
  }
  Crowd crowd(Span<const Character* const>(characters, 1), instances);
  WorkerPool pool(2);
  const float time_s = 1.3f;
  ASSERT_TRUE(crowd.Update(time_s, pool));
  EXPECT_EQ(crowd.total_vertices(), 5 * character.mesh.vertices().size());
  for (int i = 0; i < crowd.instance_count(); ++i) {
    const CrowdInstance& instance = instances[static_cast<size_t>(i)];
    const Animation& clip = character.animations[static_cast<size_t>(instance.clip)];
    float t = instance.time_offset_s + instance.speed * time_s;
    t -= clip.duration_s() * std::floor(t / clip.duration_s());
    const size_t joints = static_cast<size_t>(character.skeleton.joint_count());
    std::vector<Transform> locals(joints);
    std::vector<Float4x4> models(joints), palette(joints);
    std::vector<uint32_t> cursors(clip.tracks().size(), 0);
    SamplingJob sampling{&clip, character.skeleton.rest_pose(), {cursors}, t, locals};
    ASSERT_TRUE(sampling.Run());
    LocalToModelJob local_to_model;
    local_to_model.skeleton = &character.skeleton;
    local_to_model.locals = locals;
    local_to_model.root = instance.placement;
    local_to_model.models = models;
    ASSERT_TRUE(local_to_model.Run());
    ASSERT_TRUE((SkinningPaletteJob{models, character.mesh.inverse_bind_matrices(), palette}.Run()));
    std::vector<SkinnedVertex> expected(character.mesh.vertices().size());
    ASSERT_TRUE((SkinningJob{palette, character.mesh.vertices(), expected, SkinningPath::kAuto}.Run()));
    const Span<const SkinnedVertex> skinned = crowd.skinned(i);
    ASSERT_EQ(skinned.size(), expected.size());
    for (size_t v = 0; v < expected.size(); v += 17) {
      for (int k = 0; k < 3; ++k) ASSERT_FLOAT_EQ(skinned[v].position[k], expected[v].position[k]) << "instance " << i;
    }
    for (size_t j = 0; j < joints; ++j) EXPECT_FLOAT_EQ(crowd.palette(i)[j].m[12], palette[j].m[12]);
  }
}

}  // namespace
}  // namespace rigcook::runtime
