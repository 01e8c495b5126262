// Automatic landmarks (humanoid_landmarks.h) against landmarks placed by the
// same anatomical rules from each character's true joints, on rigged files:
//
//   rigcook_bench_landmarks [FILE ...]   (default: CesiumMan and arnaud from ../shared)
//
// For each rigged file it prints, in % of the body's height:
//   - skeleton: the landmarks placed from the joints rigcook finds in the
//     skeleton (by topology and shape), against those from the joints the
//     file's names give (the procedural humanoid's, arnaud's; CesiumMan's by
//     index), when the names are known;
//   - shape, own proportions: the mesh taken as static, its joints estimated
//     from the shape with the proportions measured on its own rig (the shape
//     analysis alone);
//   - shape, typical proportions: the same with TypicalProportions(), what
//     `rigcook landmarks` does without --like;
// and the proportions measured, the numbers TypicalProportions() is made of;
// then the procedural humanoid in three rest poses, three orientations and
// two scales, taken as static (RunProceduralPoses).
#include <algorithm>
#include <chrono>
#include <map>
#include <cstdio>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <Eigen/LU>

#include "anatomical_landmarks.h"
#include "bench_scene.h"
#include "bench_support.h"
#include "character_surface.h"
#include "humanoid_landmarks.h"
#include "pose_reference.h"
#include "rigcook/file_io.h"
#include "rigcook/pipeline.h"
#include "rigcook/procedural/humanoid.h"

#include <nlohmann/json.hpp>

namespace {

namespace clone = rigcook::clone;

using Errors = rigcook::bench::LandmarkErrors;
constexpr auto Compare = rigcook::bench::CompareLandmarks;

void PrintRow(const std::string& file, const char* what, const Errors& e) {
  std::printf("%-24s %-28s | median %6.2f  max %6.2f (%s)\n", file.c_str(), what, e.median, e.max, e.worst.c_str());
}

// Every role of a set of proportions, named: the trunk's and the left
// side's, then the right side's.
std::vector<std::pair<const char*, clone::HumanoidProportions::Role*>> Roles(clone::HumanoidProportions& p) {
  return {{"hips", &p.hips},          {"spine", &p.spine},     {"chest", &p.chest},       {"neck", &p.neck},
          {"head", &p.head},          {"shoulder", &p.shoulder[0]}, {"elbow", &p.elbow[0]}, {"wrist", &p.wrist[0]},
          {"upper_leg", &p.upper_leg[0]}, {"knee", &p.knee[0]}, {"ankle", &p.ankle[0]},   {"shoulder", &p.shoulder[1]},
          {"elbow", &p.elbow[1]},     {"wrist", &p.wrist[1]},  {"upper_leg", &p.upper_leg[1]}, {"knee", &p.knee[1]},
          {"ankle", &p.ankle[1]}};
}
constexpr size_t kLeftRoles = 11;  // the trunk's and the left side's

// The left side's proportions, as TypicalProportions() spells them.
void PrintProportions(const std::string& file, clone::HumanoidProportions p) {
  std::printf("%s proportions (fraction, forward, outward, up):\n", file.c_str());
  const auto roles = Roles(p);
  for (size_t r = 0; r < kLeftRoles; ++r) {
    const clone::HumanoidProportions::Role& role = *roles[r].second;
    std::printf("  p.%s = {%.3f, %.4f, %.4f, %.4f};\n", roles[r].first, role.fraction, role.forward, role.outward, role.up);
  }
}

struct Measured {
  std::string name;
  clone::HumanoidShape shape;
  clone::LandmarkSet from_skeleton;
  clone::HumanoidProportions own;
};

std::vector<Measured> measured;

int Run(const std::string& path) {
  rigcook::Reporter reporter;
  rigcook::StatusOr<rigcook::Scene> scene = rigcook::ReadScene(rigcook::bench::Registry(), path, {}, reporter);
  const std::string name = path.substr(path.find_last_of('/') + 1);
  if (!scene.ok()) {
    std::fprintf(stderr, "landmarks: %s\n", scene.status().message().c_str());
    return 1;
  }
  if (scene->skins.empty()) {
    std::fprintf(stderr, "landmarks: %s has no skin\n", path.c_str());
    return 1;
  }
  // The welded surface PlaceLandmarks analyses.
  rigcook::StatusOr<clone::WeldedSurface> surface = clone::WeldedCharacter(*scene, 0);
  if (!surface.ok()) {
    std::fprintf(stderr, "landmarks: %s\n", surface.status().message().c_str());
    return 1;
  }
  const auto start = std::chrono::steady_clock::now();
  rigcook::StatusOr<clone::HumanoidShape> shape = clone::AnalyzeHumanoid(surface->V, surface->F, path);
  const double analysis_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  if (!shape.ok()) {
    std::printf("%-24s refused: %s\n", name.c_str(), shape.status().message().c_str());
    return 0;
  }
  std::printf("%-24s %lld vertices, analysis %.1f ms, up (%.2f %.2f %.2f) forward (%.2f %.2f %.2f) height %.3f\n",
              name.c_str(), static_cast<long long>(shape->V.rows()), analysis_ms, shape->frame.up.x(),
              shape->frame.up.y(), shape->frame.up.z(), shape->frame.forward.x(), shape->frame.forward.y(),
              shape->frame.forward.z(), shape->height);
  const rigcook::Skin& skin = scene->skins[0];
  rigcook::StatusOr<clone::HumanoidJoints> found = clone::SkeletonJoints(*shape, *scene, 0);
  if (!found.ok()) {
    std::printf("%-24s skeleton refused: %s\n", name.c_str(), found.status().message().c_str());
    return 0;
  }
  const double layer = clone::kStandardLayerDepth * shape->height;
  auto place = [&](const clone::HumanoidJoints& joints) {
    return clone::PlaceStandardLandmarks(shape->V, shape->F, joints, shape->frame, layer, true, path);
  };
  rigcook::StatusOr<clone::LandmarkSet> from_skeleton = place(*found);
  if (!from_skeleton.ok()) {
    std::printf("%-24s %s\n", name.c_str(), from_skeleton.status().message().c_str());
    return 0;
  }
  // The joints the file's names give.
  std::optional<rigcook::bench::JointRoles> roles;
  if (skin.joints.size() == 19 && name.find("cesium") != std::string::npos) roles = rigcook::bench::CesiumRoles();
  if (!roles) roles = rigcook::bench::RolesByName(*scene, rigcook::bench::HumanoidRoleNames());
  if (!roles) roles = rigcook::bench::RolesByName(*scene, rigcook::bench::ArnaudRoleNames());
  if (roles) {
    rigcook::StatusOr<clone::LandmarkSet> named = place(rigcook::bench::JointsByRole(*roles, rigcook::bench::BindJointPositions(skin)));
    if (named.ok()) PrintRow(name, "skeleton vs named joints", Compare(*from_skeleton, *named, shape->height));
  }
  const clone::HumanoidProportions own = clone::MeasureProportions(*shape, *found);
  for (const auto& [what, proportions] : {std::pair{"shape, own proportions", &own},
                                          std::pair{"shape, typical proportions", &clone::TypicalProportions()}}) {
    rigcook::StatusOr<clone::LandmarkSet> estimated = place(clone::EstimateJoints(*shape, *proportions));
    if (!estimated.ok()) {
      std::printf("%-24s %-28s | %s\n", name.c_str(), what, estimated.status().message().c_str());
      continue;
    }
    PrintRow(name, what, Compare(*estimated, *from_skeleton, shape->height));
  }
  PrintProportions(name, own);
  measured.push_back({name, *shape, *from_skeleton, own});
  return 0;
}

// A static target with truth joints (rigcook-make-humanoids' NAME.obj and
// NAME.truth.json), its joints estimated with the reference's proportions.
void RunVariant(const std::string& obj, const clone::HumanoidProportions& proportions) {
  const std::string name = obj.substr(obj.find_last_of('/') + 1);
  rigcook::Reporter reporter;
  rigcook::StatusOr<rigcook::Scene> scene = rigcook::ReadScene(rigcook::bench::Registry(), obj, {}, reporter);
  rigcook::StatusOr<std::vector<uint8_t>> truth_bytes =
      rigcook::ReadFileBytes(obj.substr(0, obj.size() - 4) + ".truth.json");
  if (!scene.ok() || !truth_bytes.ok()) {
    std::fprintf(stderr, "landmarks: %s: cannot read it or its truth\n", obj.c_str());
    return;
  }
  const nlohmann::json truth = nlohmann::json::parse(truth_bytes->begin(), truth_bytes->end());
  auto joint = [&](const std::string& joint_name) {
    const auto& p = truth["joints"][joint_name];
    return Eigen::Vector3d(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
  };
  const clone::HumanoidJoints joints = rigcook::bench::JointsNamed(rigcook::bench::HumanoidRoleNames(), joint);
  rigcook::StatusOr<clone::WeldedSurface> surface = clone::WeldedCharacter(*scene, -1);
  if (!surface.ok()) {
    std::printf("%-24s %s\n", name.c_str(), surface.status().message().c_str());
    return;
  }
  const auto start = std::chrono::steady_clock::now();
  rigcook::StatusOr<clone::HumanoidShape> shape = clone::AnalyzeHumanoid(surface->V, surface->F, obj);
  if (!shape.ok()) {
    std::printf("%-24s refused: %s\n", name.c_str(), shape.status().message().c_str());
    return;
  }
  const double layer = clone::kStandardLayerDepth * shape->height;
  rigcook::StatusOr<clone::LandmarkSet> estimated = clone::PlaceStandardLandmarks(
      shape->V, shape->F, clone::EstimateJoints(*shape, proportions), shape->frame, layer, true, obj);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  rigcook::StatusOr<clone::LandmarkSet> true_set =
      clone::PlaceStandardLandmarks(shape->V, shape->F, joints, clone::BodyFrame{}, layer, true, obj);
  if (!estimated.ok() || !true_set.ok()) {
    std::printf("%-24s %s\n", name.c_str(), (!estimated.ok() ? estimated : true_set).status().message().c_str());
    return;
  }
  const std::string what = "shape, reference's (" + std::to_string(static_cast<int>(ms)) + " ms)";
  PrintRow(name, what.c_str(), Compare(*estimated, *true_set, shape->height));
}

// The procedural humanoid (rigcook-make-humanoids' reference) in three rest
// poses (T, arms 45 degrees down, arms 75 degrees down: posed by its own skin
// weights), three orientations (as built, Z up, oblique) and two scales (metres,
// centimetres), taken as static and placed with its own proportions, against
// the same rules on its posed true joints.
void RunProceduralPoses() {
  rigcook::procedural::HumanoidFilesOptions files;
  files.variants = {};
  const std::string folder = rigcook::bench::Scratch("landmarks_poses");
  std::string error;
  if (!rigcook::procedural::WriteHumanoidFiles(files, folder, &error)) {
    std::fprintf(stderr, "landmarks: %s\n", error.c_str());
    return;
  }
  rigcook::Reporter reporter;
  rigcook::StatusOr<rigcook::Scene> read =
      rigcook::ReadScene(rigcook::bench::Registry(), folder + "/reference.gltf", {}, reporter);
  if (!read.ok()) {
    std::fprintf(stderr, "landmarks: %s\n", read.status().message().c_str());
    return;
  }
  const rigcook::Scene& reference = *read;
  rigcook::StatusOr<clone::PlacedLandmarks> placed_reference = clone::PlaceLandmarks(reference, 0, nullptr);
  if (!placed_reference.ok()) {
    std::fprintf(stderr, "landmarks: %s\n", placed_reference.status().message().c_str());
    return;
  }
  const clone::SkeletonBind skeleton = clone::SkeletonBind::Of(reference, 0);
  const rigcook::Primitive& body = reference.meshes[0].primitives[0];
  const Eigen::MatrixXi F = rigcook::bench::FacesOf(body);
  std::printf("\nprocedural humanoid (%zu vertices), static, in other rest poses, orientations and scales (%% of height):\n",
              body.vertex_count());
  std::printf("%-14s %-10s %-6s | %7s %7s %-16s | %7s\n", "pose", "turned", "scale", "median", "max", "worst", "ms");
  for (const double degrees : {0.0, 45.0, 75.0}) {
    // Each arm turned down about its shoulder, about the facing axis, and the
    // body skinned so.
    clone::JointRotations pose(skeleton.bind.size(), Eigen::Matrix3d::Identity());
    for (int side = 0; side < 2; ++side) {
      const int j = rigcook::bench::SkinJointNamed(reference, side == 0 ? "l_shoulder" : "r_shoulder");
      const double angle = (side == 0 ? -1 : 1) * degrees * M_PI / 180;
      pose[j] = clone::TurnedInBindSpace(pose[j], clone::PosedBind(skeleton, pose)[j],
                                         Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix());
    }
    const std::vector<Eigen::Matrix4d> posed_bind = clone::PosedBind(skeleton, pose);
    const Eigen::MatrixXd V = rigcook::bench::PositionsOf(clone::PoseScene(reference, 0, skeleton, pose).meshes[0].primitives[0]);
    const std::pair<const char*, Eigen::Matrix3d> turns[] = {
        {"as built", Eigen::Matrix3d::Identity()},
        {"Z up", Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix()},
        {"oblique", Eigen::AngleAxisd(0.6, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix()}};
    for (const auto& [turn_name, rotation] : turns) {
      for (const double scale : {1.0, 100.0}) {
        const Eigen::MatrixXd turned = (scale * (rotation * V.transpose())).transpose();
        const auto start = std::chrono::steady_clock::now();
        rigcook::StatusOr<clone::HumanoidShape> shape = clone::AnalyzeHumanoid(turned, F, "posed");
        rigcook::StatusOr<clone::LandmarkSet> estimated =
            shape.ok() ? clone::PlaceStandardLandmarks(shape->V, shape->F, clone::EstimateJoints(*shape, placed_reference->proportions),
                                                       shape->frame, clone::kStandardLayerDepth * shape->height, true, "posed")
                       : rigcook::StatusOr<clone::LandmarkSet>(shape.status());
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
        const std::string label = std::to_string(static_cast<int>(degrees)) + " deg down";
        if (!estimated.ok()) {
          std::printf("%-14s %-10s %-6.0f | %s\n", label.c_str(), turn_name, scale, estimated.status().message().c_str());
          continue;
        }
        const clone::HumanoidJoints joints = rigcook::bench::JointsNamed(
            rigcook::bench::HumanoidRoleNames(),
            [&](const std::string& name) {
              const Eigen::Vector3d at = posed_bind[rigcook::bench::SkinJointNamed(reference, name)].block<3, 1>(0, 3);
              return Eigen::Vector3d(scale * (rotation * at));
            });
        clone::BodyFrame frame;
        frame.up = rotation * frame.up, frame.left = rotation * frame.left, frame.forward = rotation * frame.forward;
        rigcook::StatusOr<clone::LandmarkSet> truth =
            clone::PlaceStandardLandmarks(shape->V, shape->F, joints, frame, clone::kStandardLayerDepth * shape->height, true, "truth");
        if (!truth.ok()) {
          std::printf("%-14s %-10s %-6.0f | truth: %s\n", label.c_str(), turn_name, scale, truth.status().message().c_str());
          continue;
        }
        const Errors e = Compare(*estimated, *truth, shape->height);
        std::printf("%-14s %-10s %-6.0f | %7.2f %7.2f %-16s | %7.1f\n", label.c_str(), turn_name, scale, e.median, e.max,
                    e.worst.c_str(), ms);
      }
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> files, variants;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    (arg.size() > 4 && arg.substr(arg.size() - 4) == ".obj" ? variants : files).push_back(arg);
  }
  if (files.empty()) {
    files = {rigcook::bench::CesiumMan(), std::string(RIGCOOK_BENCH_SHARED_DIR) + "/assets/pab/arnaud.glb"};
  }
  int status = 0;
  for (const std::string& file : files) status |= Run(file);
  // Each character's mesh taken as static with another's proportions: what
  // a zero-touch clone with that other as its reference places.
  for (const Measured& target : measured) {
    for (const Measured& reference : measured) {
      if (&target == &reference) continue;
      rigcook::StatusOr<clone::LandmarkSet> estimated = clone::PlaceStandardLandmarks(
          target.shape.V, target.shape.F, clone::EstimateJoints(target.shape, reference.own), target.shape.frame,
          clone::kStandardLayerDepth * target.shape.height, true, target.name);
      const std::string what = "shape, " + reference.name + "'s";
      if (!estimated.ok()) {
        std::printf("%-24s %-28s | %s\n", target.name.c_str(), what.c_str(), estimated.status().message().c_str());
        continue;
      }
      PrintRow(target.name, what.c_str(), Compare(*estimated, target.from_skeleton, target.shape.height));
    }
  }
  for (const std::string& variant : variants) {
    if (!measured.empty()) RunVariant(variant, measured.back().own);
  }
  RunProceduralPoses();
  if (!measured.empty()) {
    clone::HumanoidProportions mean = measured[0].own;
    const auto sum = Roles(mean);
    for (size_t m = 1; m < measured.size(); ++m) {
      clone::HumanoidProportions other = measured[m].own;
      const auto add = Roles(other);
      for (size_t r = 0; r < sum.size(); ++r) {
        clone::HumanoidProportions::Role& to = *sum[r].second;
        const clone::HumanoidProportions::Role& from = *add[r].second;
        to.fraction += from.fraction, to.forward += from.forward, to.outward += from.outward, to.up += from.up;
      }
    }
    for (const auto& [name, r] : sum) {
      const double n = static_cast<double>(measured.size());
      r->fraction /= n, r->forward /= n, r->outward /= n, r->up /= n;
    }
    PrintProportions("mean", mean);
  }
  return status;
}
