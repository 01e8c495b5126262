#include "transfer_weights.h"

#include <algorithm>
#include <limits>

#include <nanoflann.hpp>

#include "geometry/closest_point.h"

#include "rigcook/mesh_repair.h"

namespace rigcook::clone {
namespace {

// Sums weighted influences into at most 4, renormalized.
class InfluenceBlend {
 public:
  void Add(const Influences& influences, double weight) {
    for (int k = 0; k < kMaxInfluences; ++k) {
      if (influences.weights[k] <= 0 || weight <= 0) continue;
      int slot = 0;
      while (slot < count_ && joints_[slot] != influences.joints[k]) ++slot;
      if (slot == count_) {
        if (count_ == kCapacity) continue;
        joints_[count_] = influences.joints[k];
        weights_[count_++] = 0;
      }
      weights_[slot] += static_cast<float>(weight * influences.weights[k]);
    }
  }
  Influences Result() const {
    Influences out;
    ReduceInfluences(joints_, weights_, static_cast<size_t>(count_), 0, &out.joints, &out.weights);
    return out;
  }

 private:
  static constexpr int kCapacity = 16;
  uint32_t joints_[kCapacity] = {};
  float weights_[kCapacity] = {};
  int count_ = 0;
};

}  // namespace

std::vector<Influences> ReferenceInfluences(const Scene& scene, const CharacterSurface& reference) {
  std::vector<Influences> influences(static_cast<size_t>(reference.V.rows()));
  std::vector<char> assigned(influences.size(), 0);
  for (const PrimitiveSpan& span : reference.primitives) {
    const Primitive& primitive = scene.meshes[span.mesh].primitives[span.primitive];
    for (int v = 0; v < span.vertex_count; ++v) {
      const int welded = reference.welded.welded_of_input[span.first_vertex + v];
      if (assigned[welded]) continue;
      assigned[welded] = 1;
      influences[welded] = {primitive.joints[v], primitive.weights[v]};
    }
  }
  // Fill centres, from their holes' rims.
  const int welded_count = static_cast<int>(reference.welded.V.rows());
  for (size_t h = 0; h < reference.hole_rims.size(); ++h) {
    InfluenceBlend blend;
    for (int v : reference.hole_rims[h]) blend.Add(influences[v], 1.0);
    influences[welded_count + h] = blend.Result();
  }
  // Vertices inserted since (subdivision midpoints, landmarks), in order: each
  // from the corners it was placed between.
  for (const InsertedVertex& vertex : reference.inserted) {
    InfluenceBlend blend;
    for (int k = 0; k < 3; ++k) blend.Add(influences[vertex.corners[k]], vertex.barycentric[k]);
    influences[vertex.vertex] = blend.Result();
  }
  return influences;
}

namespace {

// Closest points on a surface's real faces: a k-d tree over its vertices
// proposes the faces around the nearest few, the closest of those wins.
class ClosestSurfacePoint {
 public:
  ClosestSurfacePoint(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, Eigen::Index face_count)
      : V_(V), F_(F), tree_(3, std::cref(V), 10) {
    face_start_.assign(static_cast<size_t>(V.rows()) + 1, 0);
    for (Eigen::Index f = 0; f < face_count; ++f) {
      for (int k = 0; k < 3; ++k) ++face_start_[static_cast<size_t>(F(f, k)) + 1];
    }
    for (size_t v = 0; v < static_cast<size_t>(V.rows()); ++v) face_start_[v + 1] += face_start_[v];
    faces_.resize(face_start_.back());
    std::vector<int> fill(face_start_.begin(), face_start_.end() - 1);
    for (Eigen::Index f = 0; f < face_count; ++f) {
      for (int k = 0; k < 3; ++k) faces_[static_cast<size_t>(fill[static_cast<size_t>(F(f, k))]++)] = static_cast<int>(f);
    }
  }

  // The face and barycentric weights of the closest point to p (face -1 if none).
  int Find(const Eigen::Vector3d& p, Eigen::Vector3d* barycentric) const {
    constexpr size_t kNeighbours = 8;
    Eigen::Index nearest[kNeighbours];
    double distance_squared[kNeighbours];
    const size_t found = std::min(kNeighbours, static_cast<size_t>(V_.rows()));
    tree_.query(p.data(), found, nearest, distance_squared);
    int best_face = -1;
    double best = std::numeric_limits<double>::infinity();
    for (size_t n = 0; n < found; ++n) {
      const size_t v = static_cast<size_t>(nearest[n]);
      for (int i = face_start_[v]; i < face_start_[v + 1]; ++i) {
        const int f = faces_[static_cast<size_t>(i)];
        Eigen::Vector3d w;
        const Eigen::Vector3d q = ClosestPointOnTriangle(p, V_.row(F_(f, 0)).transpose(), V_.row(F_(f, 1)).transpose(),
                                                         V_.row(F_(f, 2)).transpose(), &w);
        const double d = (q - p).squaredNorm();
        if (d < best) {
          best = d;
          best_face = f;
          *barycentric = w;
        }
      }
    }
    return best_face;
  }

 private:
  const Eigen::MatrixXd& V_;
  const Eigen::MatrixXi& F_;
  nanoflann::KDTreeEigenMatrixAdaptor<Eigen::MatrixXd> tree_;
  std::vector<int> face_start_, faces_;
};

}  // namespace

std::vector<Influences> TransferWeights(const std::vector<Influences>& reference_influences,
                                        const CharacterSurface& reference,
                                        const SurfaceCorrespondence& correspondence,
                                        const CharacterSurface& target, const SeparatePartMapping* parts,
                                        WeightTransferReport* report) {
  const int welded = static_cast<int>(target.welded.V.rows());
  std::vector<Influences> result(static_cast<size_t>(welded));
  std::vector<char> done(static_cast<size_t>(welded), 0);
  std::vector<int> placed;
  auto blend_face = [&](int face, const Eigen::Vector3d& barycentric) {
    InfluenceBlend blend;
    for (int k = 0; k < 3; ++k) blend.Add(reference_influences[reference.F(face, k)], barycentric[k]);
    return blend.Result();
  };
  for (int v = 0; v < welded; ++v) {
    if (!target.on_main_body[v]) continue;
    const SurfacePoint& point = correspondence.TargetVertexOnReference(v);
    if (point.face < 0) continue;
    result[v] = blend_face(point.face, point.barycentric);
    done[v] = 1;
    placed.push_back(v);
    ++report->interpolated_vertices;
  }
  if (parts != nullptr && parts->warped_reference_V != nullptr &&
      std::find(parts->mapped_part.begin(), parts->mapped_part.end(), 1) != parts->mapped_part.end()) {
    const ClosestSurfacePoint closest(*parts->warped_reference_V, reference.F, reference.fill_face_begin);
    for (int v = 0; v < welded; ++v) {
      const int part = target.part_of_vertex[static_cast<size_t>(v)];
      if (done[v] || part < 0 || static_cast<size_t>(part) >= parts->mapped_part.size() || !parts->mapped_part[part]) continue;
      Eigen::Vector3d barycentric;
      const int face = closest.Find(target.welded.V.row(v).transpose(), &barycentric);
      if (face < 0) continue;
      result[v] = blend_face(face, barycentric);
      done[v] = 1;
      placed.push_back(v);
      ++report->warped_part_vertices;
    }
  }
  if (placed.empty()) return result;
  Eigen::MatrixXd points(static_cast<Eigen::Index>(placed.size()), 3);
  for (size_t i = 0; i < placed.size(); ++i) points.row(static_cast<Eigen::Index>(i)) = target.welded.V.row(placed[i]);
  using Tree = nanoflann::KDTreeEigenMatrixAdaptor<Eigen::MatrixXd>;
  const Tree tree(3, std::cref(points), 10);
  for (int v = 0; v < welded; ++v) {
    if (done[v]) continue;
    const Eigen::Vector3d query = target.welded.V.row(v).transpose();
    Eigen::Index nearest = 0;
    double distance_squared = 0;
    tree.query(query.data(), 1, &nearest, &distance_squared);
    result[v] = result[placed[static_cast<size_t>(nearest)]];
    ++report->nearest_vertices;
  }
  return result;
}

}  // namespace rigcook::clone
