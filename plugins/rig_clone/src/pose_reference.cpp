#include "pose_reference.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>
#include <Eigen/SVD>

#include "rig_math.h"
#include "rigcook/scene_evaluation.h"

namespace rigcook::clone {
namespace {

Eigen::Matrix4d WithRotation(const Eigen::Matrix3d& rotation) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = rotation;
  return m;
}

// The rotation part of a matrix that may carry a uniform scale.
Eigen::Matrix3d RotationOf(const Eigen::Matrix4d& m) { return Orthonormalize(m.topLeftCorner<3, 3>()); }

// A joint's parent's posed bind carried to the joint by its bind offset (the
// joint's own bind for a root): the joint's frame before its own turn.
Eigen::Matrix4d Above(const SkeletonBind& skeleton, const std::vector<Eigen::Matrix4d>& posed, size_t joint) {
  const int parent = skeleton.parent[joint];
  if (parent < 0) return skeleton.bind[joint];
  const size_t p = static_cast<size_t>(parent);
  return posed[p] * skeleton.bind[p].inverse() * skeleton.bind[joint];
}

// A joint's own turn, scaled by exp(log_scale) about the joint.
Eigen::Matrix4d Own(const Eigen::Matrix3d& rotation, double log_scale) {
  Eigen::Matrix4d own = WithRotation(rotation);
  if (log_scale != 0) own.topLeftCorner<3, 3>() *= std::exp(log_scale);
  return own;
}

// The posed bind of every joint, parents first; log_scales may be null (none).
std::vector<Eigen::Matrix4d> ChainBind(const SkeletonBind& skeleton, const JointRotations& pose,
                                       const std::vector<double>* log_scales) {
  std::vector<Eigen::Matrix4d> posed(skeleton.bind.size());
  for (int j : skeleton.order) {
    const size_t i = static_cast<size_t>(j);
    posed[i] = Above(skeleton, posed, i) * Own(pose[i], log_scales ? (*log_scales)[i] : 0.0);
  }
  return posed;
}

// Skinning matrices (posed bind times inverse bind) from posed binds.
std::vector<Eigen::Matrix4d> SkinningFrom(const SkeletonBind& skeleton, std::vector<Eigen::Matrix4d> posed) {
  for (size_t j = 0; j < posed.size(); ++j) posed[j] = posed[j] * skeleton.bind[j].inverse();
  return posed;
}

double Residual(const Eigen::MatrixXd& posed, const Eigen::MatrixXd& target, double extent) {
  const Eigen::Matrix4d s = BestSimilarity(posed, target);
  double sum = 0;
  for (Eigen::Index i = 0; i < posed.rows(); ++i) {
    const Eigen::Vector3d p = (s * posed.row(i).transpose().homogeneous()).head<3>();
    sum += (p - target.row(i).transpose()).squaredNorm();
  }
  return posed.rows() > 0 && extent > 0 ? std::sqrt(sum / static_cast<double>(posed.rows())) / extent : 0.0;
}

}  // namespace

double RotationDegrees(const Eigen::Matrix3d& r) {
  const double c = std::clamp((r.trace() - 1) / 2, -1.0, 1.0);
  return std::acos(c) * 180 / M_PI;
}

SkeletonBind SkeletonBind::Of(const Scene& scene, int skin_index) {
  SkeletonBind skeleton;
  const Skin& skin = scene.skins[static_cast<size_t>(skin_index)];
  const size_t count = skin.joints.size();
  std::vector<int> joint_of_node(scene.nodes.size(), -1);
  for (size_t j = 0; j < count; ++j) joint_of_node[static_cast<size_t>(skin.joints[j])] = static_cast<int>(j);
  skeleton.parent.assign(count, -1);
  skeleton.bind.resize(count);
  for (size_t j = 0; j < count; ++j) {
    for (int n = scene.nodes[static_cast<size_t>(skin.joints[j])].parent; n >= 0; n = scene.nodes[static_cast<size_t>(n)].parent) {
      if (joint_of_node[static_cast<size_t>(n)] >= 0) {
        skeleton.parent[j] = joint_of_node[static_cast<size_t>(n)];
        break;
      }
    }
    skeleton.bind[j] = ToEigen(skin.inverse_bind_matrices[j]).inverse();
  }
  // Parents first: by depth, then skin order.
  std::vector<int> depth(count, 0);
  for (size_t j = 0; j < count; ++j) {
    for (int p = skeleton.parent[j]; p >= 0 && depth[j] <= static_cast<int>(count); p = skeleton.parent[static_cast<size_t>(p)]) ++depth[j];
  }
  for (size_t j = 0; j < count; ++j) skeleton.order.push_back(static_cast<int>(j));
  std::stable_sort(skeleton.order.begin(), skeleton.order.end(),
                   [&](int a, int b) { return depth[static_cast<size_t>(a)] < depth[static_cast<size_t>(b)]; });
  return skeleton;
}

Eigen::Matrix3d TurnedInBindSpace(const Eigen::Matrix3d& rotation, const Eigen::Matrix4d& posed_bind,
                                  const Eigen::Matrix3d& turn) {
  // The joint's frame before its own rotation: the turn is carried into it.
  const Eigen::Matrix3d frame = Orthonormalize(posed_bind.topLeftCorner<3, 3>()) * rotation.transpose();
  return Orthonormalize(frame.transpose() * turn * frame * rotation);
}

std::vector<Eigen::Matrix4d> PosedBind(const SkeletonBind& skeleton, const JointRotations& pose) {
  return ChainBind(skeleton, pose, nullptr);
}

std::vector<Eigen::Matrix4d> SkinningMatrices(const SkeletonBind& skeleton, const JointRotations& pose) {
  return SkinningFrom(skeleton, PosedBind(skeleton, pose));
}

Eigen::Vector3d SkinPoint(const std::vector<Eigen::Matrix4d>& skinning, const Influences& influences,
                          const Eigen::Vector3d& p) {
  Eigen::Vector3d out = Eigen::Vector3d::Zero();
  double total = 0;
  for (int k = 0; k < 4; ++k) {
    const double w = influences.weights[static_cast<size_t>(k)];
    const size_t joint = influences.joints[static_cast<size_t>(k)];
    if (w <= 0 || joint >= skinning.size()) continue;
    out += w * (skinning[joint] * p.homogeneous()).head<3>();
    total += w;
  }
  return total > 0 ? Eigen::Vector3d(out / total) : p;
}

Eigen::Matrix4d BlendedSkinning(const std::vector<Eigen::Matrix4d>& skinning, const Influences& influences) {
  Eigen::Matrix4d blend = Eigen::Matrix4d::Zero();
  double total = 0;
  for (int k = 0; k < 4; ++k) {
    const double w = influences.weights[static_cast<size_t>(k)];
    const size_t joint = influences.joints[static_cast<size_t>(k)];
    if (w <= 0 || joint >= skinning.size()) continue;
    blend += w * skinning[joint];
    total += w;
  }
  return total > 0 ? Eigen::Matrix4d(blend / total) : Eigen::Matrix4d::Identity();
}

std::vector<double> PoseDegrees(const JointRotations& pose) {
  std::vector<double> degrees;
  for (const Eigen::Matrix3d& r : pose) degrees.push_back(RotationDegrees(r));
  return degrees;
}

namespace {

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

Eigen::Vector3d RotationVector(const Eigen::Matrix3d& r) {
  const Eigen::AngleAxisd axis_angle(r);
  return axis_angle.angle() * axis_angle.axis();
}

// Points carried by influences (the landmarks, or surface samples), with the
// weight of each one's residual, where it should go, and whether it counts.
struct CarriedPoints {
  const Eigen::MatrixXd* points = nullptr;
  const std::vector<Influences>* influences = nullptr;
  std::vector<double> weight;  // per point, of its residual
  Eigen::MatrixXd wanted;      // per point, where it should go (posed space)
  std::vector<char> active;
};

}  // namespace

PoseFit FitPoseToLandmarks(const SkeletonBind& skeleton, const Eigen::MatrixXd& reference_points,
                           const std::vector<Influences>& influences, const Eigen::MatrixXd& target_points,
                           const PoseFitOptions& options, const PoseSurfaces* surfaces) {
  const size_t joints = skeleton.bind.size();
  const Eigen::Index count = reference_points.rows();
  PoseFit fit;
  fit.pose.assign(joints, Eigen::Matrix3d::Identity());
  const double extent = count > 0 ? (target_points.colwise().maxCoeff() - target_points.colwise().minCoeff()).norm() : 0;
  fit.rest_residual = fit.posed_residual = Residual(reference_points, target_points, extent);
  if (count < 4 || joints == 0 || extent <= 0) return fit;

  // Ancestors (and self) of each joint.
  std::vector<std::vector<int>> carriers(joints);  // per joint k: the joints whose turn moves what k carries
  for (size_t k = 0; k < joints; ++k) {
    for (int j = static_cast<int>(k); j >= 0; j = skeleton.parent[static_cast<size_t>(j)]) carriers[k].push_back(j);
  }
  // The unknowns: a turn (world frame, about the joint) per non-root joint.
  std::vector<int> unknown_of(joints, -1);
  int unknowns = 0;
  for (size_t j = 0; j < joints; ++j) {
    if (skeleton.parent[j] >= 0) unknown_of[j] = unknowns++;
  }
  if (unknowns == 0) return fit;

  CarriedPoints landmarks;
  landmarks.points = &reference_points;
  landmarks.influences = &influences;
  landmarks.weight.assign(static_cast<size_t>(count), 1.0);
  landmarks.active.assign(static_cast<size_t>(count), 1);
  // Surface samples, weighted so that each joint's own vertices count as
  // surface_weight landmarks together.
  CarriedPoints samples;
  Eigen::MatrixXd sample_points;
  std::vector<Influences> sample_influences;
  if (surfaces != nullptr && surfaces->reference_V != nullptr && surfaces->target != nullptr &&
      surfaces->reference_V->rows() > 0 && options.surface_weight > 0) {
    const Eigen::MatrixXd& V = *surfaces->reference_V;
    const Eigen::Index stride = std::max<Eigen::Index>(1, V.rows() / std::max(1, options.surface_samples));
    std::vector<Eigen::Index> picked;
    std::vector<int> dominant;
    std::vector<int> per_joint(joints, 0);
    for (Eigen::Index v = 0; v < V.rows(); v += stride) {
      const Influences& influence = (*surfaces->reference_influences)[static_cast<size_t>(v)];
      int best = -1;
      double best_weight = 0;
      for (int k = 0; k < 4; ++k) {
        if (influence.weights[static_cast<size_t>(k)] > best_weight) {
          best_weight = influence.weights[static_cast<size_t>(k)];
          best = influence.joints[static_cast<size_t>(k)];
        }
      }
      if (best < 0 || static_cast<size_t>(best) >= joints || best_weight < options.min_segment_weight) continue;
      picked.push_back(v);
      dominant.push_back(best);
      ++per_joint[static_cast<size_t>(best)];
      sample_influences.push_back(influence);
    }
    sample_points.resize(static_cast<Eigen::Index>(picked.size()), 3);
    for (size_t i = 0; i < picked.size(); ++i) {
      sample_points.row(static_cast<Eigen::Index>(i)) = V.row(picked[i]);
      samples.weight.push_back(options.surface_weight / per_joint[static_cast<size_t>(dominant[i])]);
    }
    samples.points = &sample_points;
    samples.influences = &sample_influences;
    samples.active.assign(picked.size(), 0);
  }

  // Accumulates J^T J and J^T r of a point set's residuals under `skinning`
  // (posed bind `bind`) unless JtJ is null, and returns its weighted squared
  // residual.
  auto accumulate = [&](const CarriedPoints& set, const std::vector<Eigen::Matrix4d>& skinning,
                        const std::vector<Eigen::Matrix4d>& bind, Eigen::MatrixXd* JtJ, Eigen::VectorXd* Jtr) {
    double cost = 0;
    if (set.points == nullptr) return cost;
    std::vector<Eigen::Vector3d> part(joints);
    std::vector<double> part_weight(joints);
    for (Eigen::Index i = 0; i < set.points->rows(); ++i) {
      if (!set.active[static_cast<size_t>(i)]) continue;
      const Influences& influence = (*set.influences)[static_cast<size_t>(i)];
      const Eigen::Vector3d p = set.points->row(i).transpose();
      // What each joint's subtree carries of the point.
      std::fill(part.begin(), part.end(), Eigen::Vector3d::Zero());
      std::fill(part_weight.begin(), part_weight.end(), 0.0);
      Eigen::Vector3d posed = Eigen::Vector3d::Zero();
      double total = 0;
      for (int k = 0; k < 4; ++k) {
        const double w = influence.weights[static_cast<size_t>(k)];
        const size_t joint = influence.joints[static_cast<size_t>(k)];
        if (w <= 0 || joint >= joints) continue;
        const Eigen::Vector3d carried = (skinning[joint] * p.homogeneous()).head<3>();
        posed += w * carried;
        total += w;
        if (JtJ == nullptr) continue;
        for (int j : carriers[joint]) {
          part[static_cast<size_t>(j)] += w * carried;
          part_weight[static_cast<size_t>(j)] += w;
        }
      }
      if (total <= 0) continue;
      posed /= total;
      const double weight = set.weight[static_cast<size_t>(i)];
      const Eigen::Vector3d r = posed - set.wanted.row(i).transpose();
      cost += weight * r.squaredNorm();
      if (JtJ == nullptr) continue;
      // d posed / d turn_j = -[arm]x and d posed / d log scale_j = arm, with
      // arm = (part_j - part_weight_j c_j) / total.
      std::vector<std::pair<int, Eigen::Matrix<double, 3, 4>>> rows;
      for (size_t j = 0; j < joints; ++j) {
        if (unknown_of[j] < 0 || part_weight[j] <= 0) continue;
        const Eigen::Vector3d pivot = bind[j].block<3, 1>(0, 3);
        const Eigen::Vector3d arm = (part[j] - part_weight[j] * pivot) / total;
        Eigen::Matrix<double, 3, 4> J;
        J.leftCols<3>() = -Skew(arm);
        J.col(3) = arm;
        rows.push_back({unknown_of[j], J});
      }
      for (const auto& [a, Ja] : rows) {
        Jtr->segment<4>(4 * a) += weight * Ja.transpose() * r;
        for (const auto& [b, Jb] : rows) JtJ->block<4, 4>(4 * a, 4 * b) += weight * Ja.transpose() * Jb;
      }
    }
    return cost;
  };

  // Each joint's subtree also scales about the joint (log scale): limbs
  // longer or shorter than the reference's are not explained by bending. Only
  // the turns make the pose.
  std::vector<double> log_scale(joints, 0.0);
  auto posed_bind = [&](const JointRotations& pose, const std::vector<double>& scales) {
    return ChainBind(skeleton, pose, &scales);
  };
  auto skinning_of = [&](const std::vector<Eigen::Matrix4d>& bind) { return SkinningFrom(skeleton, bind); };
  auto posed_landmarks = [&](const std::vector<Eigen::Matrix4d>& skinning) {
    Eigen::MatrixXd posed(count, 3);
    for (Eigen::Index i = 0; i < count; ++i) posed.row(i) = SkinPoint(skinning, influences[static_cast<size_t>(i)], reference_points.row(i).transpose()).transpose();
    return posed;
  };
  constexpr int kBlock = 4;
  double damping = 1e-3;
  for (fit.sweeps = 0; fit.sweeps < options.max_sweeps;) {
    ++fit.sweeps;
    const std::vector<Eigen::Matrix4d> bind = posed_bind(fit.pose, log_scale);
    const std::vector<Eigen::Matrix4d> skinning = skinning_of(bind);
    const Eigen::MatrixXd posed = posed_landmarks(skinning);
    // The target brought into the posed reference's space by the landmarks' similarity.
    const Eigen::Matrix4d to_reference = BestSimilarity(target_points, posed);
    const Eigen::Matrix4d to_target = to_reference.inverse();
    const double scale = std::cbrt(std::fabs(to_reference.topLeftCorner<3, 3>().determinant()));
    landmarks.wanted.resize(count, 3);
    for (Eigen::Index i = 0; i < count; ++i) landmarks.wanted.row(i) = (to_reference * target_points.row(i).transpose().homogeneous()).head<3>().transpose();
    if (samples.points != nullptr) {
      samples.wanted.resize(samples.points->rows(), 3);
      const double reach = options.max_surface_distance * extent;
      for (Eigen::Index i = 0; i < samples.points->rows(); ++i) {
        const Eigen::Vector3d posed_sample = SkinPoint(skinning, sample_influences[static_cast<size_t>(i)], samples.points->row(i).transpose());
        const Eigen::Vector3d there = (to_target * posed_sample.homogeneous()).head<3>();
        const SurfaceClosestPoint closest = surfaces->target->Find(there);
        samples.active[static_cast<size_t>(i)] = closest.face >= 0 && (closest.point - there).norm() <= reach;
        if (samples.active[static_cast<size_t>(i)]) samples.wanted.row(i) = (to_reference * closest.point.homogeneous()).head<3>().transpose();
      }
    }
    // The priors: each joint's whole turn from rest and its scale, scaled to the body.
    const double length = extent * scale;
    const double prior = options.rest_prior * length * length;
    const double scale_prior = options.scale_prior * length * length;
    auto total_cost = [&](const JointRotations& pose, const std::vector<double>& scales) {
      const std::vector<Eigen::Matrix4d> b = posed_bind(pose, scales);
      const std::vector<Eigen::Matrix4d> s = skinning_of(b);
      double cost = accumulate(landmarks, s, b, nullptr, nullptr) + accumulate(samples, s, b, nullptr, nullptr);
      for (size_t j = 0; j < joints; ++j) {
        if (unknown_of[j] >= 0) cost += prior * RotationVector(pose[j]).squaredNorm() + scale_prior * scales[j] * scales[j];
      }
      return cost;
    };
    Eigen::MatrixXd JtJ = Eigen::MatrixXd::Zero(kBlock * unknowns, kBlock * unknowns);
    Eigen::VectorXd Jtr = Eigen::VectorXd::Zero(kBlock * unknowns);
    double cost = accumulate(landmarks, skinning, bind, &JtJ, &Jtr) + accumulate(samples, skinning, bind, &JtJ, &Jtr);
    for (size_t j = 0; j < joints; ++j) {
      if (unknown_of[j] < 0) continue;
      // Turn (world) -> the joint's local rotation vector: frame^T.
      const Eigen::Matrix3d frame = RotationOf(bind[j]) * fit.pose[j].transpose();
      const Eigen::Vector3d r = RotationVector(fit.pose[j]);
      const Eigen::Matrix3d Jp = frame.transpose();
      const int a = unknown_of[j];
      JtJ.block<3, 3>(kBlock * a, kBlock * a) += prior * Jp.transpose() * Jp;
      Jtr.segment<3>(kBlock * a) += prior * Jp.transpose() * r;
      JtJ(kBlock * a + 3, kBlock * a + 3) += scale_prior;
      Jtr(kBlock * a + 3) += scale_prior * log_scale[j];
      cost += prior * r.squaredNorm() + scale_prior * log_scale[j] * log_scale[j];
    }
    // Levenberg-Marquardt: a damped step, kept when it lowers the cost.
    double largest_turn = 0;
    bool stepped = false;
    for (int attempt = 0; attempt < 8 && !stepped; ++attempt) {
      Eigen::MatrixXd A = JtJ;
      A.diagonal() += damping * (JtJ.diagonal().array() + 1e-12 * length * length).matrix();
      const Eigen::VectorXd step = -A.ldlt().solve(Jtr);
      JointRotations trial = fit.pose;
      std::vector<double> trial_scale = log_scale;
      std::vector<Eigen::Matrix4d> trial_bind(joints);
      double turn = 0;
      for (int j : skeleton.order) {
        const size_t joint = static_cast<size_t>(j);
        const Eigen::Matrix4d above = Above(skeleton, trial_bind, joint);
        if (unknown_of[joint] >= 0) {
          const Eigen::Vector3d omega = step.segment<3>(kBlock * unknown_of[joint]);
          turn = std::max(turn, omega.norm() * 180 / M_PI);
          const Eigen::Matrix3d frame = RotationOf(above);
          const Eigen::Matrix3d world_turn = omega.norm() > 0 ? Eigen::Matrix3d(Eigen::AngleAxisd(omega.norm(), omega.normalized()))
                                                             : Eigen::Matrix3d::Identity();
          trial[joint] = Orthonormalize(frame.transpose() * world_turn * frame * trial[joint]);
          trial_scale[joint] += step(kBlock * unknown_of[joint] + 3);
        }
        trial_bind[joint] = above * Own(trial[joint], trial_scale[joint]);
      }
      if (total_cost(trial, trial_scale) < cost) {
        fit.pose = std::move(trial);
        log_scale = std::move(trial_scale);
        largest_turn = turn;
        damping = std::max(1e-6, damping / 3);
        stepped = true;
      } else {
        damping *= 10;
      }
    }
    if (!stepped || largest_turn < options.settle_degrees) break;
  }
  fit.posed_residual = Residual(posed_landmarks(skinning_of(posed_bind(fit.pose, log_scale))), target_points, extent);
  return fit;
}

JointRotations PoseOfClip(const Scene& scene, int skin_index, const SkeletonBind& skeleton, const Animation& clip,
                          float time_s) {
  const Skin& skin = scene.skins[static_cast<size_t>(skin_index)];
  const std::vector<Matrix4> world = PoseWorldMatrices(scene, &clip, time_s);
  const std::vector<Matrix4> rest = ComputeWorldMatrices(scene);
  JointRotations pose(skeleton.bind.size(), Eigen::Matrix3d::Identity());
  // World rotation of each joint in the clip against at rest, brought into
  // bind space through the rest pose (rest = bind for the references here).
  std::vector<Eigen::Matrix3d> posed(skeleton.bind.size()), at_rest(skeleton.bind.size());
  for (size_t j = 0; j < skeleton.bind.size(); ++j) {
    posed[j] = RotationOf(ToEigen(world[static_cast<size_t>(skin.joints[j])]));
    at_rest[j] = RotationOf(ToEigen(rest[static_cast<size_t>(skin.joints[j])]));
  }
  for (size_t j = 0; j < skeleton.bind.size(); ++j) {
    const int parent = skeleton.parent[j];
    // Local rotation change: rest^-1 * posed, in the joint's frame, with the
    // parent's change taken out.
    const Eigen::Matrix3d local_rest = parent < 0 ? at_rest[j] : Eigen::Matrix3d(at_rest[static_cast<size_t>(parent)].transpose() * at_rest[j]);
    const Eigen::Matrix3d local_posed = parent < 0 ? posed[j] : Eigen::Matrix3d(posed[static_cast<size_t>(parent)].transpose() * posed[j]);
    pose[j] = parent < 0 ? Eigen::Matrix3d::Identity() : Orthonormalize(local_rest.transpose() * local_posed);
  }
  return pose;
}

Scene PoseScene(const Scene& reference, int skin_index, const SkeletonBind& skeleton, const JointRotations& pose) {
  Scene posed = reference;
  Skin& skin = posed.skins[static_cast<size_t>(skin_index)];
  const std::vector<Eigen::Matrix4d> bind = PosedBind(skeleton, pose);
  const std::vector<Eigen::Matrix4d> skinning = SkinningMatrices(skeleton, pose);
  for (size_t j = 0; j < skin.joints.size(); ++j) {
    skin.inverse_bind_matrices[j] = FromEigen(bind[j].inverse());
    Node& node = posed.nodes[static_cast<size_t>(skin.joints[j])];
    if (node.matrix) {
      node.matrix = FromEigen(ToEigen(*node.matrix) * WithRotation(pose[j]));
    } else {
      const Eigen::Quaterniond rest(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]);
      const Eigen::Quaterniond turned = (rest * Eigen::Quaterniond(pose[j])).normalized();
      node.rotation = {static_cast<float>(turned.x()), static_cast<float>(turned.y()), static_cast<float>(turned.z()),
                       static_cast<float>(turned.w())};
    }
  }
  // A clip that leaves a posed joint's rotation alone played it at the
  // reference's rest: it keeps doing so, by a constant key, so that every clip
  // plays the reference's motion and not the pose.
  for (Animation& clip : posed.animations) {
    std::vector<char> rotated(posed.nodes.size(), 0);
    float first = 0;
    bool any = false;
    for (const Channel& channel : clip.channels) {
      if (channel.path == AnimationPath::kRotation && channel.node >= 0) rotated[static_cast<size_t>(channel.node)] = 1;
      if (!channel.times.empty()) first = any ? std::min(first, channel.times.front()) : channel.times.front(), any = true;
    }
    for (size_t j = 0; j < skin.joints.size(); ++j) {
      const int node = skin.joints[j];
      if (rotated[static_cast<size_t>(node)] || pose[j].isIdentity(1e-12)) continue;
      const Node& rest = reference.nodes[static_cast<size_t>(node)];
      Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
      if (rest.matrix) {
        q = Eigen::Quaterniond(RotationOf(ToEigen(*rest.matrix)));
      } else {
        q = Eigen::Quaterniond(rest.rotation[3], rest.rotation[0], rest.rotation[1], rest.rotation[2]);
      }
      Channel hold;
      hold.node = node;
      hold.path = AnimationPath::kRotation;
      hold.interpolation = Interpolation::kStep;
      hold.times = {first};
      hold.values = {static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z()), static_cast<float>(q.w())};
      clip.channels.push_back(std::move(hold));
    }
  }
  std::vector<char> done(posed.meshes.size(), 0);
  for (const Node& node : posed.nodes) {
    if (node.mesh < 0 || node.skin != skin_index || done[static_cast<size_t>(node.mesh)]) continue;
    done[static_cast<size_t>(node.mesh)] = 1;
    for (Primitive& primitive : posed.meshes[static_cast<size_t>(node.mesh)].primitives) {
      if (!primitive.skinned()) continue;
      for (size_t v = 0; v < primitive.vertex_count(); ++v) {
        const Eigen::Matrix4d blend = BlendedSkinning(skinning, Influences{primitive.joints[v], primitive.weights[v]});
        const Float3& p = primitive.positions[v];
        const Eigen::Vector3d moved = (blend * Eigen::Vector4d(p[0], p[1], p[2], 1)).head<3>();
        primitive.positions[v] = {static_cast<float>(moved.x()), static_cast<float>(moved.y()), static_cast<float>(moved.z())};
        if (v < primitive.normals.size()) {
          const Float3& n = primitive.normals[v];
          Eigen::Vector3d turned = blend.topLeftCorner<3, 3>().inverse().transpose() * Eigen::Vector3d(n[0], n[1], n[2]);
          if (turned.norm() > 0) turned.normalize();
          primitive.normals[v] = {static_cast<float>(turned.x()), static_cast<float>(turned.y()), static_cast<float>(turned.z())};
        }
      }
    }
  }
  return posed;
}

}  // namespace rigcook::clone
