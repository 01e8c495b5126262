#include "geometry/envelope_surface.h"

#include <array>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include <Eigen/Geometry>

#include "geometry/mesh_connectivity.h"
#include "geometry/point_tree.h"
#include "geometry/surface_closest_points.h"
#include "geometry/surface_topology.h"

namespace rigcook::clone {
namespace {

// Empty voxels around the pieces on every side, so the outside surrounds them.
constexpr int kPadding = 2;
// Projected vertices closer than this many cells to another keep their
// smoothed positions (far above the welding of the surface built from them).
constexpr double kMinVertexGap = 1e-3;

struct Grid {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // the corner of voxel (0, 0, 0)
  double cell = 0;
  int nx = 0, ny = 0, nz = 0;

  int64_t Index(int i, int j, int k) const { return i + static_cast<int64_t>(nx) * (j + static_cast<int64_t>(ny) * k); }
  int64_t Count() const { return static_cast<int64_t>(nx) * ny * nz; }
  Eigen::Vector3d Centre(int i, int j, int k) const { return origin + cell * Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5); }
};

// Marks every voxel a triangle passes through, by samples every half cell.
void MarkTriangles(const Grid& grid, const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, std::vector<uint8_t>* marked) {
  const double step = grid.cell / 2;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    const int n = std::max(1, static_cast<int>(std::ceil(longest / step)));
    for (int u = 0; u <= n; ++u) {
      for (int v = 0; u + v <= n; ++v) {
        const Eigen::Vector3d p = a + (b - a) * (static_cast<double>(u) / n) + (c - a) * (static_cast<double>(v) / n);
        const Eigen::Vector3d cell = (p - grid.origin) / grid.cell;
        const int i = static_cast<int>(std::floor(cell.x())), j = static_cast<int>(std::floor(cell.y())),
                  k = static_cast<int>(std::floor(cell.z()));
        if (i < 0 || j < 0 || k < 0 || i >= grid.nx || j >= grid.ny || k >= grid.nz) continue;
        (*marked)[static_cast<size_t>(grid.Index(i, j, k))] = 1;
      }
    }
  }
}

// The voxels within `radius` voxels (a cube) of a set voxel.
std::vector<uint8_t> Dilated(const Grid& grid, const std::vector<uint8_t>& set, int radius) {
  std::vector<uint8_t> result = set;
  for (int axis = 0; axis < 3 && radius > 0; ++axis) {
    const std::vector<uint8_t> before = result;
    const int64_t stride = axis == 0 ? 1 : axis == 1 ? grid.nx : static_cast<int64_t>(grid.nx) * grid.ny;
    const int size = axis == 0 ? grid.nx : axis == 1 ? grid.ny : grid.nz;
    for (int64_t index = 0; index < grid.Count(); ++index) {
      if (!before[static_cast<size_t>(index)]) continue;
      const int coordinate = static_cast<int>((index / stride) % size);
      for (int d = -radius; d <= radius; ++d) {
        if (coordinate + d >= 0 && coordinate + d < size) result[static_cast<size_t>(index + d * stride)] = 1;
      }
    }
  }
  return result;
}

// 1 for the voxels that the unmarked voxels touching the border cannot reach
// (6-connected): the solid. Gaps up to 2 closing_radius voxels wide between
// marked voxels are closed first (the marks dilated, the outside found, then
// dilated back), so that the air under a loose sleeve does not tunnel
// through the envelope from one opening to another.
std::vector<uint8_t> Solid(const Grid& grid, const std::vector<uint8_t>& marked_thin, int closing_radius) {
  const std::vector<uint8_t> marked = Dilated(grid, marked_thin, closing_radius);
  std::vector<uint8_t> outside(marked.size(), 0);
  std::vector<int64_t> queue;
  auto visit = [&](int i, int j, int k) {
    if (i < 0 || j < 0 || k < 0 || i >= grid.nx || j >= grid.ny || k >= grid.nz) return;
    const int64_t index = grid.Index(i, j, k);
    if (marked[static_cast<size_t>(index)] || outside[static_cast<size_t>(index)]) return;
    outside[static_cast<size_t>(index)] = 1;
    queue.push_back(index);
  };
  for (int k = 0; k < grid.nz; ++k) {
    for (int j = 0; j < grid.ny; ++j) {
      for (int i = 0; i < grid.nx; ++i) {
        if (i == 0 || j == 0 || k == 0 || i == grid.nx - 1 || j == grid.ny - 1 || k == grid.nz - 1) visit(i, j, k);
      }
    }
  }
  for (size_t head = 0; head < queue.size(); ++head) {
    const int64_t index = queue[head];
    const int i = static_cast<int>(index % grid.nx);
    const int j = static_cast<int>((index / grid.nx) % grid.ny);
    const int k = static_cast<int>(index / (static_cast<int64_t>(grid.nx) * grid.ny));
    visit(i - 1, j, k), visit(i + 1, j, k), visit(i, j - 1, k), visit(i, j + 1, k), visit(i, j, k - 1), visit(i, j, k + 1);
  }
  outside = Dilated(grid, outside, closing_radius);
  std::vector<uint8_t> solid(marked.size());
  for (size_t v = 0; v < solid.size(); ++v) solid[v] = outside[v] ? 0 : 1;
  return solid;
}

// The solid's indicator averaged over each voxel's 3 by 3 by 3 block, in
// 27ths: an integer never equal to 13.5, the level contoured.
std::vector<uint8_t> Blurred(const Grid& grid, const std::vector<uint8_t>& solid) {
  std::vector<uint8_t> along_x(solid.size()), along_y(solid.size()), along_z(solid.size());
  auto at = [&](const std::vector<uint8_t>& field, int i, int j, int k) -> int {
    if (i < 0 || j < 0 || k < 0 || i >= grid.nx || j >= grid.ny || k >= grid.nz) return 0;
    return field[static_cast<size_t>(grid.Index(i, j, k))];
  };
  for (int k = 0; k < grid.nz; ++k) {
    for (int j = 0; j < grid.ny; ++j) {
      for (int i = 0; i < grid.nx; ++i) {
        along_x[static_cast<size_t>(grid.Index(i, j, k))] =
            static_cast<uint8_t>(at(solid, i - 1, j, k) + at(solid, i, j, k) + at(solid, i + 1, j, k));
      }
    }
  }
  for (int k = 0; k < grid.nz; ++k) {
    for (int j = 0; j < grid.ny; ++j) {
      for (int i = 0; i < grid.nx; ++i) {
        along_y[static_cast<size_t>(grid.Index(i, j, k))] =
            static_cast<uint8_t>(at(along_x, i, j - 1, k) + at(along_x, i, j, k) + at(along_x, i, j + 1, k));
      }
    }
  }
  for (int k = 0; k < grid.nz; ++k) {
    for (int j = 0; j < grid.ny; ++j) {
      for (int i = 0; i < grid.nx; ++i) {
        along_z[static_cast<size_t>(grid.Index(i, j, k))] =
            static_cast<uint8_t>(at(along_y, i, j, k - 1) + at(along_y, i, j, k) + at(along_y, i, j, k + 1));
      }
    }
  }
  return along_z;
}

// The six tetrahedra of a cube, by corner (bit 0: +x, bit 1: +y, bit 2: +z),
// all around the diagonal from corner 0 to corner 7: the same split in every
// cube, so neighbouring cubes agree on their shared faces' diagonals.
constexpr std::array<std::array<int, 4>, 6> kTetrahedra = {
    {{0, 1, 3, 7}, {0, 1, 5, 7}, {0, 2, 3, 7}, {0, 2, 6, 7}, {0, 4, 5, 7}, {0, 4, 6, 7}}};

// Level 1/2 of the blurred indicator (in 27ths: 13.5) between voxel centres.
constexpr double kLevel = 13.5;

class Contour {
 public:
  Contour(const Grid& grid, const std::vector<uint8_t>& field) : grid_(grid), field_(field) {}

  void Run() {
    for (int k = 0; k + 1 < grid_.nz; ++k) {
      for (int j = 0; j + 1 < grid_.ny; ++j) {
        for (int i = 0; i + 1 < grid_.nx; ++i) Cube(i, j, k);
      }
    }
  }

  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> faces;

 private:
  void Cube(int i, int j, int k) {
    std::array<int64_t, 8> corner;
    std::array<int, 8> value;
    int inside = 0;
    for (int c = 0; c < 8; ++c) {
      corner[static_cast<size_t>(c)] = grid_.Index(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1));
      value[static_cast<size_t>(c)] = field_[static_cast<size_t>(corner[static_cast<size_t>(c)])];
      inside += value[static_cast<size_t>(c)] > kLevel;
    }
    if (inside == 0 || inside == 8) return;
    for (const auto& tetrahedron : kTetrahedra) {
      std::array<int64_t, 4> ids;
      std::array<int, 4> values;
      for (int t = 0; t < 4; ++t) {
        ids[static_cast<size_t>(t)] = corner[static_cast<size_t>(tetrahedron[static_cast<size_t>(t)])];
        values[static_cast<size_t>(t)] = value[static_cast<size_t>(tetrahedron[static_cast<size_t>(t)])];
      }
      Tetrahedron(ids, values);
    }
  }

  void Tetrahedron(const std::array<int64_t, 4>& ids, const std::array<int, 4>& values) {
    std::array<int, 4> in, out;
    int in_count = 0, out_count = 0;
    for (int t = 0; t < 4; ++t) {
      if (values[static_cast<size_t>(t)] > kLevel) {
        in[static_cast<size_t>(in_count++)] = t;
      } else {
        out[static_cast<size_t>(out_count++)] = t;
      }
    }
    if (in_count == 0 || in_count == 4) return;
    // From the inside corners towards the outside ones: the outward direction.
    Eigen::Vector3d inward = Eigen::Vector3d::Zero(), outward = Eigen::Vector3d::Zero();
    for (int t = 0; t < in_count; ++t) inward += Position(ids[static_cast<size_t>(in[static_cast<size_t>(t)])]) / in_count;
    for (int t = 0; t < out_count; ++t) outward += Position(ids[static_cast<size_t>(out[static_cast<size_t>(t)])]) / out_count;
    const Eigen::Vector3d direction = outward - inward;
    auto crossing = [&](int a, int b) { return Crossing(ids[static_cast<size_t>(a)], values[static_cast<size_t>(a)], ids[static_cast<size_t>(b)], values[static_cast<size_t>(b)]); };
    if (in_count == 1 || in_count == 3) {
      const int lone = in_count == 1 ? in[0] : out[0];
      std::array<int, 3> others;
      int n = 0;
      for (int t = 0; t < 4; ++t) {
        if (t != lone) others[static_cast<size_t>(n++)] = t;
      }
      Emit(crossing(lone, others[0]), crossing(lone, others[1]), crossing(lone, others[2]), direction);
      return;
    }
    // Two in (a, b), two out (c, d): the quad a-c, a-d, b-d, b-c.
    const int ac = crossing(in[0], out[0]), ad = crossing(in[0], out[1]);
    const int bd = crossing(in[1], out[1]), bc = crossing(in[1], out[0]);
    Emit(ac, ad, bd, direction);
    Emit(ac, bd, bc, direction);
  }

  Eigen::Vector3d Position(int64_t id) const {
    const int i = static_cast<int>(id % grid_.nx);
    const int j = static_cast<int>((id / grid_.nx) % grid_.ny);
    const int k = static_cast<int>(id / (static_cast<int64_t>(grid_.nx) * grid_.ny));
    return grid_.Centre(i, j, k);
  }

  // The vertex where the level crosses the segment between two voxel centres.
  int Crossing(int64_t a, int value_a, int64_t b, int value_b) {
    if (a > b) std::swap(a, b), std::swap(value_a, value_b);
    const uint64_t key = static_cast<uint64_t>(a) * static_cast<uint64_t>(grid_.Count()) + static_cast<uint64_t>(b);
    const auto found = vertex_of_edge_.find(key);
    if (found != vertex_of_edge_.end()) return found->second;
    const double t = (kLevel - value_a) / static_cast<double>(value_b - value_a);
    vertices.push_back(Position(a) + t * (Position(b) - Position(a)));
    const int vertex = static_cast<int>(vertices.size()) - 1;
    vertex_of_edge_.emplace(key, vertex);
    return vertex;
  }

  void Emit(int a, int b, int c, const Eigen::Vector3d& outward) {
    const Eigen::Vector3d normal = (vertices[static_cast<size_t>(b)] - vertices[static_cast<size_t>(a)])
                                       .cross(vertices[static_cast<size_t>(c)] - vertices[static_cast<size_t>(a)]);
    faces.emplace_back(a, b, c);
    if (normal.dot(outward) < 0) std::swap(faces.back()[1], faces.back()[2]);
  }

  const Grid& grid_;
  const std::vector<uint8_t>& field_;
  std::unordered_map<uint64_t, int> vertex_of_edge_;
};

// The contour's connected parts of at least min_fraction of its faces, as
// one mesh with its vertices renumbered in order of first use; *components
// gets how many were kept.
void KeepLargeComponents(const std::vector<Eigen::Vector3d>& vertices, const std::vector<Eigen::Vector3i>& faces,
                         double min_fraction, Eigen::MatrixXd* V, Eigen::MatrixXi* F, int* components) {
  Eigen::MatrixXi all(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t f = 0; f < faces.size(); ++f) all.row(static_cast<Eigen::Index>(f)) = faces[f].transpose();
  int count = 0;
  const std::vector<int> component = FaceComponents(MeshConnectivity(static_cast<int>(vertices.size()), all), all, &count);
  std::vector<int> size(static_cast<size_t>(count), 0);
  for (int c : component) ++size[static_cast<size_t>(c)];
  std::vector<char> kept(static_cast<size_t>(count), 0);
  *components = 0;
  for (int c = 0; c < count; ++c) {
    kept[static_cast<size_t>(c)] = size[static_cast<size_t>(c)] >= min_fraction * static_cast<double>(faces.size());
    *components += kept[static_cast<size_t>(c)];
  }
  std::vector<int> new_index(vertices.size(), -1);
  std::vector<Eigen::Vector3d> kept_vertices;
  std::vector<Eigen::Vector3i> kept_faces;
  for (size_t f = 0; f < faces.size(); ++f) {
    if (!kept[static_cast<size_t>(component[f])]) continue;
    Eigen::Vector3i face = faces[f];
    for (int k = 0; k < 3; ++k) {
      int& index = new_index[static_cast<size_t>(face[k])];
      if (index < 0) index = static_cast<int>(kept_vertices.size()), kept_vertices.push_back(vertices[static_cast<size_t>(face[k])]);
      face[k] = index;
    }
    kept_faces.push_back(face);
  }
  V->resize(static_cast<Eigen::Index>(kept_vertices.size()), 3);
  for (size_t v = 0; v < kept_vertices.size(); ++v) V->row(static_cast<Eigen::Index>(v)) = kept_vertices[v].transpose();
  F->resize(static_cast<Eigen::Index>(kept_faces.size()), 3);
  for (size_t f = 0; f < kept_faces.size(); ++f) F->row(static_cast<Eigen::Index>(f)) = kept_faces[f].transpose();
}

}  // namespace

std::optional<Envelope> EnvelopeOfPieces(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                         const EnvelopeOptions& options, std::string* error) {
  if (V.rows() == 0 || F.rows() == 0 || !(options.cell_size > 0)) {
    if (error != nullptr) *error = "no faces to enclose";
    return std::nullopt;
  }
  Grid grid;
  const Eigen::Vector3d low = V.colwise().minCoeff(), high = V.colwise().maxCoeff();
  grid.cell = options.cell_size;
  auto dimensions = [&] {
    const Eigen::Vector3d extent = (high - low) / grid.cell;
    grid.nx = static_cast<int>(std::ceil(extent.x())) + 2 * kPadding + 1;
    grid.ny = static_cast<int>(std::ceil(extent.y())) + 2 * kPadding + 1;
    grid.nz = static_cast<int>(std::ceil(extent.z())) + 2 * kPadding + 1;
  };
  dimensions();
  while (grid.Count() > options.max_cells) {
    grid.cell *= 1.25;
    dimensions();
  }
  grid.origin = low - kPadding * grid.cell * Eigen::Vector3d::Ones();
  std::vector<uint8_t> marked(static_cast<size_t>(grid.Count()), 0);
  MarkTriangles(grid, V, F, &marked);
  const std::vector<uint8_t> field = Blurred(grid, Solid(grid, marked, options.closing_radius));
  Contour contour(grid, field);
  contour.Run();
  if (contour.faces.empty()) {
    if (error != nullptr) *error = "the pieces enclose nothing";
    return std::nullopt;
  }
  Envelope envelope;
  envelope.cell_size = grid.cell;
  envelope.closing_radius = options.closing_radius;
  KeepLargeComponents(contour.vertices, contour.faces, options.min_component_fraction, &envelope.V, &envelope.F,
                      &envelope.components);
  // Closed: every edge in two faces.
  envelope.euler_characteristic = static_cast<int>(envelope.V.rows() - envelope.F.rows() * 3 / 2 + envelope.F.rows());
  // Uniform Laplacian smoothing, then each vertex onto the pieces where they
  // lie within a cell (finer than a cell, such as between fingers, the
  // envelope keeps its own smooth shape).
  std::vector<std::vector<int>> neighbours(static_cast<size_t>(envelope.V.rows()));
  for (Eigen::Index f = 0; f < envelope.F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) neighbours[static_cast<size_t>(envelope.F(f, k))].push_back(envelope.F(f, (k + 1) % 3));
  }
  for (int round = 0; round < options.smoothing_rounds; ++round) {
    Eigen::MatrixXd smoothed = envelope.V;
    for (Eigen::Index v = 0; v < envelope.V.rows(); ++v) {
      const std::vector<int>& around = neighbours[static_cast<size_t>(v)];
      if (around.empty()) continue;
      Eigen::RowVector3d mean = Eigen::RowVector3d::Zero();
      for (int n : around) mean += envelope.V.row(n) / static_cast<double>(around.size());
      smoothed.row(v) = 0.5 * envelope.V.row(v) + 0.5 * mean;
    }
    envelope.V = std::move(smoothed);
  }
  const SurfaceClosestPoints pieces(V, F);
  const Eigen::MatrixXd smoothed = envelope.V;
  for (Eigen::Index v = 0; v < envelope.V.rows(); ++v) {
    const SurfaceClosestPoint closest = pieces.Find(envelope.V.row(v).transpose());
    if (closest.face >= 0 && (closest.point - envelope.V.row(v).transpose()).norm() <= grid.cell) {
      envelope.V.row(v) = closest.point.transpose();
    }
  }
  // Vertices projected onto (nearly) the same point of a piece, neighbours
  // on a corner or the two sides of a crease, would collapse triangles or be
  // welded into a pinch: those keep their smoothed positions.
  const double min_area = 1e-4 * grid.cell * grid.cell;
  for (Eigen::Index f = 0; f < envelope.F.rows(); ++f) {
    const Eigen::Vector3d a = envelope.V.row(envelope.F(f, 0)), b = envelope.V.row(envelope.F(f, 1)), c = envelope.V.row(envelope.F(f, 2));
    if ((b - a).cross(c - a).norm() / 2 >= min_area) continue;
    for (int k = 0; k < 3; ++k) envelope.V.row(envelope.F(f, k)) = smoothed.row(envelope.F(f, k));
  }
  const PointTree tree(envelope.V);
  const double min_gap_squared = std::pow(kMinVertexGap * grid.cell, 2);
  std::vector<char> crowded(static_cast<size_t>(envelope.V.rows()), 0);
  for (Eigen::Index v = 0; v < envelope.V.rows(); ++v) {
    Eigen::Index nearest[2];
    double distances[2];
    const Eigen::Vector3d p = envelope.V.row(v).transpose();
    if (tree.Nearest(p.data(), 2, nearest, distances) == 2 && distances[1] < min_gap_squared) crowded[static_cast<size_t>(v)] = 1;
  }
  for (Eigen::Index v = 0; v < envelope.V.rows(); ++v) {
    if (crowded[static_cast<size_t>(v)]) envelope.V.row(v) = smoothed.row(v);
  }
  return envelope;
}

}  // namespace rigcook::clone
