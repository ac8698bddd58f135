#include "balloon/geometry/icosphere.hpp"

#include <catch2/catch.hpp>
#include <cmath>

#include "balloon/errors.hpp"
#include "balloon/geometry/measures.hpp"
#include "balloon/geometry/validation.hpp"

using namespace balloon;

namespace {
constexpr double kPi = 3.14159265358979323846;
}

TEST_CASE("Icosphere counts follow V = 10*4^L + 2, F = 2V - 4, E = 3V - 6", "[icosphere]") {
  const int expected_vertices[] = {12, 42, 162, 642, 2562, 10242, 40962, 163842};
  for (int level = 0; level <= kMaxIcosphereLevel; ++level) {
    DYNAMIC_SECTION("level " << level) {
      const TriMesh m = icosphere(level, 1.0);
      const int nv = m.num_vertices();
      CHECK(nv == expected_vertices[level]);
      CHECK(m.num_faces() == 2 * nv - 4);
      CHECK(m.num_edges() == 3 * nv - 6);
      int not_two = 0;
      for (int e = 0; e < m.num_edges(); ++e) not_two += m.edge_face_count(e) != 2;
      CHECK(not_two == 0);
      // Every vertex on the sphere.
      CHECK((m.V().rowwise().norm().array() - 1.0).abs().maxCoeff() < 1e-15);
    }
  }
}

TEST_CASE("Icospheres are valid envelopes: closed, outward, no self-intersection", "[icosphere]") {
  for (int level = 0; level <= 5; ++level) {
    DYNAMIC_SECTION("level " << level) {
      const TriMesh m = icosphere(level, 0.15);
      const ValidationReport r = validate(m);
      CHECK(r.is_valid_envelope());
      CHECK(r.closed);
      CHECK(r.outward);
      CHECK(r.self_intersecting_pairs == 0);
      CHECK(r.genus == 0);
      CHECK(r.components == 1);
    }
  }
}

TEST_CASE("Icosphere volume and area errors fall with level and match the known table", "[icosphere]") {
  // SPEC.md: 1->4 midpoint split, projected, relative errors against the sphere for levels 2..6.
  const double volume_error[] = {-3.4e-2, -8.6e-3, -2.2e-3, -5.4e-4, -1.35e-4};
  const double area_error[] = {-1.9e-2, -4.8e-3, -1.2e-3, -3.0e-4, -7.5e-5};
  const double r = 0.15;
  double last_v = 1, last_a = 1;
  for (int level = 0; level <= 6; ++level) {
    const TriMesh m = icosphere(level, r);
    const double ev = enclosed_volume(m) / (4.0 / 3.0 * kPi * r * r * r) - 1.0;
    const double ea = surface_area(m) / (4.0 * kPi * r * r) - 1.0;
    INFO("level " << level << ": volume error " << ev << ", area error " << ea);
    CHECK(ev < 0);
    CHECK(ea < 0);
    CHECK(std::abs(ev) < last_v);  // falls with every level
    CHECK(std::abs(ea) < last_a);
    if (level >= 2) {
      // The table has two or three significant digits: agree to 3% of each entry.
      CHECK(ev == Approx(volume_error[level - 2]).epsilon(0.03));
      CHECK(ea == Approx(area_error[level - 2]).epsilon(0.03));
    }
    last_v = std::abs(ev);
    last_a = std::abs(ea);
  }
}

TEST_CASE("Icosphere edge lengths vary by at most 19.5%", "[icosphere]") {
  for (int level = 2; level <= 5; ++level) {
    const TriMesh m = icosphere(level, 1.0);
    const double ratio = m.rest_lengths().maxCoeff() / m.rest_lengths().minCoeff();
    INFO("level " << level << ": max/min edge " << ratio);
    CHECK(ratio > 1.1);
    CHECK(ratio < 1.196);
  }
}

TEST_CASE("Icosphere rejects levels and radii out of range", "[icosphere]") {
  CHECK_THROWS_AS(icosphere(-1, 1.0), InvalidInput);
  CHECK_THROWS_AS(icosphere(kMaxIcosphereLevel + 1, 1.0), InvalidInput);
  CHECK_THROWS_AS(icosphere(2, 0.0), InvalidInput);
  CHECK_THROWS_AS(icosphere(2, -1.0), InvalidInput);
  CHECK_THROWS_WITH(icosphere(9, 1.0), Catch::Contains("0..7"));
}
