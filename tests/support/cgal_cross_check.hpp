#pragma once
// Our validation (validation.hpp, balloon's own counting) held against CGAL's verdict
// (reference_validation.hpp, CGAL's own algorithms). Call inside a TEST_CASE; every comparison is
// a CHECK, each made only where CGAL can answer the question for this mesh (see the comments),
// and the mesh-wide verdict (valid envelope or not) is always compared.

#include <catch2/catch.hpp>
#include <string>
#include <vector>

#include "balloon/geometry/reference_validation.hpp"
#include "balloon/geometry/validation.hpp"

namespace balloon::test {

inline std::string describe_verdict(const ReferenceVerdict& c) {
  auto opt = [](const auto& o) { return o.has_value() ? std::to_string(*o) : std::string("-"); };
  return "CGAL: mode " + c.mode + ", soup is polygon mesh " + std::to_string(c.soup_is_polygon_mesh) +
         ", dropped " + std::to_string(c.dropped_polygons) + ", duplicate points " +
         std::to_string(c.duplicate_points) + ", isolated " + std::to_string(c.isolated_points) +
         ", nm edges " + std::to_string(c.non_manifold_edges) + ", nm vertices " +
         std::to_string(c.non_manifold_vertices) + ", reversed " +
         std::to_string(c.reversed_polygons) + ", cut " + std::to_string(c.orientation_cut_edges) +
         ", triangle " + std::to_string(c.triangle_mesh) + ", closed " + std::to_string(c.closed) +
         ", V/E/F " + std::to_string(c.mesh_vertices) + "/" + std::to_string(c.mesh_edges) + "/" +
         std::to_string(c.mesh_faces) + ", border " + std::to_string(c.border_edges) +
         ", components " + std::to_string(c.components) + ", genus " + opt(c.genus) +
         ", degenerate " + opt(c.degenerate_faces) + ", inward " + opt(c.inward_components) +
         ", outward " + opt(c.outward) + ", bounds volume " + opt(c.bounds_volume) +
         ", self-intersects " + opt(c.self_intersects);
}

inline std::string describe_report(const ValidationReport& r) {
  return "ours: V/E/F " + std::to_string(r.vertices) + "/" + std::to_string(r.edges) + "/" +
         std::to_string(r.faces) + ", non-triangles " + std::to_string(r.non_triangle_faces) +
         ", duplicates " + std::to_string(r.duplicate_vertices) + ", unused " +
         std::to_string(r.unused_vertices) + ", degenerate " + std::to_string(r.degenerate_faces) +
         ", boundary " + std::to_string(r.boundary_edges) + ", nm edges " +
         std::to_string(r.non_manifold_edges) + ", nm vertices " +
         std::to_string(r.non_manifold_vertices) + ", conflicts " +
         std::to_string(r.orientation_conflicts) + ", components " + std::to_string(r.components) +
         ", genus " + std::to_string(r.genus) + ", inward " + std::to_string(r.inward_components) +
         ", outward " + std::to_string(r.outward) + ", pairs " +
         std::to_string(r.self_intersecting_pairs) + "; " + r.summary();
}

/// CHECKs that our report `r` agrees with CGAL's verdict `c` on the same mesh.
inline void check_against_cgal(const ValidationReport& r, const ReferenceVerdict& c) {
  INFO(describe_report(r));
  INFO(describe_verdict(c));
  REQUIRE(c.polygons > 0);  // an empty mesh has nothing to compare (validate() says "empty")
  REQUIRE(c.mode != "none");  // CGAL's orienter always yields a polygon mesh

  // Soup level: always comparable.
  CHECK(r.duplicate_vertices == c.duplicate_points);
  CHECK((r.non_triangle_faces == 0) == c.triangle_mesh);
  REQUIRE(c.degenerate_faces.has_value() == c.triangle_mesh);
  if (c.degenerate_faces) CHECK(r.degenerate_faces == *c.degenerate_faces);

  // Polygons CGAL cannot hold (a repeated corner) are left out on its side; our counts still see
  // their edges and corners, so the finer counts are compared only without them.
  if (c.dropped_polygons == 0) {
    CHECK(r.unused_vertices == c.isolated_points);
    CHECK(r.non_manifold_edges == c.non_manifold_edges);
    // is_polygon_soup_a_polygon_mesh: no edge used twice in one direction or by 3+ polygons,
    // no pinched vertex.
    CHECK(c.soup_is_polygon_mesh == (r.manifold && r.consistently_oriented));
    if (c.orientation_cut_edges > 0) {
      // CGAL could not orient the soup (non-orientable): we must have seen conflicts.
      CHECK(r.orientation_conflicts > 0);
      CHECK_FALSE(r.consistently_oriented);
    } else {
      // Orientable: CGAL duplicates points exactly at non-manifold edges and pinched vertices.
      CHECK(c.oriented_without_duplication == r.manifold);
      // CGAL splits its mesh at non-manifold edges (ours joins faces across them).
      if (c.triangle_mesh) CHECK(c.components >= r.components);
      if (c.non_manifold_edges == 0) {
        // CGAL also counts the ends of non-manifold edges as non-manifold vertices; without
        // such edges the two definitions coincide.
        CHECK(r.non_manifold_vertices == c.non_manifold_vertices);
        // It reverses polygons exactly when some edge is used twice in one direction.
        CHECK((r.orientation_conflicts > 0) == (c.reversed_polygons > 0));
        // Duplicating a pinched vertex keeps every edge: the mesh has the soup's edges.
        CHECK(r.boundary_edges == c.border_edges);
        CHECK(r.closed == c.closed);
        CHECK(r.components == c.components);
        if (c.triangle_mesh) CHECK(r.edges == c.mesh_edges);
        if (c.triangle_mesh) CHECK(r.faces == c.mesh_faces);
      }
      if (c.oriented_without_duplication) {
        // Same connectivity as given: vertices and genus too.
        CHECK(r.vertices - r.unused_vertices == c.mesh_vertices);
        CHECK(r.genus == c.genus.value_or(-1));
      }
    }
  }

  // Orientation: CGAL answers for a closed triangle mesh whose faces it holds as given, and
  // whose components do not intersect themselves.
  const bool cgal_can_orient = c.mode == "direct" && c.closed && c.triangle_mesh;
  if (c.outward.has_value()) CHECK(cgal_can_orient);
  if (c.dropped_polygons == 0 && r.non_triangle_faces == 0 && r.closed && r.manifold &&
      r.consistently_oriented && c.self_intersects == false)
    CHECK(c.outward.has_value());
  if (c.outward && c.dropped_polygons == 0) {
    CHECK(r.outward == *c.outward);
    // CGAL's "not outward" includes a flat (zero-volume) component; ours counts negative volumes.
    CHECK(r.inward_components <= *c.inward_components);
    if (r.degenerate_faces == 0) {
      CHECK(r.inward_components == *c.inward_components);
      CHECK(r.has(DefectKind::Inward) == (*c.inward_components > 0));
    }
  }
  // does_bound_a_volume: all top-level components wound alike (all outward, or all inward for
  // the unbounded outside), nested ones alternating. None of our meshes nests one shell inside
  // another, so it must say: all components outward, or all inward.
  if (c.bounds_volume && c.dropped_polygons == 0)
    CHECK(*c.bounds_volume == (r.inward_components == 0 || r.inward_components == r.components));

  // Self-intersections (ours are CGAL's self_intersections too; this checks the mesh we feed it).
  if (c.self_intersects && r.self_intersecting_pairs >= 0)
    CHECK((r.self_intersecting_pairs > 0) == *c.self_intersects);

  // The verdict: an envelope is one closed, outward, non-self-intersecting triangle mesh that
  // CGAL holds as given, with no degenerate face and no duplicate or stray vertex.
  if (c.self_intersects && r.self_intersecting_pairs >= 0) {
    const bool cgal_valid = c.dropped_polygons == 0 && c.soup_is_polygon_mesh && c.triangle_mesh &&
                            c.closed && c.components == 1 && c.outward.value_or(false) &&
                            !*c.self_intersects && c.degenerate_faces.value_or(1) == 0 &&
                            c.duplicate_points == 0 && c.isolated_points == 0;
    CHECK(r.is_valid_envelope() == cgal_valid);
  }
}

/// validate() and cgal_reference_verdict() on the same polygons, compared. Where CGAL had to leave
/// polygons out (a repeated corner, fewer than three corners), the mesh without them is compared
/// as well, so that the rest of it is held to every check.
inline void cross_check(const Vertices& V, const std::vector<std::vector<int>>& polygons,
                        const ReferenceVerdict& c) {
  check_against_cgal(validate(V, polygons), c);
  if (c.dropped_polygons > 0) {
    std::vector<std::vector<int>> kept;
    for (const auto& p : polygons) {
      bool repeated = p.size() < 3;
      for (size_t i = 0; i < p.size() && !repeated; ++i)
        for (size_t j = i + 1; j < p.size(); ++j) repeated = repeated || p[i] == p[j];
      if (!repeated) kept.push_back(p);
    }
    INFO("without the " << c.dropped_polygons << " polygons CGAL cannot hold");
    const ReferenceVerdict k = cgal_reference_verdict(V, kept);
    REQUIRE(k.dropped_polygons == 0);
    check_against_cgal(validate(V, kept), k);
  }
}

inline void cross_check(const Vertices& V, const std::vector<std::vector<int>>& polygons) {
  cross_check(V, polygons, cgal_reference_verdict(V, polygons));
}

inline void cross_check(const Vertices& V, const Faces& F) {
  std::vector<std::vector<int>> polygons(static_cast<size_t>(F.rows()));
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    polygons[static_cast<size_t>(f)] = {F(f, 0), F(f, 1), F(f, 2)};
  // validate(V, F) is the overload the importer and the simulator use: compare it too, with the
  // one CGAL verdict (cgal_reference_verdict(V, F) is the same polygons' verdict)
  const ReferenceVerdict c = cgal_reference_verdict(V, polygons);
  check_against_cgal(validate(V, F), c);
  cross_check(V, polygons, c);
}

}  // namespace balloon::test
