// Binding weights transfer (paper section 5.2): a target vertex takes the
// barycentric blend of the weights of the reference triangle it corresponds
// to, cut to the four largest influences and renormalized.
//
// Vertices off the target's main body: a separate part that carries landmarks
// of its own (a head modelled apart and not resting in a neck hole) takes, per
// vertex, the weights at the closest point of the reference surface warped
// onto the target's landmarks; the other parts (eyes, teeth, buttons) take the
// weights of the nearest vertex weighted so far. No vertex is left unweighted.
#pragma once

#include <vector>

#include "character_surface.h"
#include "correspondence.h"
#include "rigcook/scene.h"

namespace rigcook::clone {

struct Influences {
  Joints4 joints = {0, 0, 0, 0};  // into the skin's joint list
  Float4 weights = {1, 0, 0, 0};
};

// Influences of every reference surface vertex (rows of reference.V): a welded
// vertex takes those of its first input vertex; a hole's fill centre the blend
// of the hole's rim.
std::vector<Influences> ReferenceInfluences(const Scene& scene, const CharacterSurface& reference);

struct WeightTransferReport {
  int interpolated_vertices = 0;  // from the correspondence
  int warped_part_vertices = 0;   // on separate parts with landmarks, from the warped reference
  int nearest_vertices = 0;       // from the nearest weighted vertex
};

// The separate target parts mapped through the warped reference.
struct SeparatePartMapping {
  const Eigen::MatrixXd* warped_reference_V = nullptr;  // rows of reference.V, in the target's space
  std::vector<char> mapped_part;                        // per target part: 1 to map it
};

// Influences per target welded vertex (rows of target.welded.V). `parts` may be null.
std::vector<Influences> TransferWeights(const std::vector<Influences>& reference_influences,
                                        const CharacterSurface& reference,
                                        const SurfaceCorrespondence& correspondence,
                                        const CharacterSurface& target, const SeparatePartMapping* parts,
                                        WeightTransferReport* report);

// Per row of points (P by 3): the influences at its closest point on the
// surface V, F (the blend of its face's corners, which `influences` gives per
// vertex of V); nearest_vertex gets the corner of that face weighing most.
std::vector<Influences> InfluencesAtClosestPoints(const Eigen::MatrixXd& points, const Eigen::MatrixXd& V,
                                                  const Eigen::MatrixXi& F, const std::vector<Influences>& influences,
                                                  std::vector<int>* nearest_vertex);

}  // namespace rigcook::clone
