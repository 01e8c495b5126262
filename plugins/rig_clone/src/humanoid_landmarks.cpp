#include "humanoid_landmarks.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <optional>
#include <queue>
#include <utility>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <nlohmann/json.hpp>

#include "character_surface.h"
#include "geometry/landmark_warp.h"
#include "geometry/mesh_connectivity.h"
#include "geometry/point_tree.h"
#include "geometry/ray_caster.h"
#include "geometry/surface_closest_points.h"
#include "pose_reference.h"
#include "rig_math.h"

namespace rigcook::clone {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// ---------------------------------------------------------------------------
// The standard layout's rules.

// The tip of the vertices for which keep holds along score: the kept vertex
// nearest the centroid of those within tip_depth of the highest score (a
// single extremal vertex jumps about on a flat fingertip); nullopt when none
// is kept.
template <typename Keep, typename Score>
std::optional<Eigen::Vector3d> Tip(const Eigen::MatrixXd& V, Keep keep, Score score, double tip_depth) {
  double best = -kInfinity;
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    const Eigen::Vector3d p = V.row(v).transpose();
    if (keep(p)) best = std::max(best, score(p));
  }
  if (!std::isfinite(best)) return std::nullopt;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  int count = 0;
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    const Eigen::Vector3d p = V.row(v).transpose();
    if (keep(p) && score(p) >= best - tip_depth) centroid += p, ++count;
  }
  centroid /= count;
  std::optional<Eigen::Vector3d> nearest;
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    const Eigen::Vector3d p = V.row(v).transpose();
    if (keep(p) && score(p) >= best - tip_depth && (!nearest || (p - centroid).norm() < (*nearest - centroid).norm())) {
      nearest = p;
    }
  }
  return nearest;
}

// ---------------------------------------------------------------------------
// The surface as a graph: welded edges, plus bridges between separate pieces.

struct SurfaceGraph {
  std::vector<int> start;  // V + 1
  std::vector<int> to;
  std::vector<double> length;
};

int FindRoot(std::vector<int>& parent, int a) {
  while (parent[a] != a) a = parent[a] = parent[parent[a]];
  return a;
}

// Pieces within `reach` of another are also bridged at their closest vertices, the
// nearest pairs first, until one piece remains or none is within reach.
SurfaceGraph BuildGraph(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, double seam, double reach) {
  const int count = static_cast<int>(V.rows());
  const MeshConnectivity connectivity(count, F);
  std::vector<std::array<int, 2>> edges;
  edges.reserve(static_cast<size_t>(connectivity.edge_count()));
  std::vector<int> parent(static_cast<size_t>(count));
  std::iota(parent.begin(), parent.end(), 0);
  for (int e = 0; e < connectivity.edge_count(); ++e) {
    const auto& ends = connectivity.edge_vertices(e);
    edges.push_back(ends);
    parent[FindRoot(parent, ends[0])] = FindRoot(parent, ends[1]);
  }
  // Seams: every vertex joins its nearest vertex of another piece within
  // `seam` (a garment over the skin, a head modelled apart, limbs pushed into
  // a trunk), so that paths cross between pieces wherever they meet, not at
  // one point.
  const PointTree tree(V);
  auto in_a_face = [&](int v) { return connectivity.neighbours_begin(v) != connectivity.neighbours_end(v); };
  // The nearest vertex to v (among its `neighbours` nearest, at most 24) in
  // a face of another piece, and its distance; -1 when there is none.
  auto nearest_other = [&](const std::vector<int>& piece, int v, size_t neighbours) -> std::pair<int, double> {
    Eigen::Index indices[24];
    double distances[24];
    const Eigen::Vector3d p = V.row(v).transpose();
    const size_t found = tree.Nearest(p.data(), std::min<size_t>(neighbours, 24), indices, distances);
    for (size_t k = 0; k < found; ++k) {
      const int w = static_cast<int>(indices[k]);
      if (piece[w] != piece[v] && in_a_face(w)) return {w, std::sqrt(distances[k])};
    }
    return {-1, kInfinity};
  };
  auto pieces = [&] {
    std::vector<int> piece(static_cast<size_t>(count));
    for (int v = 0; v < count; ++v) piece[v] = FindRoot(parent, v);
    return piece;
  };
  {
    const std::vector<int> piece = pieces();
    for (int v = 0; v < count; ++v) {
      if (!in_a_face(v)) continue;
      const auto [w, d] = nearest_other(piece, v, 16);
      if (w >= 0 && d <= seam) {
        edges.push_back({v, w});
        parent[FindRoot(parent, v)] = FindRoot(parent, w);
      }
    }
  }
  // Bridges: each piece's closest vertex pair to another piece.
  for (int round = 0; round < 8; ++round) {
    const std::vector<int> piece = pieces();
    struct Bridge {
      double distance;
      int a, b;
    };
    std::vector<Bridge> best(static_cast<size_t>(count), Bridge{kInfinity, -1, -1});
    bool any = false;
    for (int v = 0; v < count; ++v) {
      if (!in_a_face(v)) continue;
      const auto [w, d] = nearest_other(piece, v, 24);
      if (w >= 0 && d <= reach && d < best[piece[v]].distance) best[piece[v]] = {d, v, w}, any = true;
    }
    if (!any) break;
    std::vector<Bridge> bridges;
    for (const Bridge& bridge : best) {
      if (bridge.a >= 0) bridges.push_back(bridge);
    }
    std::sort(bridges.begin(), bridges.end(), [](const Bridge& x, const Bridge& y) {
      return x.distance != y.distance ? x.distance < y.distance : x.a < y.a;
    });
    bool joined = false;
    for (const Bridge& bridge : bridges) {
      const int ra = FindRoot(parent, bridge.a), rb = FindRoot(parent, bridge.b);
      if (ra == rb) continue;
      parent[ra] = rb;
      edges.push_back({bridge.a, bridge.b});
      joined = true;
    }
    if (!joined) break;
  }
  SurfaceGraph graph;
  graph.start.assign(static_cast<size_t>(count) + 1, 0);
  for (const auto& e : edges) ++graph.start[e[0] + 1], ++graph.start[e[1] + 1];
  for (int v = 0; v < count; ++v) graph.start[v + 1] += graph.start[v];
  graph.to.resize(2 * edges.size());
  graph.length.resize(2 * edges.size());
  std::vector<int> fill(graph.start.begin(), graph.start.end() - 1);
  for (const auto& e : edges) {
    const double length = (V.row(e[0]) - V.row(e[1])).norm();
    graph.to[fill[e[0]]] = e[1], graph.length[fill[e[0]]++] = length;
    graph.to[fill[e[1]]] = e[0], graph.length[fill[e[1]]++] = length;
  }
  return graph;
}

// Dijkstra from source; previous (optional) gets each vertex's predecessor.
std::vector<double> Distances(const SurfaceGraph& graph, int source, std::vector<int>* previous = nullptr) {
  const size_t count = graph.start.size() - 1;
  std::vector<double> distance(count, kInfinity);
  if (previous != nullptr) previous->assign(count, -1);
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
  distance[source] = 0;
  queue.push({0.0, source});
  while (!queue.empty()) {
    const auto [d, v] = queue.top();
    queue.pop();
    if (d > distance[v]) continue;
    for (int slot = graph.start[v]; slot < graph.start[v + 1]; ++slot) {
      const int w = graph.to[slot];
      const double through = d + graph.length[slot];
      if (through < distance[w]) {
        distance[w] = through;
        if (previous != nullptr) (*previous)[w] = v;
        queue.push({through, w});
      }
    }
  }
  return distance;
}

int ArgMax(const std::vector<double>& values) {
  int best = -1;
  for (size_t i = 0; i < values.size(); ++i) {
    if (std::isfinite(values[i]) && (best < 0 || values[i] > values[best])) best = static_cast<int>(i);
  }
  return best;
}

// The unit coordinate axis within max_degrees of direction, or direction.
Eigen::Vector3d SnapToAxis(const Eigen::Vector3d& direction, double max_degrees) {
  int axis = 0;
  direction.cwiseAbs().maxCoeff(&axis);
  Eigen::Vector3d snapped = Eigen::Vector3d::Zero();
  snapped[axis] = direction[axis] > 0 ? 1 : -1;
  const double cosine = std::clamp(snapped.dot(direction.normalized()), -1.0, 1.0);
  return std::acos(cosine) * 180 / M_PI <= max_degrees ? snapped : direction.normalized();
}

// Where a field linear over a triangle (value[k] at V's row corner[k])
// crosses level t: the ends of that segment; false when it does not cross.
bool Crossing(const Eigen::MatrixXd& V, const int corner[3], const double value[3], double t, Eigen::Vector3d ends[2]) {
  int found = 0;
  for (int e = 0; e < 3 && found < 2; ++e) {
    const int i = e, j = (e + 1) % 3;
    if ((value[i] < t) == (value[j] < t)) continue;
    const double f = (t - value[i]) / (value[j] - value[i]);
    ends[found++] = V.row(corner[i]).transpose() + f * (V.row(corner[j]) - V.row(corner[i])).transpose();
  }
  return found == 2;
}

// Level sets of a distance field: the isolines at (k + 1/2) step, traced
// through the faces (linear interpolation along their edges, so a coarse mesh
// gives as many samples as a fine one), with each isoline's length-weighted
// centroid and mean distance from that centroid.
struct Bands {
  std::vector<Eigen::Vector3d> centroid;
  std::vector<double> radius;
  std::vector<double> area;  // the isoline's length
};

Bands LevelSets(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const std::vector<double>& distance, double step,
                int band_count) {
  Bands bands;
  bands.centroid.assign(static_cast<size_t>(band_count), Eigen::Vector3d::Zero());
  bands.radius.assign(static_cast<size_t>(band_count), 0);
  bands.area.assign(static_cast<size_t>(band_count), 0);
  struct Piece {
    int band;
    double length;
    Eigen::Vector3d middle;
  };
  std::vector<Piece> pieces;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const int corner[3] = {F(f, 0), F(f, 1), F(f, 2)};
    const double d[3] = {distance[corner[0]], distance[corner[1]], distance[corner[2]]};
    if (!std::isfinite(d[0]) || !std::isfinite(d[1]) || !std::isfinite(d[2])) continue;
    const double low = std::min({d[0], d[1], d[2]}), high = std::max({d[0], d[1], d[2]});
    const int first = std::max(0, static_cast<int>(std::ceil(low / step - 0.5)));
    const int last = std::min(band_count - 1, static_cast<int>(std::floor(high / step - 0.5)));
    for (int k = first; k <= last; ++k) {
      Eigen::Vector3d ends[2];
      if (!Crossing(V, corner, d, (k + 0.5) * step, ends)) continue;
      const double length = (ends[1] - ends[0]).norm();
      if (length <= 0) continue;
      pieces.push_back({k, length, 0.5 * (ends[0] + ends[1])});
      bands.centroid[k] += length * pieces.back().middle;
      bands.area[k] += length;
    }
  }
  for (int k = 0; k < band_count; ++k) {
    if (bands.area[k] > 0) bands.centroid[k] /= bands.area[k];
  }
  for (const Piece& piece : pieces) bands.radius[piece.band] += piece.length * (piece.middle - bands.centroid[piece.band]).norm();
  for (int k = 0; k < band_count; ++k) {
    if (bands.area[k] > 0) bands.radius[k] /= bands.area[k];
  }
  return bands;
}

double Median(std::vector<double> values) {
  if (values.empty()) return 0;
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  return values[values.size() / 2];
}

// A cross-section: its centre and its extent along the body's axes (the
// area-weighted mean distance of its vertices from the centre along forward,
// left and up), the unit in which a joint's offset from the centre is kept,
// so that it scales with the girth.
struct Centre {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d extent = Eigen::Vector3d::Ones();  // forward, left, up
};

// The section at height h of the faces of the two regions (a face belongs
// to a region when all its corners do): the plane's intersection segments,
// length-weighted, so that a coarse mesh gives a full ring. nullopt when the
// plane meets none of them.
std::optional<Centre> Section(const HumanoidShape& shape, int region_a, int region_b, double h) {
  const Eigen::Vector3d& up = shape.frame.up;
  struct Piece {
    double length;
    Eigen::Vector3d middle;
  };
  std::vector<Piece> pieces;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double total = 0;
  for (Eigen::Index f = 0; f < shape.F.rows(); ++f) {
    int corner[3];
    double height[3];
    bool in = true;
    for (int k = 0; k < 3; ++k) {
      corner[k] = shape.F(f, k);
      const int r = shape.region[corner[k]];
      in = in && (r == region_a || r == region_b);
      height[k] = shape.V.row(corner[k]).dot(up);
    }
    Eigen::Vector3d ends[2];
    if (!in || !Crossing(shape.V, corner, height, h, ends)) continue;
    const double length = (ends[1] - ends[0]).norm();
    if (length <= 0) continue;
    pieces.push_back({length, 0.5 * (ends[0] + ends[1])});
    sum += length * pieces.back().middle;
    total += length;
  }
  if (total <= 0) return std::nullopt;
  Centre centre;
  centre.point = sum / total;
  Eigen::Vector3d spread = Eigen::Vector3d::Zero();
  for (const Piece& piece : pieces) {
    const Eigen::Vector3d d = piece.middle - centre.point;
    spread += piece.length * Eigen::Vector3d(std::abs(d.dot(shape.frame.forward)), std::abs(d.dot(shape.frame.left)), 0);
  }
  centre.extent = (spread / total).cwiseMax(1e-3 * shape.height);
  centre.extent[2] = centre.extent[0];  // a plane's section has no height of its own
  return centre;
}

// The nearest non-empty section, searching outwards from h within [low, high],
// centred at height h exactly.
Centre SectionNear(const HumanoidShape& shape, int region_a, int region_b, double h, double low, double high) {
  const double half_width = 0.01 * shape.height;
  for (int k = 0; k < 40; ++k) {
    for (double sign : {1.0, -1.0}) {
      const double at = std::clamp(h + sign * k * half_width, low, high);
      if (std::optional<Centre> c = Section(shape, region_a, region_b, at)) {
        c->point += (h - c->point.dot(shape.frame.up)) * shape.frame.up;
        return *c;
      }
    }
  }
  Centre fallback;
  fallback.point = shape.crotch + (h - shape.crotch.dot(shape.frame.up)) * shape.frame.up;
  fallback.extent.setConstant(0.05 * shape.height);
  return fallback;
}

// A point along a polyline sampled every step, at arc parameter t (clamped
// before 0; extrapolated along the last segment beyond the end).
Eigen::Vector3d AlongLine(const std::vector<Eigen::Vector3d>& line, double step, double t) {
  if (line.size() == 1) return line[0];
  const double k = std::max(0.0, t / step);
  const size_t i = std::min(static_cast<size_t>(k), line.size() - 2);
  const double f = k - static_cast<double>(i);
  return line[i] + f * (line[i + 1] - line[i]);
}

// The arc parameter of the point of the polyline nearest p (extending the last
// segment outward).
double NearestOnLine(const std::vector<Eigen::Vector3d>& line, double step, const Eigen::Vector3d& p) {
  double best_t = 0, best_distance = kInfinity;
  for (size_t i = 0; i + 1 < line.size(); ++i) {
    const Eigen::Vector3d a = line[i], ab = line[i + 1] - line[i];
    const double length_squared = ab.squaredNorm();
    double f = length_squared > 0 ? (p - a).dot(ab) / length_squared : 0;
    f = std::max(0.0, i + 2 == line.size() ? f : std::min(1.0, f));
    const double d = (a + f * ab - p).norm();
    if (d < best_distance) best_distance = d, best_t = (static_cast<double>(i) + f) * step;
  }
  return best_t;
}

Eigen::Vector3d Outward(const BodyFrame& frame, int side) { return side == 0 ? frame.left : Eigen::Vector3d(-frame.left); }

// The direction with its component along the limb axis taken out: a ray
// across the limb, whichever way the limb points (a bent elbow's forearm
// has a forward part, along which a "forward" ray would run down the hand).
Eigen::Vector3d Across(const Eigen::Vector3d& direction, const Eigen::Vector3d& axis) {
  const double length = axis.norm();
  if (length == 0) return direction;
  const Eigen::Vector3d unit = axis / length;
  const Eigen::Vector3d across = direction - direction.dot(unit) * unit;
  return across.norm() > 0.25 * direction.norm() ? across : direction;
}

// Where an arm meets the trunk: its level sets' radius starts to grow at this
// rate (0 along a limb, about 1 spreading over a wide surface). On the
// procedural variants 0.3-0.5 place every landmark within 1.3% of the
// height; 0.6 and more let the arm run on into the trunk.
constexpr double kJunctionSlope = 0.4;

// Region codes.
constexpr int8_t kTrunk = 0, kArm = 1, kLeg = 3;

}  // namespace

const std::vector<std::string>& StandardLandmarkNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> list = {"head_top", "chin",  "neck_front", "neck_back", "chest",
                                     "upper_back", "navel", "lower_back", "crotch"};
    for (const char* side : {"l_", "r_"}) {
      for (const char* name : {"shoulder_top", "elbow_back", "wrist_front", "hand_tip", "hip_side", "knee_cap",
                               "ankle_outer", "heel", "toe"}) {
        list.push_back(std::string(side) + name);
      }
    }
    return list;
  }();
  return names;
}

StatusOr<LandmarkSet> PlaceStandardLandmarks(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                             const HumanoidJoints& joints, const BodyFrame& frame,
                                             double layer_depth, bool with_loop, const std::string& file) {
  const RayCaster caster(V, F);
  LandmarkSet set;
  set.file = file;
  std::string missed;
  auto add = [&](const std::string& name, const std::optional<Eigen::Vector3d>& p) {
    if (!p) {
      if (missed.empty()) missed = name;
      return;
    }
    set.landmarks.push_back({name, *p});
  };
  // Where the ray from a joint leaves the body: its last crossing of a
  // surface within layer_depth of the first, the outermost of layers (a shirt
  // over the skin), which is the one a person clicks.
  // (Stepping past a hit by a 3000th of the layer depth, 10 um for 3 cm.)
  auto exit = [&](const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) -> std::optional<Eigen::Vector3d> {
    const Eigen::Vector3d unit = direction.normalized();
    std::optional<RayHit> hit = caster.Cast(origin, unit);
    if (!hit) return std::nullopt;
    double distance = hit->distance;
    for (std::optional<RayHit> next = caster.Cast(origin, unit, distance + layer_depth / 3000);
         next && next->distance < distance + layer_depth;
         next = caster.Cast(origin, unit, distance + layer_depth / 3000)) {
      distance = next->distance;
    }
    return origin + distance * unit;
  };
  const Eigen::Vector3d& up = frame.up;
  const Eigen::Vector3d& forward = frame.forward;
  const std::optional<Eigen::Vector3d> head_top = exit(joints.head, up);
  add("head_top", head_top);
  // The front of the face, a third of the way from the head joint to the top.
  add("chin", head_top ? exit(joints.head + (*head_top - joints.head) / 3, forward) : std::nullopt);
  add("neck_front", exit(joints.neck, forward));
  add("neck_back", exit(joints.neck, -forward));
  add("chest", exit(joints.chest, forward));
  add("upper_back", exit(joints.chest, -forward));
  add("navel", exit(joints.spine, forward));
  add("lower_back", exit(joints.spine, -forward));
  add("crotch", exit(joints.hips, -up));
  for (int side = 0; side < 2; ++side) {
    const std::string prefix = side == 0 ? "l_" : "r_";
    const Eigen::Vector3d outward = Outward(frame, side);
    add(prefix + "shoulder_top", exit(joints.shoulder[side], up));
    const Eigen::Vector3d upper_arm = (joints.elbow[side] - joints.shoulder[side]).normalized();
    const Eigen::Vector3d forearm = joints.wrist[side] - joints.elbow[side];
    const Eigen::Vector3d along = forearm.normalized();
    add(prefix + "elbow_back", exit(joints.elbow[side], Across(-forward, upper_arm + along)));
    add(prefix + "wrist_front", exit(joints.wrist[side], Across(forward, along)));
    // The hand's tip: the vertex farthest along the forearm beyond the wrist,
    // within a forearm's length of the wrist.
    add(prefix + "hand_tip", Tip(
                                 V,
                                 [&](const Eigen::Vector3d& p) {
                                   const Eigen::Vector3d d = p - joints.wrist[side];
                                   return d.dot(along) > 0 && d.norm() < forearm.norm();
                                 },
                                 [&](const Eigen::Vector3d& p) { return (p - joints.wrist[side]).dot(along); },
                                 0.05 * forearm.norm()));
    add(prefix + "hip_side", exit(joints.upper_leg[side], outward));
    const Eigen::Vector3d thigh = (joints.knee[side] - joints.upper_leg[side]).normalized();
    const Eigen::Vector3d shin = (joints.ankle[side] - joints.knee[side]).normalized();
    add(prefix + "knee_cap", exit(joints.knee[side], Across(forward, thigh + shin)));
    add(prefix + "ankle_outer", exit(joints.ankle[side], outward));
    // The heel: back and down from the ankle, turned with the shin (a bent
    // knee lifts the foot with it).
    const Eigen::Matrix3d shin_turn = Eigen::Quaterniond::FromTwoVectors(-up, shin).toRotationMatrix();
    add(prefix + "heel", exit(joints.ankle[side], shin_turn * (-forward - 0.5 * up)));
    // The toe: the foremost vertex below the ankle and nearer this ankle than the other.
    const Eigen::Vector3d& ankle = joints.ankle[side];
    const Eigen::Vector3d& other_ankle = joints.ankle[1 - side];
    add(prefix + "toe", Tip(
                            V,
                            [&](const Eigen::Vector3d& p) {
                              return (p - ankle).dot(up) < 0 && (p - ankle).norm() < (p - other_ankle).norm();
                            },
                            [&](const Eigen::Vector3d& p) { return p.dot(forward); },
                            0.02 * (joints.knee[side] - ankle).norm()));
  }
  if (!missed.empty()) return InvalidInput(file, "landmark " + missed, "its ray from the joint misses the body");
  if (with_loop) set.cuts = {{"head_top", "l_hand_tip", "l_toe", "crotch", "r_toe", "r_hand_tip"}};
  return set;
}

StatusOr<HumanoidShape> AnalyzeHumanoid(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const std::string& file) {
  auto refuse = [&](const std::string& why) {
    return InvalidInput(file, "shape", "cannot place landmarks: " + why +
                                           "; it does not look like a humanoid, so it needs a landmarks file");
  };
  HumanoidShape shape;
  shape.V = V;
  shape.F = F;
  const int count = static_cast<int>(V.rows());
  if (count < 50 || F.rows() < 50) return refuse("it has too few vertices (" + std::to_string(count) + ")");
  const double diagonal = (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();
  if (!(diagonal > 0) || !std::isfinite(diagonal)) return refuse("it has no extent");
  shape.area.assign(static_cast<size_t>(count), 0);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    const double third = (b - a).cross(c - a).norm() / 6;
    for (int k = 0; k < 3; ++k) shape.area[F(f, k)] += third;
  }
  const SurfaceGraph graph = BuildGraph(V, F, 0.01 * diagonal, 0.05 * diagonal);

  // 1. Extremities: farthest-point samples by geodesic distance, starting
  // from the vertex farthest from the first vertex in a face.
  int seed = 0;
  while (seed < count && graph.start[seed] == graph.start[seed + 1]) ++seed;
  if (seed == count) return refuse("it has no faces");
  std::vector<std::vector<double>> fields;
  std::vector<int> tips;
  {
    const std::vector<double> from_seed = Distances(graph, seed);
    tips.push_back(ArgMax(from_seed));
  }
  // The first four samples are the limbs' tips (hands and feet); the head is
  // then the point farthest from them in sum, away from them all (on a long-
  // armed body the small of the back is farther from the nearest limb tip
  // than the crown is, but much nearer the feet).
  std::vector<double> nearest_tip(static_cast<size_t>(count), kInfinity);
  for (int k = 0; k < 4; ++k) {
    fields.push_back(Distances(graph, tips.back()));
    for (int v = 0; v < count; ++v) nearest_tip[v] = std::min(nearest_tip[v], fields.back()[v]);
    if (k < 3) tips.push_back(ArgMax(nearest_tip));
  }
  {
    const double span = fields[0][tips[1]];
    int crown = -1;
    double best = -1;
    for (int v = 0; v < count; ++v) {
      if (!(nearest_tip[v] > 0.25 * span) || !std::isfinite(nearest_tip[v])) continue;
      const double sum = fields[0][v] + fields[1][v] + fields[2][v] + fields[3][v];
      if (sum > best) best = sum, crown = v;
    }
    if (crown < 0) return refuse("it has no head apart from its limbs");
    tips.push_back(crown);
    fields.push_back(Distances(graph, crown));
  }
  // Pieces the bridges did not reach stay out (a prop far from the body).
  std::vector<char> reached(static_cast<size_t>(count));
  for (int v = 0; v < count; ++v) reached[v] = std::isfinite(fields[0][v]);
  auto geodesic = [&](int a, int b) { return fields[a][tips[b]]; };
  // Which tip is the head, and how the other four pair into hands and feet:
  // the assignment a left-right symmetric body makes symmetric. Each pair is
  // as far from the head on both sides, and a left hand is as far from the
  // left foot (and from the right foot) as the right hand from the right (and
  // left) one. The feet are the pair farther from the head.
  int head = 0, foot[2] = {1, 2}, hand[2] = {3, 4};
  {
    double best = kInfinity;
    for (int h = 0; h < 5; ++h) {
      int rest[4], n = 0;
      for (int a = 0; a < 5; ++a) {
        if (a != h) rest[n++] = a;
      }
      // The three ways to pair rest: (0,k) and the other two.
      for (int k = 1; k < 4; ++k) {
        const int p[2] = {rest[0], rest[k]};
        int q[2], m = 0;
        for (int i = 1; i < 4; ++i) {
          if (i != k) q[m++] = rest[i];
        }
        const double cross = std::min(std::abs(geodesic(p[0], q[0]) - geodesic(p[1], q[1])) +
                                          std::abs(geodesic(p[0], q[1]) - geodesic(p[1], q[0])),
                                      std::abs(geodesic(p[0], q[1]) - geodesic(p[1], q[0])) +
                                          std::abs(geodesic(p[0], q[0]) - geodesic(p[1], q[1])));
        const double asymmetry = std::abs(geodesic(h, p[0]) - geodesic(h, p[1])) +
                                 std::abs(geodesic(h, q[0]) - geodesic(h, q[1])) + cross;
        if (asymmetry < best) {
          best = asymmetry;
          head = h;
          const bool p_feet = geodesic(h, p[0]) + geodesic(h, p[1]) > geodesic(h, q[0]) + geodesic(h, q[1]);
          foot[0] = p_feet ? p[0] : q[0], foot[1] = p_feet ? p[1] : q[1];
          hand[0] = p_feet ? q[0] : p[0], hand[1] = p_feet ? q[1] : p[1];
        }
      }
    }
  }
  const double leg_reach = 0.5 * (geodesic(head, foot[0]) + geodesic(head, foot[1]));
  const double arm_reach = 0.5 * (geodesic(head, hand[0]) + geodesic(head, hand[1]));
  if (!std::isfinite(leg_reach) || leg_reach <= 0) return refuse("its extremities are not connected");
  if (std::abs(geodesic(head, foot[0]) - geodesic(head, foot[1])) > 0.15 * leg_reach ||
      std::abs(geodesic(head, hand[0]) - geodesic(head, hand[1])) > 0.15 * leg_reach) {
    return refuse("its limbs are not in left and right pairs of similar length");
  }
  auto position = [&](int vertex) { return Eigen::Vector3d(V.row(vertex).transpose()); };
  // Each tip must end a limb: the level set a fifth of the body's reach from
  // it is a narrow ring, not a growing cap (the corner of a box, the rim of a can).
  const double step = 0.01 * leg_reach;
  const int band_count = static_cast<int>(0.7 * leg_reach / step);
  std::vector<Bands> bands(5);  // the head's are not needed
  for (int a = 0; a < 5; ++a) {
    if (a == head) continue;
    bands[a] = LevelSets(V, F, fields[a], step, band_count);
    std::vector<double> radii;
    for (int k = static_cast<int>(0.12 * leg_reach / step); k < static_cast<int>(0.2 * leg_reach / step); ++k) {
      radii.push_back(bands[a].radius[k]);
    }
    if (Median(radii) > 0.09 * leg_reach) {
      return refuse("it has no five limb tips (head, hands and feet)");
    }
  }
  if (arm_reach > 0.95 * leg_reach) return refuse("its hands are not nearer its head than its feet are");

  // 2. The crotch: the highest point of the shortest path between the feet.
  std::vector<int> previous;
  Distances(graph, tips[foot[0]], &previous);
  std::vector<int> path;
  for (int v = tips[foot[1]]; v >= 0; v = previous[v]) path.push_back(v);
  shape.head_tip = position(tips[head]);
  auto highest_on_path = [&](const Eigen::Vector3d& up) {
    int best = path.front();
    for (int v : path) {
      if (position(v).dot(up) > position(best).dot(up)) best = v;
    }
    return position(best);
  };
  const Eigen::Vector3d feet_middle = 0.5 * (position(tips[foot[0]]) + position(tips[foot[1]]));
  shape.crotch = highest_on_path((shape.head_tip - feet_middle).normalized());
  Eigen::Vector3d up = shape.head_tip - shape.crotch;
  const double trunk = up.norm();
  if (trunk < 0.2 * leg_reach) return refuse("it has no trunk between its legs and head");
  up = SnapToAxis(up, 8);
  // The legs hang from the crotch roughly along the trunk; a quadruped's
  // legs stand across its body.
  const Eigen::Vector3d legs = shape.crotch - feet_middle;
  if (legs.normalized().dot(up) < std::cos(40 * M_PI / 180)) {
    return refuse("its legs do not continue its trunk (bent at the hips, as a four-legged body's are)");
  }
  // Facing: along each foot, from the centroid of its lowest part to its tip.
  Eigen::Vector3d forward = Eigen::Vector3d::Zero();
  for (int side = 0; side < 2; ++side) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    double area = 0;
    for (int v = 0; v < count; ++v) {
      if (fields[foot[side]][v] < 0.12 * leg_reach) sum += shape.area[v] * position(v), area += shape.area[v];
    }
    if (area > 0) forward += position(tips[foot[side]]) - sum / area;
  }
  forward -= forward.dot(up) * up;
  if (forward.norm() < 1e-3 * leg_reach) return refuse("its feet show no facing direction");
  forward = SnapToAxis(forward, 8);
  forward = (forward - forward.dot(up) * up).normalized();
  shape.frame.up = up;
  shape.frame.forward = forward;
  shape.frame.left = up.cross(forward).normalized();
  if ((position(tips[hand[0]]) - position(tips[hand[1]])).dot(shape.frame.left) < 0) std::swap(hand[0], hand[1]);
  if ((position(tips[foot[0]]) - position(tips[foot[1]])).dot(shape.frame.left) < 0) std::swap(foot[0], foot[1]);
  shape.crotch = highest_on_path(up);

  // 3. Regions, arms' centrelines, floor and top.
  shape.region.assign(static_cast<size_t>(count), -1);
  for (int side = 0; side < 2; ++side) {
    const Bands& arm = bands[hand[side]];
    std::vector<double> radii;
    for (int k = static_cast<int>(0.08 * leg_reach / step); k < static_cast<int>(0.18 * leg_reach / step); ++k) {
      if (arm.area[k] > 0) radii.push_back(arm.radius[k]);
    }
    const double arm_radius = Median(radii);
    int junction = band_count - 1;
    for (int k = static_cast<int>(0.12 * leg_reach / step); k + 2 < band_count; ++k) {
      const double slope = (arm.radius[k + 2] - arm.radius[k - 1]) / (3 * step);
      if (slope > kJunctionSlope && arm.radius[k] > 1.2 * arm_radius) {
        junction = k;
        break;
      }
    }
    shape.arm_length[side] = junction * step;
    shape.arm_step = step;
    shape.arm_line[side].clear();
    shape.arm_radius[side].clear();
    for (int k = 0; k < junction; ++k) {
      shape.arm_radius[side].push_back(arm.area[k] > 0 ? arm.radius[k] : arm_radius);
      if (arm.area[k] > 0) {
        shape.arm_line[side].push_back(arm.centroid[k]);
      } else if (!shape.arm_line[side].empty()) {
        shape.arm_line[side].push_back(shape.arm_line[side].back());
      } else {
        shape.arm_line[side].push_back(position(tips[hand[side]]));
      }
    }
    if (shape.arm_line[side].size() < 2) return refuse("its arms are too short");
  }
  const double crotch_height = shape.crotch.dot(up);
  for (int v = 0; v < count; ++v) {
    if (!reached[v]) continue;
    const double h = position(v).dot(up);
    int8_t region = kTrunk;
    for (int side = 0; side < 2 && region == kTrunk; ++side) {
      if (fields[hand[side]][v] < shape.arm_length[side]) region = static_cast<int8_t>(kArm + side);
    }
    if (region == kTrunk && h < crotch_height) {
      region = static_cast<int8_t>(kLeg + (fields[foot[0]][v] <= fields[foot[1]][v] ? 0 : 1));
    }
    shape.region[v] = region;
  }
  shape.floor[0] = shape.floor[1] = kInfinity;
  shape.top = -kInfinity;
  double lowest = kInfinity;
  for (int v = 0; v < count; ++v) {
    if (shape.region[v] < 0) continue;
    const double h = position(v).dot(up);
    lowest = std::min(lowest, h);
    if (shape.region[v] >= kLeg) shape.floor[shape.region[v] - kLeg] = std::min(shape.floor[shape.region[v] - kLeg], h);
    if (shape.region[v] == kTrunk) shape.top = std::max(shape.top, h);
  }
  if (!std::isfinite(shape.floor[0]) || !std::isfinite(shape.floor[1]) || !std::isfinite(shape.top)) {
    return refuse("it has no legs below its crotch");
  }
  shape.height = shape.top - lowest;
  // The neck: the trunk's narrowest section between the arms' junctions and
  // the top of the head.
  {
    double from = -kInfinity;
    for (int side = 0; side < 2; ++side) from = std::max(from, shape.arm_line[side].back().dot(up));
    from = std::clamp(from, crotch_height + 0.3 * (shape.top - crotch_height), shape.top - 0.1 * shape.height);
    double narrowest = kInfinity;
    shape.neck = 0.5 * (from + shape.top);
    for (double h = from; h < shape.top - 0.05 * shape.height; h += 0.005 * shape.height) {
      const std::optional<Centre> section = Section(shape, kTrunk, kTrunk, h);
      if (!section) continue;
      const double girth = section->extent[0] + section->extent[1];
      if (girth < narrowest) narrowest = girth, shape.neck = h;
    }
  }
  for (int side = 0; side < 2; ++side) {
    shape.hand_tip[side] = position(tips[hand[side]]);
    shape.foot_tip[side] = position(tips[foot[side]]);
  }
  return shape;
}

namespace {

// Offsets in the frame (forward, outward, up), in units of the centre's extent.
HumanoidProportions::Role Offsets(const HumanoidShape& shape, int side, double fraction, const Centre& centre,
                                  const Eigen::Vector3d& joint) {
  const BodyFrame& frame = shape.frame;
  const Eigen::Vector3d offset = joint - centre.point;
  return {fraction, offset.dot(frame.forward) / centre.extent[0], offset.dot(Outward(frame, side)) / centre.extent[1],
          offset.dot(frame.up) / centre.extent[2]};
}

Eigen::Vector3d Apply(const HumanoidShape& shape, int side, const Centre& centre, const HumanoidProportions::Role& role) {
  const BodyFrame& frame = shape.frame;
  return centre.point + role.forward * centre.extent[0] * frame.forward +
         role.outward * centre.extent[1] * Outward(frame, side) + role.up * centre.extent[2] * frame.up;
}

double Up(const HumanoidShape& shape, const Eigen::Vector3d& p) { return p.dot(shape.frame.up); }

// Trunk joints: by height, 0 at the crotch, 1 at the neck's narrowest and 2
// at the top of the head (piecewise linear, so that a child's big head and
// short neck keep their joints where they belong); offset from the trunk's
// section there.
double TrunkFraction(const HumanoidShape& shape, double h) {
  const double low = Up(shape, shape.crotch);
  return h <= shape.neck ? (h - low) / (shape.neck - low) : 1 + (h - shape.neck) / (shape.top - shape.neck);
}

double TrunkHeight(const HumanoidShape& shape, double fraction) {
  const double low = Up(shape, shape.crotch);
  return fraction <= 1 ? low + fraction * (shape.neck - low) : shape.neck + (fraction - 1) * (shape.top - shape.neck);
}

HumanoidProportions::Role MeasureTrunk(const HumanoidShape& shape, const Eigen::Vector3d& joint) {
  const double h = Up(shape, joint);
  return Offsets(shape, 0, TrunkFraction(shape, h), SectionNear(shape, kTrunk, kTrunk, h, Up(shape, shape.crotch), shape.top),
                 joint);
}

Eigen::Vector3d EstimateTrunk(const HumanoidShape& shape, const HumanoidProportions::Role& role) {
  // Kept strictly inside the trunk's extent, so that its rays start inside the body.
  const double h = TrunkHeight(shape, std::clamp(role.fraction, 0.03, 1.97));
  return Apply(shape, 0, SectionNear(shape, kTrunk, kTrunk, h, Up(shape, shape.crotch), shape.top), role);
}

// Leg joints: fraction of the floor-to-crotch height; offset from the leg's
// section there (taken at most nine tenths of the way up, where it is still a
// leg, and carried up to the joint's height beyond).
constexpr double kLegSectionTop = 0.9;

Centre LegCentre(const HumanoidShape& shape, int side, double fraction) {
  const double low = shape.floor[side], high = Up(shape, shape.crotch);
  const double h = low + std::clamp(fraction, 0.02, kLegSectionTop) * (high - low);
  Centre centre = SectionNear(shape, kLeg + side, kLeg + side, h, low, high);
  centre.point += (fraction * (high - low) + low - h) * shape.frame.up;
  return centre;
}

HumanoidProportions::Role MeasureLeg(const HumanoidShape& shape, int side, const Eigen::Vector3d& joint) {
  const double low = shape.floor[side], high = Up(shape, shape.crotch);
  const double fraction = (Up(shape, joint) - low) / (high - low);
  return Offsets(shape, side, fraction, LegCentre(shape, side, fraction), joint);
}

Eigen::Vector3d EstimateLeg(const HumanoidShape& shape, int side, const HumanoidProportions::Role& role) {
  return Apply(shape, side, LegCentre(shape, side, role.fraction), role);
}

// Arm joints: fraction of the arm's length from the hand tip; offset from the
// centreline, in units of the arm's radius there.
Centre ArmCentre(const HumanoidShape& shape, int side, double t) {
  Centre centre;
  centre.point = AlongLine(shape.arm_line[side], shape.arm_step, t);
  const std::vector<double>& radius = shape.arm_radius[side];
  const size_t k = std::min(radius.size() - 1, static_cast<size_t>(std::max(0.0, t / shape.arm_step)));
  centre.extent.setConstant(std::max(radius[k], 1e-6 * shape.height));
  return centre;
}

HumanoidProportions::Role MeasureArm(const HumanoidShape& shape, int side, const Eigen::Vector3d& joint) {
  const double t = NearestOnLine(shape.arm_line[side], shape.arm_step, joint);
  return Offsets(shape, side, t / shape.arm_length[side], ArmCentre(shape, side, t), joint);
}

Eigen::Vector3d EstimateArm(const HumanoidShape& shape, int side, const HumanoidProportions::Role& role) {
  return Apply(shape, side, ArmCentre(shape, side, role.fraction * shape.arm_length[side]), role);
}

// Every role: its joint, its proportion and its part of the body.
using TrunkJoint = Eigen::Vector3d HumanoidJoints::*;
using TrunkRole = HumanoidProportions::Role HumanoidProportions::*;
using LimbJoint = Eigen::Vector3d (HumanoidJoints::*)[2];
using LimbRole = HumanoidProportions::Role (HumanoidProportions::*)[2];
constexpr std::pair<TrunkJoint, TrunkRole> kTrunkRoles[] = {
    {&HumanoidJoints::hips, &HumanoidProportions::hips},   {&HumanoidJoints::spine, &HumanoidProportions::spine},
    {&HumanoidJoints::chest, &HumanoidProportions::chest}, {&HumanoidJoints::neck, &HumanoidProportions::neck},
    {&HumanoidJoints::head, &HumanoidProportions::head}};
struct LimbRoleOf {
  LimbJoint joint;
  LimbRole role;
  bool arm;
};
constexpr LimbRoleOf kLimbRoles[] = {
    {&HumanoidJoints::shoulder, &HumanoidProportions::shoulder, true},
    {&HumanoidJoints::elbow, &HumanoidProportions::elbow, true},
    {&HumanoidJoints::wrist, &HumanoidProportions::wrist, true},
    {&HumanoidJoints::upper_leg, &HumanoidProportions::upper_leg, false},
    {&HumanoidJoints::knee, &HumanoidProportions::knee, false},
    {&HumanoidJoints::ankle, &HumanoidProportions::ankle, false}};

}  // namespace

HumanoidProportions MeasureProportions(const HumanoidShape& shape, const HumanoidJoints& joints) {
  HumanoidProportions p;
  for (const auto& [joint, role] : kTrunkRoles) p.*role = MeasureTrunk(shape, joints.*joint);
  for (const LimbRoleOf& limb : kLimbRoles) {
    for (int side = 0; side < 2; ++side) {
      const Eigen::Vector3d& at = (joints.*limb.joint)[side];
      (p.*limb.role)[side] = limb.arm ? MeasureArm(shape, side, at) : MeasureLeg(shape, side, at);
    }
  }
  return p;
}

const HumanoidProportions& TypicalProportions() {
  // The mean of the proportions rigcook_bench_landmarks prints for
  // CesiumMan, arnaud and rigcook's procedural humanoid.
  static const HumanoidProportions typical = [] {
    HumanoidProportions p;
    p.hips = {0.192, -0.1717, 0.0207, 0.0};
    p.spine = {0.404, -0.0422, 0.0227, 0.0};
    p.chest = {0.742, 0.0872, 0.0342, 0.0};
    p.neck = {0.928, 0.3264, 0.0414, 0.0};
    p.head = {1.155, -0.5521, 0.0338, 0.0};
    p.shoulder[0] = p.shoulder[1] = {0.973, 0.1512, 0.0140, 0.2160};
    p.elbow[0] = p.elbow[1] = {0.597, 0.1461, -0.0128, 0.0841};
    p.wrist[0] = p.wrist[1] = {0.281, -0.0530, -0.0180, -0.0977};
    p.upper_leg[0] = p.upper_leg[1] = {1.080, -0.1115, -0.0419, 0.0};
    p.knee[0] = p.knee[1] = {0.603, -0.0033, 0.0593, 0.0};
    p.ankle[0] = p.ankle[1] = {0.124, -0.4298, 0.0610, 0.0};
    return p;
  }();
  return typical;
}

HumanoidJoints EstimateJoints(const HumanoidShape& shape, const HumanoidProportions& p) {
  HumanoidJoints joints;
  for (const auto& [joint, role] : kTrunkRoles) joints.*joint = EstimateTrunk(shape, p.*role);
  for (const LimbRoleOf& limb : kLimbRoles) {
    for (int side = 0; side < 2; ++side) {
      const HumanoidProportions::Role& role = (p.*limb.role)[side];
      (joints.*limb.joint)[side] = limb.arm ? EstimateArm(shape, side, role) : EstimateLeg(shape, side, role);
    }
  }
  return joints;
}

StatusOr<HumanoidJoints> SkeletonJoints(const HumanoidShape& shape, const Scene& scene, int skin) {
  const std::string& file = scene.source.path;
  const SkeletonBind skeleton = SkeletonBind::Of(scene, skin);
  std::vector<Eigen::Vector3d> positions;
  for (const Eigen::Matrix4d& bind : skeleton.bind) positions.push_back(bind.block<3, 1>(0, 3));
  const std::vector<int>& parents = skeleton.parent;
  auto refuse = [&](const std::string& why) {
    return InvalidInput(file, "skeleton", "cannot place landmarks: " + why + "; it needs a landmarks file");
  };
  const int count = static_cast<int>(positions.size());
  if (count < 9) return refuse("it has " + std::to_string(count) + " joints, too few for a humanoid");
  auto nearest_joint = [&](const Eigen::Vector3d& p) {
    int best = 0;
    for (int j = 1; j < count; ++j) {
      if ((positions[j] - p).norm() < (positions[best] - p).norm()) best = j;
    }
    return best;
  };
  auto chain = [&](int joint) {  // root first
    std::vector<int> list;
    for (int j = joint; j >= 0 && list.size() <= static_cast<size_t>(count); j = parents[j]) list.push_back(j);
    std::reverse(list.begin(), list.end());
    return list;
  };
  // The index in `a` of the last joint shared with `b` (-1 if none).
  auto last_shared = [](const std::vector<int>& a, const std::vector<int>& b) {
    int i = -1;
    while (i + 1 < static_cast<int>(std::min(a.size(), b.size())) && a[i + 1] == b[i + 1]) ++i;
    return i;
  };
  const std::vector<int> head_chain = chain(nearest_joint(shape.head_tip));
  std::vector<int> arm[2], leg[2];
  for (int side = 0; side < 2; ++side) {
    arm[side] = chain(nearest_joint(shape.hand_tip[side]));
    leg[side] = chain(nearest_joint(shape.foot_tip[side]));
  }
  // Where the arms' chains part (also an index into the head's chain, which
  // they share up to there), where the legs' part, and where the legs leave
  // the head's chain: the hips (the same joint, or the root above a pelvis
  // joint the legs hang from, as BCN_Epileptic's do).
  const int arms_at = last_shared(arm[0], arm[1]);
  const int legs_at = last_shared(leg[0], leg[1]);
  const int hips_at = std::min(last_shared(leg[0], head_chain), last_shared(leg[1], head_chain));
  if (arms_at < 0 || legs_at < 0 || hips_at < 0 || last_shared(arm[0], head_chain) < arms_at ||
      last_shared(arm[1], head_chain) < arms_at || arms_at <= hips_at) {
    return refuse("its arms, legs and head do not hang from one spine");
  }
  // Down the head's chain: the head, the deepest joint not at the crown (an
  // end joint marks the crown on some rigs); the neck, its parent; the
  // chest, the neck's parent (the arms may hang from the neck, as arnaud's do).
  int head_at = static_cast<int>(head_chain.size()) - 1;
  while (head_at > arms_at && (positions[head_chain[head_at]] - shape.head_tip).norm() < 0.06 * shape.height) --head_at;
  const int neck_at = std::max(head_at - 1, arms_at);
  const int chest_at = std::max(neck_at - 1, hips_at + 1);
  if (head_at <= hips_at + 1 || chest_at >= head_at) return refuse("it has no neck and head joints above the chest");
  HumanoidJoints joints;
  joints.hips = positions[head_chain[hips_at]];
  joints.chest = positions[head_chain[chest_at]];
  joints.neck = positions[head_chain[neck_at]];
  joints.head = positions[head_chain[head_at]];
  // Between the hips and the chest, the spine: the joint nearest two fifths
  // of the way up (the waist; arnaud's Spine1 of Spine to Spine3).
  const Eigen::Vector3d halfway = joints.hips + 0.4 * (joints.chest - joints.hips);
  joints.spine = halfway;
  double best = kInfinity;
  for (int i = hips_at + 1; i < chest_at; ++i) {
    const double d = (positions[head_chain[i]] - halfway).norm();
    if (d < best) best = d, joints.spine = positions[head_chain[i]];
  }
  // A limb's three joints: those of its two longest consecutive bones.
  auto limb = [&](const std::vector<int>& limb_chain, int from, Eigen::Vector3d* a, Eigen::Vector3d* b,
                  Eigen::Vector3d* c) {
    double best_length = -1;
    for (size_t i = static_cast<size_t>(from); i + 2 < limb_chain.size(); ++i) {
      const double shorter = std::min((positions[limb_chain[i + 1]] - positions[limb_chain[i]]).norm(),
                                      (positions[limb_chain[i + 2]] - positions[limb_chain[i + 1]]).norm());
      if (shorter > best_length) {
        best_length = shorter;
        *a = positions[limb_chain[i]], *b = positions[limb_chain[i + 1]], *c = positions[limb_chain[i + 2]];
      }
    }
    return best_length > 0;
  };
  for (int side = 0; side < 2; ++side) {
    if (!limb(arm[side], arms_at + 1, &joints.shoulder[side], &joints.elbow[side], &joints.wrist[side])) {
      return refuse(std::string("its ") + (side == 0 ? "left" : "right") + " arm has fewer than three joints");
    }
    if (!limb(leg[side], legs_at + 1, &joints.upper_leg[side], &joints.knee[side], &joints.ankle[side])) {
      return refuse(std::string("its ") + (side == 0 ? "left" : "right") + " leg has fewer than three joints");
    }
  }
  return joints;
}

StatusOr<PlacedLandmarks> PlaceLandmarks(const Scene& scene, int skin, const HumanoidProportions* proportions) {
  const std::string& file = scene.source.path;
  // The welded surface alone: the clone's further repairs (stitching, hole
  // filling) neither move it nor are needed to mark it.
  RIGCOOK_ASSIGN_OR_RETURN(const WeldedSurface surface, WeldedCharacter(scene, skin));
  RIGCOOK_ASSIGN_OR_RETURN(HumanoidShape shape, AnalyzeHumanoid(surface.V, surface.F, file));
  PlacedLandmarks placed;
  HumanoidJoints joints;
  if (skin >= 0) {
    RIGCOOK_ASSIGN_OR_RETURN(joints, SkeletonJoints(shape, scene, skin));
    placed.proportions = MeasureProportions(shape, joints);
  } else {
    placed.proportions = proportions != nullptr ? *proportions : TypicalProportions();
    joints = EstimateJoints(shape, placed.proportions);
  }
  RIGCOOK_ASSIGN_OR_RETURN(placed.landmarks, PlaceStandardLandmarks(shape.V, shape.F, joints, shape.frame,
                                                                    kStandardLayerDepth * shape.height, true, file));
  placed.frame = shape.frame;
  placed.height = shape.height;
  placed.V = std::move(shape.V);
  placed.F = std::move(shape.F);
  return placed;
}

StatusOr<LandmarkSet> PlaceOnClone(const Scene& cloned, const LandmarkSet* reference_layout,
                                   const LandmarkSet& reference_standard, const std::string& file) {
  // A clone has one skin (the output contract).
  if (cloned.skins.size() != 1) return InvalidInput(file, "landmarks", "the clone has no single skin to place them on");
  RIGCOOK_ASSIGN_OR_RETURN(PlacedLandmarks again, PlaceLandmarks(cloned, 0, nullptr));
  LandmarkSet result;
  if (reference_layout != nullptr) {
    RIGCOOK_ASSIGN_OR_RETURN(result, TransferLandmarks(*reference_layout, reference_standard, again, file));
  } else {
    result = std::move(again.landmarks);
  }
  result.file = file;
  return result;
}

StatusOr<Scene> CloneTwice(const Scene& reference, const Scene& target, const LandmarkSet& reference_landmarks,
                           bool reference_from_file, const LandmarkSet& reference_standard, const CloneOptions& options,
                           plugin::Host& host, LandmarkSet* target_landmarks, nlohmann::json* report,
                           CloneDiagnostics* diagnostics, PlacedAgain* placed_again) {
  plugin::ReportLog first_log;
  nlohmann::json first_report;
  CloneDiagnostics first_diagnostics;
  StatusOr<Scene> first = CloneRig(reference, target, reference_landmarks, *target_landmarks, options, first_log.host(),
                                   &first_report, &first_diagnostics);
  auto keep_first = [&](const std::string& why) {
    first_log.ForwardTo(host);
    if (!why.empty()) host.Warn(target.source.path, "landmarks", why + "; the first clone is kept");
    if (report != nullptr) *report = std::move(first_report);
    if (diagnostics != nullptr) *diagnostics = std::move(first_diagnostics);
    *placed_again = PlacedAgain{false, why};
    return std::move(first);
  };
  if (!first.ok()) return keep_first("");
  StatusOr<LandmarkSet> again = PlaceOnClone(*first, reference_from_file ? &reference_landmarks : nullptr,
                                             reference_standard, target_landmarks->file);
  if (!again.ok()) return keep_first("not placed again on the cloned skeleton (" + again.status().message() + ")");
  plugin::ReportLog second_log;
  nlohmann::json second_report;
  CloneDiagnostics second_diagnostics;
  StatusOr<Scene> second = CloneRig(reference, target, reference_landmarks, *again, options, second_log.host(),
                                    &second_report, &second_diagnostics);
  if (!second.ok()) {
    return keep_first("the clone from the landmarks placed again on the first one failed (" + second.status().message() +
                      ")");
  }
  second_log.ForwardTo(host);
  PlacedAgain moved;
  moved.placed_on_clone = true;
  for (const Landmark& landmark : again->landmarks) {
    const int i = target_landmarks->IndexOf(landmark.name);
    if (i < 0) continue;
    const double d = (landmark.position - target_landmarks->landmarks[static_cast<size_t>(i)].position).norm();
    moved.moved_max_distance = std::max(moved.moved_max_distance, d);
    moved.moved_mean_distance += d;
  }
  if (!again->landmarks.empty()) moved.moved_mean_distance /= static_cast<double>(again->landmarks.size());
  *placed_again = moved;
  if (report != nullptr) *report = std::move(second_report);
  if (diagnostics != nullptr) *diagnostics = std::move(second_diagnostics);
  *target_landmarks = std::move(*again);
  return second;
}

StatusOr<LandmarkSet> TransferLandmarks(const LandmarkSet& like, const LandmarkSet& like_standard,
                                        const PlacedLandmarks& placed, const std::string& file) {
  const Eigen::Index n = static_cast<Eigen::Index>(placed.landmarks.landmarks.size());
  Eigen::MatrixXd from(n, 3), to(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) {
    const int j = like_standard.IndexOf(placed.landmarks.landmarks[i].name);
    if (j < 0) return Internal("the standard layouts differ in " + placed.landmarks.landmarks[i].name);
    from.row(i) = like_standard.landmarks[j].position.transpose();
    to.row(i) = placed.landmarks.landmarks[i].position.transpose();
  }
  std::optional<LandmarkWarp> warp = LandmarkWarp::Fit(from, to, 0.01 * placed.height);
  if (!warp) return InvalidInput(file, "landmarks", "the two characters' standard layouts do not span space");
  const SurfaceClosestPoints closest(placed.V, placed.F);
  LandmarkSet transferred;
  transferred.file = file;
  transferred.cuts = like.cuts;
  for (const Landmark& landmark : like.landmarks) {
    transferred.landmarks.push_back({landmark.name, closest.Find(warp->Apply(landmark.position)).point});
  }
  return transferred;
}

std::string LandmarksJson(const LandmarkSet& landmarks) {
  std::string text = "{\n  \"landmarks\": [\n";
  char number[64];
  for (size_t i = 0; i < landmarks.landmarks.size(); ++i) {
    const Landmark& l = landmarks.landmarks[i];
    text += "    {\"name\": " + nlohmann::json(l.name).dump() + ", \"position\": [";
    for (int k = 0; k < 3; ++k) {
      std::snprintf(number, sizeof(number), "%.9g", l.position[k]);
      text += std::string(k ? ", " : "") + number;
    }
    text += std::string("]}") + (i + 1 < landmarks.landmarks.size() ? "," : "") + "\n";
  }
  text += "  ]";
  if (!landmarks.cuts.empty()) {
    text += ",\n  \"cuts\": [";
    for (size_t c = 0; c < landmarks.cuts.size(); ++c) {
      text += c ? ", [" : "[";
      for (size_t i = 0; i < landmarks.cuts[c].size(); ++i) {
        text += (i ? ", " : "") + nlohmann::json(landmarks.cuts[c][i]).dump();
      }
      text += "]";
    }
    text += "]";
  }
  text += "\n}\n";
  return text;
}

}  // namespace rigcook::clone
