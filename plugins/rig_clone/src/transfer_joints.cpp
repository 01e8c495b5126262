#include "transfer_joints.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <utility>

#include <Eigen/Geometry>

namespace rigcook::clone {
namespace {

constexpr int kRingRays = 12;  // chords through the joint, spread over 180 degrees

// Two unit vectors perpendicular to axis (and to each other).
void Perpendiculars(const Eigen::Vector3d& axis, Eigen::Vector3d* u, Eigen::Vector3d* v) {
  const Eigen::Vector3d helper = std::fabs(axis.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  *u = axis.cross(helper).normalized();
  *v = axis.cross(*u).normalized();
}

SurfacePoint ToSurfacePoint(const RayHit& hit) { return SurfacePoint{hit.face, hit.barycentric}; }

// The landmark-fit estimate of a joint and its variance (LandmarkFit); false
// when fewer than four landmarks are available.
bool LandmarkFitEstimate(const LandmarkFit& fit, const Eigen::Vector3d& joint, Eigen::Vector3d* estimate,
                         double* variance) {
  const Eigen::MatrixXd& from = *fit.reference_points;
  const Eigen::MatrixXd& to = *fit.target_points;
  std::vector<std::pair<double, Eigen::Index>> nearest;
  nearest.reserve(static_cast<size_t>(from.rows()));
  for (Eigen::Index i = 0; i < from.rows(); ++i) nearest.push_back({(from.row(i).transpose() - joint).squaredNorm(), i});
  const size_t used = std::min<size_t>(static_cast<size_t>(std::max(fit.count, 0)), nearest.size());
  if (used < 4) return false;
  std::partial_sort(nearest.begin(), nearest.begin() + static_cast<std::ptrdiff_t>(used), nearest.end());
  Eigen::MatrixXd design(static_cast<Eigen::Index>(used), 4), goal(static_cast<Eigen::Index>(used), 3);
  double weight2 = 0;
  for (size_t k = 0; k < used; ++k) {
    const double w = 1.0 / std::sqrt(nearest[k].first + 1e-6);
    const Eigen::Index i = nearest[k].second;
    design.row(static_cast<Eigen::Index>(k)) << w * from(i, 0), w * from(i, 1), w * from(i, 2), w;
    goal.row(static_cast<Eigen::Index>(k)) = w * to.row(i);
    weight2 += w * w;
  }
  const Eigen::MatrixXd affine = design.colPivHouseholderQr().solve(goal);
  *estimate = (Eigen::RowVector4d(joint.x(), joint.y(), joint.z(), 1) * affine).transpose();
  *variance = (design * affine - goal).squaredNorm() / weight2;
  return estimate->allFinite() && std::isfinite(*variance);
}

}  // namespace

bool IsInside(const RayCaster& caster, const Eigen::Vector3d& p) {
  static const Eigen::Vector3d directions[] = {
      Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(-1, 0, 0), Eigen::Vector3d(0, 1, 0),
      Eigen::Vector3d(0, -1, 0), Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0, 0, -1),
      Eigen::Vector3d(1, 1, 1).normalized()};
  int leaving = 0, total = 0;
  for (const Eigen::Vector3d& d : directions) {
    const std::optional<RayHit> hit = caster.Cast(p, d);
    if (!hit) continue;
    ++total;
    if (hit->leaving) ++leaving;
  }
  return total > 0 && 2 * leaving > total;
}

std::vector<JointRecord> RecordJoints(const CharacterSurface& reference, const RayCaster& caster,
                                      const Eigen::MatrixXd& joints,
                                      const Eigen::MatrixXd& bone_directions) {
  std::vector<JointRecord> records(static_cast<size_t>(joints.rows()));
  const int welded = static_cast<int>(reference.welded.V.rows());
  std::vector<int> face_of_vertex(static_cast<size_t>(reference.V.rows()), -1);
  for (Eigen::Index f = reference.F.rows() - 1; f >= 0; --f) {
    for (int k = 0; k < 3; ++k) face_of_vertex[reference.F(f, k)] = static_cast<int>(f);
  }
  for (Eigen::Index j = 0; j < joints.rows(); ++j) {
    const Eigen::Vector3d joint = joints.row(j).transpose();
    JointRecord& record = records[j];
    record.position = joint;
    record.inside = IsInside(caster, joint);

    // The paper's chord: A = nearest body vertex, B = exit of the ray A -> J.
    int nearest = -1;
    double best = std::numeric_limits<double>::max();
    for (int v = 0; v < welded; ++v) {
      if (!reference.on_main_body[v]) continue;
      const double d = (reference.V.row(v).transpose() - joint).squaredNorm();
      if (d < best) {
        best = d;
        nearest = v;
      }
    }
    if (nearest >= 0) {
      // Any face at the vertex serves as its surface point.
      record.nearest.face = face_of_vertex[nearest];
      if (record.nearest.face >= 0) {
        record.nearest.barycentric = Eigen::Vector3d::Zero();
        for (int k = 0; k < 3; ++k) {
          if (reference.F(record.nearest.face, k) == nearest) record.nearest.barycentric[k] = 1.0;
        }
      }
      const Eigen::Vector3d a = reference.V.row(nearest).transpose();
      record.offset = joint - a;
      const std::optional<RayHit> exit = best > 0 ? caster.Cast(joint, joint - a, 1e-9) : std::nullopt;
      if (exit && exit->leaving && record.nearest.face >= 0) {
        JointChord chord;
        chord.first = record.nearest;
        chord.second = ToSurfacePoint(*exit);
        const double length = std::sqrt(best) + exit->distance;
        chord.fraction = std::sqrt(best) / length;
        chord.weight = 1.0 / (length * length);
        record.chords.push_back(chord);
      }
    }
    // The ring: chords through J across the bone.
    Eigen::Vector3d axis = bone_directions.row(j).transpose();
    if (!(axis.norm() > 0.5)) axis = Eigen::Vector3d::UnitY();
    Eigen::Vector3d u, v;
    Perpendiculars(axis.normalized(), &u, &v);
    for (int r = 0; r < kRingRays; ++r) {
      const double angle = M_PI * r / kRingRays;
      const Eigen::Vector3d d = std::cos(angle) * u + std::sin(angle) * v;
      const std::optional<RayHit> forward = caster.Cast(joint, d);
      const std::optional<RayHit> backward = caster.Cast(joint, -d);
      if (!forward || !backward || !forward->leaving || !backward->leaving) continue;
      JointChord chord;
      chord.first = ToSurfacePoint(*backward);
      chord.second = ToSurfacePoint(*forward);
      const double length = forward->distance + backward->distance;
      if (!(length > 0)) continue;
      chord.fraction = backward->distance / length;
      chord.weight = 1.0 / (length * length);
      record.chords.push_back(chord);
    }
  }
  return records;
}

std::vector<TransferredJoint> TransferJoints(const std::vector<JointRecord>& records,
                                             const SurfaceCorrespondence& correspondence,
                                             const CharacterSurface& target,
                                             const RayCaster& target_caster,
                                             const LandmarkFit* fit) {
  std::vector<TransferredJoint> joints(records.size());
  for (size_t j = 0; j < records.size(); ++j) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    double weight_sum = 0;
    for (const JointChord& chord : records[j].chords) {
      const SurfacePoint first = correspondence.ReferencePointOnTarget(chord.first);
      const SurfacePoint second = correspondence.ReferencePointOnTarget(chord.second);
      if (first.face < 0 || second.face < 0) continue;
      const Eigen::Vector3d estimate = (1 - chord.fraction) * PositionOf(target, first) +
                                       chord.fraction * PositionOf(target, second);
      sum += chord.weight * estimate;
      weight_sum += chord.weight;
      ++joints[j].chords_used;
    }
    if (weight_sum > 0) {
      joints[j].position = sum / weight_sum;
    } else if (records[j].nearest.face >= 0) {
      const SurfacePoint anchor = correspondence.ReferencePointOnTarget(records[j].nearest);
      if (anchor.face >= 0) joints[j].position = PositionOf(target, anchor) + records[j].offset;
    }
    Eigen::Vector3d estimate;
    double variance = 0;
    if (fit != nullptr && joints[j].chords_used > 0 && LandmarkFitEstimate(*fit, records[j].position, &estimate, &variance)) {
      const double chord_variance = fit->chord_sigma * fit->chord_sigma;
      const double blend = chord_variance / (chord_variance + variance);
      joints[j].position = (1 - blend) * joints[j].position + blend * estimate;
    }
    joints[j].inside_target = IsInside(target_caster, joints[j].position);
  }
  return joints;
}

}  // namespace rigcook::clone
