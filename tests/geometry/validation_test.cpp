#include "balloon/geometry/validation.hpp"

#include <catch2/catch.hpp>

#include "balloon/errors.hpp"
#include "balloon/geometry/icosphere.hpp"
#include "support/test_meshes.hpp"

using namespace balloon;

TEST_CASE("Clean meshes validate with no defect", "[validation]") {
  for (const auto& s : {test::tetrahedron(), test::cube(1.0), test::ellipsoid(3, 2, 1, 0.5)}) {
    const ValidationReport r = validate(s.V, s.F);
    INFO(r.summary());
    CHECK(r.is_valid_envelope());
    CHECK(r.closed);
    CHECK(r.manifold);
    CHECK(r.consistently_oriented);
    CHECK(r.outward);
    CHECK(r.genus == 0);
    CHECK(r.mode == "direct");
  }
}

TEST_CASE("Every face flipped: reported inward, nothing else", "[validation]") {
  const auto s = test::flipped(test::cube(1.0));
  const ValidationReport r = validate(s.V, s.F);
  CHECK(r.closed);
  CHECK(r.consistently_oriented);
  CHECK_FALSE(r.outward);
  CHECK(r.inward_components == 1);
  CHECK(r.signed_volume == Approx(-1.0));
  REQUIRE(r.defects.size() == 1);
  CHECK(r.defects[0].kind == DefectKind::Inward);
  CHECK_THAT(r.defects[0].message, Catch::Contains("flip every face"));
}

TEST_CASE("One face flipped: inconsistent orientation on its three edges", "[validation]") {
  const TriMesh m = icosphere(2, 1.0);
  const auto s = test::flip_face({m.V(), m.F()}, 17);
  const ValidationReport r = validate(s.V, s.F);
  CHECK(r.closed);
  CHECK(r.orientation_conflicts == 3);
  CHECK_FALSE(r.consistently_oriented);
  CHECK_FALSE(r.outward);
  CHECK(r.has(DefectKind::OrientationConflicts));
  CHECK_FALSE(r.has(DefectKind::Inward));
  CHECK(r.mode == "repaired");  // CGAL could not hold it as given
  CHECK(r.self_intersecting_pairs == 0);
}

TEST_CASE("Open cone: boundary edges counted", "[validation]") {
  const auto s = test::open_cone(12);
  const ValidationReport r = validate(s.V, s.F);
  CHECK(r.boundary_edges == 12);
  CHECK_FALSE(r.closed);
  CHECK(r.manifold);
  CHECK(r.genus == -1);
  CHECK(r.has(DefectKind::BoundaryEdges));
  CHECK_THAT(r.summary(), Catch::Contains("12 boundary edges") && Catch::Contains("open"));
}

TEST_CASE("Non-manifold fan: one edge shared by three faces", "[validation]") {
  const auto s = test::non_manifold_fan();
  const ValidationReport r = validate(s.V, s.F);
  CHECK(r.non_manifold_edges == 1);
  CHECK(r.boundary_edges == 6);
  CHECK_FALSE(r.manifold);
  CHECK_FALSE(r.closed);
  CHECK(r.components == 1);  // faces are joined across any shared edge
  CHECK(r.mode == "repaired");
  CHECK(r.has(DefectKind::NonManifoldEdges));
}

TEST_CASE("Bowtie: two tetrahedra sharing one vertex are pinched there", "[validation]") {
  const auto s = test::bowtie_tetrahedra();
  const ValidationReport r = validate(s.V, s.F);
  CHECK(r.non_manifold_vertices == 1);
  CHECK(r.non_manifold_edges == 0);
  CHECK(r.boundary_edges == 0);
  CHECK(r.closed);
  CHECK_FALSE(r.manifold);
  CHECK(r.components == 2);
  CHECK(r.has(DefectKind::NonManifoldVertices));
}

TEST_CASE("Two overlapping spheres: self-intersections and two components", "[validation]") {
  const auto s = test::two_spheres(2, 1.0);
  const ValidationReport r = validate(s.V, s.F);
  CHECK(r.closed);
  CHECK(r.outward);
  CHECK(r.components == 2);
  CHECK(r.self_intersecting_pairs > 0);
  CHECK(r.has(DefectKind::SelfIntersections));
  CHECK(r.has(DefectKind::MultipleComponents));
  // Apart, they do not intersect; they are still two pieces.
  const auto apart = test::two_spheres(2, 2.5);
  const ValidationReport q = validate(apart.V, apart.F);
  CHECK(q.self_intersecting_pairs == 0);
  CHECK(q.components == 2);
  CHECK(q.defects.size() == 1);
}

TEST_CASE("Zero-area faces: collinear corners are degenerate", "[validation]") {
  // A tetrahedron with one extra vertex on the midpoint of edge (1,2), splitting face (1,2,3) into
  // two and face (0,2,1) into two: then move nothing. Add instead a sliver: a face whose corners
  // are collinear, made by splitting edge (1,2) at its midpoint m and keeping the cap triangle
  // (1, m, 2) with zero area glued into both neighbours.
  test::Soup s = test::tetrahedron();
  Vertices V(5, 3);
  V.topRows(4) = s.V;
  V.row(4) = 0.5 * (s.V.row(1) + s.V.row(2));  // m on edge 1-2
  Faces F(6, 3);
  F << 0, 2, 4,  // face (0,2,1) split at m
      0, 4, 1,   //
      0, 1, 3,   //
      0, 3, 2,   //
      4, 2, 3,   // face (1,2,3) split at m
      1, 4, 3;
  const ValidationReport clean = validate(V, F);
  CHECK(clean.degenerate_faces == 0);
  CHECK(clean.is_valid_envelope());
  // Now a zero-area face: collapse vertex 3 onto the line through 1 and 2.
  Vertices flat = V;
  flat.row(3) = s.V.row(1) + 2.0 * (s.V.row(2) - s.V.row(1));
  const ValidationReport r = validate(flat, F);
  CHECK(r.degenerate_faces >= 2);  // (4,2,3) and (1,4,3) are now collinear
  CHECK(r.has(DefectKind::DegenerateFaces));
}

TEST_CASE("Duplicate and unused vertices are counted", "[validation]") {
  test::Soup s = test::tetrahedron();
  Vertices V(6, 3);
  V.topRows(4) = s.V;
  V.row(4) = s.V.row(2);  // duplicate of 2, used by one face
  V.row(5) << 9, 9, 9;    // unused
  Faces F = s.F;
  F(3, 1) = 4;  // face (1,2,3) now uses the duplicate: the mesh opens along edges 1-2 and 2-3
  const ValidationReport r = validate(V, F);
  CHECK(r.duplicate_vertices == 1);
  CHECK(r.unused_vertices == 1);
  CHECK(r.boundary_edges == 4);
  CHECK(r.has(DefectKind::DuplicateVertices));
  CHECK(r.has(DefectKind::UnusedVertices));
}

TEST_CASE("Polygons: quads are counted and triangulated", "[validation]") {
  test::Soup c = test::cube(1.0);
  const std::vector<std::vector<int>> quads = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                               {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  const ValidationReport r = validate(c.V, quads);
  CHECK(r.non_triangle_faces == 6);
  CHECK(r.faces == 12);
  CHECK(r.closed);
  CHECK(r.outward);
  CHECK(r.signed_volume == Approx(1.0));
  CHECK(r.has(DefectKind::NonTriangle));
}

TEST_CASE("Validation refuses what cannot be measured", "[validation]") {
  test::Soup s = test::tetrahedron();
  s.F(0, 0) = 11;
  CHECK_THROWS_AS(validate(s.V, s.F), InvalidInput);
  s = test::tetrahedron();
  s.V(0, 0) = std::numeric_limits<double>::infinity();
  CHECK_THROWS_AS(validate(s.V, s.F), InvalidInput);
  const ValidationReport empty = validate(Vertices(0, 3), Faces(0, 3));
  CHECK(empty.has(DefectKind::Empty));
}

TEST_CASE("Sequential and parallel self-intersection tests agree", "[validation]") {
  const auto s = test::two_spheres(3, 1.2);
  ValidationOptions seq, par;
  seq.threads = ValidationOptions::Threads::Sequential;
  par.threads = ValidationOptions::Threads::Parallel;
  const long a = validate(s.V, s.F, seq).self_intersecting_pairs;
  const long b = validate(s.V, s.F, par).self_intersecting_pairs;
  CHECK(a > 0);
  CHECK(a == b);
}
