#pragma once
/// \file validation.hpp
/// Envelope validation: what is wrong with a triangle mesh, counted, with what to do about it.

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

/// Everything validation found. Counts are exact; -1 means "not computed" (see the comment).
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
  long self_intersecting_pairs = 0;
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
  /// triangle mesh with no degenerate face and no stray vertex).
  bool is_valid_envelope() const { return defects.empty(); }
  /// True when a defect of this kind was found.
  bool has(DefectKind kind) const;
  /// All defect messages on one line (for exceptions).
  std::string summary() const;
};

/// Options for validate().
struct ValidationOptions {
  /// Run CGAL's self-intersection test (the costly part, parallel with TBB).
  bool self_intersections = true;
  /// How to run it: CGAL's sequential variant, or its TBB-parallel one. Measured on 2 cores
  /// (README), the parallel variant is ~10% slower at 82k faces, so Auto picks it only on
  /// machines with 4 or more hardware threads.
  enum class Threads { Auto, Sequential, Parallel } threads = Threads::Auto;
};

/// Validates the triangle mesh (V #V by 3, F #F by 3) through CGAL: combinatorial checks on the
/// indices, CGAL's exact collinearity predicate for degenerate faces, CGAL's Surface_mesh and
/// Polygon_mesh_processing for orientation, components and self-intersections.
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
