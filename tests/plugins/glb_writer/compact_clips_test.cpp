#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include <draco/compression/decode.h>
#include <nlohmann/json.hpp>

#include "compact_clips.h"
#include "draco_encode.h"
#include "rigcook/glb_container.h"
#include "rigcook/scene_evaluation.h"
#include "write_glb.h"

namespace rigcook::glb {
namespace {

using nlohmann::json;

constexpr float kPi = 3.14159265358979f;

Float4 TurnAboutZ(float radians) { return {0, 0, std::sin(radians / 2), std::cos(radians / 2)}; }

// An arm of `joints` joints along +Y, one unit apart, with a skinned column of
// vertices around it (each vertex bound to its nearest two joints), and one clip.
Scene MakeArm(int joints) {
  Scene scene;
  scene.source.path = "arm";
  for (int j = 0; j < joints; ++j) {
    Node joint;
    joint.name = "joint" + std::to_string(j);
    joint.parent = j - 1;
    joint.translation = {0, j == 0 ? 0.0f : 1.0f, 0};
    scene.nodes.push_back(joint);
  }
  Node body;
  body.name = "body";
  body.mesh = 0;
  body.skin = 0;
  scene.nodes.push_back(body);
  scene.roots = {0, joints};
  Skin skin;
  for (int j = 0; j < joints; ++j) {
    skin.joints.push_back(j);
    Matrix4 inverse = kIdentityMatrix;
    inverse[13] = -static_cast<float>(j);
    skin.inverse_bind_matrices.push_back(inverse);
  }
  scene.skins.push_back(skin);
  Primitive primitive;
  const int rows = 4 * joints;
  for (int row = 0; row <= rows; ++row) {
    const float y = static_cast<float>(joints) * row / rows;
    for (int side = 0; side < 4; ++side) {
      const float angle = kPi / 2 * side;
      primitive.positions.push_back({0.2f * std::cos(angle), y, 0.2f * std::sin(angle)});
      primitive.normals.push_back({std::cos(angle), 0, std::sin(angle)});
      const int below = std::min(static_cast<int>(std::floor(y)), joints - 1);
      const int above = std::min(below + 1, joints - 1);
      const float t = std::clamp(y - below, 0.0f, 1.0f);
      if (above == below) {
        primitive.joints.push_back({static_cast<uint16_t>(below), 0, 0, 0});
        primitive.weights.push_back({1, 0, 0, 0});
      } else {
        primitive.joints.push_back({static_cast<uint16_t>(below), static_cast<uint16_t>(above), 0, 0});
        primitive.weights.push_back({1 - t, t, 0, 0});
      }
    }
  }
  for (int row = 0; row < rows; ++row) {
    for (int side = 0; side < 4; ++side) {
      const uint32_t a = row * 4 + side, b = row * 4 + (side + 1) % 4;
      primitive.indices.insert(primitive.indices.end(), {a, b, b + 4, a, b + 4, a + 4});
    }
  }
  scene.meshes.push_back(Mesh{"arm", {primitive}});
  return scene;
}

Channel RotationTrack(int node, int keys, float seconds, float (*angle)(float)) {
  Channel channel;
  channel.node = node;
  channel.path = AnimationPath::kRotation;
  for (int k = 0; k < keys; ++k) {
    const float t = seconds * k / (keys - 1);
    channel.times.push_back(t);
    const Float4 q = TurnAboutZ(angle(t));
    channel.values.insert(channel.values.end(), q.begin(), q.end());
  }
  return channel;
}

// The largest distance between where two clips put any vertex or joint, over
// the given times, measured here independently of the compactor.
double MeasuredDisplacement(const Scene& scene, const Animation& a, const Animation& b, const std::vector<float>& times) {
  double largest = 0.0;
  const int mesh_node = static_cast<int>(scene.nodes.size()) - 1;
  for (float t : times) {
    const std::vector<Matrix4> wa = PoseWorldMatrices(scene, &a, t), wb = PoseWorldMatrices(scene, &b, t);
    const std::vector<Float3> pa = SkinPositions(scene, mesh_node, 0, wa), pb = SkinPositions(scene, mesh_node, 0, wb);
    for (size_t i = 0; i < pa.size(); ++i) {
      largest = std::max(largest, std::hypot(double(pa[i][0]) - pb[i][0], double(pa[i][1]) - pb[i][1], double(pa[i][2]) - pb[i][2]));
    }
    for (size_t n = 0; n < wa.size(); ++n) {
      largest = std::max(largest, std::hypot(double(wa[n][12]) - wb[n][12], double(wa[n][13]) - wb[n][13], double(wa[n][14]) - wb[n][14]));
    }
  }
  return largest;
}

double RestDiagonal(const Scene& scene) {
  const std::vector<Matrix4> rest = PoseWorldMatrices(scene, nullptr, 0.0f);
  std::vector<Float3> points = SkinPositions(scene, static_cast<int>(scene.nodes.size()) - 1, 0, rest);
  for (const Matrix4& m : rest) points.push_back({m[12], m[13], m[14]});
  Float3 low = points[0], high = points[0];
  for (const Float3& p : points) {
    for (int c = 0; c < 3; ++c) low[c] = std::min(low[c], p[c]), high[c] = std::max(high[c], p[c]);
  }
  return std::hypot(double(high[0]) - low[0], double(high[1]) - low[1], double(high[2]) - low[2]);
}

const CompactTrack* FindTrack(const CompactClip& clip, int node, AnimationPath path) {
  for (const CompactTrack& track : clip.tracks) {
    if (track.node == node && track.path == path) return &track;
  }
  return nullptr;
}

TEST(CompactClips, ASteadyTurnNeedsOnlyItsEndsAndRestingTracksAreDropped) {
  Scene scene = MakeArm(3);
  Animation clip{"turn", {}};
  clip.channels.push_back(RotationTrack(1, 61, 2.0f, [](float t) { return 0.4f * t; }));
  // Joint 2 holds its rest rotation at every key; joint 0 holds another one.
  clip.channels.push_back(RotationTrack(2, 61, 2.0f, [](float) { return 0.0f; }));
  clip.channels.push_back(RotationTrack(0, 61, 2.0f, [](float) { return 0.3f; }));
  scene.animations.push_back(clip);

  StatusOr<std::vector<CompactClip>> compact = CompactClips(scene, ClipOptions{});
  ASSERT_TRUE(compact.ok()) << compact.status().message();
  const CompactClip& result = compact.value()[0];
  const CompactTrack* steady = FindTrack(result, 1, AnimationPath::kRotation);
  const CompactTrack* resting = FindTrack(result, 2, AnimationPath::kRotation);
  const CompactTrack* held = FindTrack(result, 0, AnimationPath::kRotation);
  ASSERT_NE(steady, nullptr);
  ASSERT_NE(held, nullptr);
  EXPECT_EQ(resting, nullptr);
  EXPECT_EQ(steady->times, (std::vector<float>{0.0f, 2.0f}));
  EXPECT_TRUE(steady->short_rotation());
  EXPECT_EQ(held->times.size(), 1u);
  EXPECT_EQ(result.keys_before, 183u);
  EXPECT_EQ(result.keys_after, 3u);
  EXPECT_EQ(result.tracks_before, 3u);

  const Animation decoded = DecodedClip(result, "turn");
  const double error = MeasuredDisplacement(scene, clip, decoded, clip.channels[0].times) / RestDiagonal(scene);
  EXPECT_LE(error, 1e-4);
  EXPECT_NEAR(result.max_error, error, 1e-6);
}

TEST(CompactClips, EveryOriginalKeyStaysWithinTheBoundAndTheClipKeepsItsLength) {
  Scene scene = MakeArm(5);
  Animation clip{"wave", {}};
  clip.channels.push_back(RotationTrack(0, 121, 4.0f, [](float t) { return 0.6f * std::sin(1.7f * t); }));
  clip.channels.push_back(RotationTrack(1, 121, 4.0f, [](float t) { return 0.9f * std::sin(2.3f * t + 1.0f); }));
  clip.channels.push_back(RotationTrack(2, 121, 4.0f, [](float t) { return 0.5f * std::sin(5.0f * t) * t; }));
  clip.channels.push_back(RotationTrack(3, 121, 4.0f, [](float t) { return t > 2.0f ? 1.0f : 0.0f; }));
  // A translation that ends before the others, and one constant that ends last.
  Channel slide;
  slide.node = 0;
  slide.path = AnimationPath::kTranslation;
  for (int k = 0; k < 31; ++k) {
    slide.times.push_back(0.1f * k);
    slide.values.insert(slide.values.end(), {0.05f * std::sin(0.3f * k), 0, 0});
  }
  clip.channels.push_back(slide);
  Channel still;
  still.node = 4;
  still.path = AnimationPath::kTranslation;
  still.times = {0.0f, 5.0f};
  still.values = {0, 1, 0, 0, 1, 0};
  clip.channels.push_back(still);
  scene.animations.push_back(clip);

  std::vector<float> times;
  for (const Channel& channel : clip.channels) times.insert(times.end(), channel.times.begin(), channel.times.end());
  for (double bound : {1e-4, 1e-3}) {
    ClipOptions options;
    options.max_error = bound;
    StatusOr<std::vector<CompactClip>> compact = CompactClips(scene, options);
    ASSERT_TRUE(compact.ok()) << compact.status().message();
    const CompactClip& result = compact.value()[0];
    const Animation decoded = DecodedClip(result, "wave");
    EXPECT_LE(MeasuredDisplacement(scene, clip, decoded, times) / RestDiagonal(scene), bound) << bound;
    EXPECT_FLOAT_EQ(decoded.duration_s(), 5.0f) << bound;
    EXPECT_LT(result.keys_after, result.keys_before) << bound;
    for (const Channel& channel : decoded.channels) {
      EXPECT_TRUE(std::is_sorted(channel.times.begin(), channel.times.end()));
      EXPECT_EQ(channel.values.size(), channel.times.size() * ComponentCount(channel.path));
    }
  }
  // A looser bound keeps fewer keys.
  ClipOptions tight, loose;
  tight.max_error = 1e-5;
  loose.max_error = 1e-3;
  EXPECT_LT(CompactClips(scene, loose).value()[0].keys_after, CompactClips(scene, tight).value()[0].keys_after);
}

TEST(CompactClips, ZeroKeepsEveryKeyAsFloatsAndCubicSplinesAreKept) {
  Scene scene = MakeArm(2);
  Animation clip{"turn", {}};
  clip.channels.push_back(RotationTrack(1, 11, 1.0f, [](float t) { return 0.4f * t; }));
  Channel cubic = RotationTrack(0, 3, 1.0f, [](float t) { return 0.2f * t; });
  cubic.interpolation = Interpolation::kCubicSpline;
  std::vector<float> values;
  for (size_t k = 0; k < 3; ++k) {
    values.insert(values.end(), 4, 0.0f);
    values.insert(values.end(), cubic.values.begin() + 4 * k, cubic.values.begin() + 4 * k + 4);
    values.insert(values.end(), 4, 0.0f);
  }
  cubic.values = values;
  clip.channels.push_back(cubic);
  scene.animations.push_back(clip);
  ClipOptions exact;
  exact.max_error = 0.0;
  const CompactClip kept = CompactClips(scene, exact).value()[0];
  ASSERT_EQ(kept.tracks.size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_FALSE(kept.tracks[i].short_rotation());
    EXPECT_EQ(kept.tracks[i].times, clip.channels[i].times);
    EXPECT_EQ(kept.tracks[i].values, clip.channels[i].values);
  }
  const CompactClip compact = CompactClips(scene, ClipOptions{}).value()[0];
  const CompactTrack* spline = FindTrack(compact, 0, AnimationPath::kRotation);
  ASSERT_NE(spline, nullptr);
  EXPECT_EQ(spline->interpolation, Interpolation::kCubicSpline);
  EXPECT_EQ(spline->values, cubic.values);

  ClipOptions bad;
  bad.max_error = -1.0;
  EXPECT_FALSE(CompactClips(scene, bad).ok());
}

TEST(EncodeGlb, StoresCompactRotationsAsNormalizedShortsInOneBufferView) {
  Scene scene = MakeArm(3);
  Animation clip{"wave", {}};
  clip.channels.push_back(RotationTrack(1, 41, 2.0f, [](float t) { return 0.8f * std::sin(3.0f * t); }));
  clip.channels.push_back(RotationTrack(2, 41, 2.0f, [](float t) { return 0.5f * std::sin(2.0f * t); }));
  scene.animations.push_back(clip);
  plugin::Host host(nullptr);
  StatusOr<std::vector<uint8_t>> bytes = EncodeGlb(scene, {}, host);
  ASSERT_TRUE(bytes.ok()) << bytes.status().message();
  StatusOr<GlbChunks> chunks = ParseGlb(bytes.value().data(), bytes.value().size(), "arm.glb");
  ASSERT_TRUE(chunks.ok()) << chunks.status().message();
  const std::string text(reinterpret_cast<const char*>(chunks.value().json), chunks.value().json_size);
  const json gltf = json::parse(text);
  std::set<int> views;
  for (const json& sampler : gltf["animations"][0]["samplers"]) {
    const json& output = gltf["accessors"][sampler["output"].get<int>()];
    EXPECT_EQ(output["componentType"], 5122);
    EXPECT_EQ(output["normalized"], true);
    views.insert(output["bufferView"].get<int>());
    views.insert(gltf["accessors"][sampler["input"].get<int>()]["bufferView"].get<int>());
  }
  EXPECT_EQ(views.size(), 1u);
  // Node values are written in their shortest decimal form.
  EXPECT_NE(text.find("\"translation\":[0.0,1.0,0.0]"), std::string::npos);
}

TEST(ArrangeInfluenceSlots, KeepsEveryPairAndGivesEachJointOneSlotAlongAChain) {
  // Vertices along a chain of five joints, each bound to its two nearest, in
  // the order of their weights (as readers and the clone deliver them).
  std::vector<Joints4> joints;
  std::vector<Float4> weights;
  for (int i = 0; i <= 80; ++i) {
    const float y = i / 20.0f;
    const int below = std::min(static_cast<int>(y), 3);
    const float t = y - below;
    const uint16_t a = static_cast<uint16_t>(below), b = static_cast<uint16_t>(below + 1);
    if (t < 0.5f) {
      joints.push_back({a, b, 0, 0});
      weights.push_back({1 - t, t, 0, 0});
    } else {
      joints.push_back({b, a, 0, 0});
      weights.push_back({t, 1 - t, 0, 0});
    }
  }
  std::vector<Joints4> arranged_joints;
  std::vector<Float4> arranged_weights;
  ArrangeInfluenceSlots(joints, weights, &arranged_joints, &arranged_weights);
  ASSERT_EQ(arranged_joints.size(), joints.size());
  std::vector<std::set<int>> slots_of_joint(5);
  for (size_t v = 0; v < joints.size(); ++v) {
    std::multiset<std::pair<int, float>> before, after;
    for (int k = 0; k < 4; ++k) {
      if (weights[v][k] > 0) before.insert({joints[v][k], weights[v][k]});
      if (arranged_weights[v][k] > 0) {
        after.insert({arranged_joints[v][k], arranged_weights[v][k]});
        slots_of_joint[arranged_joints[v][k]].insert(k);
      }
      EXPECT_LT(arranged_joints[v][k], 5);
    }
    EXPECT_EQ(before, after) << "vertex " << v;
  }
  for (int j = 0; j < 5; ++j) EXPECT_EQ(slots_of_joint[j].size(), 1u) << "joint " << j;
  // Same input, same arrangement.
  std::vector<Joints4> again_joints;
  std::vector<Float4> again_weights;
  ArrangeInfluenceSlots(joints, weights, &again_joints, &again_weights);
  EXPECT_EQ(again_joints, arranged_joints);
  EXPECT_EQ(again_weights, arranged_weights);
}

TEST(EncodePrimitive, AMeshSplitAlongASeamDecodesEveryCornerAndStoresSharedPositionsOnce) {
  // A grid whose middle column is split for the texture: the same positions
  // twice, with different texture coordinates.
  Primitive primitive;
  const int n = 12;
  for (int side = 0; side < 2; ++side) {
    for (int row = 0; row <= n; ++row) {
      for (int column = 0; column <= n / 2; ++column) {
        const float x = static_cast<float>(side * n / 2 + column) / n, y = static_cast<float>(row) / n;
        primitive.positions.push_back({x, y, 0.1f * std::sin(7 * x) * std::cos(5 * y)});
        primitive.normals.push_back({0, 0, 1});
        primitive.texcoords.push_back({0.5f * side + 0.4f * column / (n / 2), y});
      }
    }
  }
  const uint32_t width = n / 2 + 1, half = width * (n + 1);
  for (uint32_t side = 0; side < 2; ++side) {
    for (uint32_t row = 0; row < static_cast<uint32_t>(n); ++row) {
      for (uint32_t column = 0; column + 1 < width; ++column) {
        const uint32_t v = side * half + row * width + column;
        primitive.indices.insert(primitive.indices.end(), {v, v + 1, v + width + 1, v, v + width + 1, v + width});
      }
    }
  }
  StatusOr<EncodedPrimitive> encoded = EncodePrimitive(primitive, 0, QuantizationBits{}, DracoSpeed{}, "grid");
  ASSERT_TRUE(encoded.ok()) << encoded.status().message();
  EXPECT_EQ(encoded.value().point_count, primitive.vertex_count());
  EXPECT_EQ(encoded.value().index_count, primitive.indices.size());
  draco::DecoderBuffer buffer;
  buffer.Init(reinterpret_cast<const char*>(encoded.value().bytes.data()), encoded.value().bytes.size());
  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
  ASSERT_TRUE(decoded.ok());
  const draco::PointAttribute* positions = decoded.value()->GetNamedAttribute(draco::GeometryAttribute::POSITION);
  const draco::PointAttribute* texcoords = decoded.value()->GetNamedAttribute(draco::GeometryAttribute::TEX_COORD);
  // Seam positions are one value shared by two points.
  EXPECT_LT(positions->size(), primitive.vertex_count());
  // Every input corner (position, texcoord) comes back within quantization.
  for (size_t v = 0; v < primitive.vertex_count(); ++v) {
    bool found = false;
    for (draco::PointIndex p(0); p < decoded.value()->num_points() && !found; ++p) {
      float xyz[3], uv[2];
      positions->ConvertValue<float>(positions->mapped_index(p), 3, xyz);
      texcoords->ConvertValue<float>(texcoords->mapped_index(p), 2, uv);
      found = std::fabs(xyz[0] - primitive.positions[v][0]) < 1e-3f && std::fabs(xyz[1] - primitive.positions[v][1]) < 1e-3f &&
              std::fabs(xyz[2] - primitive.positions[v][2]) < 1e-3f && std::fabs(uv[0] - primitive.texcoords[v][0]) < 1e-3f &&
              std::fabs(uv[1] - primitive.texcoords[v][1]) < 1e-3f;
    }
    EXPECT_TRUE(found) << "vertex " << v;
  }
}

}  // namespace
}  // namespace rigcook::glb
