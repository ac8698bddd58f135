#include "balloon/geometry/tri_mesh.hpp"

#include <catch2/catch.hpp>
#include <set>

#include "balloon/errors.hpp"
#include "support/test_meshes.hpp"

using namespace balloon;

TEST_CASE("TriMesh builds unique edges, face edges and incidences of a tetrahedron", "[tri_mesh]") {
  const auto t = test::tetrahedron();
  const TriMesh m(t.V, t.F);
  REQUIRE(m.num_vertices() == 4);
  REQUIRE(m.num_faces() == 4);
  REQUIRE(m.num_edges() == 6);  // K4
  std::set<std::pair<int, int>> seen;
  for (int e = 0; e < m.num_edges(); ++e) {
    CHECK(m.edges()(e, 0) < m.edges()(e, 1));
    seen.insert({m.edges()(e, 0), m.edges()(e, 1)});
    CHECK(m.edge_face_count(e) == 2);
    const double expected = (t.V.row(m.edges()(e, 0)) - t.V.row(m.edges()(e, 1))).norm();
    CHECK(m.rest_lengths()(e) == expected);
  }
  CHECK(seen.size() == 6);
  // face_edges(f, k) joins corner k and corner k+1 of face f.
  for (int f = 0; f < m.num_faces(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int e = m.face_edges()(f, k);
      const int a = m.F()(f, k), b = m.F()(f, (k + 1) % 3);
      CHECK(std::min(a, b) == m.edges()(e, 0));
      CHECK(std::max(a, b) == m.edges()(e, 1));
      auto [first, last] = m.edge_faces(e);
      CHECK(std::find(first, last, f) != last);
    }
  }
  for (int v = 0; v < 4; ++v) {
    auto [first, last] = m.vertex_faces(v);
    CHECK(last - first == 3);
    for (auto it = first; it != last; ++it) CHECK((m.F().row(*it).array() == v).any());
  }
}

TEST_CASE("TriMesh counts the faces on each edge of an open cone", "[tri_mesh]") {
  const auto c = test::open_cone(8);
  const TriMesh m(c.V, c.F);
  int one = 0, two = 0;
  for (int e = 0; e < m.num_edges(); ++e) (m.edge_face_count(e) == 1 ? one : two)++;
  CHECK(one == 8);  // the rim
  CHECK(two == 8);  // the spokes
}

TEST_CASE("TriMesh rejects out-of-range indices, repeated corners and NaN", "[tri_mesh]") {
  auto t = test::tetrahedron();
  Faces bad = t.F;
  bad(2, 1) = 7;
  CHECK_THROWS_AS(TriMesh(t.V, bad), InvalidInput);
  CHECK_THROWS_WITH(TriMesh(t.V, bad), Catch::Contains("face 2") && Catch::Contains("vertex 7"));
  bad = t.F;
  bad(1, 2) = bad(1, 0);
  CHECK_THROWS_AS(TriMesh(t.V, bad), InvalidInput);
  Vertices nan = t.V;
  nan(3, 1) = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(TriMesh(nan, t.F), Catch::Contains("vertex 3"));
}
