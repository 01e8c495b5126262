#include "character_surface.h"

#include <algorithm>
#include <array>
#include <tuple>

#include "geometry/mesh_connectivity.h"
#include "geometry/stitch_boundaries.h"
#include "geometry/surface_topology.h"

namespace rigcook::clone {
namespace {

// Welding merges positions closer than this fraction of the bounding-box diagonal.
constexpr double kWeldFraction = 1e-6;
// Open boundaries of separate parts closer than this fraction of the diagonal are stitched.
constexpr double kStitchFraction = 0.01;

// Appends a primitive's triangles and vertices (through `transform`).
void Append(const Primitive& primitive, const Matrix4& transform, int node, int mesh, int index,
            std::vector<Eigen::Vector3d>* positions, std::vector<Eigen::Vector3i>* triangles,
            std::vector<PrimitiveSpan>* spans) {
  PrimitiveSpan span{node, mesh, index, static_cast<int>(positions->size()),
                     static_cast<int>(primitive.vertex_count())};
  for (const Float3& p : primitive.positions) {
    const Float3 q = TransformPoint(transform, p);
    positions->emplace_back(q[0], q[1], q[2]);
  }
  for (size_t t = 0; t < primitive.triangle_count(); ++t) {
    triangles->emplace_back(span.first_vertex + static_cast<int>(primitive.indices[3 * t]),
                            span.first_vertex + static_cast<int>(primitive.indices[3 * t + 1]),
                            span.first_vertex + static_cast<int>(primitive.indices[3 * t + 2]));
  }
  spans->push_back(span);
}

// Faces beyond the first two (by index) of every edge shared by three or more
// faces are removed from `welded` (F and input_face). Returns how many.
int DropNonManifoldFaces(WeldedSurface* welded) {
  struct EdgeFace {
    int a, b, face;
  };
  std::vector<EdgeFace> edges;
  edges.reserve(static_cast<size_t>(welded->F.rows()) * 3);
  for (Eigen::Index f = 0; f < welded->F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int a = welded->F(f, k), b = welded->F(f, (k + 1) % 3);
      edges.push_back({std::min(a, b), std::max(a, b), static_cast<int>(f)});
    }
  }
  std::sort(edges.begin(), edges.end(), [](const EdgeFace& x, const EdgeFace& y) {
    return std::tie(x.a, x.b, x.face) < std::tie(y.a, y.b, y.face);
  });
  std::vector<char> drop(static_cast<size_t>(welded->F.rows()), 0);
  for (size_t i = 0; i < edges.size();) {
    size_t j = i;
    while (j < edges.size() && edges[j].a == edges[i].a && edges[j].b == edges[i].b) ++j;
    // The first two faces that are not dropped already keep the edge.
    int kept = 0;
    for (size_t e = i; e < j; ++e) {
      if (drop[static_cast<size_t>(edges[e].face)]) continue;
      if (kept < 2) {
        ++kept;
      } else {
        drop[static_cast<size_t>(edges[e].face)] = 1;
      }
    }
    i = j;
  }
  const int dropped = static_cast<int>(std::count(drop.begin(), drop.end(), 1));
  if (dropped == 0) return 0;
  Eigen::MatrixXi kept_F(welded->F.rows() - dropped, 3);
  std::vector<int> kept_input;
  Eigen::Index row = 0;
  for (Eigen::Index f = 0; f < welded->F.rows(); ++f) {
    if (drop[static_cast<size_t>(f)]) continue;
    kept_F.row(row++) = welded->F.row(f);
    if (static_cast<size_t>(f) < welded->input_face.size()) kept_input.push_back(welded->input_face[static_cast<size_t>(f)]);
  }
  welded->F = std::move(kept_F);
  welded->input_face = std::move(kept_input);
  return dropped;
}

// Vertices where the surface touches itself at a point (their faces form two
// or more fans, joined through no edge: a bowtie, or a boundary passing
// through the vertex twice, as where faces on non-manifold edges were left
// out) are split, one copy per fan after the first face's, appended to
// welded->V (and welded->split_from). connectivity: of welded->F, without
// non-manifold edges. Input vertices keep the first fan's copy. Returns how
// many vertices were split.
int SplitPinchedVertices(const MeshConnectivity& connectivity, WeldedSurface* welded) {
  const int vertex_count = static_cast<int>(welded->V.rows());
  std::vector<Eigen::RowVector3d> added;
  int split = 0;
  std::vector<int> around, fan;  // faces around the vertex, ascending; each one's fan (union-find)
  for (int v = 0; v < vertex_count; ++v) {
    const int degree = static_cast<int>(connectivity.neighbours_end(v) - connectivity.neighbours_begin(v));
    around.clear();
    for (int slot = 0; slot < degree; ++slot) {
      for (int f : connectivity.edge_faces(connectivity.neighbour_edge(v, slot))) {
        if (f >= 0) around.push_back(f);
      }
    }
    std::sort(around.begin(), around.end());
    around.erase(std::unique(around.begin(), around.end()), around.end());
    if (around.size() < 2) continue;
    fan.resize(around.size());
    for (size_t i = 0; i < fan.size(); ++i) fan[i] = static_cast<int>(i);
    auto root = [&](int i) {
      while (fan[static_cast<size_t>(i)] != i) i = fan[static_cast<size_t>(i)] = fan[static_cast<size_t>(fan[static_cast<size_t>(i)])];
      return i;
    };
    auto local = [&](int f) { return static_cast<int>(std::lower_bound(around.begin(), around.end(), f) - around.begin()); };
    // The two faces of each edge from v are in one fan.
    for (int slot = 0; slot < degree; ++slot) {
      const std::array<int, 2>& faces = connectivity.edge_faces(connectivity.neighbour_edge(v, slot));
      if (faces[1] >= 0) fan[static_cast<size_t>(root(local(faces[1])))] = root(local(faces[0]));
    }
    std::vector<std::pair<int, int>> copy_of_fan;  // (fan root, new vertex)
    const int first = root(0);
    for (size_t i = 0; i < around.size(); ++i) {
      const int r = root(static_cast<int>(i));
      if (r == first) continue;
      int copy = -1;
      for (const auto& [fan_root, vertex] : copy_of_fan) {
        if (fan_root == r) copy = vertex;
      }
      if (copy < 0) {
        copy = vertex_count + static_cast<int>(added.size());
        added.push_back(welded->V.row(v));
        welded->split_from.push_back(v);
        copy_of_fan.emplace_back(r, copy);
      }
      for (int k = 0; k < 3; ++k) {
        if (welded->F(around[i], k) == v) welded->F(around[i], k) = copy;
      }
    }
    if (!copy_of_fan.empty()) ++split;
  }
  if (added.empty()) return 0;
  welded->V.conservativeResize(vertex_count + static_cast<Eigen::Index>(added.size()), 3);
  for (size_t i = 0; i < added.size(); ++i) welded->V.row(vertex_count + static_cast<Eigen::Index>(i)) = added[i];
  return split;
}

// Welds, finds the main part and closes its holes.
Status Finish(const std::vector<Eigen::Vector3d>& positions,
              const std::vector<Eigen::Vector3i>& triangles, const std::string& file,
              plugin::Host& host, CharacterSurface* surface) {
  if (triangles.empty()) return InvalidInput(file, "mesh", "has no faces");
  surface->input_V.resize(static_cast<Eigen::Index>(positions.size()), 3);
  for (size_t v = 0; v < positions.size(); ++v) surface->input_V.row(static_cast<Eigen::Index>(v)) = positions[v];
  Eigen::MatrixXi F(static_cast<Eigen::Index>(triangles.size()), 3);
  for (size_t t = 0; t < triangles.size(); ++t) F.row(static_cast<Eigen::Index>(t)) = triangles[t];
  const Eigen::Vector3d low = surface->input_V.colwise().minCoeff();
  const Eigen::Vector3d high = surface->input_V.colwise().maxCoeff();
  surface->diagonal = (high - low).norm();
  if (!(surface->diagonal > 0)) return InvalidInput(file, "mesh", "has zero extent");
  surface->welded = WeldVertices(surface->input_V, F, kWeldFraction * surface->diagonal);
  const WeldedSurface& welded = surface->welded;
  if (welded.collapsed_triangles + welded.duplicate_triangles > 0) {
    host.Warn(file, "mesh", std::to_string(welded.collapsed_triangles) + " degenerate and " +
                                std::to_string(welded.duplicate_triangles) +
                                " duplicate triangles ignored for cloning");
  }
  // An edge shared by three or more faces cannot lie on a surface that maps to
  // the plane: keep its first two faces and leave the others out of the
  // cloning surface (their vertices are still weighted, by the body's result).
  const int left_out = DropNonManifoldFaces(&surface->welded);
  if (left_out > 0) {
    host.Warn(file, "mesh", std::to_string(left_out) +
                                " faces on non-manifold edges (edges of 3 or more faces) left out of the cloning "
                                "surface; their vertices take the weights of the body around them");
  }
  MeshConnectivity connectivity(static_cast<int>(welded.V.rows()), welded.F);
  if (connectivity.non_manifold_edge_count() > 0) {
    return Internal(file + ": mesh: non-manifold edges remain after their extra faces were left out");
  }
  // Nor can a vertex where the surface touches itself at a point.
  const int split = SplitPinchedVertices(connectivity, &surface->welded);
  if (split > 0) {
    host.Warn(file, "mesh", std::to_string(split) +
                                " vertices where the surface touches itself at a point (pinched) split for cloning");
    connectivity = MeshConnectivity(static_cast<int>(welded.V.rows()), welded.F);
  }
  const int welded_count = static_cast<int>(welded.V.rows());
  // Parts whose open boundaries lie against each other become one surface
  // through bridge strips (temporary fill, like the hole fans below).
  int input_parts = 0;
  const std::vector<int> input_part = FaceComponents(connectivity, welded.F, &input_parts);
  StitchResult stitched;
  if (input_parts > 1) stitched = StitchOpenBoundaries(welded.V, welded.F, input_part, kStitchFraction * surface->diagonal);
  surface->stitched_seams = static_cast<int>(stitched.seams.size());
  Eigen::MatrixXi all_F(welded.F.rows() + stitched.bridge_faces.rows(), 3);
  all_F.topRows(welded.F.rows()) = welded.F;
  all_F.bottomRows(stitched.bridge_faces.rows()) = stitched.bridge_faces;
  const MeshConnectivity all_connectivity(welded_count, all_F);
  if (all_connectivity.non_manifold_edge_count() > 0) {
    // A strip never shares an edge with a part, but keep the guarantee cheap to check.
    return InvalidInput(file, "mesh", "stitching the separate parts made non-manifold edges");
  }
  std::vector<int> part = FaceComponents(all_connectivity, all_F, &surface->part_count);
  std::vector<int> faces_per_part(surface->part_count, 0);
  for (int f = 0; f < welded.F.rows(); ++f) ++faces_per_part[part[f]];
  const int main_part = static_cast<int>(std::max_element(faces_per_part.begin(), faces_per_part.end()) -
                                         faces_per_part.begin());
  if (!stitched.seams.empty()) {
    double widest = 0;
    for (const StitchedSeam& seam : stitched.seams) widest = std::max(widest, seam.gap);
    host.Info(file, "mesh", std::to_string(stitched.seams.size()) +
                                " seams between separate parts stitched temporarily for cutting (widest gap " +
                                std::to_string(100 * widest / surface->diagonal) + "% of the diagonal)");
  }
  if (surface->part_count > 1) {
    host.Warn(file, "mesh", std::to_string(surface->part_count - 1) +
                                " separate parts besides the main body; those with landmarks take their "
                                "weights from the reference warped onto them, the others from the nearest "
                                "weighted vertex");
  }
  surface->main_part = main_part;
  surface->part_of_vertex.assign(welded_count, -1);
  for (Eigen::Index f = 0; f < all_F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) surface->part_of_vertex[all_F(f, k)] = part[f];
  }
  std::vector<Eigen::Vector3i> main_faces, bridges;
  surface->on_main_body.assign(welded_count, 0);
  for (Eigen::Index f = 0; f < all_F.rows(); ++f) {
    if (part[f] != main_part) continue;
    (f < welded.F.rows() ? main_faces : bridges).push_back(all_F.row(f));
    for (int k = 0; k < 3; ++k) surface->on_main_body[all_F(f, k)] = 1;
  }
  const size_t real_face_count = main_faces.size();
  main_faces.insert(main_faces.end(), bridges.begin(), bridges.end());
  Eigen::MatrixXi main_F(static_cast<Eigen::Index>(main_faces.size()), 3);
  for (size_t f = 0; f < main_faces.size(); ++f) main_F.row(static_cast<Eigen::Index>(f)) = main_faces[f];
  const MeshConnectivity main_connectivity(welded_count, main_F);
  bool pinched = false;
  const std::vector<std::vector<int>> holes = BoundaryLoops(main_connectivity, main_F, &pinched);
  if (pinched) return InvalidInput(file, "mesh", "the main body has a pinched boundary vertex");
  // Fill each hole with a fan around its centroid, wound against the hole's
  // boundary direction so the closed surface stays consistently oriented.
  surface->filled_holes = static_cast<int>(holes.size());
  surface->hole_rims = holes;
  surface->V.resize(welded_count + surface->filled_holes, 3);
  surface->V.topRows(welded_count) = welded.V;
  std::vector<Eigen::Vector3i> fill;
  for (size_t h = 0; h < holes.size(); ++h) {
    const int centre = welded_count + static_cast<int>(h);
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int v : holes[h]) sum += welded.V.row(v).transpose();
    surface->V.row(centre) = sum / static_cast<double>(holes[h].size());
    for (size_t i = 0; i < holes[h].size(); ++i) {
      const int a = holes[h][i], b = holes[h][(i + 1) % holes[h].size()];
      fill.emplace_back(b, a, centre);
    }
  }
  if (!holes.empty()) {
    host.Info(file, "mesh", std::to_string(holes.size()) + " holes closed temporarily for cutting");
  }
  surface->fill_face_begin = static_cast<int>(real_face_count);
  surface->F.resize(static_cast<Eigen::Index>(main_faces.size() + fill.size()), 3);
  surface->F.topRows(main_F.rows()) = main_F;
  for (size_t f = 0; f < fill.size(); ++f) surface->F.row(main_F.rows() + static_cast<Eigen::Index>(f)) = fill[f];
  // Closed, the body should be a sphere; a handle (a limb fused to the body
  // where it touched it, a loop of a belt or a strap) keeps the cut loops from
  // cutting it into disks, and the clone then stops there.
  // (Each fan closing a hole adds a vertex, and as many edges as faces.)
  const int euler = EulerCharacteristic(main_connectivity, main_F) + static_cast<int>(holes.size());
  if (euler < 2) {
    const int handles = (2 - euler) / 2;
    host.Warn(file, "mesh",
              "the main body, holes closed, has " + std::to_string(handles) + (handles == 1 ? " handle" : " handles") +
                  " (Euler characteristic " + std::to_string(euler) +
                  ", a sphere has 2): a limb fused to the body where it touches it, or a loop such as a strap; the "
                  "cut loops may not cut it into disks");
  }
  return Status::Ok();
}

}  // namespace

namespace {

// Every primitive a character presents: with skin >= 0, the skinned
// primitives of the nodes bound to it, positions as stored (glTF skinned
// meshes live in their bind space); with skin < 0, every primitive of every
// mesh node, with node transforms applied. Fails when there is none.
Status Gather(const Scene& scene, int skin, std::vector<Eigen::Vector3d>* positions,
              std::vector<Eigen::Vector3i>* triangles, std::vector<PrimitiveSpan>* spans) {
  const std::vector<Matrix4> world = skin < 0 ? ComputeWorldMatrices(scene) : std::vector<Matrix4>();
  for (size_t n = 0; n < scene.nodes.size(); ++n) {
    const Node& node = scene.nodes[n];
    if (node.mesh < 0 || (skin >= 0 && node.skin != skin)) continue;
    const Mesh& mesh = scene.meshes[node.mesh];
    for (size_t p = 0; p < mesh.primitives.size(); ++p) {
      if (skin >= 0 && !mesh.primitives[p].skinned()) continue;
      Append(mesh.primitives[p], skin >= 0 ? kIdentityMatrix : world[n], static_cast<int>(n), node.mesh,
             static_cast<int>(p), positions, triangles, spans);
    }
  }
  if (!spans->empty()) return Status::Ok();
  if (skin >= 0) return InvalidInput(scene.source.path, "skin " + std::to_string(skin), "no skinned mesh uses it");
  return InvalidInput(scene.source.path, "scene", "has no mesh to rig");
}

}  // namespace

StatusOr<CharacterSurface> ReferenceSurface(const Scene& scene, int skin, plugin::Host& host) {
  CharacterSurface surface;
  std::vector<Eigen::Vector3d> positions;
  std::vector<Eigen::Vector3i> triangles;
  RIGCOOK_RETURN_IF_ERROR(Gather(scene, skin, &positions, &triangles, &surface.primitives));
  RIGCOOK_RETURN_IF_ERROR(Finish(positions, triangles, scene.source.path, host, &surface));
  return surface;
}

Scene MeshScene(const std::string& name, const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  Scene scene;
  Node node;
  node.name = name;
  node.mesh = 0;
  scene.nodes.push_back(node);
  scene.roots.push_back(0);
  Mesh mesh;
  Primitive primitive;
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    primitive.positions.push_back({static_cast<float>(V(v, 0)), static_cast<float>(V(v, 1)), static_cast<float>(V(v, 2))});
  }
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) primitive.indices.push_back(static_cast<uint32_t>(F(f, k)));
  }
  mesh.primitives.push_back(std::move(primitive));
  scene.meshes.push_back(std::move(mesh));
  return scene;
}

StatusOr<CharacterSurface> TargetSurface(const Scene& scene, plugin::Host& host) {
  CharacterSurface surface;
  std::vector<Eigen::Vector3d> positions;
  std::vector<Eigen::Vector3i> triangles;
  RIGCOOK_RETURN_IF_ERROR(Gather(scene, -1, &positions, &triangles, &surface.primitives));
  RIGCOOK_RETURN_IF_ERROR(Finish(positions, triangles, scene.source.path, host, &surface));
  return surface;
}

StatusOr<WeldedSurface> WeldedCharacter(const Scene& scene, int skin) {
  std::vector<Eigen::Vector3d> positions;
  std::vector<Eigen::Vector3i> triangles;
  std::vector<PrimitiveSpan> spans;
  RIGCOOK_RETURN_IF_ERROR(Gather(scene, skin, &positions, &triangles, &spans));
  if (triangles.empty()) return InvalidInput(scene.source.path, "mesh", "has no faces");
  Eigen::MatrixXd V(static_cast<Eigen::Index>(positions.size()), 3);
  for (size_t v = 0; v < positions.size(); ++v) V.row(static_cast<Eigen::Index>(v)) = positions[v];
  Eigen::MatrixXi F(static_cast<Eigen::Index>(triangles.size()), 3);
  for (size_t t = 0; t < triangles.size(); ++t) F.row(static_cast<Eigen::Index>(t)) = triangles[t];
  const double diagonal = (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();
  if (!(diagonal > 0)) return InvalidInput(scene.source.path, "mesh", "has zero extent");
  WeldedSurface welded = WeldVertices(V, F, kWeldFraction * diagonal);
  DropNonManifoldFaces(&welded);
  return welded;
}

namespace {

// F reordered so that the real faces (kind 0) come first, then the fill.
void RealFacesFirst(const std::vector<char>& kind, CharacterSurface* surface) {
  Eigen::MatrixXi ordered(surface->F.rows(), 3);
  Eigen::Index row = 0;
  for (const char wanted : {char{0}, char{1}}) {
    if (wanted == 1) surface->fill_face_begin = static_cast<int>(row);
    for (Eigen::Index f = 0; f < surface->F.rows(); ++f) {
      if (kind[f] == wanted) ordered.row(row++) = surface->F.row(f);
    }
  }
  surface->F = std::move(ordered);
}

std::vector<char> FaceKinds(const CharacterSurface& surface) {
  std::vector<char> kind(static_cast<size_t>(surface.F.rows()), 0);
  for (Eigen::Index f = surface.fill_face_begin; f < surface.F.rows(); ++f) kind[f] = 1;
  return kind;
}

}  // namespace

double MeanEdgeLength(const CharacterSurface& surface) {
  double sum = 0;
  for (Eigen::Index f = 0; f < surface.fill_face_begin; ++f) {
    for (int k = 0; k < 3; ++k) sum += (surface.V.row(surface.F(f, k)) - surface.V.row(surface.F(f, (k + 1) % 3))).norm();
  }
  return surface.fill_face_begin > 0 ? sum / (3.0 * surface.fill_face_begin) : 0.0;
}

void Refine(CharacterSurface* surface) {
  std::vector<char> kind = FaceKinds(*surface);
  const std::vector<InsertedVertex> midpoints = SubdivideMidpoints(&surface->V, &surface->F, &kind);
  RealFacesFirst(kind, surface);
  surface->inserted.insert(surface->inserted.end(), midpoints.begin(), midpoints.end());
}

std::vector<int> InsertLandmarks(const std::vector<Eigen::Vector3d>& points, CharacterSurface* surface) {
  std::vector<char> kind = FaceKinds(*surface);
  SurfaceInsertionResult result = InsertSurfacePoints(points, &surface->V, &surface->F, &kind);
  RealFacesFirst(kind, surface);
  surface->inserted.insert(surface->inserted.end(), result.inserted.begin(), result.inserted.end());
  return result.vertices;
}

}  // namespace rigcook::clone
