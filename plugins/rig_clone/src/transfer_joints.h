// Skeleton transfer (paper section 5.1), with more markers than the paper.
//
// The paper records a joint J by two surface markers: A, the nearest vertex,
// and B, where the ray from A through J leaves the body; J = alpha A + beta B
// with alpha = |B - J| / |A - B|, beta = |A - J| / |A - B|. On the target,
// J' = alpha A' + beta B' where A', B' correspond to A, B. The paper notes its
// limitation: one chord can leave J' off-centre when proportions differ.
//
// Here each joint is also recorded by a ring of chords through J perpendicular
// to its bone: each ray pair from J hits the surface at P+ and P-, J sits at a
// fixed fraction along that chord, and J' is the weighted least-squares point
// of all the transferred chord estimates (short chords, the limb's own cross-
// section, weigh most). The paper's A-B chord is one of the estimates.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "character_surface.h"
#include "correspondence.h"
#include "geometry/ray_caster.h"

namespace rigcook::clone {

struct JointChord {
  SurfacePoint first, second;  // on the reference surface
  double fraction = 0.5;       // J = (1 - fraction) * first + fraction * second
  double weight = 1;
};

struct JointRecord {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // the reference joint
  std::vector<JointChord> chords;
  bool inside = true;  // the joint lies inside the reference body
  // For a joint no chord can record (outside the body): its offset from the
  // nearest body vertex, carried over unchanged.
  SurfacePoint nearest;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
};

struct TransferredJoint {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  int chords_used = 0;  // 0: placed by the nearest-vertex offset
  bool inside_target = true;  // a ray test on the target surface
};

// joints: J by 3 bind positions; bone_directions: J by 3 (unit, or zero when a
// joint has no bone to orient the ring).
std::vector<JointRecord> RecordJoints(const CharacterSurface& reference, const RayCaster& caster,
                                      const Eigen::MatrixXd& joints,
                                      const Eigen::MatrixXd& bone_directions);

// A second estimate of each joint: the affine map that best fits the `count`
// landmark pairs nearest the reference joint (weights 1 / distance) carries the
// joint over. It is fused with the chords' estimate by inverse variances:
// chord_sigma^2 for the chords (the correspondence's typical error, a length),
// the fit's weighted mean squared residual for the affine estimate. The
// residual is small where the two characters differ by a locally affine map
// (a limb made longer or thicker) and large where they do not (proportions
// changing across the pelvis), so each estimate wins where it is reliable.
struct LandmarkFit {
  const Eigen::MatrixXd* reference_points = nullptr;  // N by 3
  const Eigen::MatrixXd* target_points = nullptr;     // N by 3, the same landmarks
  int count = 8;
  double chord_sigma = 0;
};

// fit (optional) fuses each joint with its landmark-fit estimate, as above.
std::vector<TransferredJoint> TransferJoints(const std::vector<JointRecord>& records,
                                             const SurfaceCorrespondence& correspondence,
                                             const CharacterSurface& target,
                                             const RayCaster& target_caster,
                                             const LandmarkFit* fit = nullptr);

// True when most of a few rays from p leave the surface on their first hit.
bool IsInside(const RayCaster& caster, const Eigen::Vector3d& p);

}  // namespace rigcook::clone
