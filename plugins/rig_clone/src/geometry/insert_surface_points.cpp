#include "geometry/insert_surface_points.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <utility>

#include <Eigen/Geometry>

#include "geometry/closest_point.h"

namespace rigcook::clone {
namespace {

using Eigen::Vector3d;
using Eigen::Vector3i;

// A point closer than this fraction of its face's mean edge length to a corner
// is that corner; closer to an edge, it splits the edge.
constexpr double kCornerFraction = 0.01;
constexpr double kEdgeFraction = 0.01;
// Flips are limited to nearly flat pairs of faces (normals within 30 degrees),
// so that they do not change the surface's shape, and bounded per insertion.
constexpr double kFlatCosine = 0.8660254037844387;
constexpr int kMaxFlipsPerPoint = 64;
// The faces indexed around an insertion: corners within this many of the
// longest edge (of the faces points land on) of the point (its face's neighbours and a few rings
// beyond for the flips; a flip whose far face lies outside is not made).
constexpr double kNeighbourhoodEdges = 4;

uint64_t Key(int a, int b) { return (static_cast<uint64_t>(static_cast<uint32_t>(a)) << 32) | static_cast<uint32_t>(b); }

class EditableMesh {
 public:
  EditableMesh(Eigen::MatrixXd* V, Eigen::MatrixXi* F, std::vector<char>* kind) : kind_(*kind) {
    vertices_.reserve(static_cast<size_t>(V->rows()));
    for (Eigen::Index v = 0; v < V->rows(); ++v) vertices_.push_back(V->row(v).transpose());
    faces_.reserve(static_cast<size_t>(F->rows()));
    for (Eigen::Index f = 0; f < F->rows(); ++f) faces_.push_back(F->row(f).transpose());
    kind_.resize(faces_.size(), 0);
    for (size_t f = 0; f < faces_.size(); ++f) NoteEdgeLengths(static_cast<int>(f));
  }

  void WriteBack(Eigen::MatrixXd* V, Eigen::MatrixXi* F) const {
    V->resize(static_cast<Eigen::Index>(vertices_.size()), 3);
    for (size_t v = 0; v < vertices_.size(); ++v) V->row(static_cast<Eigen::Index>(v)) = vertices_[v].transpose();
    F->resize(static_cast<Eigen::Index>(faces_.size()), 3);
    for (size_t f = 0; f < faces_.size(); ++f) F->row(static_cast<Eigen::Index>(f)) = faces_[f].transpose();
  }

  // The face of kind 0 closest to p and the barycentric weights of the closest point.
  int ClosestFace(const Vector3d& p, Vector3d* barycentric) const {
    int best_face = -1;
    double best = std::numeric_limits<double>::max();
    double reach2 = best;  // a face with a corner farther than this cannot hold a closer point
    for (size_t f = 0; f < faces_.size(); ++f) {
      if (kind_[f] != 0) continue;
      const Vector3d& a = vertices_[faces_[f][0]];
      if ((p - a).squaredNorm() > reach2) continue;
      const Vector3d& b = vertices_[faces_[f][1]];
      const Vector3d& c = vertices_[faces_[f][2]];
      const Vector3d w = ClosestPointBarycentric(p, a, b, c);
      const double distance = (w[0] * a + w[1] * b + w[2] * c - p).squaredNorm();
      if (distance < best) {
        best = distance;
        best_face = static_cast<int>(f);
        *barycentric = w;
        const double reach = std::sqrt(best) + longest_edge_;
        reach2 = reach * reach;
      }
    }
    return best_face;
  }

  // The directed-edge map of the faces with a corner within radius of p: the
  // only ones an insertion at p can split or flip (its face, the faces across
  // its edges, and a few rings for the flips), so the map stays small however
  // large the mesh.
  void IndexNeighbourhood(const Vector3d& p, double radius) {
    edge_face_.clear();
    const double radius2 = radius * radius;
    for (size_t f = 0; f < faces_.size(); ++f) {
      for (int k = 0; k < 3; ++k) {
        if ((vertices_[faces_[f][k]] - p).squaredNorm() <= radius2) {
          AddEdges(static_cast<int>(f));
          break;
        }
      }
    }
  }

  int Insert(const Vector3d& p, InsertedVertex* record, bool* inserted) {
    *inserted = false;
    Vector3d w;
    const int f = ClosestFace(p, &w);
    if (f < 0) return -1;
    const Vector3i face = faces_[f];
    const Vector3d corner[3] = {vertices_[face[0]], vertices_[face[1]], vertices_[face[2]]};
    const Vector3d q = w[0] * corner[0] + w[1] * corner[1] + w[2] * corner[2];
    IndexNeighbourhood(q, kNeighbourhoodEdges * longest_edge_);
    const double scale = ((corner[1] - corner[0]).norm() + (corner[2] - corner[1]).norm() + (corner[0] - corner[2]).norm()) / 3;
    for (int k = 0; k < 3; ++k) {
      if ((q - corner[k]).norm() <= kCornerFraction * scale) return face[k];
    }
    const double area2 = (corner[1] - corner[0]).cross(corner[2] - corner[0]).norm();
    for (int k = 0; k < 3; ++k) {
      // Edge (k, k + 1), opposite corner k + 2.
      const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
      const double length = (corner[k1] - corner[k]).norm();
      const double distance = length > 0 ? w[k2] * area2 / length : 0;
      if (distance > kEdgeFraction * scale) continue;
      const double t = std::clamp(w[k1] / std::max(w[k] + w[k1], 1e-300), 0.0, 1.0);
      const int v = AddVertex((1 - t) * corner[k] + t * corner[k1]);
      record->vertex = v;
      record->corners[0] = face[k];
      record->corners[1] = face[k1];
      record->corners[2] = face[k];
      record->barycentric = Vector3d(1 - t, t, 0);
      *inserted = true;
      Legalize(v, SplitEdge(face[k], face[k1], v));
      return v;
    }
    const int v = AddVertex(q);
    record->vertex = v;
    for (int k = 0; k < 3; ++k) record->corners[k] = face[k];
    record->barycentric = w;
    *inserted = true;
    Legalize(v, SplitFace(f, v));
    return v;
  }

 private:
  int AddVertex(const Vector3d& p) {
    vertices_.push_back(p);
    return static_cast<int>(vertices_.size()) - 1;
  }

  // The longest edge of the faces points are projected onto (kind 0).
  void NoteEdgeLengths(int f) {
    if (kind_[f] != 0) return;
    const Vector3i& face = faces_[f];
    for (int k = 0; k < 3; ++k) {
      longest_edge_ = std::max(longest_edge_, (vertices_[face[k]] - vertices_[face[(k + 1) % 3]]).norm());
    }
  }

  void AddEdges(int f) {
    for (int k = 0; k < 3; ++k) edge_face_[Key(faces_[f][k], faces_[f][(k + 1) % 3])] = f;
  }
  void RemoveEdges(int f) {
    for (int k = 0; k < 3; ++k) edge_face_.erase(Key(faces_[f][k], faces_[f][(k + 1) % 3]));
  }
  int FaceWithEdge(int a, int b) const {
    const auto found = edge_face_.find(Key(a, b));
    return found == edge_face_.end() ? -1 : found->second;
  }
  bool HasEdge(int a, int b) const { return FaceWithEdge(a, b) >= 0 || FaceWithEdge(b, a) >= 0; }

  void SetFace(int f, const Vector3i& face) {
    RemoveEdges(f);
    faces_[f] = face;
    AddEdges(f);
    NoteEdgeLengths(f);
  }
  int AppendFace(const Vector3i& face, char kind) {
    faces_.push_back(face);
    kind_.push_back(kind);
    const int f = static_cast<int>(faces_.size()) - 1;
    AddEdges(f);
    NoteEdgeLengths(f);
    return f;
  }

  // One face (a, b, c) becomes (a, b, v), (b, c, v), (c, a, v).
  std::vector<int> SplitFace(int f, int v) {
    const Vector3i face = faces_[f];
    SetFace(f, Vector3i(face[0], face[1], v));
    return {f, AppendFace(Vector3i(face[1], face[2], v), kind_[f]),
            AppendFace(Vector3i(face[2], face[0], v), kind_[f])};
  }

  // Every face at edge (a, b) is cut in two at v, each keeping its own corner order.
  std::vector<int> SplitEdge(int a, int b, int v) {
    std::vector<int> faces;
    for (const auto& [from, to] : {std::pair<int, int>(a, b), std::pair<int, int>(b, a)}) {
      const int f = FaceWithEdge(from, to);
      if (f < 0) continue;
      const Vector3i face = faces_[f];
      int k = 0;
      while (!(face[k] == from && face[(k + 1) % 3] == to)) ++k;
      Vector3i first = face, second = face;
      first[(k + 1) % 3] = v;
      second[k] = v;
      SetFace(f, first);
      faces.push_back(f);
      faces.push_back(AppendFace(second, kind_[f]));
    }
    return faces;
  }

  static double Angle(const Vector3d& at, const Vector3d& p, const Vector3d& q) {
    const Vector3d u = p - at, w = q - at;
    return std::atan2(u.cross(w).norm(), u.dot(w));
  }

  // Lawson flips of the edges opposite v (in the faces around it) until each
  // is locally Delaunay.
  void Legalize(int v, const std::vector<int>& faces_at_v) {
    std::vector<std::pair<int, int>> pending;  // edges (a, b) of faces (v, a, b)
    for (int f : faces_at_v) {
      const Vector3i& face = faces_[f];
      for (int k = 0; k < 3; ++k) {
        if (face[k] == v) pending.emplace_back(face[(k + 1) % 3], face[(k + 2) % 3]);
      }
    }
    int flips = 0;
    while (!pending.empty() && flips < kMaxFlipsPerPoint) {
      const auto [a, b] = pending.back();
      pending.pop_back();
      const int f = FaceWithEdge(a, b);
      const int g = FaceWithEdge(b, a);
      if (f < 0 || g < 0 || kind_[f] != kind_[g]) continue;
      int y = -1;
      for (int k = 0; k < 3; ++k) {
        if (faces_[g][k] != a && faces_[g][k] != b) y = faces_[g][k];
      }
      if (y < 0 || y == v || HasEdge(v, y)) continue;
      const Vector3d &pv = vertices_[v], &pa = vertices_[a], &pb = vertices_[b], &py = vertices_[y];
      const Vector3d nf = (pa - pv).cross(pb - pv), ng = (pa - pb).cross(py - pb);
      if (!(nf.norm() > 0 && ng.norm() > 0) || nf.normalized().dot(ng.normalized()) < kFlatCosine) continue;
      if (Angle(pv, pa, pb) + Angle(py, pb, pa) <= M_PI + 1e-12) continue;
      // The flipped pair must stay consistently oriented with the old one.
      const Vector3d n1 = (pa - pv).cross(py - pv), n2 = (py - pv).cross(pb - pv);
      if (n1.dot(nf) <= 0 || n2.dot(nf) <= 0) continue;
      SetFace(f, Vector3i(v, a, y));
      SetFace(g, Vector3i(v, y, b));
      ++flips;
      pending.emplace_back(a, y);
      pending.emplace_back(y, b);
    }
  }

  std::vector<Vector3d> vertices_;
  std::vector<Vector3i> faces_;
  std::vector<char>& kind_;
  std::unordered_map<uint64_t, int> edge_face_;  // of the faces around the current insertion
  double longest_edge_ = 0;                       // of the faces of kind 0
};

}  // namespace

SurfaceInsertionResult InsertSurfacePoints(const std::vector<Vector3d>& points, Eigen::MatrixXd* V,
                                           Eigen::MatrixXi* F, std::vector<char>* kind) {
  SurfaceInsertionResult result;
  EditableMesh mesh(V, F, kind);
  for (const Vector3d& p : points) {
    InsertedVertex record;
    bool inserted = false;
    result.vertices.push_back(mesh.Insert(p, &record, &inserted));
    if (inserted) result.inserted.push_back(record);
  }
  mesh.WriteBack(V, F);
  return result;
}

}  // namespace rigcook::clone
