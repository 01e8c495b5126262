// body_warp.cpp: the body warps of humanoid.h -- monotone splines, banded maps,
// triangular stages -- and the named presets.
//
// Every map here is a strictly increasing C1 function of one coordinate once the
// controlling coordinate is fixed, so each stage, and their composition, is a C1
// bijection of R^3 whose inverse is a sequence of 1-D solves (Newton with a
// bisection fallback inside a bracket that is known exactly).
#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "rigcook/procedural/humanoid.h"

namespace rigcook::procedural {
namespace {

using Eigen::Vector3d;

// The root of an increasing function in [low, high], where value(low) <= target
// <= value(high). value_and_slope(t) returns {value, slope}. Newton steps that
// leave the bracket are replaced by bisection; stops at a step below 1e-15 m or
// a bracket below 1e-13 m.
template <typename Function>
double SolveIncreasing(const Function& value_and_slope, double target, double low, double high) {
  double t = 0.5 * (low + high);
  for (int iteration = 0; iteration < 200; ++iteration) {
    const std::pair<double, double> sample = value_and_slope(t);
    const double residual = sample.first - target;
    if (residual == 0) return t;
    (residual < 0 ? low : high) = t;
    double next = sample.second > 0 ? t - residual / sample.second : 0.5 * (low + high);
    if (!(next > low && next < high)) next = 0.5 * (low + high);
    if (std::abs(next - t) <= 1e-15 * (1 + std::abs(t)) || high - low <= 1e-13) return next;
    t = next;
  }
  return t;
}

bool Fail(std::string* error, const std::string& message) {
  if (error != nullptr) *error = message;
  return false;
}

// Cubic smoothstep on [start, end] (C1) and its derivative.
double Smoothstep(double start, double end, double x) {
  const double u = std::clamp((x - start) / (end - start), 0.0, 1.0);
  return u * u * (3 - 2 * u);
}
double SmoothstepSlope(double start, double end, double x) {
  const double u = (x - start) / (end - start);
  if (u <= 0 || u >= 1) return 0;
  return 6 * u * (1 - u) / (end - start);
}

// ----------------------------------------------------------------- presets

// q = fixed_point + slope * (p - fixed_point).
MonotoneSpline Linear(double slope, double fixed_point = 0) {
  return MonotoneSpline::FromSlopeProfile({{fixed_point, slope}}, fixed_point, fixed_point);
}

// An odd map with slope inner_slope for |x| < ramp_start, outer_slope beyond
// ramp_end, linear in between.
MonotoneSpline OddRamp(double inner_slope, double ramp_start, double ramp_end, double outer_slope) {
  return MonotoneSpline::OddFromSlopeProfile(
      {{0, inner_slope}, {ramp_start, inner_slope}, {ramp_end, outer_slope}});
}

// Primary x: arm length beyond the shoulder (|x| > 0.17 m to 0.22 m), arm
// thickness in y (about the arm axis y = 1.42 m) and z, switched on over
// |x| in [0.20 m, 0.26 m]. Leaves |x| < 0.17 m unchanged.
WarpStage ArmStage(double length_scale, double thickness_y_scale, double thickness_z_scale) {
  constexpr double kArmAxisY_m = 1.42;
  WarpStage stage;
  stage.primary_axis = 0;
  stage.primary = OddRamp(1.0, 0.17, 0.22, length_scale);
  stage.secondary[0] = {
      {MonotoneSpline::Identity(), Linear(thickness_y_scale, kArmAxisY_m)}, {0.20}, {0.26}, true};
  stage.secondary[1] = {
      {MonotoneSpline::Identity(), Linear(thickness_z_scale)}, {0.20}, {0.26}, true};
  return stage;
}

// Scales of the trunk stage's bands: legs (and pelvis) below y = 0.80 m, torso
// (with the arms) over y in [0.92 m, 1.50 m], head above 1.58 m; for depth, feet
// below 0.10 m, body over [0.16 m, 1.50 m], head above 1.58 m.
struct TrunkScales {
  MonotoneSpline height;
  double leg_width;
  double torso_width;  // for |x| < 0.16 m; beyond 0.22 m the arms only move
  double head_width;
  double foot_depth;
  double body_depth;
  double head_depth;
};

// Primary y: heights; widths (x) and depths (z) varying with height.
WarpStage TrunkStage(const TrunkScales& scales) {
  WarpStage stage;
  stage.primary_axis = 1;
  stage.primary = scales.height;
  stage.secondary[0] = {{Linear(scales.leg_width), OddRamp(scales.torso_width, 0.16, 0.22, 1.0),
                         Linear(scales.head_width)},
                        {0.80, 1.50},
                        {0.92, 1.58},
                        false};
  stage.secondary[1] = {
      {Linear(scales.foot_depth), Linear(scales.body_depth), Linear(scales.head_depth)},
      {0.10, 1.50},
      {0.16, 1.58},
      false};
  return stage;
}

}  // namespace

// ------------------------------------------------------------ MonotoneSpline

double MonotoneSpline::Value(double t) const {
  if (t <= knots.front()) return values.front() + slopes.front() * (t - knots.front());
  if (t >= knots.back()) return values.back() + slopes.back() * (t - knots.back());
  const size_t i =
      static_cast<size_t>(std::upper_bound(knots.begin(), knots.end(), t) - knots.begin()) - 1;
  const double h = knots[i + 1] - knots[i];
  const double s = (t - knots[i]) / h;
  const double s2 = s * s, s3 = s2 * s;
  return (2 * s3 - 3 * s2 + 1) * values[i] + (s3 - 2 * s2 + s) * h * slopes[i] +
         (-2 * s3 + 3 * s2) * values[i + 1] + (s3 - s2) * h * slopes[i + 1];
}

double MonotoneSpline::Slope(double t) const {
  if (t <= knots.front()) return slopes.front();
  if (t >= knots.back()) return slopes.back();
  const size_t i =
      static_cast<size_t>(std::upper_bound(knots.begin(), knots.end(), t) - knots.begin()) - 1;
  const double h = knots[i + 1] - knots[i];
  const double s = (t - knots[i]) / h;
  const double s2 = s * s;
  return (6 * s2 - 6 * s) * (values[i] - values[i + 1]) / h + (3 * s2 - 4 * s + 1) * slopes[i] +
         (3 * s2 - 2 * s) * slopes[i + 1];
}

double MonotoneSpline::Inverse(double value) const {
  if (value <= values.front()) return knots.front() + (value - values.front()) / slopes.front();
  if (value >= values.back()) return knots.back() + (value - values.back()) / slopes.back();
  const size_t i =
      static_cast<size_t>(std::upper_bound(values.begin(), values.end(), value) - values.begin()) -
      1;
  return SolveIncreasing([this](double t) { return std::make_pair(Value(t), Slope(t)); }, value,
                         knots[i], knots[i + 1]);
}

bool MonotoneSpline::Validate(std::string* error) const {
  if (knots.empty() || values.size() != knots.size() || slopes.size() != knots.size()) {
    return Fail(error, "monotone spline: knots, values and slopes need the same size >= 1");
  }
  for (size_t i = 0; i < knots.size(); ++i) {
    if (!std::isfinite(knots[i]) || !std::isfinite(values[i]) || !std::isfinite(slopes[i]) ||
        slopes[i] <= 0) {
      return Fail(error, "monotone spline: knot " + std::to_string(i) +
                             " has a non-finite number or a slope <= 0");
    }
    if (i == 0) continue;
    const double secant = (values[i] - values[i - 1]) / (knots[i] - knots[i - 1]);
    if (!(knots[i] > knots[i - 1]) || !(secant > 0) || slopes[i - 1] > 3 * secant ||
        slopes[i] > 3 * secant) {
      return Fail(error, "monotone spline: piece " + std::to_string(i - 1) +
                             " is not increasing (knots and values must increase, slopes at "
                             "most 3 times the secant)");
    }
  }
  return true;
}

MonotoneSpline MonotoneSpline::Identity() { return MonotoneSpline{{0.0}, {0.0}, {1.0}}; }

MonotoneSpline MonotoneSpline::FromSlopeProfile(const std::vector<std::array<double, 2>>& profile,
                                                double anchor_t, double anchor_value) {
  MonotoneSpline spline;
  double value = 0;
  for (size_t i = 0; i < profile.size(); ++i) {
    if (i > 0)
      value += (profile[i][0] - profile[i - 1][0]) * 0.5 * (profile[i][1] + profile[i - 1][1]);
    spline.knots.push_back(profile[i][0]);
    spline.values.push_back(value);
    spline.slopes.push_back(profile[i][1]);
  }
  const double shift = anchor_value - spline.Value(anchor_t);
  for (double& knot_value : spline.values) knot_value += shift;
  return spline;
}

MonotoneSpline MonotoneSpline::OddFromSlopeProfile(
    const std::vector<std::array<double, 2>>& profile) {
  std::vector<std::array<double, 2>> full;
  for (size_t i = profile.size(); i-- > 1;) full.push_back({-profile[i][0], profile[i][1]});
  full.insert(full.end(), profile.begin(), profile.end());
  return FromSlopeProfile(full, 0, 0);
}

// ----------------------------------------------------------------- BandedMap

namespace {

using BandWeights = std::array<double, kMaxBands>;

// beta_i(control) of a banded map, for its B splines (the rest 0).
BandWeights WeightsAt(const BandedMap& map, double control) {
  const double c = map.mirrored ? std::abs(control) : control;
  BandWeights weights{};
  double previous = 1;  // sigma_{i-1}
  for (size_t i = 0; i < map.transition_starts.size(); ++i) {
    const double sigma = Smoothstep(map.transition_starts[i], map.transition_ends[i], c);
    weights[i] = previous - sigma;
    previous = sigma;
  }
  weights[map.splines.size() - 1] = previous;
  return weights;
}

std::pair<double, double> WeightedValueAndSlope(const BandedMap& map, const BandWeights& weights,
                                                double t) {
  double value = 0, slope = 0;
  for (size_t i = 0; i < map.splines.size(); ++i) {
    if (weights[i] <= 0) continue;
    value += weights[i] * map.splines[i].Value(t);
    slope += weights[i] * map.splines[i].Slope(t);
  }
  return {value, slope};
}

}  // namespace

double BandedMap::Value(double control, double t) const {
  return WeightedValueAndSlope(*this, WeightsAt(*this, control), t).first;
}

double BandedMap::Slope(double control, double t) const {
  return WeightedValueAndSlope(*this, WeightsAt(*this, control), t).second;
}

double BandedMap::ControlSlope(double control, double t) const {
  const double c = mirrored ? std::abs(control) : control;
  const double sign = mirrored && control < 0 ? -1.0 : 1.0;
  double slope = 0;
  for (size_t i = 0; i < transition_starts.size(); ++i) {
    const double sigma_slope = SmoothstepSlope(transition_starts[i], transition_ends[i], c);
    if (sigma_slope != 0) slope += sigma_slope * (splines[i + 1].Value(t) - splines[i].Value(t));
  }
  return sign * slope;
}

double BandedMap::Inverse(double control, double value) const {
  const BandWeights weights = WeightsAt(*this, control);
  // A convex combination of increasing maps lies between them, so the inverses
  // of the active splines bracket the root.
  double low = 0, high = 0;
  bool first = true;
  for (size_t i = 0; i < splines.size(); ++i) {
    if (weights[i] <= 0) continue;
    const double t = splines[i].Inverse(value);
    low = first ? t : std::min(low, t);
    high = first ? t : std::max(high, t);
    first = false;
  }
  if (high - low <= 1e-15) return low;
  return SolveIncreasing(
      [this, &weights](double t) { return WeightedValueAndSlope(*this, weights, t); }, value, low,
      high);
}

bool BandedMap::Validate(std::string* error) const {
  if (splines.empty() || splines.size() > kMaxBands ||
      transition_starts.size() + 1 != splines.size() ||
      transition_ends.size() + 1 != splines.size()) {
    return Fail(error, "banded map: needs 1 to " + std::to_string(kMaxBands) +
                           " splines and one transition fewer");
  }
  for (size_t i = 0; i < transition_starts.size(); ++i) {
    if (!(transition_starts[i] < transition_ends[i]) ||
        (i > 0 && !(transition_ends[i - 1] <= transition_starts[i]))) {
      return Fail(error, "banded map: transition " + std::to_string(i) +
                             " is empty or overlaps the previous one");
    }
  }
  if (mirrored && !transition_starts.empty() && !(transition_starts[0] > 0)) {
    return Fail(error, "banded map: a mirrored map's first transition must start above 0");
  }
  for (const MonotoneSpline& spline : splines) {
    if (!spline.Validate(error)) return false;
  }
  return true;
}

// ------------------------------------------------------------------ BodyWarp

namespace {

std::array<int, 2> SecondaryAxes(int primary_axis) {
  return primary_axis == 0   ? std::array<int, 2>{1, 2}
         : primary_axis == 1 ? std::array<int, 2>{0, 2}
                             : std::array<int, 2>{0, 1};
}

Vector3d ApplyStage(const WarpStage& stage, const Vector3d& p) {
  const int a = stage.primary_axis;
  const std::array<int, 2> others = SecondaryAxes(a);
  Vector3d q;
  q[a] = stage.primary.Value(p[a]);
  for (int k = 0; k < 2; ++k) q[others[k]] = stage.secondary[k].Value(p[a], p[others[k]]);
  return q;
}

Vector3d InvertStage(const WarpStage& stage, const Vector3d& q) {
  const int a = stage.primary_axis;
  const std::array<int, 2> others = SecondaryAxes(a);
  Vector3d p;
  p[a] = stage.primary.Inverse(q[a]);
  for (int k = 0; k < 2; ++k) p[others[k]] = stage.secondary[k].Inverse(p[a], q[others[k]]);
  return p;
}

Eigen::Matrix3d StageJacobian(const WarpStage& stage, const Vector3d& p) {
  const int a = stage.primary_axis;
  const std::array<int, 2> others = SecondaryAxes(a);
  Eigen::Matrix3d jacobian = Eigen::Matrix3d::Zero();
  jacobian(a, a) = stage.primary.Slope(p[a]);
  for (int k = 0; k < 2; ++k) {
    const int b = others[k];
    jacobian(b, a) = stage.secondary[k].ControlSlope(p[a], p[b]);
    jacobian(b, b) = stage.secondary[k].Slope(p[a], p[b]);
  }
  return jacobian;
}

}  // namespace

Vector3d BodyWarp::Apply(const Vector3d& p) const {
  Vector3d q = p;
  for (const WarpStage& stage : stages) q = ApplyStage(stage, q);
  return q;
}

Vector3d BodyWarp::Inverse(const Vector3d& q) const {
  Vector3d p = q;
  for (auto stage = stages.rbegin(); stage != stages.rend(); ++stage) p = InvertStage(*stage, p);
  return p;
}

Eigen::Matrix3d BodyWarp::Jacobian(const Vector3d& p) const {
  Eigen::Matrix3d jacobian = Eigen::Matrix3d::Identity();
  Vector3d point = p;
  for (const WarpStage& stage : stages) {
    jacobian = StageJacobian(stage, point) * jacobian;
    point = ApplyStage(stage, point);
  }
  return jacobian;
}

bool BodyWarp::Validate(std::string* error) const {
  for (size_t i = 0; i < stages.size(); ++i) {
    const WarpStage& stage = stages[i];
    std::string detail;
    if (stage.primary_axis < 0 || stage.primary_axis > 2) {
      return Fail(error, "body warp '" + name + "': stage " + std::to_string(i) +
                             " has primary axis " + std::to_string(stage.primary_axis) +
                             "; use 0 (x), 1 (y) or 2 (z)");
    }
    if (!stage.primary.Validate(&detail) || !stage.secondary[0].Validate(&detail) ||
        !stage.secondary[1].Validate(&detail)) {
      return Fail(error, "body warp '" + name + "': stage " + std::to_string(i) + ": " + detail);
    }
  }
  return true;
}

const std::vector<std::string>& BodyWarpNames() {
  static const std::vector<std::string> names = {"remesh", "tall_thin", "heavy",
                                                 "child",  "long_arms", "short_legs"};
  return names;
}

std::optional<BodyWarp> MakeBodyWarp(const std::string& name) {
  BodyWarp warp;
  warp.name = name;
  if (name == "remesh") return warp;
  if (name == "tall_thin") {
    // Lengths x1.12, girth x0.85: the arm stage pre-compensates the trunk
    // stage's height scale in the arms' thickness.
    warp.stages = {ArmStage(1.12, 0.85 / 1.12, 1.0),
                   TrunkStage({Linear(1.12), 0.85, 0.85, 0.90, 1.05, 0.85, 0.90})};
    return warp;
  }
  if (name == "heavy") {
    warp.stages = {ArmStage(1.0, 1.3, 1.0),
                   TrunkStage({MonotoneSpline::Identity(), 1.3, 1.3, 1.05, 1.0, 1.3, 1.05})};
    return warp;
  }
  if (name == "child") {
    // Body heights x0.62, the head x0.85 (total x0.65), arms x0.58.
    const MonotoneSpline height =
        MonotoneSpline::FromSlopeProfile({{1.50, 0.62}, {1.58, 0.85}}, 0, 0);
    warp.stages = {ArmStage(0.58, 1.0, 1.0),
                   TrunkStage({height, 0.62, 0.66, 0.85, 0.62, 0.66, 0.85})};
    return warp;
  }
  if (name == "long_arms") {
    warp.stages = {ArmStage(1.2, 1.0, 1.0)};
    return warp;
  }
  if (name == "short_legs") {
    // Heights between the ankles and the hips x0.85; feet and upper body keep
    // their sizes.
    const MonotoneSpline height = MonotoneSpline::FromSlopeProfile(
        {{0.07, 1.0}, {0.13, 0.85}, {0.82, 0.85}, {0.92, 1.0}}, 0, 0);
    warp.stages = {TrunkStage({height, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0})};
    return warp;
  }
  if (name == "heavier") {
    // Trunk and thigh girth x1.35, arm girth x1.2, legs x0.9 long (heights
    // below the hips; the upper body keeps its size).
    const MonotoneSpline height = MonotoneSpline::FromSlopeProfile({{0.80, 0.9}, {0.92, 1.0}}, 0, 0);
    warp.stages = {ArmStage(1.0, 1.2, 1.2), TrunkStage({height, 1.35, 1.35, 1.0, 1.0, 1.35, 1.0})};
    return warp;
  }
  if (name == "young") {
    // Limbs x0.75, trunk x0.85, head x1.3 (heights, widths and depths).
    const MonotoneSpline height =
        MonotoneSpline::FromSlopeProfile({{0.80, 0.75}, {0.92, 0.85}, {1.50, 0.85}, {1.58, 1.3}}, 0, 0);
    warp.stages = {ArmStage(0.75, 0.85, 0.85), TrunkStage({height, 0.75, 0.85, 1.3, 0.75, 0.85, 1.3})};
    return warp;
  }
  return std::nullopt;
}

}  // namespace rigcook::procedural
