#include "balloon/geometry/subdivide.hpp"

#include <catch2/catch.hpp>

#include "balloon/geometry/icosphere.hpp"
#include "balloon/geometry/measures.hpp"
#include "balloon/geometry/validation.hpp"

using namespace balloon;

TEST_CASE("Midpoint subdivision keeps the surface: volume, area and closedness, 4x the faces", "[geometry][subdivide]") {
  const TriMesh ico = icosphere(2, 0.3);
  const TriMesh sub = subdivide_midpoint(ico);
  CHECK(sub.num_faces() == 4 * ico.num_faces());
  CHECK(sub.num_vertices() == ico.num_vertices() + ico.num_edges());
  CHECK(sub.num_edges() == 2 * ico.num_edges() + 3 * ico.num_faces());
  // The same polyhedron: volume and area equal the original's (to rounding).
  CHECK(enclosed_volume(sub.V(), sub.F()) == Approx(enclosed_volume(ico.V(), ico.F())).epsilon(1e-13));
  CHECK(surface_area(sub.V(), sub.F()) == Approx(surface_area(ico.V(), ico.F())).epsilon(1e-13));
  const ValidationReport r = validate(sub.V(), sub.F());
  CHECK(r.boundary_edges == 0);
  CHECK(r.non_manifold_edges == 0);
  CHECK(r.orientation_conflicts == 0);
  CHECK(r.genus == 0);
  // every new vertex is the midpoint of an original edge
  for (int e = 0; e < ico.num_edges(); ++e)
    CHECK((sub.V().row(ico.num_vertices() + e) - 0.5 * (ico.V().row(ico.edges()(e, 0)) + ico.V().row(ico.edges()(e, 1)))).norm() == 0.0);
}
