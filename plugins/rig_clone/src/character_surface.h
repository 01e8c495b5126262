// The surface a character presents to the cloning pipeline: every primitive's
// vertices in the character's bind space, welded into one mesh; separate parts
// whose open boundaries lie against each other stitched with temporary strips
// (stitch_boundaries.h); its main body (largest connected part) closed with
// temporary fill triangles so that the cut patches can be disks; and the small
// separate parts (eyes, teeth) set aside to take their weights from the main
// body afterwards.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "geometry/insert_surface_points.h"
#include "geometry/subdivide_midpoints.h"
#include "geometry/weld_vertices.h"
#include "rigcook/plugin_sdk.h"
#include "rigcook/scene.h"

namespace rigcook::clone {

// Where a primitive's vertices sit in the concatenated input.
struct PrimitiveSpan {
  int node = -1;       // the scene node that draws the mesh
  int mesh = -1;
  int primitive = -1;
  int first_vertex = 0;  // into the concatenated input vertices
  int vertex_count = 0;
};

struct CharacterSurface {
  std::vector<PrimitiveSpan> primitives;
  Eigen::MatrixXd input_V;  // all primitives' vertices, bind space (N by 3)
  WeldedSurface welded;     // input_V welded: W vertices
  // The main body, closed: V = welded.V, one centre vertex per filled hole,
  // then vertices inserted on the surface (Refine, InsertLandmarks), each
  // interpolated from vertices before it; F = the main part's faces, then the
  // fill faces.
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  int filled_holes = 0;
  std::vector<std::vector<int>> hole_rims;  // per filled hole: its rim (welded vertices); centre welded.V.rows() + h
  int fill_face_begin = 0;                  // F rows from here on are temporary fill
  std::vector<InsertedVertex> inserted;     // rows of V after the fill centres, in order
  std::vector<char> on_main_body;          // per welded vertex
  std::vector<int> part_of_vertex;         // per welded vertex: its part (after stitching), -1 if in no face
  int main_part = -1;
  int stitched_seams = 0;                  // boundary pairs of separate parts bridged by fill strips
  int part_count = 0;                      // after stitching
  double diagonal = 0;                     // bounding-box diagonal
};

// The skinned primitives of the nodes bound to `skin`, positions as stored
// (glTF skinned meshes live in their bind space). Fails when there are none.
StatusOr<CharacterSurface> ReferenceSurface(const Scene& scene, int skin, plugin::Host& host);

// Every primitive of every mesh node, with node transforms applied.
StatusOr<CharacterSurface> TargetSurface(const Scene& scene, plugin::Host& host);

// A static scene of one mesh node named `name` (an envelope, a simplified
// target), for TargetSurface.
Scene MeshScene(const std::string& name, const Eigen::MatrixXd& V, const Eigen::MatrixXi& F);

// The welded surface alone (the first steps of the two above: no stitching,
// no hole filling), for placing landmarks on a mesh the clone may refuse.
// skin >= 0: that skin's skinned primitives; skin < 0: every mesh node's.
StatusOr<WeldedSurface> WeldedCharacter(const Scene& scene, int skin);

// Mean edge length of the real (not fill) faces.
double MeanEdgeLength(const CharacterSurface& surface);

// Midpoint subdivision of the whole closed surface (real and fill faces), for
// a surface much coarser than the one it is matched with (subdivide_midpoints.h).
void Refine(CharacterSurface* surface);

// Makes each point's closest point on the main body (real faces only) a vertex
// of V, splitting the face or edge it falls in, and returns those vertices.
// A landmark between vertices thus corresponds exactly, not to within half an
// edge. Call before anything indexes the surface's faces.
std::vector<int> InsertLandmarks(const std::vector<Eigen::Vector3d>& points, CharacterSurface* surface);

}  // namespace rigcook::clone
