// Our validation against CGAL's own verdict on every mesh the tests build in code
// (tests/support/test_meshes.cpp and a few more defects made here).

#include "balloon/geometry/reference_validation.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "balloon/errors.hpp"
#include "balloon/geometry/icosphere.hpp"
#include "balloon/geometry/sphere_meshes.hpp"
#include "balloon/geometry/subdivide.hpp"
#include "balloon/geometry/validation.hpp"
#include "support/cgal_cross_check.hpp"
#include "support/test_meshes.hpp"

using namespace balloon;

namespace {

struct Named {
  std::string name;
  test::Soup soup;
};

test::Soup soup_of(const TriMesh& m) { return {m.V(), m.F()}; }

/// A Möbius strip of n segments: a manifold with one boundary loop that no winding makes
/// consistent (one edge is always used twice in the same direction).
test::Soup moebius(int n) {
  test::Soup s;
  s.V.resize(2 * n, 3);
  for (int i = 0; i < n; ++i) {
    const double t = 2.0 * 3.14159265358979323846 * i / n;
    const Eigen::Vector3d centre(std::cos(t), std::sin(t), 0.0);
    const Eigen::Vector3d across =
        0.3 * (std::cos(t / 2) * centre + std::sin(t / 2) * Eigen::Vector3d::UnitZ());
    s.V.row(2 * i) = (centre + across).transpose();
    s.V.row(2 * i + 1) = (centre - across).transpose();
  }
  s.F.resize(2 * n, 3);
  for (int i = 0; i < n; ++i) {
    const int a = 2 * i, b = 2 * i + 1;
    // After the last segment the rails have swapped sides.
    const int a1 = i + 1 < n ? 2 * (i + 1) : 1, b1 = i + 1 < n ? 2 * (i + 1) + 1 : 0;
    s.F.row(2 * i) << a, b, a1;
    s.F.row(2 * i + 1) << b, b1, a1;
  }
  return s;
}

/// s with face f stored a second time.
test::Soup with_face_twice(test::Soup s, int f) {
  s.F.conservativeResize(s.F.rows() + 1, 3);
  s.F.row(s.F.rows() - 1) = s.F.row(f);
  return s;
}

/// s with an extra face that repeats a corner: (a, a, b).
test::Soup with_collapsed_face(test::Soup s) {
  s.F.conservativeResize(s.F.rows() + 1, 3);
  s.F.row(s.F.rows() - 1) << s.F(0, 0), s.F(0, 0), s.F(0, 1);
  return s;
}

/// Two separate unit icospheres (level 2), the second one wound inward.
test::Soup outward_and_inward() {
  test::Soup s = test::two_spheres(2, 2.5);
  const Eigen::Index half = s.F.rows() / 2;
  for (Eigen::Index f = half; f < s.F.rows(); ++f) std::swap(s.F(f, 1), s.F(f, 2));
  return s;
}

/// The tetrahedron split at the midpoint m of edge 1-2 (a clean envelope), and the same with
/// vertex 3 moved onto the line through 1 and 2 (two faces of zero area).
test::Soup split_tetrahedron(bool flat) {
  const test::Soup t = test::tetrahedron();
  test::Soup s;
  s.V.resize(5, 3);
  s.V.topRows(4) = t.V;
  s.V.row(4) = 0.5 * (t.V.row(1) + t.V.row(2));
  if (flat) s.V.row(3) = t.V.row(1) + 2.0 * (t.V.row(2) - t.V.row(1));
  s.F.resize(6, 3);
  s.F << 0, 2, 4, 0, 4, 1, 0, 1, 3, 0, 3, 2, 4, 2, 3, 1, 4, 3;
  return s;
}

/// The tetrahedron with a duplicate of vertex 2 used by one face, and one unused vertex.
test::Soup tetrahedron_with_stray_vertices() {
  const test::Soup t = test::tetrahedron();
  test::Soup s;
  s.V.resize(6, 3);
  s.V.topRows(4) = t.V;
  s.V.row(4) = t.V.row(2);
  s.V.row(5) << 9, 9, 9;
  s.F = t.F;
  s.F(3, 1) = 4;
  return s;
}

std::vector<Named> code_meshes() {
  std::vector<Named> m;
  m.push_back({"tetrahedron", test::tetrahedron()});
  m.push_back({"cube", test::cube(1.0)});
  m.push_back({"cube 10 km up", test::translated(test::cube(2.5), {0, 0, 1e4})});
  m.push_back({"ellipsoid", test::ellipsoid(3, 2, 1, 0.5)});
  m.push_back({"flipped cube", test::flipped(test::cube(1.0))});
  m.push_back({"flipped tetrahedron", test::flipped(test::tetrahedron())});
  m.push_back({"icosphere 2, face 17 flipped", test::flip_face(soup_of(icosphere(2, 1.0)), 17)});
  m.push_back({"open cone 12", test::open_cone(12)});
  m.push_back({"open cone 3", test::open_cone(3)});
  m.push_back({"non-manifold fan", test::non_manifold_fan()});
  m.push_back({"bowtie tetrahedra", test::bowtie_tetrahedra()});
  m.push_back({"flipped bowtie tetrahedra", test::flipped(test::bowtie_tetrahedra())});
  m.push_back({"two overlapping spheres", test::two_spheres(2, 1.0)});
  m.push_back({"two separate spheres", test::two_spheres(2, 2.5)});
  m.push_back({"two separate spheres, flipped", test::flipped(test::two_spheres(2, 2.5))});
  m.push_back({"outward and inward sphere", outward_and_inward()});
  m.push_back({"split tetrahedron", split_tetrahedron(false)});
  m.push_back({"flattened split tetrahedron", split_tetrahedron(true)});
  m.push_back({"tetrahedron with stray vertices", tetrahedron_with_stray_vertices()});
  m.push_back({"tetrahedron with a face twice", with_face_twice(test::tetrahedron(), 2)});
  m.push_back({"tetrahedron with a collapsed face", with_collapsed_face(test::tetrahedron())});
  m.push_back({"one open triangle", [] {
                 test::Soup s;
                 s.V.resize(3, 3);
                 s.V << 0, 0, 0, 1, 0, 0, 0, 1, 0;
                 s.F.resize(1, 3);
                 s.F << 0, 1, 2;
                 return s;
               }()});
  m.push_back({"moebius strip", moebius(12)});
  for (int level = 0; level <= 4; ++level)
    m.push_back({"icosphere " + std::to_string(level), soup_of(icosphere(level, 1.0))});
  m.push_back({"uv sphere 8x12", soup_of(uv_sphere(8, 12))});
  m.push_back({"octahedron sphere 4", soup_of(octahedron_sphere(4))});
  const test::Soup cube = test::cube(1.0);
  m.push_back({"subdivided cube", soup_of(subdivide_midpoint(TriMesh(cube.V, cube.F)))});
  return m;
}

}  // namespace

TEST_CASE("CGAL cross-check: every mesh built in code gets CGAL's verdict", "[validation][cgal]") {
  for (const Named& n : code_meshes()) {
    DYNAMIC_SECTION(n.name) {
      test::cross_check(n.soup.V, n.soup.F);
    }
  }
}

TEST_CASE("CGAL cross-check: polygons (quads) get CGAL's verdict", "[validation][cgal]") {
  const test::Soup c = test::cube(1.0);
  const std::vector<std::vector<int>> quads = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                               {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  const ValidationReport ours = validate(c.V, quads);
  const ReferenceVerdict cgal = cgal_reference_verdict(c.V, quads);
  CHECK_FALSE(cgal.triangle_mesh);
  test::check_against_cgal(ours, cgal);
  // A polygon with two corners is dropped on both sides and counted as degenerate by us.
  std::vector<std::vector<int>> with_short = quads;
  with_short.push_back({0, 1});
  test::cross_check(c.V, with_short);
}

TEST_CASE("CGAL cross-check: the verdicts that make the comparison meaningful", "[validation][cgal]") {
  // The comparison above could pass vacuously if CGAL answered nothing; pin what it must answer.
  const test::Soup ico = soup_of(icosphere(3, 1.0));
  const ReferenceVerdict clean = cgal_reference_verdict(ico.V, ico.F);
  CHECK(clean.mode == "direct");
  CHECK(clean.closed);
  CHECK(clean.components == 1);
  CHECK(clean.genus == 0);
  CHECK(clean.outward == true);
  CHECK(clean.bounds_volume == true);
  CHECK(clean.self_intersects == false);
  CHECK(clean.degenerate_faces == 0L);

  const test::Soup inward = test::flipped(ico);
  const ReferenceVerdict in = cgal_reference_verdict(inward.V, inward.F);
  CHECK(in.outward == false);
  CHECK(in.inward_components == 1L);
  CHECK(in.bounds_volume == true);  // CGAL: an inward shell bounds the unbounded outside

  const test::Soup mixed = outward_and_inward();
  const ReferenceVerdict mx = cgal_reference_verdict(mixed.V, mixed.F);
  CHECK(mx.inward_components == 1L);
  CHECK(mx.bounds_volume == false);

  const test::Soup overlapping = test::two_spheres(2, 1.0);
  const ReferenceVerdict ov = cgal_reference_verdict(overlapping.V, overlapping.F);
  CHECK(ov.self_intersects == true);
  CHECK(ov.outward == true);  // each sphere on its own is free of self-intersections
  CHECK_FALSE(ov.bounds_volume.has_value());

  const test::Soup strip = moebius(12);
  const ReferenceVerdict m = cgal_reference_verdict(strip.V, strip.F);
  CHECK(m.orientation_cut_edges > 0);
  CHECK_FALSE(m.oriented_without_duplication);
  const ValidationReport ours = validate(strip.V, strip.F);
  CHECK(ours.orientation_conflicts == 1);
  CHECK(ours.manifold);  // a Möbius strip is a manifold; our counts cannot see that it is not orientable

  const test::Soup fan = test::non_manifold_fan();
  const ReferenceVerdict f = cgal_reference_verdict(fan.V, fan.F);
  CHECK_FALSE(f.soup_is_polygon_mesh);
  CHECK(f.non_manifold_edges == 1);
  CHECK(f.mode == "duplicated");

  CHECK_FALSE(cgal_reference_verdict(ico.V, ico.F, /*self_intersections=*/false).self_intersects.has_value());
  Faces bad = ico.F;
  bad(0, 0) = static_cast<int>(ico.V.rows());
  CHECK_THROWS_AS(cgal_reference_verdict(ico.V, bad), InvalidInput);
}
