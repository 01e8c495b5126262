#include "geometry/surface_closest_points.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>

#include "geometry/closest_point.h"
#include "geometry/point_tree.h"

namespace rigcook::clone {
namespace {

// Faces remembered per query to skip repeats (beyond, repeats are measured again).
constexpr int kMaxTested = 64;
// Nearest vertices a query looks around at most.
constexpr int kMaxNeighbours = 16;

}  // namespace

struct SurfaceClosestPoints::Impl {
  size_t neighbours = 4;
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  Eigen::MatrixXd face_normals;  // F by 3
  // Per face: the centre of its bounding sphere (the centroid) and the
  // sphere's radius, so that faces that cannot be closer are skipped.
  Eigen::MatrixXd face_centres;  // F by 3
  Eigen::VectorXd face_radii;    // F
  std::vector<int> face_start;   // V + 1: faces of vertex v are faces[face_start[v] .. face_start[v + 1])
  std::vector<int> faces;
  std::unique_ptr<PointTree> tree;
};

SurfaceClosestPoints::SurfaceClosestPoints(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, Eigen::Index face_count,
                                           int neighbours)
    : impl_(new Impl) {
  Impl& impl = *impl_;
  impl.neighbours = static_cast<size_t>(std::clamp(neighbours, 1, kMaxNeighbours));
  impl.V = V;
  impl.F = face_count < 0 ? F : Eigen::MatrixXi(F.topRows(std::min(face_count, F.rows())));
  const Eigen::MatrixXi& faces = impl.F;
  impl.face_normals.resize(faces.rows(), 3);
  impl.face_centres.resize(faces.rows(), 3);
  impl.face_radii.resize(faces.rows());
  std::vector<int> count(static_cast<size_t>(V.rows()) + 1, 0);
  for (Eigen::Index f = 0; f < faces.rows(); ++f) {
    for (int k = 0; k < 3; ++k) ++count[static_cast<size_t>(faces(f, k)) + 1];
    const Eigen::Vector3d a = V.row(faces(f, 0)), b = V.row(faces(f, 1)), c = V.row(faces(f, 2));
    const Eigen::Vector3d n = (b - a).cross(c - a);
    impl.face_normals.row(f) = n.norm() > 0 ? Eigen::RowVector3d(n.normalized().transpose()) : Eigen::RowVector3d::Zero();
    const Eigen::Vector3d centre = (a + b + c) / 3;
    impl.face_centres.row(f) = centre.transpose();
    impl.face_radii[f] = std::sqrt(std::max({(a - centre).squaredNorm(), (b - centre).squaredNorm(), (c - centre).squaredNorm()}));
  }
  for (size_t v = 1; v < count.size(); ++v) count[v] += count[v - 1];
  impl.face_start = count;
  impl.faces.resize(static_cast<size_t>(count.back()));
  for (Eigen::Index f = 0; f < faces.rows(); ++f) {
    for (int k = 0; k < 3; ++k) impl.faces[static_cast<size_t>(count[static_cast<size_t>(faces(f, k))]++)] = static_cast<int>(f);
  }
  if (V.rows() > 0) impl.tree = std::make_unique<PointTree>(V, 16);
}

SurfaceClosestPoints::~SurfaceClosestPoints() = default;

SurfaceClosestPoint SurfaceClosestPoints::Find(const Eigen::Vector3d& p) const {
  const Impl& impl = *impl_;
  SurfaceClosestPoint result;
  if (!impl.tree) return result;
  Eigen::Index nearest[kMaxNeighbours];
  double distances[kMaxNeighbours];
  const size_t found = impl.tree->Nearest(p.data(), impl.neighbours, nearest, distances);
  double best = std::numeric_limits<double>::infinity();
  // Faces shared by several of the nearest vertices are measured once.
  int tested[kMaxTested];
  int tested_count = 0;
  for (size_t i = 0; i < found; ++i) {
    const size_t v = static_cast<size_t>(nearest[i]);
    for (int s = impl.face_start[v]; s < impl.face_start[v + 1]; ++s) {
      const int f = impl.faces[static_cast<size_t>(s)];
      if (std::find(tested, tested + tested_count, f) != tested + tested_count) continue;
      if (tested_count < kMaxTested) tested[tested_count++] = f;
      const double reach = (p - impl.face_centres.row(f).transpose()).norm() - impl.face_radii[f];
      if (reach > 0 && reach * reach >= best) continue;
      const Eigen::Vector3d a = impl.V.row(impl.F(f, 0)), b = impl.V.row(impl.F(f, 1)), c = impl.V.row(impl.F(f, 2));
      const Eigen::Vector3d w = ClosestPointBarycentric(p, a, b, c);
      const Eigen::Vector3d q = w[0] * a + w[1] * b + w[2] * c;
      const double d = (q - p).squaredNorm();
      if (d < best) {
        best = d;
        result.face = f;
        result.barycentric = w;
        result.point = q;
        result.face_normal = impl.face_normals.row(f).transpose();
      }
    }
  }
  if (result.face < 0 && found > 0) result.point = impl.V.row(nearest[0]).transpose();  // vertices in no face
  return result;
}

double SurfaceClosestPoints::NearestVertexDistance(const Eigen::Vector3d& p) const {
  if (!impl_->tree) return std::numeric_limits<double>::infinity();
  double distance_squared = 0;
  impl_->tree->Nearest(p.data(), &distance_squared);
  return std::sqrt(distance_squared);
}

const Eigen::MatrixXd& SurfaceClosestPoints::V() const { return impl_->V; }
const Eigen::MatrixXi& SurfaceClosestPoints::F() const { return impl_->F; }

}  // namespace rigcook::clone
