#pragma once
/// \file reference_validation.hpp
/// CGAL's own verdict on a triangle (or polygon) mesh: the independent reference that our fast
/// validation (validation.hpp) is checked against in the tests.
///
/// validate() counts boundary edges, non-manifold edges and vertices, orientation conflicts,
/// components, duplicate and unused vertices with balloon's own sort-and-union-find code, and
/// decides "outward" from the sign of our per-component volume. This function asks CGAL 5.5 the
/// same questions through CGAL's own algorithms and predicates only:
///  - polygon soup: `PMP::merge_duplicate_points_in_polygon_soup`,
///    `PMP::remove_isolated_points_in_polygon_soup`, `PMP::is_polygon_soup_a_polygon_mesh`, and
///    CGAL's polygon-soup orienter (the algorithm of `PMP::orient_polygon_soup`), whose visitor
///    reports CGAL's non-manifold edges and vertices and the polygons it had to reverse;
///  - the Surface_mesh built from the (oriented) soup: `CGAL::is_closed`, `CGAL::is_triangle_mesh`,
///    `CGAL::is_border` per halfedge, `PMP::connected_components`, the Euler characteristic of
///    CGAL's own vertex/edge/face counts, `PMP::is_degenerate_triangle_face`;
///  - orientation, where the faces are as given (the soup is a polygon mesh), closed and free of
///    self-intersections: `PMP::is_outward_oriented` on every connected component
///    (`PMP::split_connected_components`), and `PMP::does_bound_a_volume`;
///  - optionally `PMP::does_self_intersect` (our count of pairs is CGAL's `self_intersections`
///    already, so this only checks that validate() feeds CGAL the right mesh).
/// It costs a few times validate() without self-intersections; it is meant for tests and
/// diagnostics, not for the import path.

#include <optional>
#include <string>
#include <vector>

#include "balloon/geometry/tri_mesh.hpp"

namespace balloon {

/// What CGAL says about a mesh. Optional fields are empty where CGAL cannot answer the question
/// for this mesh (the reason is in the comment), never filled with a guess.
struct ReferenceVerdict {
  // --- The polygon soup (every mesh) ---
  long points = 0;                  ///< vertex rows given
  long polygons = 0;                ///< polygons given
  /// Polygons CGAL cannot hold at all (fewer than three corners, or a corner repeated, e.g.
  /// (a, a, b)); they are left out of everything below.
  long dropped_polygons = 0;
  long duplicate_points = 0;        ///< `merge_duplicate_points_in_polygon_soup`: points merged
  long isolated_points = 0;         ///< `remove_isolated_points_in_polygon_soup`: points no polygon uses
  bool soup_is_polygon_mesh = false;  ///< `is_polygon_soup_a_polygon_mesh` on the kept polygons
  /// CGAL's orienter (as `orient_polygon_soup`) on the kept polygons. Its visitor's reports:
  long non_manifold_edges = 0;      ///< distinct edges used by more than two polygons
  long non_manifold_vertices = 0;   ///< points whose link, cut at marked edges, is not one piece
  long reversed_polygons = 0;       ///< polygons the orienter reversed
  /// Edges the orienter cut because the polygons on either side could not be oriented
  /// compatibly (beyond the non-manifold edges; non-zero only for non-orientable soups).
  long orientation_cut_edges = 0;
  bool oriented_without_duplication = false;  ///< `orient_polygon_soup`'s return value

  // --- The Surface_mesh built from the soup (after the orienter, which may duplicate points) ---
  /// "direct": the soup as given is a polygon mesh; "oriented": the orienter reversed polygons
  /// but duplicated no point (same connectivity as given); "duplicated": the orienter split
  /// non-manifold points (the mesh's connectivity differs from the soup's there).
  std::string mode;
  bool triangle_mesh = false;       ///< `CGAL::is_triangle_mesh`
  bool closed = false;              ///< `CGAL::is_closed`
  long mesh_vertices = 0;           ///< non-isolated vertices of the Surface_mesh
  long mesh_edges = 0;
  long mesh_faces = 0;
  long border_edges = 0;            ///< edges with a border halfedge (`CGAL::is_border`)
  long components = 0;              ///< `PMP::connected_components`
  /// Total genus (2 C − χ) / 2 from CGAL's counts; empty unless closed.
  std::optional<int> genus;
  /// `PMP::is_degenerate_triangle_face` count (plus dropped_polygons); empty for a
  /// non-triangle mesh (CGAL's predicate is for triangles).
  std::optional<long> degenerate_faces;

  // --- Orientation: only where the faces are CGAL's as given (mode "direct"), closed, triangles,
  // and self-intersections were asked for (CGAL's orientation predicates need meshes free of them).
  /// Components for which `PMP::is_outward_oriented` is false (a flat, zero-volume component
  /// counts: it is not outward). Empty also when a component intersects itself.
  std::optional<long> inward_components;
  /// Every component `is_outward_oriented`. Empty when inward_components is.
  std::optional<bool> outward;
  /// `PMP::does_bound_a_volume`: the components, nested or not, are oriented consistently with
  /// the volume they bound. Not the same as outward: a mesh wound entirely inward "bounds" the
  /// unbounded outside, so it is true for every single closed component, inward or not; it is
  /// false when top-level components disagree or a nested one has the wrong winding.
  /// Empty when the mesh self-intersects (CGAL's answer is undefined then).
  std::optional<bool> bounds_volume;

  /// `PMP::does_self_intersect` on the Surface_mesh; empty unless asked for.
  std::optional<bool> self_intersects;
};

/// CGAL's verdict on the polygon mesh (V #V by 3, polygons of any size, 0-based indices).
/// Throws InvalidInput if an index is out of range or a coordinate is not finite.
/// `self_intersections` runs `PMP::does_self_intersect` (the costly part).
ReferenceVerdict cgal_reference_verdict(const Vertices& V,
                                        const std::vector<std::vector<int>>& polygons,
                                        bool self_intersections = true);

/// Same, for a triangle mesh (F #F by 3).
ReferenceVerdict cgal_reference_verdict(const Vertices& V, const Faces& F,
                                        bool self_intersections = true);

}  // namespace balloon
