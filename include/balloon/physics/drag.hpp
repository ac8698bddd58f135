#pragma once
/// \file drag.hpp
/// Drag area A⊥ of the envelope seen along a flow direction, behind one interface for every
/// method: the equal-volume sphere, the face projection, and (geometry/silhouette) Embree's
/// silhouette.

#include <Eigen/Core>
#include <memory>
#include <string>

#include "balloon/geometry/silhouette.hpp"
#include "balloon/geometry/tri_mesh.hpp"

namespace balloon {

/// A way to compute the area the envelope presents to a flow along unit vector `dir`.
class DragAreaMethod {
 public:
  virtual ~DragAreaMethod() = default;
  /// Short name: "sphere", "projection", "silhouette".
  virtual std::string name() const = 0;
  /// A⊥ (m²) of the closed mesh (X #V by 3, F #F by 3) seen along `dir` (unit length);
  /// `volume` is its enclosed volume, which the caller has at hand (the sphere method needs it).
  virtual double area(const Vertices& X, const Faces& F, const Eigen::Vector3d& dir, double volume) = 0;
  /// How many times the area was really computed, and how many times it was asked for (a cached
  /// method answers some requests from its last evaluation).
  virtual long evaluations() const { return requests_; }
  long requests() const { return requests_; }

 protected:
  long requests_ = 0;
};

/// π r² with r = (3 V / 4π)^(1/3): the equal-volume sphere (ignores shape and direction).
double equal_volume_sphere_area(double volume);

/// ½ Σ_f A_f |n_f · dir|: exact for convex shapes, overcounts concave ones (every layer the flow
/// crosses is counted).
double face_projection_area(const Vertices& X, const Faces& F, const Eigen::Vector3d& dir);

std::unique_ptr<DragAreaMethod> make_sphere_area();
std::unique_ptr<DragAreaMethod> make_projection_area();
/// Embree silhouette of a mesh with faces F and `num_vertices` vertices.
std::unique_ptr<DragAreaMethod> make_silhouette_area(const Faces& F, Eigen::Index num_vertices,
                                                     const SilhouetteOptions& options);

/// Wraps a method so it recomputes only when the flow direction has turned by more than
/// `angle_tolerance` (radians) or some vertex has moved, relative to the centroid, by more than
/// `shape_tolerance` × the bounding-box diagonal since the last evaluation; otherwise it answers
/// with the last area.
std::unique_ptr<DragAreaMethod> make_cached_area(std::unique_ptr<DragAreaMethod> inner,
                                                 double angle_tolerance, double shape_tolerance);

/// Drag force F = −½ C_d ρ |u| u A⊥ on a body moving with relative velocity u (m/s).
inline Eigen::Vector3d drag_force(double cd, double rho, const Eigen::Vector3d& u, double area) {
  return -0.5 * cd * rho * u.norm() * area * u;
}

}  // namespace balloon
