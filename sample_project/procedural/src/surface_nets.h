// surface_nets.h (internal): meshing an implicit surface on a uniform lattice.
//
// Surface nets (dual contouring without normals): a vertex per surface patch of
// each lattice cell whose corners change sign, at the mean of the patch's edge
// crossings; a quad per lattice edge that changes sign, joining the patches
// through it in the four cells around it, wound counter-clockwise seen from the
// outside (f >= 0 is outside). A cell usually holds one patch; faces with four
// crossings are resolved by the asymptotic decider, consistently in both cells
// that share them, so the quads always form a closed manifold. Its topology is
// that of the surface wherever the lattice resolves it (no feature thinner than
// about two cells).
#pragma once

#include <Eigen/Core>
#include <array>
#include <functional>
#include <vector>

#include "rigcook/procedural/humanoid.h"

namespace rigcook::procedural::internal {

// Samples (i, j, k) at origin_m + cell_size_m * (i, j, k), for i in
// [0, sample_counts[0]) and so on; i varies fastest in sample order.
struct SampleGrid {
  Eigen::Vector3d origin_m = Eigen::Vector3d::Zero();
  double cell_size_m = 0;
  std::array<int, 3> sample_counts = {0, 0, 0};

  size_t SampleCount() const;
  size_t SampleIndex(int i, int j, int k) const;
  Eigen::Vector3d SamplePosition(int i, int j, int k) const;
};

// The part of the lattice grid_offset_m + cell_size_m * Z^3 that covers
// [box_min_m, box_max_m] with margin_cells more cells on every side.
SampleGrid GridCovering(const Eigen::Vector3d& box_min_m, const Eigen::Vector3d& box_max_m,
                        double cell_size_m, const Eigen::Vector3d& grid_offset_m, int margin_cells);

// A lower bound of a field over an axis-aligned box (box_min_m, box_max_m).
using BoxLowerBound = std::function<double(const Eigen::Vector3d&, const Eigen::Vector3d&)>;

// field at every sample, in sample order (grid.SampleCount()). With a
// lower_bound, blocks of 8^3 samples bounded below by more than two cells are
// not evaluated: their samples get the bound (positive, so every sign is
// exact; only values far from the surface differ).
std::vector<double> SampleField(const SampleGrid& grid,
                                const std::function<double(const Eigen::Vector3d&)>& field,
                                const BoxLowerBound& lower_bound = {});

// Surface nets of sampled values (grid.SampleCount(), < 0 inside); every sample
// within one cell of the grid's boundary must be >= 0 (GridCovering with
// margin_cells >= 2 around a box that holds the surface guarantees it). Outputs
// vertices (per cell in cell order, its patches in order of their first edge)
// and quads (4 vertex indices each, counter-clockwise seen from outside, in
// lattice-edge order: x, y, z edges of each sample in sample order).
void ExtractSurfaceNets(const SampleGrid& grid, const std::vector<double>& values,
                        std::vector<Eigen::Vector3d>& vertices,
                        std::vector<std::array<int, 4>>& quads);

// Moves each vertex onto field = 0 by Newton steps along the gradient
// (x -= f * grad / |grad|^2, each step at most max_step_m), until |f| < 1e-12
// or 12 steps.
void ProjectOntoSurface(const std::function<FieldSample(const Eigen::Vector3d&)>& field,
                        double max_step_m, std::vector<Eigen::Vector3d>& vertices);

// Splits every quad along its shorter diagonal (ties: the 0-2 diagonal) into two
// triangles of the same winding. Returns F by 3.
Eigen::MatrixXi TriangulateQuads(const std::vector<Eigen::Vector3d>& vertices,
                                 const std::vector<std::array<int, 4>>& quads);

}  // namespace rigcook::procedural::internal
