#pragma once
/// \file reference_measures.hpp
/// CGAL's measures of a triangle mesh: the independent reference our own measures are checked
/// against (balloon check prints both side by side).

#include "balloon/geometry/tri_mesh.hpp"

namespace balloon {

/// Volume and area as CGAL computes them.
struct ReferenceMeasures {
  double volume = 0;        ///< CGAL::Polygon_mesh_processing::volume (origin-based, double)
  double area = 0;          ///< CGAL::Polygon_mesh_processing::area
  double exact_volume = 0;  ///< the same signed-tetrahedron sum in exact rational arithmetic
                            ///< (GMP), rounded once: the true volume of the double-precision mesh
};

/// CGAL's reference measures of the closed triangle mesh (V #V by 3, F #F by 3).
/// Preconditions: F indexes rows of V; the faces form a polygon mesh CGAL can hold (validated
/// envelopes always do). Throws InvalidInput otherwise. The exact volume costs a GMP rational sum
/// (about a microsecond per face) and is computed only when `exact` is true.
ReferenceMeasures cgal_reference_measures(const Vertices& V, const Faces& F, bool exact = false);

inline ReferenceMeasures cgal_reference_measures(const TriMesh& mesh, bool exact = false) {
  return cgal_reference_measures(mesh.V(), mesh.F(), exact);
}

}  // namespace balloon
