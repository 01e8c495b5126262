#include "correspondence.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <limits>
#include <map>
#include <cmath>

#include <Eigen/Geometry>
#include <Eigen/SVD>

#include "geometry/align_features.h"
#include "geometry/closest_point.h"
#include "geometry/cut_along_loops.h"
#include "geometry/locate_points.h"
#include "geometry/mesh_connectivity.h"
#include "geometry/parallel_for.h"
#include "geometry/shortest_paths.h"
#include "geometry/surface_closest_points.h"
#include "geometry/vertex_normals.h"

namespace rigcook::clone {
namespace {

using Clock = std::chrono::steady_clock;

double Since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// The normal of the plane that best fits the points: for the silhouette loop's
// anchors, the body's front (or back) direction.
Eigen::Vector3d PlaneNormal(const std::vector<Eigen::Vector3d>& points) {
  if (points.size() < 3) return Eigen::Vector3d::Zero();
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const auto& p : points) centre += p;
  centre /= static_cast<double>(points.size());
  Eigen::MatrixXd centred(static_cast<Eigen::Index>(points.size()), 3);
  for (size_t i = 0; i < points.size(); ++i) centred.row(static_cast<Eigen::Index>(i)) = points[i] - centre;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(centred, Eigen::ComputeFullV);
  const Eigen::Vector3d singular = svd.singularValues();
  if (!(singular(1) > 1e-9 * std::max(1.0, singular(0)))) return Eigen::Vector3d::Zero();
  return svd.matrixV().col(2);
}

// A patch's anchor sequence, rotated to start at its smallest landmark index:
// corresponding patches of the two surfaces have the same sequence.
std::vector<int> AnchorKey(const Patch& patch, const std::vector<int>& marker_landmark) {
  std::vector<int> key;
  for (int marker : patch.boundary_markers) key.push_back(marker_landmark[marker]);
  if (!key.empty()) std::rotate(key.begin(), std::min_element(key.begin(), key.end()), key.end());
  return key;
}

// Arc-length fractions of the anchors along the boundary, starting at the
// anchor whose landmark is smallest; slots gets the matching boundary slots.
std::vector<double> AnchorFractions(const Patch& patch, const Eigen::MatrixXd& smoothed,
                                    const std::vector<int>& marker_landmark, std::vector<int>* slots) {
  const int count = static_cast<int>(patch.boundary_markers.size());
  int first = 0;
  for (int k = 1; k < count; ++k) {
    if (marker_landmark[patch.boundary_markers[k]] < marker_landmark[patch.boundary_markers[first]]) first = k;
  }
  const Eigen::Index boundary = patch.boundary.size();
  std::vector<double> cumulative(static_cast<size_t>(boundary) + 1, 0.0);
  const int start = patch.boundary_marker_slots[first];
  for (Eigen::Index i = 0; i < boundary; ++i) {
    const int a = patch.boundary[(start + i) % boundary];
    const int b = patch.boundary[(start + i + 1) % boundary];
    cumulative[i + 1] = cumulative[i] + (smoothed.row(a) - smoothed.row(b)).norm();
  }
  std::vector<double> fractions;
  slots->clear();
  for (int k = 0; k < count; ++k) {
    const int slot = patch.boundary_marker_slots[(first + k) % count];
    slots->push_back(slot);
    const Eigen::Index offset = (slot - start + boundary) % boundary;
    fractions.push_back(cumulative[offset] / cumulative[boundary]);
  }
  return fractions;
}

// The reference's boundary placed by projection onto the target's: when the
// reference lies on the target (warped into its space), each reference
// boundary vertex takes the circle angle of its closest point on the target's
// boundary between the same two anchors, so both boundaries agree where they
// lie, not only in proportion of length (arc length slides along a path whose
// zigzag differs between the two meshes). Angles are kept strictly increasing
// between anchors; a segment where projection cannot keep them so keeps its
// arc-length placement. Returns the number of segments that fell back.
int ProjectBoundaryOntoTarget(const Patch& reference, const std::vector<int>& reference_slots, const Patch& target,
                              const std::vector<int>& target_slots, const Eigen::MatrixXd& target_placed,
                              Eigen::MatrixXd* reference_placed) {
  const Eigen::Index n = reference.boundary.size(), m = target.boundary.size();
  const int anchors = static_cast<int>(reference_slots.size());
  if (anchors == 0 || n == 0 || m == 0) return 0;
  // Unwrapped target angles along the loop from its first anchor.
  std::vector<double> target_angle(static_cast<size_t>(m) + 1);
  const Eigen::Index target_start = target_slots[0];
  double previous = std::atan2(target_placed(target_start, 1), target_placed(target_start, 0));
  target_angle[0] = previous;
  for (Eigen::Index i = 1; i <= m; ++i) {
    const Eigen::Index slot = (target_start + i) % m;
    double angle = std::atan2(target_placed(slot, 1), target_placed(slot, 0));
    while (angle <= previous - M_PI) angle += 2 * M_PI;
    while (angle > previous + M_PI) angle -= 2 * M_PI;
    target_angle[static_cast<size_t>(i)] = angle;
    previous = angle;
  }
  auto offset_in_target = [&](int slot) { return ((slot - target_start) % m + m) % m; };
  int fell_back = 0;
  std::vector<double> angles;
  for (int k = 0; k < anchors; ++k) {
    const bool last = k + 1 == anchors;
    const Eigen::Index r_begin = reference_slots[k];
    Eigen::Index r_steps = ((reference_slots[last ? 0 : k + 1] - r_begin) % n + n) % n;
    if (r_steps == 0) r_steps = n;
    const Eigen::Index t_begin = offset_in_target(target_slots[k]);
    Eigen::Index t_end = last ? m : offset_in_target(target_slots[k + 1]);
    if (t_end <= t_begin) t_end += m;
    if (t_end > m) return fell_back;  // anchors out of order: keep the arc-length placement
    const double start_angle = target_angle[static_cast<size_t>(t_begin)];
    const double end_angle = target_angle[static_cast<size_t>(t_end)];
    const double span = end_angle - start_angle;
    if (!(span > 0)) {
      ++fell_back;
      continue;
    }
    const double gap = 1e-4 * span / static_cast<double>(r_steps);
    angles.assign(static_cast<size_t>(r_steps), start_angle);
    bool ok = true;
    for (Eigen::Index step = 1; step < r_steps && ok; ++step) {
      const Eigen::Vector3d p = reference.V.row(reference.boundary[(r_begin + step) % n]).transpose();
      double best = std::numeric_limits<double>::infinity(), best_angle = start_angle;
      for (Eigen::Index j = t_begin; j < t_end; ++j) {
        const Eigen::Vector3d a = target.V.row(target.boundary[(target_start + j) % m]).transpose();
        const Eigen::Vector3d b = target.V.row(target.boundary[(target_start + j + 1) % m]).transpose();
        const double t = ClosestSegmentParameter(p, a, b);
        const double d = (a + t * (b - a) - p).squaredNorm();
        if (d < best) {
          best = d;
          best_angle = target_angle[static_cast<size_t>(j)] + t * (target_angle[static_cast<size_t>(j + 1)] - target_angle[static_cast<size_t>(j)]);
        }
      }
      angles[static_cast<size_t>(step)] = std::max(best_angle, angles[static_cast<size_t>(step - 1)] + gap);
      ok = angles[static_cast<size_t>(step)] < end_angle - gap;
    }
    if (!ok) {
      ++fell_back;
      continue;
    }
    for (Eigen::Index step = 1; step < r_steps; ++step) {
      const double angle = angles[static_cast<size_t>(step)];
      reference_placed->row((r_begin + step) % n) << std::cos(angle), std::sin(angle);
    }
  }
  return fell_back;
}

// Patch positions with the boundary loop smoothed along itself (anchors held):
// an edge path zigzags across the curve it follows, and by different amounts
// on different triangulations, so its raw arc length would misplace the
// boundary correspondence; the smoothed polyline's length follows the curve.
Eigen::MatrixXd SmoothedBoundary(const Patch& patch, int sweeps) {
  Eigen::MatrixXd V = patch.V;
  const Eigen::Index count = patch.boundary.size();
  std::vector<char> anchor(static_cast<size_t>(count), 0);
  for (int slot : patch.boundary_marker_slots) anchor[slot] = 1;
  Eigen::MatrixXd next(count, 3);
  for (int sweep = 0; sweep < sweeps; ++sweep) {
    for (Eigen::Index i = 0; i < count; ++i) {
      const Eigen::RowVector3d here = V.row(patch.boundary[i]);
      next.row(i) = anchor[i] ? here
                              : Eigen::RowVector3d(0.25 * V.row(patch.boundary[(i + count - 1) % count]) + 0.5 * here +
                                                   0.25 * V.row(patch.boundary[(i + 1) % count]));
    }
    for (Eigen::Index i = 0; i < count; ++i) V.row(patch.boundary[i]) = next.row(i);
  }
  return V;
}

std::vector<bool> BoundaryFlags(const Patch& patch) {
  std::vector<bool> fixed(static_cast<size_t>(patch.V.rows()), false);
  for (Eigen::Index i = 0; i < patch.boundary.size(); ++i) fixed[patch.boundary[i]] = true;
  return fixed;
}

// Vertices of a patch sharing a face with a boundary (fixed) vertex.
std::vector<char> NextToBoundary(const Patch& patch, const std::vector<bool>& fixed) {
  std::vector<char> next(static_cast<size_t>(patch.V.rows()), 0);
  for (Eigen::Index f = 0; f < patch.F.rows(); ++f) {
    if (!fixed[patch.F(f, 0)] && !fixed[patch.F(f, 1)] && !fixed[patch.F(f, 2)]) continue;
    for (int k = 0; k < 3; ++k) next[patch.F(f, k)] = 1;
  }
  return next;
}

struct TracedSurface {
  std::vector<std::vector<int>> loops;
  std::vector<std::vector<int>> anchor_slots;  // per loop: each anchor's index in it
  std::vector<Patch> patches;
};

std::vector<double> SilhouetteCosts(const CharacterSurface& surface, const MeshConnectivity& connectivity,
                                    const std::vector<int>& landmark_vertices,
                                    const std::vector<std::vector<int>>& loops, double floor, double plane_weight) {
  std::vector<Eigen::Vector3d> first_loop_points;
  for (int landmark : loops.front()) first_loop_points.push_back(surface.V.row(landmark_vertices[landmark]));
  SilhouettePlane plane;
  plane.normal = PlaneNormal(first_loop_points);
  for (const Eigen::Vector3d& p : first_loop_points) plane.point += p / static_cast<double>(first_loop_points.size());
  plane.weight = plane_weight;
  plane.scale = 0.05 * surface.diagonal;
  return SilhouetteEdgeCosts(connectivity, surface.V, surface.F, plane, floor);
}

// A guided path's cost per unit length: floor + (distance to the guide / its mean segment length)^2.
constexpr double kGuideFloor = 0.001;

// The traced loops as segments of surface.V.
std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> LoopSegments(const CharacterSurface& surface,
                                                                      const std::vector<std::vector<int>>& loops) {
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> segments;
  for (const std::vector<int>& loop : loops) {
    for (size_t i = 0; i < loop.size(); ++i) {
      segments.emplace_back(surface.V.row(loop[i]).transpose(), surface.V.row(loop[(i + 1) % loop.size()]).transpose());
    }
  }
  return segments;
}

Status TraceAndCut(const CharacterSurface& surface, const std::vector<int>& landmark_vertices,
                   const std::vector<std::string>& names, const std::vector<std::vector<int>>& loops,
                   double floor, double plane_weight, const std::string& file, TracedSurface* traced,
                   const std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>>* guide = nullptr) {
  const MeshConnectivity connectivity(static_cast<int>(surface.V.rows()), surface.F);
  std::vector<double> costs;
  if (guide != nullptr) {
    double length = 0;
    for (const auto& [p, q] : *guide) length += (q - p).norm() / static_cast<double>(guide->size());
    costs = GuidedEdgeCosts(connectivity, surface.V, *guide, length, kGuideFloor);
  } else {
    costs = SilhouetteCosts(surface, connectivity, landmark_vertices, loops, floor, plane_weight);
  }
  std::vector<char> used(static_cast<size_t>(surface.V.rows()), 0);
  for (int v : landmark_vertices) used[v] = 1;
  for (size_t l = 0; l < loops.size(); ++l) {
    std::vector<int> anchors;
    std::vector<std::string> anchor_names;
    for (int landmark : loops[l]) {
      anchors.push_back(landmark_vertices[landmark]);
      anchor_names.push_back(names[landmark]);
    }
    std::vector<int> loop, slots;
    Status traced_loop = TraceLoop(connectivity, costs, anchors, anchor_names, used, &loop, &slots);
    if (!traced_loop.ok()) {
      return InvalidInput(file, "cut loop " + std::to_string(l), traced_loop.message());
    }
    for (int v : loop) used[v] = 1;
    traced->loops.push_back(std::move(loop));
    traced->anchor_slots.push_back(std::move(slots));
  }
  StatusOr<std::vector<Patch>> patches =
      CutAlongLoops(surface.V, surface.F, connectivity, traced->loops, landmark_vertices);
  if (!patches.ok()) return InvalidInput(file, "", patches.status().message());
  traced->patches = std::move(patches).value();
  return Status::Ok();
}


// Both surfaces traced and cut along the same loops: the target along its
// silhouette, the reference following the target's cut when it lies in the
// target's space (so that both run over the same part of the body even where
// the silhouette is ambiguous, a foot's sole), else along its own.
Status TraceBoth(const CharacterSurface& reference, const CharacterSurface& target, const Landmarks3& landmarks,
                 const std::vector<std::vector<int>>& loops, const CorrespondenceOptions& options, plugin::Host& host,
                 TracedSurface* reference_cut, TracedSurface* target_cut) {
  *reference_cut = TracedSurface{};
  *target_cut = TracedSurface{};
  RIGCOOK_RETURN_IF_ERROR(TraceAndCut(target, landmarks.target_vertices, landmarks.names, loops,
                                      options.silhouette_floor, options.silhouette_plane_weight, "target", target_cut));
  if (options.reference_in_target_space && options.guide_reference_cut) {
    const auto guide = LoopSegments(target, target_cut->loops);
    if (TraceAndCut(reference, landmarks.reference_vertices, landmarks.names, loops, options.silhouette_floor,
                    options.silhouette_plane_weight, "reference", reference_cut, &guide)
            .ok()) {
      return Status::Ok();
    }
    *reference_cut = TracedSurface{};
    host.Info("", "cut loops", "the reference could not follow the target's cut; traced along its own silhouette");
  }
  return TraceAndCut(reference, landmarks.reference_vertices, landmarks.names, loops, options.silhouette_floor,
                     options.silhouette_plane_weight, "reference", reference_cut);
}

// Where a landmark lies against a traced surface: the nearest loop vertex
// and the patch it is inside of (-1 on a loop).
struct LandmarkPlace {
  double distance_to_loop = std::numeric_limits<double>::infinity();
  int loop = -1, loop_position = -1;  // the nearest loop vertex
  int patch = -1;
};

LandmarkPlace PlaceLandmark(const CharacterSurface& surface, const TracedSurface& traced, int vertex,
                            const std::vector<int>& patch_of_interior_vertex) {
  LandmarkPlace place;
  const Eigen::RowVector3d p = surface.V.row(vertex);
  for (size_t l = 0; l < traced.loops.size(); ++l) {
    for (size_t i = 0; i < traced.loops[l].size(); ++i) {
      const double d = (surface.V.row(traced.loops[l][i]) - p).norm();
      if (d < place.distance_to_loop) {
        place.distance_to_loop = d;
        place.loop = static_cast<int>(l);
        place.loop_position = static_cast<int>(i);
      }
    }
  }
  place.patch = patch_of_interior_vertex[vertex];
  return place;
}

// Per surface vertex: the patch it is an interior vertex of, -1 on a loop or off the body.
std::vector<int> PatchOfInteriorVertex(const CharacterSurface& surface, const TracedSurface& traced) {
  std::vector<int> patch_of(static_cast<size_t>(surface.V.rows()), -1);
  for (size_t p = 0; p < traced.patches.size(); ++p) {
    const Patch& patch = traced.patches[p];
    std::vector<char> on_boundary(patch.mesh_vertex.size(), 0);
    for (Eigen::Index i = 0; i < patch.boundary.size(); ++i) on_boundary[patch.boundary[i]] = 1;
    for (size_t v = 0; v < patch.mesh_vertex.size(); ++v) {
      if (!on_boundary[v]) patch_of[patch.mesh_vertex[v]] = static_cast<int>(p);
    }
  }
  return patch_of;
}

// The anchor sequence of each traced patch (AnchorKey) by patch index.
std::vector<std::vector<int>> PatchKeys(const TracedSurface& traced, const std::vector<int>& marker_landmark) {
  std::vector<std::vector<int>> keys;
  for (const Patch& patch : traced.patches) keys.push_back(AnchorKey(patch, marker_landmark));
  return keys;
}

// A patch's discrete conformal map with its boundary held at `boundary`.
Status MapPatch(const Patch& patch, const Eigen::MatrixXd& boundary, const ConformalMapOptions& options,
                Eigen::MatrixXd* uv) {
  RIGCOOK_ASSIGN_OR_RETURN(auto solver, ConformalMapSolver::Create(patch.V, patch.F, patch.boundary, options));
  return solver->Solve(boundary, uv);
}

// A closest point replaces the overlay's only where the surfaces face alike.
constexpr double kRefineMinNormalCosine = 0.5;

// A landmark this close to a loop (in mean edge lengths of its surface, or
// as a fraction of its bounding-box diagonal, whichever is larger) lies on the
// cut: the boundary correspondence must hold it, as an anchor.
constexpr double kNearLoopEdges = 2.0;
constexpr double kNearLoopFraction = 0.01;
// Rounds of adding anchors and tracing again at most.
constexpr int kMaxLoopRounds = 4;

// Traces and cuts both surfaces; every landmark that is not an anchor but lies
// next to a loop on either character, or inside patches that do not correspond,
// is made an anchor of the loop where the target's loop passes nearest to it,
// and the loops traced again, until no landmark is left so. No landmark is
// dropped for lying near a cut: it constrains the cut instead.
Status ResolveLoops(const CharacterSurface& reference, const CharacterSurface& target, const Landmarks3& landmarks,
                    const CorrespondenceOptions& options, plugin::Host& host, std::vector<std::vector<int>>* loops,
                    std::vector<std::string>* roles, TracedSurface* reference_cut, TracedSurface* target_cut) {
  const size_t count = landmarks.names.size();
  std::vector<int> marker_landmark(count);
  for (size_t i = 0; i < count; ++i) marker_landmark[i] = static_cast<int>(i);
  std::vector<std::string> added_why(count);
  const double reference_near = std::max(kNearLoopEdges * MeanEdgeLength(reference), kNearLoopFraction * reference.diagonal);
  const double target_near = std::max(kNearLoopEdges * MeanEdgeLength(target), kNearLoopFraction * target.diagonal);
  std::vector<std::vector<int>> last_traced = *loops;
  for (int round = 0;; ++round) {
    const Status traced = TraceBoth(reference, target, landmarks, *loops, options, host, reference_cut, target_cut);
    if (!traced.ok()) {
      if (round == 0) return traced;
      // The landmarks added last leave no path: cut along the loops before them.
      std::vector<char> kept(count, 0);
      for (const auto& loop : last_traced) {
        for (int landmark : loop) kept[static_cast<size_t>(landmark)] = 1;
      }
      std::string names;
      for (size_t i = 0; i < count; ++i) {
        if (added_why[i].empty() || kept[i]) continue;
        names += (names.empty() ? "'" : ", '") + landmarks.names[i] + "'";
        added_why[i].clear();
      }
      host.Warn("", "cut loops", "landmarks " + names + " lie next to the cut but cannot join it (" + traced.message() +
                                     "); cut without them");
      *loops = last_traced;
      RIGCOOK_RETURN_IF_ERROR(TraceBoth(reference, target, landmarks, *loops, options, host, reference_cut, target_cut));
      break;
    }
    last_traced = *loops;
    if (!options.resolve_loop_landmarks || round == kMaxLoopRounds) break;
    std::vector<char> anchor(count, 0);
    for (const auto& loop : *loops) {
      for (int landmark : loop) anchor[static_cast<size_t>(landmark)] = 1;
    }
    const std::vector<int> reference_patch_of = PatchOfInteriorVertex(reference, *reference_cut);
    const std::vector<int> target_patch_of = PatchOfInteriorVertex(target, *target_cut);
    const std::vector<std::vector<int>> reference_keys = PatchKeys(*reference_cut, marker_landmark);
    const std::vector<std::vector<int>> target_keys = PatchKeys(*target_cut, marker_landmark);
    // (loop, position along the target's loop, landmark) of each landmark to add.
    std::vector<std::array<int, 3>> additions;
    // A landmark on the vertex of an anchor (or of another landmark added)
    // cannot be an anchor itself: landmarks snapped from a separate part onto
    // the body share its nearest vertex.
    std::vector<char> reference_taken(static_cast<size_t>(reference.V.rows()), 0);
    std::vector<char> target_taken(static_cast<size_t>(target.V.rows()), 0);
    for (size_t i = 0; i < count; ++i) {
      if (!anchor[i]) continue;
      reference_taken[static_cast<size_t>(landmarks.reference_vertices[i])] = 1;
      target_taken[static_cast<size_t>(landmarks.target_vertices[i])] = 1;
    }
    for (size_t i = 0; i < count; ++i) {
      if (anchor[i] || reference_taken[static_cast<size_t>(landmarks.reference_vertices[i])] ||
          target_taken[static_cast<size_t>(landmarks.target_vertices[i])]) {
        continue;
      }
      const LandmarkPlace on_reference =
          PlaceLandmark(reference, *reference_cut, landmarks.reference_vertices[i], reference_patch_of);
      const LandmarkPlace on_target = PlaceLandmark(target, *target_cut, landmarks.target_vertices[i], target_patch_of);
      if (on_target.loop < 0) continue;
      std::string why;
      if (on_reference.distance_to_loop <= reference_near || on_target.distance_to_loop <= target_near) {
        why = "lies next to the cut";
      } else if (on_reference.patch < 0 || on_target.patch < 0 ||
                 reference_keys[static_cast<size_t>(on_reference.patch)] != target_keys[static_cast<size_t>(on_target.patch)]) {
        why = "falls in different patches on the two characters";
      } else {
        continue;
      }
      added_why[i] = why;
      additions.push_back({on_target.loop, on_target.loop_position, static_cast<int>(i)});
      reference_taken[static_cast<size_t>(landmarks.reference_vertices[i])] = 1;
      target_taken[static_cast<size_t>(landmarks.target_vertices[i])] = 1;
    }
    if (additions.empty()) break;
    std::sort(additions.begin(), additions.end());
    // Rebuild each loop: between consecutive anchors, the landmarks whose
    // nearest loop vertex lies on the path joining them, in path order.
    for (size_t l = 0; l < loops->size(); ++l) {
      const std::vector<int>& slots = target_cut->anchor_slots[l];
      const std::vector<int> old_loop = (*loops)[l];
      std::vector<int> rebuilt;
      for (size_t k = 0; k < old_loop.size(); ++k) {
        rebuilt.push_back(old_loop[k]);
        const int begin = slots[k];
        const int end = k + 1 < slots.size() ? slots[k + 1] : static_cast<int>(target_cut->loops[l].size());
        for (const auto& [loop, position, landmark] : additions) {
          if (loop == static_cast<int>(l) && position >= begin && position < end) rebuilt.push_back(landmark);
        }
      }
      (*loops)[l] = std::move(rebuilt);
    }
  }
  roles->assign(count, "");
  for (size_t l = 0; l < loops->size(); ++l) {
    for (int landmark : (*loops)[l]) {
      const size_t i = static_cast<size_t>(landmark);
      (*roles)[i] = "anchor of cut loop " + std::to_string(l) +
                    (added_why[i].empty() ? "" : " (added: it " + added_why[i] + ")");
    }
  }
  return Status::Ok();
}

}  // namespace

Eigen::Vector3d PositionOf(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const SurfacePoint& point) {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; ++k) p += point.barycentric[k] * V.row(F(point.face, k)).transpose();
  return p;
}

Eigen::Vector3d PositionOf(const CharacterSurface& surface, const SurfacePoint& point) {
  return PositionOf(surface.V, surface.F, point);
}

struct SurfaceCorrespondence::Impl {
  struct Pair {
    Patch reference, target;
    Eigen::MatrixXd reference_uv, target_uv;
    std::unique_ptr<PointLocator> reference_locator, target_locator;
  };
  std::vector<Pair> pairs;
  std::vector<std::pair<int, int>> reference_face_home;  // reference face -> (pair, local face)
  std::vector<SurfacePoint> target_on_reference;
  std::vector<PatchPairReport> reports;
  std::vector<std::pair<std::string, double>> stage_seconds;
  std::vector<std::vector<int>> loops;      // as cut, with the landmarks added to them
  std::vector<std::string> landmark_roles;  // per landmark
  // The closest-point refinement (CorrespondenceOptions::refine_by_closest_point):
  // the closest-point queries of both surfaces (the target's is the caller's)
  // and how far a refined point may lie from the overlay's.
  std::unique_ptr<SurfaceClosestPoints> reference_closest;
  const SurfaceClosestPoints* target_closest = nullptr;
  double refine_radius = 0;
  int refined_vertices = 0;
};

SurfaceCorrespondence::SurfaceCorrespondence() : impl_(new Impl) {}
SurfaceCorrespondence::~SurfaceCorrespondence() = default;

StatusOr<std::unique_ptr<SurfaceCorrespondence>> SurfaceCorrespondence::Build(
    const CharacterSurface& reference, const CharacterSurface& target, const SurfaceClosestPoints& target_closest,
    const Landmarks3& landmarks,
    const std::vector<std::vector<int>>& loops, const CorrespondenceOptions& options,
    plugin::Host& host) {
  std::unique_ptr<SurfaceCorrespondence> result(new SurfaceCorrespondence);
  Impl& impl = *result->impl_;
  double cut_seconds = 0, map_seconds = 0, relax_seconds = 0, align_seconds = 0, overlay_seconds = 0;
  auto start = Clock::now();
  TracedSurface reference_cut, target_cut;
  std::vector<std::vector<int>> resolved_loops = loops;
  RIGCOOK_RETURN_IF_ERROR(ResolveLoops(reference, target, landmarks, options, host, &resolved_loops, &impl.landmark_roles,
                                       &reference_cut, &target_cut));
  impl.loops = resolved_loops;
  cut_seconds += Since(start);

  // Markers are landmark indices here: CutAlongLoops was given all landmarks.
  std::vector<int> marker_landmark(landmarks.names.size());
  for (size_t i = 0; i < marker_landmark.size(); ++i) marker_landmark[i] = static_cast<int>(i);
  std::map<std::vector<int>, int> target_by_key;
  for (size_t p = 0; p < target_cut.patches.size(); ++p) {
    target_by_key[AnchorKey(target_cut.patches[p], marker_landmark)] = static_cast<int>(p);
  }
  if (reference_cut.patches.size() != target_cut.patches.size() ||
      target_by_key.size() != target_cut.patches.size()) {
    return InvalidInput("", "patches", "the cut loops split the reference into " +
                                           std::to_string(reference_cut.patches.size()) +
                                           " patches and the target into " +
                                           std::to_string(target_cut.patches.size()) +
                                           " that cannot be told apart by their anchors");
  }
  impl.reference_face_home.assign(static_cast<size_t>(reference.F.rows()), {-1, -1});
  impl.target_on_reference.assign(static_cast<size_t>(target.V.rows()), SurfacePoint{});

  for (Patch& reference_patch : reference_cut.patches) {
    const std::vector<int> key = AnchorKey(reference_patch, marker_landmark);
    const auto found = target_by_key.find(key);
    if (found == target_by_key.end()) {
      return InvalidInput("", "patches", "a reference patch has no target patch with the same anchors");
    }
    Impl::Pair pair;
    pair.reference = std::move(reference_patch);
    pair.target = std::move(target_cut.patches[found->second]);
    PatchPairReport report;
    for (int landmark : key) report.anchors.push_back(landmarks.names[landmark]);
    report.reference_triangles = static_cast<int>(pair.reference.F.rows());
    report.target_triangles = static_cast<int>(pair.target.F.rows());

    // Same anchor angles on both sides: the mean of the two arc-length fractions.
    start = Clock::now();
    std::vector<int> reference_slots, target_slots;
    const Eigen::MatrixXd reference_smoothed = SmoothedBoundary(pair.reference, options.boundary_smoothing_sweeps);
    const Eigen::MatrixXd target_smoothed = SmoothedBoundary(pair.target, options.boundary_smoothing_sweeps);
    const std::vector<double> reference_fractions =
        AnchorFractions(pair.reference, reference_smoothed, marker_landmark, &reference_slots);
    const std::vector<double> target_fractions = AnchorFractions(pair.target, target_smoothed, marker_landmark, &target_slots);
    std::vector<double> angles;
    for (size_t k = 0; k < reference_fractions.size(); ++k) {
      angles.push_back(M_PI * (reference_fractions[k] + target_fractions[k]));
    }
    Eigen::MatrixXd reference_boundary =
        PlaceBoundaryOnCircle(reference_smoothed, pair.reference.boundary, reference_slots, angles);
    const Eigen::MatrixXd target_boundary =
        PlaceBoundaryOnCircle(target_smoothed, pair.target.boundary, target_slots, angles);
    if (options.reference_in_target_space && options.project_reference_boundary) {
      ProjectBoundaryOntoTarget(pair.reference, reference_slots, pair.target, target_slots, target_boundary,
                                &reference_boundary);
    }
    // The two characters' maps (and below, their relaxations and locators)
    // are independent: each runs on its own core.
    Status reference_mapped, target_mapped;
    ParallelInvoke(
        [&] { reference_mapped = MapPatch(pair.reference, reference_boundary, options.conformal, &pair.reference_uv); },
        [&] { target_mapped = MapPatch(pair.target, target_boundary, options.conformal, &pair.target_uv); });
    RIGCOOK_RETURN_IF_ERROR(reference_mapped);
    RIGCOOK_RETURN_IF_ERROR(target_mapped);
    map_seconds += Since(start);

    start = Clock::now();
    report.reference_foldovers = CountFoldovers(pair.reference_uv, pair.reference.F);
    report.target_foldovers = CountFoldovers(pair.target_uv, pair.target.F);
    const std::vector<bool> reference_fixed = BoundaryFlags(pair.reference);
    const std::vector<bool> target_fixed = BoundaryFlags(pair.target);
    RelaxationResult reference_relaxed, target_relaxed;
    ParallelInvoke(
        [&] {
          reference_relaxed = RelaxFoldovers(pair.reference.V, pair.reference.F, reference_fixed, options.relaxation,
                                             &pair.reference_uv);
        },
        [&] {
          target_relaxed =
              RelaxFoldovers(pair.target.V, pair.target.F, target_fixed, options.relaxation, &pair.target_uv);
        });
    report.relaxed_vertices = reference_relaxed.relaxed_vertices + target_relaxed.relaxed_vertices;
    report.relaxation_fallback = reference_relaxed.used_fallback || target_relaxed.used_fallback;
    relax_seconds += Since(start);

    // Interior landmarks present in both patches pull the target's embedding
    // onto the reference's.
    start = Clock::now();
    std::map<int, int> reference_local, target_local;
    for (size_t v = 0; v < pair.reference.mesh_vertex.size(); ++v) reference_local[pair.reference.mesh_vertex[v]] = static_cast<int>(v);
    for (size_t v = 0; v < pair.target.mesh_vertex.size(); ++v) target_local[pair.target.mesh_vertex[v]] = static_cast<int>(v);
    std::vector<int> features;
    std::vector<Eigen::Vector2d> targets;
    const std::vector<char> reference_at_cut = NextToBoundary(pair.reference, reference_fixed);
    const std::vector<char> target_at_cut = NextToBoundary(pair.target, target_fixed);
    for (size_t i = 0; i < landmarks.names.size(); ++i) {
      const auto in_reference = reference_local.find(landmarks.reference_vertices[i]);
      const auto in_target = target_local.find(landmarks.target_vertices[i]);
      const bool reference_inside = in_reference != reference_local.end() && !reference_fixed[in_reference->second];
      const bool target_inside = in_target != target_local.end() && !target_fixed[in_target->second];
      if (reference_inside && target_inside &&
          (reference_at_cut[in_reference->second] || target_at_cut[in_target->second])) {
        // On the cut's edge the boundary correspondence already holds it, and
        // the warp could not move it past the boundary vertex beside it.
        host.Warn("", "landmark '" + landmarks.names[i] + "'",
                  "lies next to a cut loop; not used for alignment");
        impl.landmark_roles[i] = "unused: next to a cut loop";
      } else if (reference_inside && target_inside &&
                 std::find(features.begin(), features.end(), in_target->second) != features.end()) {
        host.Warn("", "landmark '" + landmarks.names[i] + "'",
                  "lies on the same target vertex as another landmark; not used for alignment");
        impl.landmark_roles[i] = "unused: on the same vertex as another landmark";
      } else if (reference_inside && target_inside) {
        features.push_back(in_target->second);
        targets.push_back(pair.reference_uv.row(in_reference->second).transpose());
        report.aligned_landmarks.push_back(landmarks.names[i]);
        impl.landmark_roles[i] = "aligned inside patch " + std::to_string(impl.pairs.size());
      } else if (reference_inside != target_inside &&
                 (in_reference != reference_local.end() || in_target != target_local.end())) {
        host.Warn("", "landmark '" + landmarks.names[i] + "'",
                  "lies in corresponding patches on one character only; not used for alignment");
        impl.landmark_roles[i] = "unused: in corresponding patches on one character only";
      }
    }
    if (!features.empty()) {
      Eigen::MatrixXd target_positions(static_cast<Eigen::Index>(targets.size()), 2);
      for (size_t i = 0; i < targets.size(); ++i) target_positions.row(static_cast<Eigen::Index>(i)) = targets[i].transpose();
      RIGCOOK_ASSIGN_OR_RETURN(AlignmentResult aligned,
                               AlignFeatures(pair.target.F, target_fixed, features, target_positions,
                                             AlignmentOptions{}, &pair.target_uv));
      report.max_landmark_residual = aligned.max_residual;
    }
    report.remaining_foldovers = CountFoldovers(pair.reference_uv, pair.reference.F) +
                                 CountFoldovers(pair.target_uv, pair.target.F);
    align_seconds += Since(start);

    start = Clock::now();
    ParallelInvoke([&] { pair.reference_locator = std::make_unique<PointLocator>(pair.reference_uv, pair.reference.F); },
                   [&] { pair.target_locator = std::make_unique<PointLocator>(pair.target_uv, pair.target.F); });
    const int pair_index = static_cast<int>(impl.pairs.size());
    for (size_t f = 0; f < pair.reference.mesh_face.size(); ++f) {
      impl.reference_face_home[pair.reference.mesh_face[f]] = {pair_index, static_cast<int>(f)};
    }
    // Each vertex located on its own, on both cores, then placed in order.
    std::vector<PointLocation> located(pair.target.mesh_vertex.size());
    ParallelFor(static_cast<int64_t>(located.size()), 4096, [&](int64_t begin, int64_t end) {
      for (int64_t v = begin; v < end; ++v) {
        if (impl.target_on_reference[pair.target.mesh_vertex[static_cast<size_t>(v)]].face >= 0) continue;
        located[static_cast<size_t>(v)] = pair.reference_locator->Locate(pair.target_uv.row(static_cast<Eigen::Index>(v)).transpose());
      }
    });
    for (size_t v = 0; v < pair.target.mesh_vertex.size(); ++v) {
      SurfacePoint& out = impl.target_on_reference[pair.target.mesh_vertex[v]];
      if (out.face >= 0) continue;  // a cut vertex, already placed from its first patch
      const PointLocation& location = located[v];
      if (location.triangle < 0) continue;
      out.face = pair.reference.mesh_face[location.triangle];
      out.barycentric = location.barycentric;
    }
    overlay_seconds += Since(start);
    impl.reports.push_back(std::move(report));
    impl.pairs.push_back(std::move(pair));
  }
  // Where the reference lies on the target, each point's overlay image is
  // replaced by the closest point of the other surface, when that lies near
  // the overlay's (the overlay keeps the limbs apart, the closest point is
  // exact where the surfaces coincide and removes the maps' own scatter).
  start = Clock::now();
  if (options.reference_in_target_space && options.refine_by_closest_point) {
    impl.reference_closest = std::make_unique<SurfaceClosestPoints>(reference.V, reference.F);
    impl.target_closest = &target_closest;
    impl.refine_radius = options.refine_radius * target.diagonal;
    const Eigen::MatrixXd target_normals = VertexNormals(target.V, target.F);
    std::vector<char> refined(static_cast<size_t>(target.V.rows()), 0);
    ParallelFor(target.V.rows(), 2048, [&](int64_t begin, int64_t end) {
      for (Eigen::Index v = begin; v < end; ++v) {
        SurfacePoint& point = impl.target_on_reference[static_cast<size_t>(v)];
        if (point.face < 0) continue;
        const SurfaceClosestPoint closest = impl.reference_closest->Find(target.V.row(v).transpose());
        if (closest.face < 0 || (closest.point - PositionOf(reference, point)).norm() > impl.refine_radius ||
            closest.face_normal.dot(target_normals.row(v).transpose()) < kRefineMinNormalCosine) {
          continue;
        }
        point = SurfacePoint{closest.face, closest.barycentric};
        refined[static_cast<size_t>(v)] = 1;
      }
    });
    impl.refined_vertices = static_cast<int>(std::count(refined.begin(), refined.end(), 1));
  }
  overlay_seconds += Since(start);
  impl.stage_seconds = {{"cut", cut_seconds},
                        {"conformal_map", map_seconds},
                        {"relax_foldovers", relax_seconds},
                        {"align_features", align_seconds},
                        {"overlay", overlay_seconds}};
  return result;
}

const SurfacePoint& SurfaceCorrespondence::TargetVertexOnReference(int target_vertex) const {
  return impl_->target_on_reference[target_vertex];
}

SurfacePoint SurfaceCorrespondence::ReferencePointOnTarget(const SurfacePoint& point) const {
  const auto [pair_index, local_face] = impl_->reference_face_home[point.face];
  if (pair_index < 0) return SurfacePoint{};
  const Impl::Pair& pair = impl_->pairs[pair_index];
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();
  for (int k = 0; k < 3; ++k) {
    uv += point.barycentric[k] * pair.reference_uv.row(pair.reference.F(local_face, k)).transpose();
  }
  const PointLocation location = pair.target_locator->Locate(uv);
  if (location.triangle < 0) return SurfacePoint{};
  const SurfacePoint overlaid{pair.target.mesh_face[location.triangle], location.barycentric};
  if (!impl_->target_closest) return overlaid;
  const SurfaceClosestPoints& reference = *impl_->reference_closest;
  const SurfaceClosestPoints& target = *impl_->target_closest;
  const SurfaceClosestPoint closest = target.Find(PositionOf(reference.V(), reference.F(), point));
  if (closest.face < 0 || (closest.point - PositionOf(target.V(), target.F(), overlaid)).norm() > impl_->refine_radius) {
    return overlaid;
  }
  return SurfacePoint{closest.face, closest.barycentric};
}

int SurfaceCorrespondence::refined_vertices() const { return impl_->refined_vertices; }

const std::vector<PatchPairReport>& SurfaceCorrespondence::reports() const { return impl_->reports; }

const std::vector<std::vector<int>>& SurfaceCorrespondence::loops() const { return impl_->loops; }

const std::vector<std::string>& SurfaceCorrespondence::landmark_roles() const { return impl_->landmark_roles; }

const std::vector<std::pair<std::string, double>>& SurfaceCorrespondence::stage_seconds() const {
  return impl_->stage_seconds;
}

}  // namespace rigcook::clone
