// One closed surface around a character built of pieces that overlap,
// interpenetrate or float a little apart (a shirt over trousers, a head set
// into a collar, legs tucked under a jacket): the boundary of everything that
// cannot be reached from outside without crossing a piece, traced on a voxel
// grid and then laid onto the pieces' own outer surface.
//
//   1. every voxel a piece's triangle passes through is marked (samples every
//      half cell), so pieces closer than about a cell seal the gap between
//      them and open ends tucked into another piece are closed by it;
//   2. the unmarked voxels reachable from the grid's border are outside (after
//      a morphological closing that seals gaps of a couple of cells, such as
//      the air under a loose sleeve); the rest is the solid;
//   3. the solid's indicator, blurred over 3 by 3 by 3 voxels (never exactly
//      1/2 at a grid point), is contoured at 1/2 by marching tetrahedra (six
//      per cube, split alike in every cube), which gives a closed 2-manifold;
//   4. a few rounds of Laplacian smoothing even out the tetrahedra's slivers,
//      and every vertex is moved to its closest point on the pieces.
//
// Cost: linear in the grid's voxels and the pieces' area over the cell size
// squared; a 2 m character at 1 cm cells takes about 200 x 100 x 60 voxels.
#pragma once

#include <optional>
#include <string>

#include <Eigen/Core>

namespace rigcook::clone {

struct EnvelopeOptions {
  double cell_size = 0.01;  // metres (the caller scales it to the character)
  int smoothing_rounds = 3;
  int closing_radius = 1;  // voxels: gaps up to about twice this between pieces are closed
  // Connected parts with fewer faces than this fraction of the contour's (an
  // eye in front of the face) are left out; 0 keeps every part.
  double min_component_fraction = 0;
  int max_cells = 8'000'000;  // the grid's size limit; larger characters get larger cells
};

struct Envelope {
  Eigen::MatrixXd V;  // N by 3, on the pieces' outer surface
  Eigen::MatrixXi F;  // M by 3, counter-clockwise seen from outside
  int components = 0;  // connected parts kept (1 for a character in touching pieces)
  int euler_characteristic = 0;  // of the parts kept: 2 per part without handles
  double cell_size = 0;  // as used, after the size limit
  int closing_radius = 0;  // voxels, as used
};

// V: V by 3, F: F by 3, the pieces together (any orientation, open or closed).
// nullopt (with *error) when the grid would be empty.
std::optional<Envelope> EnvelopeOfPieces(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                         const EnvelopeOptions& options, std::string* error);

}  // namespace rigcook::clone
