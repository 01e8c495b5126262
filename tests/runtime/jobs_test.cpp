// Every job refuses every invalid input (and then writes nothing), and the
// sampling job's interpolation modes and forward cursor behave.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "cooked_files.h"
#include "rigcook/runtime/crowd.h"
#include "rigcook/runtime/jobs.h"
#include "rigcook/runtime/skinning_job.h"

namespace rigcook::runtime {
namespace {

const Character& Humanoid() {
  static const Character character = [] {
    Character loaded;
    const LoadResult result = LoadCharacterFile(testing::CookedHumanoid(), &loaded);
    EXPECT_TRUE(result.ok()) << result.message;
    return loaded;
  }();
  return character;
}

constexpr float kMarker = 12345.0f;

TEST(SamplingJob, RefusesEveryInvalidInput) {
  const Character& character = Humanoid();
  ASSERT_FALSE(character.animations.empty());
  const Animation& clip = character.animations[0];
  const size_t joints = static_cast<size_t>(character.skeleton.joint_count());
  std::vector<Transform> output(joints + 1);
  std::vector<uint32_t> cursors(clip.tracks().size() + 1, 0);
  auto valid = [&] {
    SamplingJob job;
    job.animation = &clip;
    job.rest_pose = character.skeleton.rest_pose();
    job.context.cursors = Span<uint32_t>(cursors.data(), clip.tracks().size());
    job.time_s = 0.25f;
    job.output = Span<Transform>(output.data(), joints);
    return job;
  };
  ASSERT_TRUE(valid().Validate());
  std::vector<SamplingJob> invalid(7, valid());
  invalid[0].animation = nullptr;
  invalid[1].rest_pose = Span<const Transform>();
  invalid[2].output = Span<Transform>(output.data(), joints - 1);
  invalid[3].output = Span<Transform>(output.data(), joints + 1);
  invalid[4].context.cursors = Span<uint32_t>(cursors.data(), clip.tracks().size() + 1);
  invalid[5].time_s = std::numeric_limits<float>::quiet_NaN();
  invalid[6].context.cursors = Span<uint32_t>();
  for (size_t i = 0; i < invalid.size(); ++i) {
    for (Transform& t : output) t.translation.x = kMarker;
    EXPECT_FALSE(invalid[i].Validate()) << "case " << i;
    EXPECT_FALSE(invalid[i].Run()) << "case " << i;
    EXPECT_EQ(output[0].translation.x, kMarker) << "case " << i << " wrote its output";
  }
}

TEST(SamplingJob, PlaysForwardBackwardAndClampsTime) {
  const Character& character = Humanoid();
  const size_t joints = static_cast<size_t>(character.skeleton.joint_count());
  for (const Animation& clip : character.animations) {
    std::vector<uint32_t> forward(clip.tracks().size(), 0), fresh(clip.tracks().size(), 0);
    std::vector<Transform> a(joints), b(joints);
    SamplingJob job;
    job.animation = &clip;
    job.rest_pose = character.skeleton.rest_pose();
    job.output = a;
    // Forward with one context, then each time again with a fresh context:
    // the cursor must not change the result.
    for (int step = -2; step <= 42; ++step) {
      job.time_s = clip.duration_s() * static_cast<float>(step) / 40.0f;
      job.context.cursors = forward;
      job.output = a;
      ASSERT_TRUE(job.Run());
      std::fill(fresh.begin(), fresh.end(), 0u);
      job.context.cursors = fresh;
      job.output = b;
      ASSERT_TRUE(job.Run());
      for (size_t j = 0; j < joints; ++j) {
        EXPECT_FLOAT_EQ(a[j].translation.y, b[j].translation.y);
        EXPECT_FLOAT_EQ(a[j].rotation.w, b[j].rotation.w);
        EXPECT_NEAR(Dot(a[j].rotation, a[j].rotation), 1.0f, 1e-5f);
      }
    }
    // Backward with the forward context.
    job.context.cursors = forward;
    job.output = a;
    job.time_s = 0.1f * clip.duration_s();
    ASSERT_TRUE(job.Run());
    std::fill(fresh.begin(), fresh.end(), 0u);
    job.context.cursors = fresh;
    job.output = b;
    ASSERT_TRUE(job.Run());
    for (size_t j = 0; j < joints; ++j) EXPECT_FLOAT_EQ(a[j].rotation.x, b[j].rotation.x);
  }
}

TEST(BlendingJob, RefusesEveryInvalidInputAndBlendsTheShortWay) {
  std::vector<Transform> a(3), b(3), out(3), short_out(2);
  a[1].rotation = {0, 0, 0, 1};
  b[1].rotation = {0, 0, 0, -1};  // the same rotation, the other hemisphere
  b[2].translation = {2, 0, 0};
  BlendingJob job;
  job.a = a;
  job.b = b;
  job.output = out;
  job.weight = 0.5f;
  ASSERT_TRUE(job.Run());
  EXPECT_NEAR(std::fabs(out[1].rotation.w), 1.0f, 1e-6f) << "opposite quaternions blend to the same rotation";
  EXPECT_FLOAT_EQ(out[2].translation.x, 1.0f);
  for (const float weight : {-0.1f, 1.1f, std::numeric_limits<float>::quiet_NaN()}) {
    BlendingJob bad = job;
    bad.weight = weight;
    EXPECT_FALSE(bad.Validate()) << weight;
    EXPECT_FALSE(bad.Run());
  }
  BlendingJob bad = job;
  bad.output = short_out;
  EXPECT_FALSE(bad.Run());
  bad = job;
  bad.b = Span<const Transform>(b.data(), 2);
  EXPECT_FALSE(bad.Run());
}

TEST(LocalToModelJob, RefusesEveryInvalidInputAndChainsParents) {
  const Character& character = Humanoid();
  const size_t joints = static_cast<size_t>(character.skeleton.joint_count());
  std::vector<Float4x4> models(joints + 1);
  LocalToModelJob job;
  job.skeleton = &character.skeleton;
  job.locals = character.skeleton.rest_pose();
  job.models = Span<Float4x4>(models.data(), joints);
  ASSERT_TRUE(job.Run());
  // A child's model translation is its parent's model applied to its local translation.
  for (size_t j = 1; j < joints; ++j) {
    const int parent = character.skeleton.parents()[j];
    const Float3 expected = TransformPoint(models[static_cast<size_t>(parent)], character.skeleton.rest_pose()[j].translation);
    EXPECT_NEAR(models[j].m[12], expected.x, 1e-6f);
    EXPECT_NEAR(models[j].m[13], expected.y, 1e-6f);
  }
  std::vector<LocalToModelJob> invalid(3, job);
  invalid[0].skeleton = nullptr;
  invalid[1].locals = Span<const Transform>(character.skeleton.rest_pose().data(), joints - 1);
  invalid[2].models = Span<Float4x4>(models.data(), joints + 1);
  for (size_t i = 0; i < invalid.size(); ++i) {
    models[0].m[12] = kMarker;
    EXPECT_FALSE(invalid[i].Run()) << "case " << i;
    EXPECT_EQ(models[0].m[12], kMarker) << "case " << i;
  }
}

TEST(SkinningPaletteJob, RefusesMismatchedSizes) {
  std::vector<Float4x4> models(4), inverse(4), palette(4), short_palette(3);
  SkinningPaletteJob job;
  job.models = models;
  job.inverse_bind_matrices = inverse;
  job.palette = palette;
  EXPECT_TRUE(job.Run());
  SkinningPaletteJob bad = job;
  bad.palette = short_palette;
  EXPECT_FALSE(bad.Run());
  bad = job;
  bad.inverse_bind_matrices = Span<const Float4x4>(inverse.data(), 3);
  EXPECT_FALSE(bad.Run());
}

TEST(SkinningJob, RefusesEveryInvalidInput) {
  const Character& character = Humanoid();
  const Span<const SkinVertex> vertices = character.mesh.vertices();
  std::vector<Float4x4> palette(static_cast<size_t>(character.skeleton.joint_count()));
  std::vector<SkinnedVertex> output(vertices.size() + 1);
  SkinningJob job;
  job.palette = palette;
  job.vertices = vertices;
  job.output = Span<SkinnedVertex>(output.data(), vertices.size());
  ASSERT_TRUE(job.Validate());
  std::vector<Float4x4> too_many(257);
  std::vector<SkinVertex> in_place(8);
  std::vector<SkinningJob> invalid(5, job);
  invalid[0].palette = Span<const Float4x4>();
  invalid[1].palette = too_many;
  invalid[2].output = Span<SkinnedVertex>(output.data(), vertices.size() + 1);
  invalid[3].output = Span<SkinnedVertex>();
  // Output overlapping the input.
  invalid[4].vertices = in_place;
  invalid[4].output = Span<SkinnedVertex>(reinterpret_cast<SkinnedVertex*>(in_place.data()), 8);
  for (size_t i = 0; i < invalid.size(); ++i) {
    output[0].position[0] = kMarker;
    EXPECT_FALSE(invalid[i].Validate()) << "case " << i;
    EXPECT_FALSE(invalid[i].Run()) << "case " << i;
    EXPECT_EQ(output[0].position[0], kMarker) << "case " << i;
  }
  EXPECT_TRUE(ValidateJointIndices(vertices, palette.size()));
  EXPECT_FALSE(ValidateJointIndices(vertices, 1));
}

TEST(WorkerPool, CoversEveryIndexOnce) {
  for (const int threads : {1, 2, 4}) {
    WorkerPool pool(threads);
    for (const size_t count : {size_t{0}, size_t{1}, size_t{7}, size_t{1000}}) {
      std::vector<std::atomic<int>> hits(count);
      auto body = [&](size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i) hits[i].fetch_add(1);
      };
      for (int repeat = 0; repeat < 3; ++repeat) pool.ParallelFor(count, 3, body);
      for (size_t i = 0; i < count; ++i) EXPECT_EQ(hits[i].load(), 3) << threads << " threads, index " << i;
    }
  }
}

}  // namespace
}  // namespace rigcook::runtime
