#include "geometry/subdivide_midpoints.h"

#include <algorithm>
#include <cstdint>
#include <unordered_map>

namespace rigcook::clone {

std::vector<InsertedVertex> SubdivideMidpoints(Eigen::MatrixXd* V, Eigen::MatrixXi* F, std::vector<char>* kind) {
  const Eigen::Index vertex_count = V->rows(), face_count = F->rows();
  std::vector<InsertedVertex> inserted;
  inserted.reserve(static_cast<size_t>(3 * face_count / 2 + 3));
  std::unordered_map<uint64_t, int> midpoint_of_edge;
  midpoint_of_edge.reserve(static_cast<size_t>(3 * face_count / 2 + 3));
  auto midpoint = [&](int a, int b) {
    const uint64_t key = (static_cast<uint64_t>(static_cast<uint32_t>(std::min(a, b))) << 32) |
                         static_cast<uint32_t>(std::max(a, b));
    const auto [found, fresh] = midpoint_of_edge.try_emplace(key, static_cast<int>(vertex_count + inserted.size()));
    if (fresh) {
      InsertedVertex vertex;
      vertex.vertex = found->second;
      vertex.corners[0] = a;
      vertex.corners[1] = b;
      vertex.corners[2] = a;
      vertex.barycentric = Eigen::Vector3d(0.5, 0.5, 0);
      inserted.push_back(vertex);
    }
    return found->second;
  };
  Eigen::MatrixXi pieces(4 * face_count, 3);
  kind->resize(static_cast<size_t>(face_count), 0);
  kind->resize(static_cast<size_t>(4 * face_count), 0);
  for (Eigen::Index f = 0; f < face_count; ++f) {
    const int a = (*F)(f, 0), b = (*F)(f, 1), c = (*F)(f, 2);
    const int ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
    pieces.row(f) << a, ab, ca;
    const Eigen::Index rest = face_count + 3 * f;
    pieces.row(rest) << ab, b, bc;
    pieces.row(rest + 1) << ca, bc, c;
    pieces.row(rest + 2) << ab, bc, ca;
    for (int k = 0; k < 3; ++k) (*kind)[static_cast<size_t>(rest + k)] = (*kind)[static_cast<size_t>(f)];
  }
  V->conservativeResize(vertex_count + static_cast<Eigen::Index>(inserted.size()), 3);
  for (const InsertedVertex& vertex : inserted) {
    V->row(vertex.vertex) = 0.5 * (V->row(vertex.corners[0]) + V->row(vertex.corners[1]));
  }
  *F = std::move(pieces);
  return inserted;
}

}  // namespace rigcook::clone
