#pragma once
// Private: one Embree 3 device + scene holding a deforming triangle mesh. Vertices are uploaded
// as float3 relative to a centre kept in double (so a balloon 10 km up keeps its precision), and
// updates refit the BVH (RTC_BUILD_QUALITY_REFIT) instead of rebuilding it.

#include <embree3/rtcore.h>

#include <Eigen/Core>
#include <vector>

#include "balloon/geometry/tri_mesh.hpp"

namespace balloon::detail {

class EmbreeMesh {
 public:
  /// Throws InvalidInput if Embree cannot create the device or the geometry.
  explicit EmbreeMesh(const Faces& F, Eigen::Index num_vertices);
  ~EmbreeMesh();
  EmbreeMesh(const EmbreeMesh&) = delete;
  EmbreeMesh& operator=(const EmbreeMesh&) = delete;

  /// Uploads positions (#V by 3) and commits: a full build the first time, a refit afterwards.
  void update(const Vertices& X);
  /// The centre subtracted from every uploaded position.
  const Eigen::Vector3d& centre() const { return centre_; }
  RTCScene scene() const { return scene_; }
  int updates() const { return updates_; }

 private:
  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
  RTCGeometry geometry_ = nullptr;
  std::vector<float> vertices_;  // 3 #V + 1 (Embree reads 16 bytes at the last vertex)
  std::vector<unsigned> indices_;
  Eigen::Vector3d centre_ = Eigen::Vector3d::Zero();
  int updates_ = 0;
};

}  // namespace balloon::detail
