#pragma once
/// \file silhouette.hpp
/// The silhouette (projected) area of a closed mesh seen along a direction, by orthographic ray
/// casting with Embree: exact for any shape as the number of rays grows.

#include <Eigen/Core>
#include <memory>

#include "balloon/geometry/tri_mesh.hpp"

namespace balloon {

namespace detail {
class EmbreeMesh;
}

struct SilhouetteOptions {
  /// Rays per side of the first, uniform grid over the projected bounding rectangle (one jittered
  /// ray per cell: stratified sampling).
  int grid = 128;
  /// Cells whose ray disagrees with a neighbour's lie on the outline; each is re-sampled with
  /// refine × refine jittered rays (0 or 1: no refinement).
  int refine = 8;
  unsigned seed = 1;
};

struct SilhouetteResult {
  double area = 0;            ///< A⊥, m²
  double rectangle_area = 0;  ///< the projected bounding rectangle, m²
  long rays = 0;              ///< rays cast
  long edge_cells = 0;        ///< cells found on the outline (and refined)
  /// One-sigma estimate of the sampling error, m²: the outline cells' Bernoulli variance.
  double error_estimate = 0;
};

/// Owns an Embree device and scene with the mesh's triangles; positions are uploaded (and the BVH
/// refitted, not rebuilt) by update(). Not copyable; one caster per thread.
class SilhouetteCaster {
 public:
  /// F is #F by 3, for a mesh of `num_vertices` vertices. Throws InvalidInput if Embree fails.
  SilhouetteCaster(const Faces& F, Eigen::Index num_vertices);
  ~SilhouetteCaster();
  SilhouetteCaster(SilhouetteCaster&&) noexcept;

  /// Uploads positions X (#V by 3) and refits the BVH.
  void update(const Vertices& X);
  /// Silhouette area along unit vector `dir` of the last uploaded positions. Throws
  /// InvalidInput if nothing was uploaded or dir is not a unit vector.
  SilhouetteResult area(const Eigen::Vector3d& dir, const SilhouetteOptions& options = {}) const;
  /// Updates with X and returns the area in one call.
  SilhouetteResult area(const Vertices& X, const Eigen::Vector3d& dir, const SilhouetteOptions& options = {});

  /// Grid size whose predicted relative error is below `relative_accuracy` for a body of
  /// roughly round outline (measured: one-sigma relative error ≈ N^-1.5 r^-1.5 for grid N and
  /// refinement r; the options aim 4 sigma at the accuracy asked).
  static SilhouetteOptions options_for_accuracy(double relative_accuracy);

 private:
  std::unique_ptr<detail::EmbreeMesh> mesh_;
  Vertices X_;  // last uploaded positions (for the projected rectangle)
};

}  // namespace balloon
