// The consistent parameterization of two characters (paper section 4): cut
// both along the same loops, map each pair of corresponding patches onto the
// unit disk with matching boundaries, relax fold-overs, align the interior
// landmarks, then overlay the embeddings to relate every point of one surface
// to a point of the other.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "character_surface.h"
#include "geometry/conformal_map.h"
#include "geometry/relax_foldovers.h"
#include "geometry/surface_closest_points.h"
#include "rigcook/plugin_sdk.h"

namespace rigcook::clone {

// A point on a CharacterSurface: a face of its F and barycentric weights.
struct SurfacePoint {
  int face = -1;
  Eigen::Vector3d barycentric = Eigen::Vector3d::Zero();
};

Eigen::Vector3d PositionOf(const CharacterSurface& surface, const SurfacePoint& point);
// The same on a mesh V (V by 3), F (F by 3).
Eigen::Vector3d PositionOf(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const SurfacePoint& point);

struct CorrespondenceOptions {
  ConformalMapOptions conformal;
  RelaxationOptions relaxation;
  double silhouette_floor = 0.2;   // cut path cost: length * (floor + |n . front| + ...
  double silhouette_plane_weight = 0.0;  // ... + weight * distance to the anchors' plane / (5% of the diagonal))
  int boundary_smoothing_sweeps = 30;  // of the cut polyline before measuring its arc length
  // The reference surface given to Build lies in the target's space (warped
  // onto its landmarks); then its cut can follow the target's.
  bool reference_in_target_space = false;
  bool guide_reference_cut = true;
  // With the reference in the target's space: its boundary takes the angles of
  // its closest points on the target's boundary, rather than its own arc length.
  bool project_reference_boundary = true;
  // Landmarks next to a loop, or in patches that do not correspond, become
  // anchors of the loop (instead of being left out of the alignment).
  bool resolve_loop_landmarks = true;
  // With the reference in the target's space: each overlay image replaced by
  // the closest point of the other surface when that lies within refine_radius
  // (a fraction of the target's bounding-box diagonal) of it.
  bool refine_by_closest_point = true;
  double refine_radius = 0.1;
};

// What happened to one pair of patches, for the report.
struct PatchPairReport {
  std::vector<std::string> anchors;  // boundary anchors in order
  int reference_triangles = 0, target_triangles = 0;
  int reference_foldovers = 0, target_foldovers = 0;  // after the conformal map
  int relaxed_vertices = 0;
  bool relaxation_fallback = false;
  int remaining_foldovers = 0;  // after relaxation and alignment (must be 0)
  std::vector<std::string> aligned_landmarks;
  double max_landmark_residual = 0;  // relative to the domain diameter
};

struct Landmarks3 {
  std::vector<std::string> names;
  std::vector<int> reference_vertices;  // into the reference surface's V
  std::vector<int> target_vertices;     // into the target surface's V
};

class SurfaceCorrespondence {
 public:
  // loops: landmark indices (into landmarks) of each closed cut loop.
  // target_closest: the closest-point query of target's V and F, which must
  // outlive the correspondence (its refinement uses it).
  static StatusOr<std::unique_ptr<SurfaceCorrespondence>> Build(
      const CharacterSurface& reference, const CharacterSurface& target,
      const SurfaceClosestPoints& target_closest, const Landmarks3& landmarks, const std::vector<std::vector<int>>& loops,
      const CorrespondenceOptions& options, plugin::Host& host);
  ~SurfaceCorrespondence();

  // Where a target surface vertex (a row of target.V on the main body) lies on
  // the reference surface. face is -1 for vertices off the main body.
  const SurfacePoint& TargetVertexOnReference(int target_vertex) const;
  // Where a point of the reference surface lies on the target surface.
  SurfacePoint ReferencePointOnTarget(const SurfacePoint& point) const;

  const std::vector<PatchPairReport>& reports() const;
  // The loops as cut (landmark indices), with the landmarks that lay next to
  // them or in patches that did not correspond added as anchors.
  const std::vector<std::vector<int>>& loops() const;
  // What each landmark constrains: "anchor of cut loop L" (and why it was
  // added), "aligned inside patch P", or why it is unused.
  const std::vector<std::string>& landmark_roles() const;
  // Target vertices whose overlay image the closest-point refinement replaced.
  int refined_vertices() const;
  // Seconds spent per stage: cut, conformal_map, relax_foldovers, align_features, overlay.
  const std::vector<std::pair<std::string, double>>& stage_seconds() const;

 private:
  SurfaceCorrespondence();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rigcook::clone
