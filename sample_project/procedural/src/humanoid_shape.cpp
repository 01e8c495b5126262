// humanoid_shape.cpp: the reference humanoid of humanoid.h as an implicit body,
// its skeleton, its skin weights as a function of position, and its landmarks.
//
// The body is a binary tree of smooth unions over primitives: the exact signed
// distance of a round cone (the convex hull of two spheres, C1 at its surface)
// and the first-order distance estimate (k0 - 1) * k0 / k1 of an ellipsoid, with
// k0 = |p / r| and k1 = |p / r^2|; both are about the Euclidean distance near
// their surfaces. The right side's primitives are the left side's mirrored, so
// the field is exactly mirror-symmetric in x.
//
// Evaluation prunes: every node carries a box and a lower bound of its value
// outside the box; a blend whose farther child is bounded below by the nearer
// child's value plus the blend radius equals the nearer child exactly, so the
// farther one is skipped. The result is bit for bit the unpruned value, at a
// few primitives per point instead of all 19.
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <string>
#include <vector>

#include "rigcook/procedural/humanoid.h"

namespace rigcook::procedural {
namespace {

using Eigen::Vector3d;

// ------------------------------------------------------------------- primitives

struct Ellipsoid {
  Vector3d center_m = Vector3d::Zero();
  Vector3d radii_m = Vector3d::Ones();
};

// The convex hull of a sphere of start_radius_m at start_m and one of
// end_radius_m at end_m (|end - start| > |start_radius - end_radius|).
struct RoundCone {
  Vector3d start_m = Vector3d::Zero();
  double start_radius_m = 0;
  Vector3d end_m = Vector3d::UnitX();
  double end_radius_m = 0;
};

// An ellipsoid with what its field needs precomputed.
struct PreparedEllipsoid {
  Vector3d center_m;
  Vector3d inverse_radii;          // 1 / r
  Vector3d inverse_radii_squared;  // 1 / r^2
  double min_radius_m;

  explicit PreparedEllipsoid(const Ellipsoid& e = {})
      : center_m(e.center_m),
        inverse_radii(e.radii_m.cwiseInverse()),
        inverse_radii_squared(inverse_radii.cwiseProduct(inverse_radii)),
        min_radius_m(e.radii_m.minCoeff()) {}
};

// A round cone with its axis frame precomputed.
struct PreparedCone {
  Vector3d start_m, end_m;
  double start_radius_m, end_radius_m;
  Vector3d axis;  // unit, start to end
  double length_m;
  double sine, cosine;  // of the side's slope, sine = (r_start - r_end) / L

  explicit PreparedCone(const RoundCone& c = {})
      : start_m(c.start_m),
        end_m(c.end_m),
        start_radius_m(c.start_radius_m),
        end_radius_m(c.end_radius_m),
        axis((c.end_m - c.start_m).normalized()),
        length_m((c.end_m - c.start_m).norm()),
        sine((c.start_radius_m - c.end_radius_m) / length_m),
        cosine(std::sqrt(1 - sine * sine)) {}
};

// kGradient false: the value alone (gradient left zero).
template <bool kGradient>
FieldSample EllipsoidField(const PreparedEllipsoid& ellipsoid, const Vector3d& position_m) {
  const Vector3d offset = position_m - ellipsoid.center_m;
  const Vector3d scaled = offset.cwiseProduct(ellipsoid.inverse_radii);                // p / r
  const Vector3d scaled_twice = offset.cwiseProduct(ellipsoid.inverse_radii_squared);  // p / r^2
  const double k0 = scaled.norm();
  const double k1 = scaled_twice.norm();
  if (k1 < 1e-12) return {-ellipsoid.min_radius_m, Vector3d::Zero()};  // the centre
  FieldSample sample;
  sample.value_m = k0 * (k0 - 1) / k1;
  if constexpr (kGradient) {
    const Vector3d k0_gradient = scaled_twice / k0;
    const Vector3d k1_gradient = scaled_twice.cwiseProduct(ellipsoid.inverse_radii_squared) / k1;
    sample.gradient = ((2 * k0 - 1) * k1 * k0_gradient - k0 * (k0 - 1) * k1_gradient) / (k1 * k1);
  }
  return sample;
}

// In the plane of the axis, with u along the axis from start and v the distance
// from it, the side of the cone is the line through the tangent points of both
// circles; its outward normal is (sine, cosine). A point projects onto that side
// when its coordinate along the side lies between the tangent points (0 and
// L * cosine), else it is nearest an end sphere.
template <bool kGradient>
FieldSample RoundConeField(const PreparedCone& cone, const Vector3d& position_m) {
  const Vector3d from_start = position_m - cone.start_m;
  const double u = from_start.dot(cone.axis);
  const Vector3d radial_vector = from_start - u * cone.axis;
  const double v = radial_vector.norm();
  const double along_side = u * cone.cosine - v * cone.sine;
  FieldSample sample;
  if (along_side < 0 || along_side > cone.length_m * cone.cosine) {
    const bool at_start = along_side < 0;
    const Vector3d from_center = at_start ? from_start : Vector3d(position_m - cone.end_m);
    const double distance = from_center.norm();
    sample.value_m = distance - (at_start ? cone.start_radius_m : cone.end_radius_m);
    if constexpr (kGradient) {
      sample.gradient = distance > 1e-12 ? Vector3d(from_center / distance) : Vector3d(-cone.axis);
    }
    return sample;
  }
  sample.value_m = u * cone.sine + v * cone.cosine - cone.start_radius_m;
  if constexpr (kGradient) {
    const Vector3d radial = v > 1e-12 ? Vector3d(radial_vector / v) : cone.axis.unitOrthogonal();
    sample.gradient = cone.sine * cone.axis + cone.cosine * radial;
  }
  return sample;
}

// Quadratic polynomial smooth minimum: min(a, b) - h^2 / (4 k), h = max(k - |a - b|, 0).
// C1; symmetric in its arguments bit for bit; blends over |a - b| < k; never
// below min(a, b) - k / 4.
template <bool kGradient>
FieldSample SmoothUnion(const FieldSample& a, const FieldSample& b, double blend_radius_m) {
  const double h = std::max(blend_radius_m - std::abs(a.value_m - b.value_m), 0.0);
  const bool a_lower = a.value_m <= b.value_m;
  const FieldSample& lower = a_lower ? a : b;
  const FieldSample& higher = a_lower ? b : a;
  if (h == 0) return lower;
  FieldSample sample;
  sample.value_m = lower.value_m - h * h / (4 * blend_radius_m);
  if constexpr (kGradient) {
    const double share = h / (2 * blend_radius_m);
    sample.gradient = (1 - share) * lower.gradient + share * higher.gradient;
  }
  return sample;
}

Vector3d Mirrored(const Vector3d& p) { return {-p.x(), p.y(), p.z()}; }

Ellipsoid Mirrored(const Ellipsoid& e) { return {Mirrored(e.center_m), e.radii_m}; }
RoundCone Mirrored(const RoundCone& c) {
  return {Mirrored(c.start_m), c.start_radius_m, Mirrored(c.end_m), c.end_radius_m};
}

double BoxDistance(const Vector3d& p, const Vector3d& box_min, const Vector3d& box_max) {
  return (box_min - p).cwiseMax(p - box_max).cwiseMax(0.0).norm();
}

// ------------------------------------------------------------------- the body

// A node of the union tree: a primitive (leaf) or the smooth union of two
// nodes. Outside its box its value is at least bound_factor * (distance to the
// box) - bound_slack_m, inside at least inner_bound_m: a round cone's distance is
// exact (factor 1, at least -its larger radius); an ellipsoid's estimate is at
// least r_min / r_max times the distance to its box (and -r_max); a union is at
// least its smaller child's bound less a quarter of its blend radius.
struct FieldNode {
  bool is_ellipsoid = false;
  PreparedEllipsoid ellipsoid;
  PreparedCone cone;
  std::array<int, 2> children = {-1, -1};  // blends: node indices; leaves: -1
  double blend_radius_m = 0;
  Vector3d box_min_m = Vector3d::Zero();
  Vector3d box_max_m = Vector3d::Zero();
  double bound_factor = 1;
  double bound_slack_m = 0;
  double inner_bound_m = 0;
};

class BodyTree {
 public:
  int Add(const Ellipsoid& e) {
    FieldNode node;
    node.is_ellipsoid = true;
    node.ellipsoid = PreparedEllipsoid(e);
    node.box_min_m = e.center_m - e.radii_m;
    node.box_max_m = e.center_m + e.radii_m;
    node.bound_factor = e.radii_m.minCoeff() / e.radii_m.maxCoeff();
    node.inner_bound_m = -e.radii_m.maxCoeff();
    return Push(node);
  }
  int Add(const RoundCone& c) {
    FieldNode node;
    node.cone = PreparedCone(c);
    node.box_min_m = (c.start_m - Vector3d::Constant(c.start_radius_m))
                         .cwiseMin(c.end_m - Vector3d::Constant(c.end_radius_m));
    node.box_max_m = (c.start_m + Vector3d::Constant(c.start_radius_m))
                         .cwiseMax(c.end_m + Vector3d::Constant(c.end_radius_m));
    node.inner_bound_m = -std::max(c.start_radius_m, c.end_radius_m);
    return Push(node);
  }
  int Blend(int a, int b, double blend_radius_m) {
    FieldNode node;
    node.children = {a, b};
    node.blend_radius_m = blend_radius_m;
    node.box_min_m = nodes_[a].box_min_m.cwiseMin(nodes_[b].box_min_m);
    node.box_max_m = nodes_[a].box_max_m.cwiseMax(nodes_[b].box_max_m);
    node.bound_factor = std::min(nodes_[a].bound_factor, nodes_[b].bound_factor);
    node.bound_slack_m =
        std::max(nodes_[a].bound_slack_m, nodes_[b].bound_slack_m) + blend_radius_m / 4;
    node.inner_bound_m =
        std::min(nodes_[a].inner_bound_m, nodes_[b].inner_bound_m) - blend_radius_m / 4;
    return Push(node);
  }

  const FieldNode& root() const { return nodes_.back(); }

  // The node's value is at least this everywhere in the box.
  double BoxLowerBound(const FieldNode& node, const Vector3d& box_min_m,
                       const Vector3d& box_max_m) const {
    if (node.children[0] < 0) {
      const double distance_m =
          (node.box_min_m - box_max_m).cwiseMax(box_min_m - node.box_max_m).cwiseMax(0.0).norm();
      return distance_m > 0 ? node.bound_factor * distance_m : node.inner_bound_m;
    }
    return std::min(BoxLowerBound(nodes_[node.children[0]], box_min_m, box_max_m),
                    BoxLowerBound(nodes_[node.children[1]], box_min_m, box_max_m)) -
           node.blend_radius_m / 4;
  }

  template <bool kGradient>
  FieldSample Evaluate(const FieldNode& node, const Vector3d& p) const {
    if (node.children[0] < 0) {
      return node.is_ellipsoid ? EllipsoidField<kGradient>(node.ellipsoid, p)
                               : RoundConeField<kGradient>(node.cone, p);
    }
    const FieldNode& first = nodes_[node.children[0]];
    const FieldNode& second = nodes_[node.children[1]];
    const double first_bound = LowerBound(first, p), second_bound = LowerBound(second, p);
    const bool first_nearer = first_bound <= second_bound;
    const FieldNode& nearer = first_nearer ? first : second;
    const FieldNode& farther = first_nearer ? second : first;
    const FieldSample near_sample = Evaluate<kGradient>(nearer, p);
    if ((first_nearer ? second_bound : first_bound) >= near_sample.value_m + node.blend_radius_m) {
      return near_sample;  // the union would return it unchanged
    }
    return SmoothUnion<kGradient>(near_sample, Evaluate<kGradient>(farther, p),
                                  node.blend_radius_m);
  }

 private:
  static double LowerBound(const FieldNode& node, const Vector3d& p) {
    const double distance_m = BoxDistance(p, node.box_min_m, node.box_max_m);
    return distance_m > 0 ? node.bound_factor * distance_m - node.bound_slack_m
                          : node.inner_bound_m;
  }
  int Push(const FieldNode& node) {
    nodes_.push_back(node);
    return static_cast<int>(nodes_.size()) - 1;
  }

  std::vector<FieldNode> nodes_;
};

// Metres; the left side (+X) of the limbs.
struct BodyShape {
  Ellipsoid pelvis{{0, 0.94, -0.005}, {0.160, 0.115, 0.105}};
  Ellipsoid waist{{0, 1.11, 0}, {0.142, 0.130, 0.098}};
  Ellipsoid chest{{0, 1.30, 0.005}, {0.170, 0.170, 0.110}};
  RoundCone neck{{0, 1.40, -0.010}, 0.056, {0, 1.565, 0}, 0.050};
  Ellipsoid head{{0, 1.648, 0.012}, {0.080, 0.102, 0.094}};
  RoundCone shoulder{{0, 1.430, -0.010}, 0.062, {0.175, 1.425, -0.005}, 0.056};
  RoundCone upper_arm{{0.175, 1.425, -0.005}, 0.053, {0.450, 1.420, -0.005}, 0.038};
  RoundCone forearm{{0.450, 1.420, -0.005}, 0.038, {0.695, 1.420, 0}, 0.029};
  Ellipsoid hand{{0.785, 1.418, 0}, {0.090, 0.026, 0.047}};
  RoundCone thigh{{0.100, 0.930, 0}, 0.082, {0.115, 0.500, 0.005}, 0.053};
  RoundCone shin{{0.115, 0.500, 0.005}, 0.053, {0.120, 0.090, -0.015}, 0.036};
  Ellipsoid foot{{0.120, 0.046, 0.045}, {0.046, 0.046, 0.125}};
};

// Blend radii (metres of field value).
constexpr double kTorsoBlend_m = 0.07;
constexpr double kNeckBlend_m = 0.03;
constexpr double kHeadBlend_m = 0.025;
constexpr double kLimbBlend_m = 0.03;
constexpr double kHandBlend_m = 0.02;
constexpr double kShouldersBlend_m = 0.03;
constexpr double kLegsBlend_m = 0.02;
constexpr double kArmpitBlend_m = 0.03;
constexpr double kHipBlend_m = 0.04;

// ((torso, (left arm, right arm)), (left leg, right leg)); each limb a chain of
// unions from the body outwards.
BodyTree MakeBodyTree() {
  const BodyShape body;
  BodyTree tree;
  int torso = tree.Blend(tree.Add(body.pelvis), tree.Add(body.waist), kTorsoBlend_m);
  torso = tree.Blend(torso, tree.Add(body.chest), kTorsoBlend_m);
  torso = tree.Blend(torso, tree.Add(body.neck), kNeckBlend_m);
  torso = tree.Blend(torso, tree.Add(body.head), kHeadBlend_m);
  std::array<int, 2> arms, legs;
  for (int side = 0; side < 2; ++side) {
    const auto sided = [side](const auto& left) { return side == 0 ? left : Mirrored(left); };
    int arm =
        tree.Blend(tree.Add(sided(body.shoulder)), tree.Add(sided(body.upper_arm)), kLimbBlend_m);
    arm = tree.Blend(arm, tree.Add(sided(body.forearm)), kLimbBlend_m);
    arms[side] = tree.Blend(arm, tree.Add(sided(body.hand)), kHandBlend_m);
    const int leg =
        tree.Blend(tree.Add(sided(body.thigh)), tree.Add(sided(body.shin)), kLimbBlend_m);
    legs[side] = tree.Blend(leg, tree.Add(sided(body.foot)), kLimbBlend_m);
  }
  const int upper =
      tree.Blend(torso, tree.Blend(arms[0], arms[1], kShouldersBlend_m), kArmpitBlend_m);
  tree.Blend(upper, tree.Blend(legs[0], legs[1], kLegsBlend_m), kHipBlend_m);
  return tree;
}

const BodyTree& Body() {
  static const BodyTree tree = MakeBodyTree();
  return tree;
}

// --------------------------------------------------------------------- skeleton

struct JointDefinition {
  const char* name;
  int parent;
  Vector3d position_m;
};

// The left side's joints are mirrored for the right side.
const std::array<JointDefinition, kHumanoidJointCount>& JointDefinitions() {
  static const std::array<JointDefinition, kHumanoidJointCount> joints = [] {
    std::array<JointDefinition, kHumanoidJointCount> table = {{
        {"hips", -1, {0, 0.940, -0.005}},
        {"spine", kHips, {0, 1.090, 0}},
        {"chest", kSpine, {0, 1.260, 0}},
        {"neck", kChest, {0, 1.450, -0.006}},
        {"head", kNeck, {0, 1.570, 0}},
        {"l_clavicle", kChest, {0.030, 1.420, -0.009}},
        {"l_shoulder", kLeftClavicle, {0.175, 1.425, -0.005}},
        {"l_elbow", kLeftShoulder, {0.450, 1.420, -0.005}},
        {"l_wrist", kLeftElbow, {0.695, 1.420, 0}},
        {"l_hand", kLeftWrist, {0.785, 1.418, 0}},
        {"r_clavicle", kChest, {}},
        {"r_shoulder", kRightClavicle, {}},
        {"r_elbow", kRightShoulder, {}},
        {"r_wrist", kRightElbow, {}},
        {"r_hand", kRightWrist, {}},
        {"l_hip", kHips, {0.101, 0.900, 0}},
        {"l_knee", kLeftHip, {0.115, 0.500, 0.005}},
        {"l_ankle", kLeftKnee, {0.120, 0.085, -0.015}},
        {"l_toe", kLeftAnkle, {0.120, 0.035, 0.120}},
        {"r_hip", kHips, {}},
        {"r_knee", kRightHip, {}},
        {"r_ankle", kRightKnee, {}},
        {"r_toe", kRightAnkle, {}},
    }};
    for (int offset = 0; offset < 5; ++offset) {
      table[kRightClavicle + offset].position_m =
          Mirrored(table[kLeftClavicle + offset].position_m);
    }
    for (int offset = 0; offset < 4; ++offset) {
      table[kRightHip + offset].position_m = Mirrored(table[kLeftHip + offset].position_m);
    }
    return table;
  }();
  return joints;
}

// ----------------------------------------------------------------- skin weights

struct BoneSegment {
  int joint;
  Vector3d start_m;
  Vector3d end_m;
};

// Each joint owns the segments to its children; leaf joints own one to the end
// of their part (tip of the hand, tip of the toes). Two exceptions: the hips also
// own the pelvic floor down to the crotch, so that the crotch is not split
// between the thighs, and the neck's segment stops 5 cm short of the head joint,
// so that the face follows the head.
const std::vector<BoneSegment>& BoneSegments() {
  static const std::vector<BoneSegment> segments = [] {
    const auto& joints = JointDefinitions();
    const auto at = [&joints](int joint) { return joints[joint].position_m; };
    std::vector<BoneSegment> list = {
        {kHips, at(kHips), at(kSpine)},          {kHips, at(kHips), at(kLeftHip)},
        {kHips, at(kHips), at(kRightHip)},       {kHips, at(kHips), {0, 0.860, -0.010}},
        {kSpine, at(kSpine), at(kChest)},        {kChest, at(kChest), at(kNeck)},
        {kChest, at(kChest), at(kLeftClavicle)}, {kChest, at(kChest), at(kRightClavicle)},
        {kNeck, at(kNeck), {0, 1.520, -0.003}},  {kHead, at(kHead), {0, 1.680, 0.012}},
    };
    const Vector3d hand_end_m = {0.850, 1.418, 0};
    const Vector3d toe_end_m = {0.120, 0.035, 0.155};
    for (int side = 0; side < 2; ++side) {
      const auto side_point = [side](const Vector3d& left) {
        return side == 0 ? left : Mirrored(left);
      };
      const int arm = side == 0 ? kLeftClavicle : kRightClavicle;
      for (int offset = 0; offset < 4; ++offset) {
        list.push_back({arm + offset, at(arm + offset), at(arm + offset + 1)});
      }
      list.push_back({arm + 4, at(arm + 4), side_point(hand_end_m)});
      const int leg = side == 0 ? kLeftHip : kRightHip;
      for (int offset = 0; offset < 3; ++offset) {
        list.push_back({leg + offset, at(leg + offset), at(leg + offset + 1)});
      }
      list.push_back({leg + 3, at(leg + 3), side_point(toe_end_m)});
    }
    return list;
  }();
  return segments;
}

double SquaredDistanceToSegment(const Vector3d& p, const Vector3d& start, const Vector3d& end) {
  const Vector3d segment = end - start;
  const double t = std::clamp((p - start).dot(segment) / segment.squaredNorm(), 0.0, 1.0);
  return (p - (start + t * segment)).squaredNorm();
}

// Falloff of the raw weights with the distance beyond the nearest bone's, and
// the raw weight below which an influence is dropped.
constexpr double kFalloff_m = 0.03;
constexpr double kMinimumRawWeight = 0.02;

// ------------------------------------------------------------------- landmarks

enum class Probe { kRay, kSilhouette };

// A landmark: the surface point reached from an interior anchor along a
// direction; a silhouette probe takes the farthest such hit over the anchor's
// line along Z, where the surface normal is perpendicular to Z.
struct LandmarkAnchor {
  const char* name;
  Vector3d anchor_m;
  Vector3d direction;  // unit
  Probe probe;
};

// Distance along `direction` from an inside point to the first surface crossing,
// to 1e-13 m: march in 5 mm steps, then bisect.
double DistanceToSurface(const Vector3d& inside_m, const Vector3d& direction) {
  constexpr double kStep_m = 0.005;
  double inner = 0;
  double outer = kStep_m;
  while (HumanoidFieldValue(inside_m + outer * direction) < 0 && outer < 3.0) {
    inner = outer;
    outer += kStep_m;
  }
  while (outer - inner > 1e-13) {
    const double middle = 0.5 * (inner + outer);
    (HumanoidFieldValue(inside_m + middle * direction) < 0 ? inner : outer) = middle;
  }
  return 0.5 * (inner + outer);
}

// The z offsets around the anchor that keep its line inside the body.
std::array<double, 2> InsideInterval(const Vector3d& anchor_m) {
  const Vector3d z_axis = Vector3d::UnitZ();
  return {-DistanceToSurface(anchor_m, -z_axis), DistanceToSurface(anchor_m, z_axis)};
}

Vector3d SilhouettePoint(const LandmarkAnchor& landmark) {
  const Vector3d z_axis = Vector3d::UnitZ();
  const auto hit = [&](double z_m) {
    const Vector3d start = landmark.anchor_m + z_m * z_axis;
    return Vector3d(start + DistanceToSurface(start, landmark.direction) * landmark.direction);
  };
  const auto reach = [&](double z_m) {
    return (hit(z_m) - landmark.anchor_m).dot(landmark.direction);
  };
  // Coarse scan of the inner 90% of the inside interval, then golden section.
  const std::array<double, 2> interval = InsideInterval(landmark.anchor_m);
  const double margin = 0.05 * (interval[1] - interval[0]);
  constexpr int kScanSteps = 48;
  const double step = (interval[1] - interval[0] - 2 * margin) / kScanSteps;
  int best = 0;
  double best_reach = -1;
  for (int i = 0; i <= kScanSteps; ++i) {
    const double value = reach(interval[0] + margin + i * step);
    if (value > best_reach) {
      best_reach = value;
      best = i;
    }
  }
  double low = interval[0] + margin + std::max(best - 1, 0) * step;
  double high = interval[0] + margin + std::min(best + 1, kScanSteps) * step;
  const double golden = 0.5 * (std::sqrt(5.0) - 1);
  double a = high - golden * (high - low);
  double b = low + golden * (high - low);
  double reach_a = reach(a);
  double reach_b = reach(b);
  while (high - low > 1e-7) {
    if (reach_a > reach_b) {
      high = b;
      b = a;
      reach_b = reach_a;
      a = high - golden * (high - low);
      reach_a = reach(a);
    } else {
      low = a;
      a = b;
      reach_a = reach_b;
      b = low + golden * (high - low);
      reach_b = reach(b);
    }
  }
  // At the farthest hit the normal's z component vanishes: refine by secant
  // steps on it.
  const auto normal_z = [&](double z_m) {
    return HumanoidField(hit(z_m)).gradient.normalized().z();
  };
  double z0 = low;
  double z1 = high;
  double f0 = normal_z(z0);
  double f1 = normal_z(z1);
  for (int iteration = 0; iteration < 30 && std::abs(f1) > 1e-13 && f1 != f0; ++iteration) {
    const double z2 = z1 - f1 * (z1 - z0) / (f1 - f0);
    if (!(z2 > interval[0] && z2 < interval[1])) break;
    z0 = z1;
    f0 = f1;
    z1 = z2;
    f1 = normal_z(z1);
  }
  return hit(std::abs(f1) <= std::abs(f0) ? z1 : z0);
}

Vector3d Diagonal(double x, double y) { return Vector3d(x, y, 0).normalized(); }

// The left side's entries carry "l_"; the right side mirrors them.
std::vector<LandmarkAnchor> LandmarkAnchors() {
  const Vector3d up = Vector3d::UnitY(), down = -Vector3d::UnitY();
  const Vector3d left = Vector3d::UnitX(), right = -Vector3d::UnitX();
  const Vector3d front = Vector3d::UnitZ(), back = -Vector3d::UnitZ();
  const Probe ray = Probe::kRay, silhouette = Probe::kSilhouette;
  return {
      {"head_top", {0, 1.648, 0.012}, up, silhouette},
      {"l_neck_side", {0, 1.515, -0.005}, left, silhouette},
      {"l_shoulder_top", {0.140, 1.425, -0.006}, up, silhouette},
      {"l_hand_tip", {0.785, 1.418, 0}, left, silhouette},
      {"l_armpit", {0.120, 1.400, -0.005}, Diagonal(1, -1), silhouette},
      {"l_hip_side", {0.100, 0.950, 0}, left, silhouette},
      {"l_ankle_outer", {0.120, 0.130, -0.012}, left, silhouette},
      {"l_toe", {0.120, 0.040, 0.050}, front, ray},
      {"l_knee_inner", {0.115, 0.500, 0.005}, right, silhouette},
      {"crotch", {0, 0.950, -0.005}, down, silhouette},
      {"r_knee_inner", {-0.115, 0.500, 0.005}, left, silhouette},
      {"r_toe", {-0.120, 0.040, 0.050}, front, ray},
      {"r_ankle_outer", {-0.120, 0.130, -0.012}, right, silhouette},
      {"r_hip_side", {-0.100, 0.950, 0}, right, silhouette},
      {"r_armpit", {-0.120, 1.400, -0.005}, Diagonal(-1, -1), silhouette},
      {"r_hand_tip", {-0.785, 1.418, 0}, right, silhouette},
      {"r_shoulder_top", {-0.140, 1.425, -0.006}, up, silhouette},
      {"r_neck_side", {0, 1.515, -0.005}, right, silhouette},
      {"nose", {0, 1.630, 0.012}, front, ray},
      {"chest", {0, 1.300, 0.005}, front, ray},
      {"navel", {0, 1.060, 0}, front, ray},
      {"l_elbow_front", {0.450, 1.420, -0.005}, front, ray},
      {"r_elbow_front", {-0.450, 1.420, -0.005}, front, ray},
      {"l_knee_front", {0.115, 0.500, 0.005}, front, ray},
      {"r_knee_front", {-0.115, 0.500, 0.005}, front, ray},
      {"head_back", {0, 1.650, 0.012}, back, ray},
      {"back_center", {0, 1.280, 0.005}, back, ray},
      {"lower_back", {0, 1.050, 0}, back, ray},
      {"l_calf", {0.1175, 0.300, -0.005}, back, ray},
      {"r_calf", {-0.1175, 0.300, -0.005}, back, ray},
      {"l_heel", {0.120, 0.040, 0.050}, back, ray},
      {"r_heel", {-0.120, 0.040, 0.050}, back, ray},
  };
}

constexpr int kSilhouetteLoopLength = 18;  // the first entries of LandmarkAnchors()

}  // namespace

FieldSample HumanoidField(const Vector3d& position_m) {
  return Body().Evaluate<true>(Body().root(), position_m);
}

double HumanoidFieldValue(const Vector3d& position_m) {
  return Body().Evaluate<false>(Body().root(), position_m).value_m;
}

double HumanoidFieldLowerBound(const Vector3d& box_min_m, const Vector3d& box_max_m) {
  return Body().BoxLowerBound(Body().root(), box_min_m, box_max_m);
}

void HumanoidBounds(Vector3d& box_min_m, Vector3d& box_max_m) {
  // Blends reach at most bound_slack_m beyond the primitives' boxes.
  const FieldNode& root = Body().root();
  const double margin_m = std::max(0.02, root.bound_slack_m);
  box_min_m = root.box_min_m - Vector3d::Constant(margin_m);
  box_max_m = root.box_max_m + Vector3d::Constant(margin_m);
}

const std::vector<std::string>& HumanoidJointNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> list;
    for (const JointDefinition& joint : JointDefinitions()) list.emplace_back(joint.name);
    return list;
  }();
  return names;
}

const std::vector<int>& HumanoidJointParents() {
  static const std::vector<int> parents = [] {
    std::vector<int> list;
    for (const JointDefinition& joint : JointDefinitions()) list.push_back(joint.parent);
    return list;
  }();
  return parents;
}

const Eigen::MatrixXd& HumanoidJointPositions() {
  static const Eigen::MatrixXd positions = [] {
    Eigen::MatrixXd matrix(kHumanoidJointCount, 3);
    for (int joint = 0; joint < kHumanoidJointCount; ++joint) {
      matrix.row(joint) = JointDefinitions()[joint].position_m.transpose();
    }
    return matrix;
  }();
  return positions;
}

SkinWeights HumanoidSkinWeights(const Vector3d& position_m) {
  std::array<double, kHumanoidJointCount> squared_distance;
  squared_distance.fill(1e9);
  for (const BoneSegment& bone : BoneSegments()) {
    squared_distance[bone.joint] =
        std::min(squared_distance[bone.joint],
                 SquaredDistanceToSegment(position_m, bone.start_m, bone.end_m));
  }
  const double nearest_m =
      std::sqrt(*std::min_element(squared_distance.begin(), squared_distance.end()));
  std::array<double, kHumanoidJointCount> raw;
  for (int joint = 0; joint < kHumanoidJointCount; ++joint) {
    const double beyond = (std::sqrt(squared_distance[joint]) - nearest_m) / kFalloff_m;
    raw[joint] = std::exp(-beyond * beyond);
  }
  std::array<int, kHumanoidJointCount> order;
  std::iota(order.begin(), order.end(), 0);
  std::partial_sort(order.begin(), order.begin() + 5, order.end(),
                    [&raw](int a, int b) { return raw[a] != raw[b] ? raw[a] > raw[b] : a < b; });
  const double threshold = std::max(raw[order[4]], kMinimumRawWeight);
  SkinWeights weights;
  double total = 0;
  for (int rank = 0; rank < 4; ++rank) {
    const double weight = raw[order[rank]] - threshold;
    if (weight <= 0) break;
    weights.push_back({order[rank], weight});
    total += weight;
  }
  for (JointWeight& influence : weights) influence.weight /= total;
  return weights;
}

const std::vector<Landmark>& HumanoidLandmarks() {
  static const std::vector<Landmark> landmarks = [] {
    std::vector<Landmark> list;
    for (const LandmarkAnchor& anchor : LandmarkAnchors()) {
      const Vector3d position =
          anchor.probe == Probe::kSilhouette
              ? SilhouettePoint(anchor)
              : Vector3d(anchor.anchor_m +
                         DistanceToSurface(anchor.anchor_m, anchor.direction) * anchor.direction);
      list.push_back({anchor.name, position});
    }
    return list;
  }();
  return landmarks;
}

const std::vector<std::vector<std::string>>& HumanoidCuts() {
  static const std::vector<std::vector<std::string>> cuts = [] {
    std::vector<std::string> loop;
    const std::vector<LandmarkAnchor> anchors = LandmarkAnchors();
    for (int i = 0; i < kSilhouetteLoopLength; ++i) loop.emplace_back(anchors[i].name);
    return std::vector<std::vector<std::string>>{loop};
  }();
  return cuts;
}

}  // namespace rigcook::procedural
