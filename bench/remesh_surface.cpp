// remesh_surface.cpp: surface nets of a triangle mesh's signed distance, then
// closest-point projection (remesh_surface.h).
#include "remesh_surface.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <nanoflann.hpp>

#include "geometry/closest_point.h"
#include "surface_nets.h"

namespace rigcook::bench {

namespace {

Eigen::Vector3d Corner(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, Eigen::Index t, int k) {
  return V.row(F(t, k)).transpose();
}

// The x of every crossing of the line (y, z) = (y_m, z_m) with the mesh, sorted.
std::vector<double> LineCrossings(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, double y_m, double z_m) {
  std::vector<double> crossings;
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    const Eigen::Vector3d a = Corner(V, F, t, 0), b = Corner(V, F, t, 1), c = Corner(V, F, t, 2);
    if (std::max({a.y(), b.y(), c.y()}) < y_m || std::min({a.y(), b.y(), c.y()}) > y_m) continue;
    if (std::max({a.z(), b.z(), c.z()}) < z_m || std::min({a.z(), b.z(), c.z()}) > z_m) continue;
    // Barycentric coordinates of (y, z) in the triangle projected on the yz plane.
    const double area = (b.y() - a.y()) * (c.z() - a.z()) - (c.y() - a.y()) * (b.z() - a.z());
    if (area == 0) continue;
    const double u = ((b.y() - y_m) * (c.z() - z_m) - (c.y() - y_m) * (b.z() - z_m)) / area;
    const double v = ((c.y() - y_m) * (a.z() - z_m) - (a.y() - y_m) * (c.z() - z_m)) / area;
    const double w = 1 - u - v;
    if (u < 0 || v < 0 || w < 0) continue;
    crossings.push_back(u * a.x() + v * b.x() + w * c.x());
  }
  std::sort(crossings.begin(), crossings.end());
  return crossings;
}

// Closest points on the mesh, exact by brute force over triangles.
Eigen::Vector3d ClosestOnMesh(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const Eigen::Vector3d& p,
                              int* triangle, Eigen::Vector3d* barycentric) {
  double best = std::numeric_limits<double>::max();
  Eigen::Vector3d closest = p;
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    Eigen::Vector3d bary;
    const Eigen::Vector3d c = rigcook::clone::ClosestPointOnTriangle(p, Corner(V, F, t, 0), Corner(V, F, t, 1), Corner(V, F, t, 2), &bary);
    const double d = (c - p).squaredNorm();
    if (d < best) {
      best = d;
      closest = c;
      *triangle = static_cast<int>(t);
      *barycentric = bary;
    }
  }
  return closest;
}

}  // namespace

RemeshedSurface RemeshSurface(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, double cell_size_m) {
  namespace internal = rigcook::procedural::internal;
  // An offset of irrational-looking fractions keeps lattice lines off mesh edges.
  const Eigen::Vector3d offset_m = cell_size_m * Eigen::Vector3d(0.3183, 0.2718, 0.4142);
  const internal::SampleGrid grid = internal::GridCovering(V.colwise().minCoeff().transpose(),
                                                           V.colwise().maxCoeff().transpose(), cell_size_m, offset_m, 3);
  std::vector<std::vector<int>> faces_of_vertex(static_cast<size_t>(V.rows()));
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    for (int k = 0; k < 3; ++k) faces_of_vertex[static_cast<size_t>(F(t, k))].push_back(static_cast<int>(t));
  }
  using Tree = nanoflann::KDTreeEigenMatrixAdaptor<Eigen::MatrixXd>;
  const Tree tree(3, std::cref(V), 10);
  std::vector<double> values(grid.SampleCount());
  for (int k = 0; k < grid.sample_counts[2]; ++k) {
    for (int j = 0; j < grid.sample_counts[1]; ++j) {
      const Eigen::Vector3d line = grid.SamplePosition(0, j, k);
      const std::vector<double> crossings = LineCrossings(V, F, line.y(), line.z());
      for (int i = 0; i < grid.sample_counts[0]; ++i) {
        const Eigen::Vector3d p = grid.SamplePosition(i, j, k);
        const auto before = std::lower_bound(crossings.begin(), crossings.end(), p.x()) - crossings.begin();
        const bool inside = before % 2 == 1;
        Eigen::Index nearest[8];
        double squared[8];
        tree.query(p.data(), 8, nearest, squared);
        double distance_m = std::numeric_limits<double>::max();
        for (Eigen::Index n : nearest) {
          for (int t : faces_of_vertex[static_cast<size_t>(n)]) {
            Eigen::Vector3d bary;
            const Eigen::Vector3d c = rigcook::clone::ClosestPointOnTriangle(p, Corner(V, F, t, 0), Corner(V, F, t, 1), Corner(V, F, t, 2), &bary);
            distance_m = std::min(distance_m, (c - p).norm());
          }
        }
        values[grid.SampleIndex(i, j, k)] = inside ? -distance_m : distance_m;
      }
    }
  }
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 4>> quads;
  internal::ExtractSurfaceNets(grid, values, vertices, quads);
  RemeshedSurface remeshed;
  remeshed.triangles = internal::TriangulateQuads(vertices, quads);
  remeshed.vertices.resize(static_cast<Eigen::Index>(vertices.size()), 3);
  remeshed.barycentric.resize(static_cast<Eigen::Index>(vertices.size()), 3);
  remeshed.source_triangle.resize(vertices.size());
  for (size_t v = 0; v < vertices.size(); ++v) {
    Eigen::Vector3d bary;
    const Eigen::Vector3d closest = ClosestOnMesh(V, F, vertices[v], &remeshed.source_triangle[v], &bary);
    remeshed.vertices.row(static_cast<Eigen::Index>(v)) = closest.transpose();
    remeshed.barycentric.row(static_cast<Eigen::Index>(v)) = bary.transpose();
  }
  return remeshed;
}

}  // namespace rigcook::bench
