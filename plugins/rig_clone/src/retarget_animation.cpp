#include "retarget_animation.h"

#include <Eigen/Geometry>

namespace rigcook::clone {

Channel RetargetChannel(const Channel& channel, const RetargetRule& rule) {
  Channel out = channel;
  const bool cubic = channel.interpolation == Interpolation::kCubicSpline;
  const size_t components = static_cast<size_t>(ComponentCount(channel.path));
  const size_t values = channel.values.size() / components;
  for (size_t i = 0; i < values; ++i) {
    float* value = out.values.data() + i * components;
    // Cubic keys are (in-tangent, value, out-tangent): only the middle one is a
    // point; tangents are directions and take no rest offset.
    const bool tangent = cubic && (i % 3) != 1;
    if (channel.path == AnimationPath::kTranslation) {
      const Eigen::Vector3d key(value[0], value[1], value[2]);
      const Eigen::Vector3d moved =
          tangent ? Eigen::Vector3d(rule.translation_scale * (rule.frame * key))
                  : Eigen::Vector3d(rule.target_rest + rule.translation_scale * (rule.frame * (key - rule.reference_rest)));
      for (int k = 0; k < 3; ++k) value[k] = static_cast<float>(moved[k]);
    } else if (channel.path == AnimationPath::kRotation && !rule.frame.isIdentity(1e-12)) {
      const Eigen::Quaterniond frame(rule.frame);
      const Eigen::Quaterniond key(value[3], value[0], value[1], value[2]);
      const Eigen::Quaterniond turned = frame * key;  // linear in the key: tangents too
      value[0] = static_cast<float>(turned.x());
      value[1] = static_cast<float>(turned.y());
      value[2] = static_cast<float>(turned.z());
      value[3] = static_cast<float>(turned.w());
    }
  }
  return out;
}

}  // namespace rigcook::clone
