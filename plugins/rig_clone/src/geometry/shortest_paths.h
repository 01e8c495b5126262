// Shortest paths along mesh edges (Dijkstra), for tracing cut loops between
// consecutive anchors. A path never enters a blocked vertex other than its own
// endpoints, which is how later paths of a loop are kept from crossing or
// touching earlier ones.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "mesh_connectivity.h"
#include "rigcook/status.h"

namespace rigcook::clone {

// edge_costs: one non-negative cost per edge (E entries). blocked: V flags.
// Returns the vertices from source to target inclusive, or NotFound.
StatusOr<std::vector<int>> ShortestEdgePath(const MeshConnectivity& connectivity,
                                            const std::vector<double>& edge_costs, int source,
                                            int target, const std::vector<char>& blocked);

// Edge lengths of V (V by 3) times
//   floor + |n . view| + plane_weight * |distance of the edge's midpoint to the plane| / plane_scale
// where n is the mean of the two incident face normals: with view the body's
// front direction, paths prefer the silhouette, where the surface turns away
// from the viewer, and among silhouette edges (a flat sole is all silhouette)
// those near the plane through the anchors, so the same loop is traced on two
// bodies of different shape. floor > 0 keeps every cost positive. An all-zero
// view gives plain edge lengths.
struct SilhouettePlane {
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // unit, or zero for plain lengths
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  double weight = 0;
  double scale = 1;  // metres
};
std::vector<double> SilhouetteEdgeCosts(const MeshConnectivity& connectivity,
                                        const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                        const SilhouettePlane& plane, double floor);

// Edge lengths of V times floor + (d / scale)^2, where d is the distance of the
// edge's midpoint to the guide polyline (segments given by their end points):
// paths follow a curve traced on another mesh of the same shape, such as the
// other character's cut warped into this one's space.
std::vector<double> GuidedEdgeCosts(const MeshConnectivity& connectivity, const Eigen::MatrixXd& V,
                                    const std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>>& guide,
                                    double scale, double floor);

// A closed loop through anchors (vertex ids, in order): consecutive anchors are
// joined by shortest paths that avoid every vertex used so far and every other
// anchor. loop_vertices gets the vertex cycle (starting at anchors[0], without
// repeating it at the end); anchor_slots[k] is anchors[k]'s index in it.
// anchor_names name the anchors in messages.
Status TraceLoop(const MeshConnectivity& connectivity, const std::vector<double>& edge_costs,
                 const std::vector<int>& anchors, const std::vector<std::string>& anchor_names,
                 const std::vector<char>& already_used, std::vector<int>* loop_vertices,
                 std::vector<int>* anchor_slots);

}  // namespace rigcook::clone
