#include "geometry/embree_scene.hpp"

#include <string>

#include "balloon/errors.hpp"
#include "common/fp_guard.hpp"

namespace balloon::detail {
namespace {
void on_error(void* user, RTCError, const char* message) {
  *static_cast<std::string*>(user) = message ? message : "unknown Embree error";
}
thread_local std::string embree_error;
}  // namespace

EmbreeMesh::EmbreeMesh(const Faces& F, Eigen::Index num_vertices) {
  FpTrapGuard guard;
  device_ = rtcNewDevice("verbose=0");
  if (!device_) throw InvalidInput("Embree: cannot create a device (error " + std::to_string(rtcGetDeviceError(nullptr)) + ")");
  rtcSetDeviceErrorFunction(device_, on_error, &embree_error);
  scene_ = rtcNewScene(device_);
  rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_DYNAMIC | RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_LOW);
  geometry_ = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
  rtcSetGeometryBuildQuality(geometry_, RTC_BUILD_QUALITY_REFIT);
  vertices_.assign(static_cast<size_t>(num_vertices) * 3 + 1, 0.0f);
  indices_.resize(static_cast<size_t>(F.rows()) * 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) indices_[static_cast<size_t>(3 * f + k)] = static_cast<unsigned>(F(f, k));
  rtcSetSharedGeometryBuffer(geometry_, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, vertices_.data(), 0,
                             3 * sizeof(float), static_cast<size_t>(num_vertices));
  rtcSetSharedGeometryBuffer(geometry_, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, indices_.data(), 0,
                             3 * sizeof(unsigned), static_cast<size_t>(F.rows()));
  rtcCommitGeometry(geometry_);
  rtcAttachGeometry(scene_, geometry_);
  if (!embree_error.empty()) {
    const std::string e = embree_error;
    embree_error.clear();
    throw InvalidInput("Embree: " + e);
  }
}

EmbreeMesh::~EmbreeMesh() {
  FpTrapGuard guard;
  if (geometry_) rtcReleaseGeometry(geometry_);
  if (scene_) rtcReleaseScene(scene_);
  if (device_) rtcReleaseDevice(device_);
}

void EmbreeMesh::update(const Vertices& X) {
  centre_ = X.colwise().mean().transpose();
  for (Eigen::Index i = 0; i < X.rows(); ++i)
    for (int k = 0; k < 3; ++k) vertices_[static_cast<size_t>(3 * i + k)] = static_cast<float>(X(i, k) - centre_(k));
  FpTrapGuard guard;
  if (updates_ > 0) rtcUpdateGeometryBuffer(geometry_, RTC_BUFFER_TYPE_VERTEX, 0);
  rtcCommitGeometry(geometry_);
  rtcCommitScene(scene_);
  ++updates_;
}

}  // namespace balloon::detail
