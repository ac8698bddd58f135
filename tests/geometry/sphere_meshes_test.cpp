#include "balloon/geometry/sphere_meshes.hpp"

#include <catch2/catch.hpp>
#include <cmath>

#include "balloon/errors.hpp"
#include "balloon/geometry/measures.hpp"
#include "balloon/geometry/validation.hpp"

using namespace balloon;

TEST_CASE("UV spheres and subdivided octahedra: counts, validity, convergence to the sphere", "[sphere_meshes]") {
  const double pi = 3.14159265358979323846;
  double last = 1, last_uv = 0;
  for (int n : {4, 8, 16, 32}) {
    const TriMesh u = uv_sphere(n, 2 * n, 1.0);
    CHECK(u.num_vertices() == (n - 1) * 2 * n + 2);
    CHECK(u.num_faces() == 2 * u.num_vertices() - 4);
    CHECK(validate(u).is_valid_envelope());
    const TriMesh o = octahedron_sphere(n, 1.0);
    CHECK(o.num_vertices() == 4 * n * n + 2);
    CHECK(o.num_faces() == 8 * n * n);
    CHECK(validate(o).is_valid_envelope());
    const double err = std::abs(enclosed_volume(o) / (4.0 / 3.0 * pi) - 1.0);
    CHECK(err < last);
    last = err;
    // Second order: the UV sphere's volume error falls 4x each time the resolution doubles.
    const double uv = std::abs(enclosed_volume(u) / (4.0 / 3.0 * pi) - 1.0);
    if (last_uv > 0) CHECK(last_uv / uv == Approx(4.0).epsilon(0.1));
    last_uv = uv;
  }
  CHECK_THROWS_AS(uv_sphere(1, 8), InvalidInput);
  CHECK_THROWS_AS(octahedron_sphere(0), InvalidInput);
}
