#include "transfer_weights.h"

#include <algorithm>
#include <limits>

#include "geometry/point_tree.h"
#include "geometry/surface_closest_points.h"
#include "rigcook/mesh_repair.h"

namespace rigcook::clone {
namespace {

// A separate part's vertices look for the warped reference's closest face
// around this many nearest vertices.
constexpr int kSeparatePartNeighbours = 8;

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
  // Copies of vertices split where the surface touched itself: the vertex's.
  const int welded_count = static_cast<int>(reference.welded.V.rows());
  const std::vector<int>& split_from = reference.welded.split_from;
  for (size_t i = 0; i < split_from.size(); ++i) {
    influences[static_cast<size_t>(welded_count) - split_from.size() + i] = influences[static_cast<size_t>(split_from[i])];
  }
  // Fill centres, from their holes' rims.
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
    // Every part of the reference (its welded faces, not only the main body's),
    // as warped: a separate part finds its counterpart there.
    const Eigen::Index welded_reference = reference.welded.V.rows();
    const SurfaceClosestPoints closest(parts->warped_reference_V->topRows(welded_reference), reference.welded.F, -1,
                                       kSeparatePartNeighbours);
    for (int v = 0; v < welded; ++v) {
      const int part = target.part_of_vertex[static_cast<size_t>(v)];
      if (done[v] || part < 0 || static_cast<size_t>(part) >= parts->mapped_part.size() || !parts->mapped_part[part]) continue;
      const SurfaceClosestPoint found = closest.Find(target.welded.V.row(v).transpose());
      if (found.face < 0) continue;
      InfluenceBlend blend;
      for (int k = 0; k < 3; ++k) blend.Add(reference_influences[reference.welded.F(found.face, k)], found.barycentric[k]);
      result[v] = blend.Result();
      done[v] = 1;
      placed.push_back(v);
      ++report->warped_part_vertices;
    }
  }
  if (placed.empty()) return result;
  Eigen::MatrixXd points(static_cast<Eigen::Index>(placed.size()), 3);
  for (size_t i = 0; i < placed.size(); ++i) points.row(static_cast<Eigen::Index>(i)) = target.welded.V.row(placed[i]);
  const PointTree tree(points);
  for (int v = 0; v < welded; ++v) {
    if (done[v]) continue;
    const Eigen::Vector3d query = target.welded.V.row(v).transpose();
    result[v] = result[placed[static_cast<size_t>(tree.Nearest(query.data()))]];
    ++report->nearest_vertices;
  }
  return result;
}

std::vector<Influences> InfluencesAtClosestPoints(const Eigen::MatrixXd& points, const Eigen::MatrixXd& V,
                                                  const Eigen::MatrixXi& F, const std::vector<Influences>& influences,
                                                  std::vector<int>* nearest_vertex) {
  const SurfaceClosestPoints surface(V, F);
  std::vector<Influences> result(static_cast<size_t>(points.rows()));
  nearest_vertex->assign(result.size(), 0);
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const SurfaceClosestPoint closest = surface.Find(points.row(i).transpose());
    if (closest.face < 0) continue;
    InfluenceBlend blend;
    int strongest = 0;
    for (int k = 0; k < 3; ++k) {
      blend.Add(influences[static_cast<size_t>(F(closest.face, k))], closest.barycentric[k]);
      if (closest.barycentric[k] > closest.barycentric[strongest]) strongest = k;
    }
    result[static_cast<size_t>(i)] = blend.Result();
    (*nearest_vertex)[static_cast<size_t>(i)] = F(closest.face, strongest);
  }
  return result;
}

}  // namespace rigcook::clone
