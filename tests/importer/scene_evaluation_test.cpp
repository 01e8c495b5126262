#include <gtest/gtest.h>

#include <cmath>

#include "rigcook/scene_evaluation.h"

namespace rigcook {
namespace {

Channel MakeChannel(AnimationPath path, Interpolation interpolation, std::vector<float> times,
                    std::vector<float> values) {
  Channel channel;
  channel.node = 0;
  channel.path = path;
  channel.interpolation = interpolation;
  channel.times = std::move(times);
  channel.values = std::move(values);
  return channel;
}

TEST(SampleChannel, LinearStepAndClamping) {
  const Channel linear = MakeChannel(AnimationPath::kTranslation, Interpolation::kLinear, {1, 3}, {0, 0, 0, 2, 4, 6});
  float out[4];
  SampleChannel(linear, 2.0f, out);
  EXPECT_FLOAT_EQ(out[0], 1.0f);
  EXPECT_FLOAT_EQ(out[2], 3.0f);
  SampleChannel(linear, 0.0f, out);  // before the first key: the first value
  EXPECT_FLOAT_EQ(out[1], 0.0f);
  SampleChannel(linear, 9.0f, out);  // after the last: the last value
  EXPECT_FLOAT_EQ(out[1], 4.0f);
  const Channel step = MakeChannel(AnimationPath::kScale, Interpolation::kStep, {0, 1}, {1, 1, 1, 2, 2, 2});
  SampleChannel(step, 0.99f, out);
  EXPECT_FLOAT_EQ(out[0], 1.0f);
}

TEST(SampleChannel, SlerpTakesTheShortWay) {
  // q and a quaternion for a 10 degree turn stored with the opposite sign.
  const float half = static_cast<float>(5.0 * M_PI / 180.0);
  const Channel rotation = MakeChannel(AnimationPath::kRotation, Interpolation::kLinear, {0, 1},
                                       {0, 0, 0, 1, 0, 0, -std::sin(half), -std::cos(half)});
  float out[4];
  SampleChannel(rotation, 0.5f, out);
  // Halfway is a 5 degree turn (up to sign), not a 175 degree one.
  const float angle = 2 * std::acos(std::fabs(out[3]));
  EXPECT_NEAR(angle, 5.0 * M_PI / 180.0, 1e-4);
}

TEST(SampleChannel, CubicSplineWithZeroTangentsIsSmoothstep) {
  const Channel cubic = MakeChannel(AnimationPath::kTranslation, Interpolation::kCubicSpline, {0, 2},
                                    {0, 0, 0, 0, 0, 0, 0, 0, 0,   // in, value, out of key 0
                                     0, 0, 0, 1, 1, 1, 0, 0, 0}); // key 1
  float out[4];
  SampleChannel(cubic, 0.5f, out);
  const float t = 0.25f;
  EXPECT_NEAR(out[0], 3 * t * t - 2 * t * t * t, 1e-6);
}

TEST(SkinPositions, BlendsTwoJoints) {
  Scene scene;
  Node a, b, body;
  b.translation = {2, 0, 0};
  body.mesh = 0;
  body.skin = 0;
  scene.nodes = {a, b, body};
  scene.roots = {0, 1, 2};
  Primitive primitive;
  primitive.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  primitive.joints = {{0, 1, 0, 0}, {0, 0, 0, 0}, {1, 0, 0, 0}};
  primitive.weights = {{0.5f, 0.5f, 0, 0}, {1, 0, 0, 0}, {1, 0, 0, 0}};
  primitive.indices = {0, 1, 2};
  scene.meshes = {Mesh{"m", {primitive}}};
  Skin skin;
  skin.joints = {0, 1};
  Matrix4 inverse_b = kIdentityMatrix;
  inverse_b[12] = -2;  // joint b sits at x = 2 in the bind pose
  skin.inverse_bind_matrices = {kIdentityMatrix, inverse_b};
  scene.skins = {skin};
  ASSERT_TRUE(scene.Validate().ok());
  // At rest every vertex stays put.
  std::vector<Float3> rest = SkinPositions(scene, 2, 0, ComputeWorldMatrices(scene));
  EXPECT_NEAR(rest[0][0], 0, 1e-6);
  EXPECT_NEAR(rest[2][1], 1, 1e-6);
  // Joint b moves up by 1: vertex 2 (all b) moves 1, vertex 0 (half b) moves 0.5.
  Animation lift;
  lift.channels = {MakeChannel(AnimationPath::kTranslation, Interpolation::kLinear, {0, 1}, {2, 0, 0, 2, 1, 0})};
  lift.channels[0].node = 1;
  std::vector<Float3> posed = SkinPositions(scene, 2, 0, PoseWorldMatrices(scene, &lift, 1.0f));
  EXPECT_NEAR(posed[2][1], 2.0f, 1e-6);
  EXPECT_NEAR(posed[0][1], 0.5f, 1e-6);
  EXPECT_NEAR(posed[1][1], 0.0f, 1e-6);
}

}  // namespace
}  // namespace rigcook
