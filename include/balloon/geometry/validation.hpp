#pragma once
/// \file validation.hpp
/// Envelope validation: what is wrong with a triangle mesh, counted, with what to do about it.
///
/// Who computes what: the combinatorial checks (duplicate and unused vertices, boundary and
/// non-manifold edges, pinched vertices, orientation conflicts, components, genus) and the
/// inward/outward decision (the sign of each component's signed-tetrahedron volume) are
/// balloon's own code, written for speed. Two checks are CGAL's: degenerate faces
/// (`CGAL::collinear`, an exact predicate) and self-intersections
/// (`CGAL::Polygon_mesh_processing::self_intersections` on a Surface_mesh). The tests hold every
/// answer of validate() against CGAL's own verdict on the same mesh (reference_validation.hpp:
/// `is_polygon_soup_a_polygon_mesh`, CGAL's soup orienter, `is_closed`, `is_triangle_mesh`,
/// `connected_components`, `is_outward_oriented` per component, `does_bound_a_volume`, ...) on
/// every test mesh, the project's meshes and the real-mesh corpus.

#include <string>
#include <vector>

#include "balloon/geometry/tri_mesh.hpp"

namespace balloon {

/// The kinds of defect validation reports. An envelope must have none of them.
enum class DefectKind {
  Empty,                ///< no faces at all
  NonTriangle,          ///< polygons with other than three corners (counted before triangulation)
  DuplicateVertices,    ///< vertices bit-identical to an earlier one (a weld would merge them)
  UnusedVertices,       ///< vertices no face uses
  DegenerateFaces,      ///< zero-area faces (collinear corners, exact predicate)
  BoundaryEdges,        ///< edges used by one face: the surface is open
  NonManifoldEdges,     ///< edges used by three or more faces
  NonManifoldVertices,  ///< vertices whose fan of faces is not one piece (pinched)
  OrientationConflicts, ///< edges used twice in the same direction: neighbours wound oppositely
  Inward,               ///< closed, consistent, but enclosing negative volume: every face is flipped
  SelfIntersections,    ///< pairs of faces that intersect away from their shared corners/edges
  MultipleComponents,   ///< more than one connected piece
};

/// Short machine name of a defect kind ("boundary_edges", ...), used as the JSON key.
const char* defect_key(DefectKind kind);

/// One defect: what, how many, and a plain sentence that says what to do.
struct Defect {
  DefectKind kind;
  long count = 0;
  std::string message;
};

/// Everything validation found. Counts are exact; -1 means "not computed" (only
/// self_intersecting_pairs, when ValidationOptions::self_intersections is false).
struct ValidationReport {
  long vertices = 0;
  long faces = 0;
  long edges = 0;                  ///< unique undirected edges
  long non_triangle_faces = 0;     ///< only set by the polygon overload
  long duplicate_vertices = 0;
  long unused_vertices = 0;
  long degenerate_faces = 0;
  long boundary_edges = 0;
  long non_manifold_edges = 0;
  long non_manifold_vertices = 0;
  long orientation_conflicts = 0;
  long components = 0;             ///< connected pieces (faces joined across shared edges)
  long self_intersecting_pairs = 0;  ///< CGAL's count of intersecting face pairs; -1: not checked
  bool closed = false;             ///< no boundary edge and no non-manifold edge
  bool manifold = false;           ///< no non-manifold edge or vertex
  bool consistently_oriented = false;
  bool outward = false;            ///< closed, consistent and every component has positive volume
  long inward_components = 0;      ///< closed consistent components whose volume is negative
  int genus = -1;                  ///< total genus from the Euler characteristic; -1 if not closed
  double signed_volume = 0;        ///< our enclosed volume of the whole mesh (meaningful if closed)
  /// "direct" when the faces form a polygon mesh CGAL can hold as given; "repaired" when CGAL had
  /// to duplicate vertices at non-manifold places (orient_polygon_soup) before the geometric tests
  /// (self-intersections) could run.
  std::string mode = "direct";
  std::vector<Defect> defects;     ///< one entry per kind present, in DefectKind order

  /// True when there is no defect at all (a single closed, manifold, outward, non-self-intersecting
  /// triangle mesh with no degenerate face and no stray vertex). When self-intersections were
  /// not checked (self_intersections_checked() is false) it means: no defect among the checks
  /// that ran, and summary() says so.
  bool is_valid_envelope() const { return defects.empty(); }
  /// False when validate() ran without the self-intersection test
  /// (ValidationOptions::self_intersections = false): self_intersecting_pairs is then -1.
  bool self_intersections_checked() const { return self_intersecting_pairs >= 0; }
  /// True when a defect of this kind was found.
  bool has(DefectKind kind) const;
  /// All defect messages on one line (for exceptions); "valid envelope" without defects, or
  /// "valid envelope (self-intersections not checked)".
  std::string summary() const;
};

/// Options for validate().
struct ValidationOptions {
  /// Run CGAL's self-intersection test (the costly part, parallel with TBB). When false, the
  /// report's self_intersecting_pairs is -1 and no SelfIntersections defect can be reported.
  bool self_intersections = true;
  /// How to run it: CGAL's sequential variant, or its TBB-parallel one. Measured on 2 cores
  /// (docs/import.md), the parallel variant is ~10% slower at 82k faces, so Auto picks it only on
  /// machines with 4 or more hardware threads.
  enum class Threads { Auto, Sequential, Parallel } threads = Threads::Auto;
};

/// Validates the triangle mesh (V #V by 3, F #F by 3): balloon's own combinatorial checks on the
/// indices (sorting and union-find) for vertices, edges, manifoldness, orientation conflicts and
/// components; balloon's own per-component signed volume for inward/outward; CGAL's exact
/// collinearity predicate for degenerate faces; CGAL's Surface_mesh and
/// `Polygon_mesh_processing::self_intersections` for self-intersections (on the faces as given
/// when they form a polygon mesh, else after CGAL's orient_polygon_soup: `mode`).
/// Never throws for a defective mesh: defects are what it reports.
/// Throws InvalidInput if an index of F is out of range or a coordinate is not finite (such a mesh
/// cannot be measured at all).
ValidationReport validate(const Vertices& V, const Faces& F,
                          const ValidationOptions& options = {});

/// Same, for polygons of any size (e.g. straight from a file). Polygons with more than three
/// corners are counted as non_triangle_faces and fan-triangulated for the remaining checks;
/// polygons with fewer than three corners are counted as degenerate.
ValidationReport validate(const Vertices& V, const std::vector<std::vector<int>>& polygons,
                          const ValidationOptions& options = {});

inline ValidationReport validate(const TriMesh& mesh, const ValidationOptions& options = {}) {
  return validate(mesh.V(), mesh.F(), options);
}

}  // namespace balloon
