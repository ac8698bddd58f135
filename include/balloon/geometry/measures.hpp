#pragma once
/// \file measures.hpp
/// Our own fast measures of a triangle mesh: enclosed volume, surface area, centroids and the
/// area vector. All are O(#F), allocate nothing, and take V (#V by 3) and F (#F by 3) directly so
/// the solver can call them on its live positions.
///
/// Precondition for every function: F indexes rows of V (TriMesh checks this; these kernels do not).

#include <Eigen/Core>

#include "balloon/geometry/tri_mesh.hpp"

namespace balloon {

/// Mean of the vertex positions (the reference point of enclosed_volume). Zero for an empty V.
Eigen::Vector3d vertex_centroid(const Vertices& V);

/// Signed enclosed volume V = (1/6) Σ_f (a × b) · c with a, b, c the corners of face f taken
/// relative to the vertex centroid (not the world origin, so a mesh far from the origin keeps its
/// digits). Positive for a closed outward mesh, negated when every face is flipped. For an open
/// mesh the value depends on the reference point and means little.
double enclosed_volume(const Vertices& V, const Faces& F);

/// Surface area A = Σ_f ½ |(b − a) × (c − a)|.
double surface_area(const Vertices& V, const Faces& F);

/// Area vector Σ_f A_f n_f = ½ Σ_f (b − a) × (c − a). Exactly zero (to rounding) for any closed
/// mesh, whatever its shape: a cheap closedness and consistency check.
Eigen::Vector3d area_vector(const Vertices& V, const Faces& F);

/// Centroid of the enclosed solid (volume-weighted centroid of the signed tetrahedra). Requires a
/// closed mesh with non-zero volume; returns the vertex centroid when the volume is zero.
Eigen::Vector3d volume_centroid(const Vertices& V, const Faces& F);

/// All of the above in one pass.
struct MeshMeasures {
  double volume = 0;                                  ///< signed enclosed volume, m³
  double area = 0;                                    ///< surface area, m²
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero(); ///< solid centroid, m
  Eigen::Vector3d area_vector = Eigen::Vector3d::Zero(); ///< Σ A_f n_f, m² (≈ 0 when closed)
};
MeshMeasures measure(const Vertices& V, const Faces& F);

/// Area-weighted unit vertex normals of (V, F), #V by 3: Σ over a vertex's faces of their
/// (x1 − x0) × (x2 − x0), normalised (zero where the faces around a vertex cancel).
Eigen::MatrixXd vertex_normals(const Vertices& V, const Faces& F);

/// Engineering strain (L − L0) / L0 of every edge of `mesh` (rest lengths L0) at positions X
/// (#V by 3). Returns #E values. Precondition: X has mesh.num_vertices() rows.
Eigen::VectorXd edge_strains(const TriMesh& mesh, const Vertices& X);

/// For every vertex, the largest value among its incident edges (#V; -inf for an isolated vertex).
Eigen::VectorXd vertex_max_of_edges(const TriMesh& mesh, const Eigen::VectorXd& edge_values);

inline MeshMeasures measure(const TriMesh& mesh) { return measure(mesh.V(), mesh.F()); }
inline double enclosed_volume(const TriMesh& mesh) { return enclosed_volume(mesh.V(), mesh.F()); }
inline double surface_area(const TriMesh& mesh) { return surface_area(mesh.V(), mesh.F()); }

}  // namespace balloon
