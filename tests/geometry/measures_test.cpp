#include "balloon/geometry/measures.hpp"

#include <catch2/catch.hpp>
#include <cmath>

#include "balloon/geometry/icosphere.hpp"
#include "balloon/geometry/reference_measures.hpp"
#include "support/test_meshes.hpp"

using namespace balloon;

namespace {
double rel(double a, double b) { return std::abs(a - b) / std::max(std::abs(a), std::abs(b)); }

struct Named {
  std::string name;
  test::Soup soup;
};

std::vector<Named> fixtures() {
  std::vector<Named> out;
  for (int level = 0; level <= 5; ++level) {
    const TriMesh m = icosphere(level, 0.15);
    out.push_back({"icosphere " + std::to_string(level), {m.V(), m.F()}});
  }
  out.push_back({"tetrahedron", test::tetrahedron()});
  out.push_back({"cube", test::cube(2.0)});
  out.push_back({"ellipsoid", test::ellipsoid(4, 0.3, 0.2, 0.1)});
  return out;
}
}  // namespace

TEST_CASE("Analytic volume and area of a tetrahedron and a cube", "[measures]") {
  const auto t = test::tetrahedron();
  CHECK(enclosed_volume(t.V, t.F) == Approx(1.0 / 6.0).epsilon(1e-15));
  CHECK(surface_area(t.V, t.F) == Approx(1.5 + std::sqrt(3.0) / 2.0).epsilon(1e-15));
  const auto c = test::cube(2.0);
  CHECK(enclosed_volume(c.V, c.F) == Approx(8.0).epsilon(1e-15));
  CHECK(surface_area(c.V, c.F) == Approx(24.0).epsilon(1e-15));
  // Solid centroid of the cube is its centre; of the tetrahedron, the mean of its corners.
  CHECK((volume_centroid(c.V, c.F) - Eigen::Vector3d(1, 1, 1)).norm() < 1e-15);
  CHECK((volume_centroid(t.V, t.F) - Eigen::Vector3d(0.25, 0.25, 0.25)).norm() < 1e-15);
}

TEST_CASE("Our volume and area equal CGAL's to 1e-12", "[measures][cgal]") {
  for (const auto& [name, s] : fixtures()) {
    DYNAMIC_SECTION(name) {
      const ReferenceMeasures ref = cgal_reference_measures(s.V, s.F, /*exact=*/true);
      const MeshMeasures ours = measure(s.V, s.F);
      CHECK(rel(ours.volume, ref.volume) < 1e-12);
      CHECK(rel(ours.volume, ref.exact_volume) < 1e-12);
      CHECK(rel(ours.area, ref.area) < 1e-12);
      CHECK(rel(enclosed_volume(s.V, s.F), ours.volume) == 0.0);
      CHECK(rel(surface_area(s.V, s.F), ours.area) < 1e-14);
    }
  }
}

TEST_CASE("The ellipsoid mesh converges to the analytic ellipsoid volume", "[measures]") {
  const double a = 0.3, b = 0.2, c = 0.1, pi = 3.14159265358979323846;
  double last = 1;
  for (int level = 1; level <= 5; ++level) {
    const auto s = test::ellipsoid(level, a, b, c);
    const double err = std::abs(enclosed_volume(s.V, s.F) / (4.0 / 3.0 * pi * a * b * c) - 1.0);
    CHECK(err < last);
    last = err;
  }
  CHECK(last < 6e-4);  // an affine image of the sphere: same relative volume error as level 5
}

TEST_CASE("Translating a mesh by (0, 0, 1e4) changes its volume by less than 1e-12", "[measures]") {
  const Eigen::Vector3d shift(0, 0, 1e4);
  for (int level = 2; level <= 5; ++level) {
    DYNAMIC_SECTION("icosphere level " << level) {
      const TriMesh m = icosphere(level, 1.0);
      const test::Soup far = test::translated({m.V(), m.F()}, shift);
      const double v0 = enclosed_volume(m.V(), m.F());
      const double v1 = enclosed_volume(far.V, far.F);
      CHECK(rel(v0, v1) < 1e-12);
      // The exact volume of the translated (rounded) coordinates agrees too: our error is not
      // hidden by the rounding of the translation itself.
      const ReferenceMeasures ref = cgal_reference_measures(far.V, far.F, /*exact=*/true);
      CHECK(rel(v1, ref.exact_volume) < 1e-12);
      // A world-origin sum would lose about 8 digits here; CGAL's origin-based PMP::volume shows it.
      INFO("CGAL origin-based volume error far away: " << rel(ref.volume, ref.exact_volume));
      CHECK(rel(ref.volume, ref.exact_volume) > rel(v1, ref.exact_volume));
    }
  }
}

TEST_CASE("The area vector of a closed mesh vanishes and flipping negates the volume", "[measures]") {
  for (const auto& [name, s] : fixtures()) {
    DYNAMIC_SECTION(name) {
      const MeshMeasures m = measure(s.V, s.F);
      CHECK(m.area_vector.norm() < 1e-15 * m.area);
      const auto f = test::flipped(s);
      CHECK(enclosed_volume(f.V, f.F) == Approx(-m.volume).epsilon(1e-15));
      CHECK(surface_area(f.V, f.F) == Approx(m.area).epsilon(1e-15));
    }
  }
  // An open cone's area vector is its missing base: pi r^2 (for a regular n-gon, its area) along -z.
  const auto cone = test::open_cone(8);
  const Eigen::Vector3d av = area_vector(cone.V, cone.F);
  const double octagon = 0.5 * 8 * std::sin(2 * 3.14159265358979323846 / 8);
  CHECK(av.z() == Approx(octagon).epsilon(1e-14));
}

TEST_CASE("Vertex normals of an octahedron point along its vertices, and are unit", "[measures]") {
  // By symmetry each vertex normal of the regular octahedron is its position over its radius.
  Vertices V(6, 3);
  V << 2, 0, 0, -2, 0, 0, 0, 2, 0, 0, -2, 0, 0, 0, 2, 0, 0, -2;
  Faces F(8, 3);
  F << 0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5;
  const Eigen::MatrixXd N = vertex_normals(V, F);
  REQUIRE(N.rows() == 6);
  for (Eigen::Index i = 0; i < 6; ++i)
    for (int k = 0; k < 3; ++k) CHECK(std::abs(N(i, k) - V(i, k) / 2) <= 1e-15);
  // Reversed winding turns every normal inward.
  const Faces R = F.rowwise().reverse();
  const Eigen::MatrixXd M = vertex_normals(V, R);
  CHECK((M + N).norm() < 1e-14);
}
