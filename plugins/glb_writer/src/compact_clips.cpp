#include "compact_clips.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "rigcook/scene_evaluation.h"

namespace rigcook::glb {
namespace {

constexpr double kShortScale = 32767.0;
constexpr int kMaxAttempts = 16;

// Rotation angle, in radians, between two unit quaternions (either sign).
double TurnBetween(const float* a, const float* b) {
  double same = 0.0, opposite = 0.0;
  for (int k = 0; k < 4; ++k) {
    same += (double(a[k]) - b[k]) * (double(a[k]) - b[k]);
    opposite += (double(a[k]) + b[k]) * (double(a[k]) + b[k]);
  }
  const double chord = std::sqrt(std::min(same, opposite));  // 2 sin(angle / 4)
  return 4.0 * std::asin(std::min(1.0, chord / 2.0));
}

void NormalizeQuaternion(float* q) {
  const double length = std::sqrt(double(q[0]) * q[0] + double(q[1]) * q[1] + double(q[2]) * q[2] + double(q[3]) * q[3]);
  if (length > 0) {
    for (int k = 0; k < 4; ++k) q[k] = static_cast<float>(q[k] / length);
  }
}

void QuantizeRotation(const float* q, int16_t* out) {
  float unit[4] = {q[0], q[1], q[2], q[3]};
  NormalizeQuaternion(unit);
  for (int k = 0; k < 4; ++k) {
    out[k] = static_cast<int16_t>(std::clamp(std::lround(unit[k] * kShortScale), -32767L, 32767L));
  }
}

void DequantizeRotation(const int16_t* q, float* out) {
  for (int k = 0; k < 4; ++k) out[k] = static_cast<float>(std::max(q[k] / kShortScale, -1.0));
  NormalizeQuaternion(out);
}

// The largest column length of a matrix's linear part (how much it scales).
double LargestScale(const Matrix4& m) {
  double largest = 0.0;
  for (int c = 0; c < 3; ++c) {
    largest = std::max(largest, std::sqrt(double(m[4 * c]) * m[4 * c] + double(m[4 * c + 1]) * m[4 * c + 1] +
                                          double(m[4 * c + 2]) * m[4 * c + 2]));
  }
  return largest;
}

double Distance(const Float3& a, const Float3& b) {
  const double x = double(a[0]) - b[0], y = double(a[1]) - b[1], z = double(a[2]) - b[2];
  return std::sqrt(x * x + y * y + z * z);
}

// How far each node reaches at rest: the largest distance from its origin to a
// node origin below it or to a vertex that it, or a joint below it, moves.
std::vector<double> NodeReach(const Scene& scene, const std::vector<Matrix4>& rest) {
  const size_t n = scene.nodes.size();
  std::vector<double> reach(n, 0.0);
  auto origin = [&](int node) { return Float3{rest[node][12], rest[node][13], rest[node][14]}; };
  auto spread = [&](int node, const Float3& point) {
    for (int a = node; a >= 0; a = scene.nodes[a].parent) reach[a] = std::max(reach[a], Distance(origin(a), point));
  };
  for (size_t i = 0; i < n; ++i) spread(static_cast<int>(i), origin(static_cast<int>(i)));
  for (size_t i = 0; i < n; ++i) {
    const Node& node = scene.nodes[i];
    if (node.mesh < 0) continue;
    for (size_t p = 0; p < scene.meshes[node.mesh].primitives.size(); ++p) {
      const Primitive& primitive = scene.meshes[node.mesh].primitives[p];
      const std::vector<Float3> points = SkinPositions(scene, static_cast<int>(i), static_cast<int>(p), rest);
      const bool skinned = node.skin >= 0 && primitive.skinned();
      for (size_t v = 0; v < points.size(); ++v) {
        if (!skinned) {
          spread(static_cast<int>(i), points[v]);
          continue;
        }
        const Skin& skin = scene.skins[node.skin];
        for (int k = 0; k < kMaxInfluences; ++k) {
          if (primitive.weights[v][k] > 0.0f) spread(skin.joints[primitive.joints[v][k]], points[v]);
        }
      }
    }
  }
  return reach;
}

// A track for the channel's target, with no keys yet.
CompactTrack TrackFor(const Channel& channel) {
  CompactTrack track;
  track.node = channel.node;
  track.path = channel.path;
  track.interpolation = channel.interpolation;
  return track;
}

// The channel's keys as they are, as floats.
CompactTrack ExactTrack(const Channel& channel) {
  CompactTrack track = TrackFor(channel);
  track.times = channel.times;
  track.values = channel.values;
  return track;
}

// Reduces one track to a tolerance (metres of displacement it may cause).
// What does not depend on the tolerance (the keys as shorts, what that costs)
// is worked out once, for every tolerance tried.
class TrackCompactor {
 public:
  TrackCompactor(const Channel& channel, const Node& node, double reach, double parent_scale, bool short_rotations)
      : channel_(channel), node_(node), reach_(std::max(reach, 1e-9)), parent_scale_(parent_scale),
        components_(ComponentCount(channel.path)) {
    segment_.path = channel.path;
    segment_.interpolation = Interpolation::kLinear;
    segment_.times.resize(2);
    segment_.values.resize(2 * static_cast<size_t>(components_));
    if (!short_rotations || channel.path != AnimationPath::kRotation ||
        channel.interpolation == Interpolation::kCubicSpline) {
      return;
    }
    quantization_error_ = QuantizationError();
    quantized_.resize(channel.values.size());
    dequantized_.resize(channel.values.size());
    for (size_t k = 0; k < channel.key_count(); ++k) {
      QuantizeRotation(Value(k), quantized_.data() + 4 * k);
      DequantizeRotation(quantized_.data() + 4 * k, dequantized_.data() + 4 * k);
    }
  }

  // Returns false when the track is dropped (all keys at the node's rest value).
  bool Compact(double tolerance, CompactTrack* out) const {
    const size_t keys = channel_.key_count();
    if (channel_.interpolation == Interpolation::kCubicSpline || tolerance <= 0.0 || keys == 0) {
      *out = ExactTrack(channel_);
      return true;
    }
    *out = TrackFor(channel_);
    const bool shorts = quantization_error_ <= 0.5 * tolerance;
    const std::vector<float>& stored = shorts ? dequantized_ : channel_.values;
    auto stored_value = [&](size_t k) { return stored.data() + k * components_; };

    std::vector<size_t> kept;
    bool constant = true;
    for (size_t k = 1; k < keys && constant; ++k) constant = Error(stored_value(0), Value(k)) <= tolerance;
    if (constant) {
      const float rest[4] = {0, 0, 0, 0};
      const float* rest_value = RestValue(rest);
      bool at_rest = !node_.matrix.has_value();
      for (size_t k = 0; k < keys && at_rest; ++k) at_rest = Error(rest_value, Value(k)) <= tolerance;
      if (at_rest) return false;
      kept.push_back(0);
    } else if (channel_.interpolation == Interpolation::kStep) {
      kept.push_back(0);
      for (size_t k = 1; k < keys; ++k) {
        if (Error(stored_value(kept.back()), Value(k)) > tolerance) kept.push_back(k);
      }
    } else {
      kept.push_back(0);
      size_t i = 0;
      while (i + 1 < keys) {
        size_t j = i + 1;
        while (j + 1 < keys && SegmentHolds(i, j + 1, stored_value(i), stored_value(j + 1), tolerance)) ++j;
        kept.push_back(j);
        i = j;
      }
    }
    // Reduced keys need their own times (4 bytes each), where the full set of
    // keys usually shares its times with other tracks: keep every key unless
    // that is the larger.
    const size_t value_bytes = shorts ? 8 : sizeof(float) * components_;
    if (!constant && kept.size() * (value_bytes + sizeof(float)) >= keys * value_bytes) {
      kept.resize(keys);
      for (size_t k = 0; k < keys; ++k) kept[k] = k;
    }
    for (size_t k : kept) {
      out->times.push_back(channel_.times[k]);
      if (shorts) {
        out->short_values.insert(out->short_values.end(), quantized_.begin() + 4 * k, quantized_.begin() + 4 * k + 4);
      } else {
        out->values.insert(out->values.end(), Value(k), Value(k) + components_);
      }
    }
    return true;
  }

 private:
  const float* Value(size_t k) const { return channel_.values.data() + k * components_; }

  const float* RestValue(const float* zeros) const {
    switch (channel_.path) {
      case AnimationPath::kTranslation: return node_.translation.data();
      case AnimationPath::kRotation: return node_.rotation.data();
      case AnimationPath::kScale: return node_.scale.data();
    }
    return zeros;
  }

  // Displacement, in metres, that using value b where a belongs may cause.
  double Error(const float* a, const float* b) const {
    switch (channel_.path) {
      case AnimationPath::kRotation: return TurnBetween(a, b) * reach_;
      case AnimationPath::kTranslation: {
        double sum = 0.0;
        for (int c = 0; c < 3; ++c) sum += (double(a[c]) - b[c]) * (double(a[c]) - b[c]);
        return std::sqrt(sum) * parent_scale_;
      }
      case AnimationPath::kScale: {
        double largest = 0.0;
        for (int c = 0; c < 3; ++c) largest = std::max(largest, std::fabs(double(a[c]) - b[c]));
        return largest * reach_ * parent_scale_;
      }
    }
    return 0.0;
  }

  double QuantizationError() const {
    double largest = 0.0;
    int16_t quantized[4];
    float decoded[4];
    for (size_t k = 0; k < channel_.key_count(); ++k) {
      float unit[4] = {Value(k)[0], Value(k)[1], Value(k)[2], Value(k)[3]};
      NormalizeQuaternion(unit);
      QuantizeRotation(unit, quantized);
      DequantizeRotation(quantized, decoded);
      largest = std::max(largest, Error(unit, decoded));
    }
    return largest;
  }

  // True when interpolating between stored keys i and j reproduces every
  // original key strictly between them within the tolerance.
  bool SegmentHolds(size_t i, size_t j, const float* a, const float* b, double tolerance) const {
    segment_.times[0] = channel_.times[i], segment_.times[1] = channel_.times[j];
    std::copy(a, a + components_, segment_.values.begin());
    std::copy(b, b + components_, segment_.values.begin() + components_);
    float value[4];
    for (size_t k = i + 1; k < j; ++k) {
      SampleChannel(segment_, channel_.times[k], value);
      if (Error(Value(k), value) > tolerance) return false;
    }
    return true;
  }

  const Channel& channel_;
  const Node& node_;
  const double reach_;
  const double parent_scale_;
  const int components_;
  // Rotations (not cubic splines): every key as shorts, as a reader decodes
  // them, and the largest displacement that costs (infinite otherwise).
  std::vector<int16_t> quantized_;
  std::vector<float> dequantized_;
  double quantization_error_ = std::numeric_limits<double>::infinity();
  mutable Channel segment_;  // two keys, refilled by SegmentHolds
};

CompactClip ExactClip(const Animation& animation) {
  CompactClip clip;
  for (const Channel& channel : animation.channels) clip.tracks.push_back(ExactTrack(channel));
  return clip;
}

// Keeps the clip as long as it was: when no compacted track still reaches the
// original last key time, the first track that did (held at its first key if
// it was dropped) is held to that time.
void KeepClipEnd(const Animation& animation, float end, CompactClip* clip) {
  for (const CompactTrack& track : clip->tracks) {
    if (!track.times.empty() && track.times.back() >= end) return;
  }
  for (const Channel& channel : animation.channels) {
    if (channel.times.empty() || channel.times.back() != end) continue;
    auto found = std::find_if(clip->tracks.begin(), clip->tracks.end(), [&](const CompactTrack& t) {
      return t.node == channel.node && t.path == channel.path;
    });
    if (found == clip->tracks.end()) {
      CompactTrack held = TrackFor(channel);
      held.times = {channel.times.front()};
      held.values.assign(channel.values.begin(), channel.values.begin() + ComponentCount(channel.path));
      found = clip->tracks.insert(clip->tracks.end(), std::move(held));
    }
    if (found->times.back() == end) return;
    found->times.push_back(end);
    if (found->short_rotation()) {
      found->short_values.insert(found->short_values.end(), found->short_values.end() - 4, found->short_values.end());
    } else {
      const size_t n = static_cast<size_t>(ComponentCount(found->path));
      const std::vector<float> last(found->values.end() - n, found->values.end());
      found->values.insert(found->values.end(), last.begin(), last.end());
    }
    return;
  }
}

}  // namespace

Animation DecodedClip(const CompactClip& clip, const std::string& name) {
  Animation animation;
  animation.name = name;
  for (const CompactTrack& track : clip.tracks) {
    Channel channel;
    channel.node = track.node;
    channel.path = track.path;
    channel.interpolation = track.interpolation;
    channel.times = track.times;
    if (track.short_rotation()) {
      channel.values.resize(track.short_values.size());
      for (size_t k = 0; k + 4 <= track.short_values.size(); k += 4) {
        DequantizeRotation(track.short_values.data() + k, channel.values.data() + k);
      }
    } else {
      channel.values = track.values;
    }
    animation.channels.push_back(std::move(channel));
  }
  return animation;
}

StatusOr<std::vector<CompactClip>> CompactClips(const Scene& scene, const ClipOptions& options) {
  if (!(options.max_error >= 0.0) || !std::isfinite(options.max_error)) {
    return InvalidArgument("clips.max_error must be a finite number >= 0");
  }
  std::vector<CompactClip> clips;
  if (scene.animations.empty()) return clips;
  const std::vector<Matrix4> rest = PoseWorldMatrices(scene, nullptr, 0.0f);
  const double diagonal = BoundsDiagonal(PosedPoints(scene, rest));
  const std::vector<double> reach = NodeReach(scene, rest);

  for (const Animation& animation : scene.animations) {
    size_t keys_before = 0;
    float end = -std::numeric_limits<float>::max();
    std::vector<TrackCompactor> compactors;
    compactors.reserve(animation.channels.size());
    for (const Channel& channel : animation.channels) {
      keys_before += channel.key_count();
      if (!channel.times.empty()) end = std::max(end, channel.times.back());
      const Node& node = scene.nodes[static_cast<size_t>(channel.node)];
      const double parent_scale = node.parent >= 0 ? LargestScale(rest[static_cast<size_t>(node.parent)]) : 1.0;
      compactors.emplace_back(channel, node, reach[static_cast<size_t>(channel.node)], parent_scale,
                              options.short_rotations);
    }
    const std::vector<float> times = KeyTimes(animation);

    const double bound = options.max_error * diagonal;
    CompactClip clip;
    bool accepted = false;
    double tolerance = bound;
    for (int attempt = 0; attempt <= kMaxAttempts && bound > 0.0 && !accepted; ++attempt) {
      clip = CompactClip();
      for (const TrackCompactor& compactor : compactors) {
        CompactTrack track;
        if (compactor.Compact(tolerance, &track)) clip.tracks.push_back(std::move(track));
      }
      KeepClipEnd(animation, end, &clip);
      const double error = LargestDisplacement(scene, animation, DecodedClip(clip, animation.name), times);
      if (error <= bound) {
        clip.max_error = error / diagonal;
        accepted = true;
      }
      // Track errors add up along a chain: tighten every tolerance by about
      // the factor the measured error overshoots, at least 10 %, at most 4x.
      tolerance *= std::clamp(0.95 * bound / std::max(error, 1e-300), 0.25, 0.9);
    }
    if (!accepted) clip = ExactClip(animation);
    clip.keys_before = keys_before;
    clip.tracks_before = animation.channels.size();
    clip.diagonal = diagonal;
    for (const CompactTrack& track : clip.tracks) clip.keys_after += track.times.size();
    clips.push_back(std::move(clip));
  }
  return clips;
}

}  // namespace rigcook::glb
