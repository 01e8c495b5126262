// Key-frame transfer: every clip, every channel. Rotations are copied (the
// skeleton keeps the reference's rest orientations, so local rotations mean the
// same thing on the target). Translations move about the target's rest pose:
// a key's offset from the reference's rest is scaled, by the bone-length ratio
// for non-root joints and by the ratio of hip heights for the root, so the
// target neither floats nor sinks. The root's keys are also turned into the
// target's frame when the two characters' frames differ.
#pragma once

#include <Eigen/Core>

#include "rigcook/scene.h"

namespace rigcook::clone {

struct RetargetRule {
  Eigen::Vector3d reference_rest = Eigen::Vector3d::Zero();  // local translation at bind
  Eigen::Vector3d target_rest = Eigen::Vector3d::Zero();
  double translation_scale = 1;                        // applied to offsets from rest
  Eigen::Matrix3d frame = Eigen::Matrix3d::Identity();  // reference parent frame -> target's
};

Channel RetargetChannel(const Channel& channel, const RetargetRule& rule);

}  // namespace rigcook::clone
