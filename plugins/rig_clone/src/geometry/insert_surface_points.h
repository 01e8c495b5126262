// Inserts given points of a triangle mesh's surface as vertices, so that a
// feature marked between vertices is exactly a vertex of the mesh.
//
// Each point is first projected onto the closest face (of the faces marked
// searchable). Within a small fraction of the face's size of a corner, the
// corner is the point's vertex and the mesh is unchanged; on an edge, the
// edge is split (and both faces at it); elsewhere the face is split in three.
// Lawson edge flips around the new vertex then restore the Delaunay condition
// locally, so that no sliver triangle spoils cotangent weights downstream.
// Flips never cross between faces of different kinds (a fill face and a real
// one), and never create an edge that already exists.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace rigcook::clone {

// How an inserted vertex is interpolated from the mesh as it was just before
// its insertion: corners (vertex ids) and barycentric weights summing to 1.
struct InsertedVertex {
  int vertex = -1;
  int corners[3] = {-1, -1, -1};
  Eigen::Vector3d barycentric = Eigen::Vector3d::Zero();
};

struct SurfaceInsertionResult {
  std::vector<int> vertices;              // the vertex of each point
  std::vector<InsertedVertex> inserted;   // new vertices, in creation order
};

// V (N by 3) and F (M by 3) are updated in place: new vertices are appended to
// V, split faces keep their row and their extra pieces are appended to F.
// kind[f] (M entries, extended for appended faces with the kind of the face
// they came from): points are projected only onto faces of kind 0, and faces
// of different kinds are never flipped against each other.
SurfaceInsertionResult InsertSurfacePoints(const std::vector<Eigen::Vector3d>& points,
                                           Eigen::MatrixXd* V, Eigen::MatrixXi* F,
                                           std::vector<char>* kind);

}  // namespace rigcook::clone
