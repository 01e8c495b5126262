#include "ray_caster.h"

#include <embree3/rtcore.h>

#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Geometry>

namespace rigcook::clone {

struct RayCaster::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

RayCaster::RayCaster(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) : impl_(new Impl) {
  impl_->V = V;
  impl_->F = F;
  // One thread: the cast count is small and the result must not depend on the
  // machine's core count.
  impl_->device = rtcNewDevice("threads=1");
  impl_->scene = rtcNewScene(impl_->device);
  RTCGeometry geometry = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
      geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), static_cast<size_t>(V.rows())));
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    for (int k = 0; k < 3; ++k) vertices[3 * v + k] = static_cast<float>(V(v, k));
  }
  auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
      geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), static_cast<size_t>(F.rows())));
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) indices[3 * f + k] = static_cast<unsigned>(F(f, k));
  }
  rtcCommitGeometry(geometry);
  rtcAttachGeometry(impl_->scene, geometry);
  rtcReleaseGeometry(geometry);
    rtcCommitScene(impl_->scene);
}

RayCaster::~RayCaster() = default;

std::optional<RayHit> RayCaster::Cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                                      double min_distance) const {
  const double length = direction.norm();
  if (!(length > 0)) return std::nullopt;
  const Eigen::Vector3d unit = direction / length;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit query{};
  query.ray.org_x = static_cast<float>(origin.x());
  query.ray.org_y = static_cast<float>(origin.y());
  query.ray.org_z = static_cast<float>(origin.z());
  query.ray.dir_x = static_cast<float>(unit.x());
  query.ray.dir_y = static_cast<float>(unit.y());
  query.ray.dir_z = static_cast<float>(unit.z());
  query.ray.tnear = static_cast<float>(min_distance);
  query.ray.tfar = std::numeric_limits<float>::infinity();
  query.ray.mask = 0xFFFFFFFFu;
  query.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->scene, &context, &query);
  if (query.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
  RayHit hit;
  hit.face = static_cast<int>(query.hit.primID);
  hit.barycentric = Eigen::Vector3d(1.0 - query.hit.u - query.hit.v, query.hit.u, query.hit.v);
  hit.distance = query.ray.tfar;
  const Eigen::Vector3d a = impl_->V.row(impl_->F(hit.face, 0));
  const Eigen::Vector3d b = impl_->V.row(impl_->F(hit.face, 1));
  const Eigen::Vector3d c = impl_->V.row(impl_->F(hit.face, 2));
  hit.leaving = (b - a).cross(c - a).dot(unit) > 0;
  return hit;
}

}  // namespace rigcook::clone
