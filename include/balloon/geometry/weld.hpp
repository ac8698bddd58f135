#pragma once
/// \file weld.hpp
/// Welding vertices by position, and the polygon operations that go with it.

#include <vector>

#include "balloon/geometry/tri_mesh.hpp"

namespace balloon {

/// Result of weld_vertices: the kept positions and, for every input vertex, its new index.
struct WeldResult {
  Vertices V;            ///< #kept by 3, each the position of the first vertex of its cluster
  std::vector<int> map;  ///< input vertex i -> row of V
  long merged = 0;       ///< input vertices that were merged into an earlier one
};

/// Merges vertices whose positions are equal (`tolerance` = 0: bit-for-bit equal coordinates) or
/// within `tolerance` metres of an earlier kept vertex (greedy in input order, grid-hashed, so
/// O(#V)). Kept vertices keep their first position exactly. Deterministic.
/// Throws InvalidInput if tolerance is negative or not finite.
WeldResult weld_vertices(const Vertices& V, double tolerance = 0.0);

/// Splits polygons into triangles: quads along their shorter diagonal, larger polygons as a fan
/// from their first corner. Polygons with fewer than three corners are dropped.
/// `non_triangles` (if given) receives the number of polygons with more than three corners.
Faces triangulate(const Vertices& V, const std::vector<std::vector<int>>& polygons,
                  long* non_triangles = nullptr);

/// Removes vertices no face uses, renumbering F. Returns how many were removed.
long remove_unused_vertices(Vertices& V, Faces& F);

}  // namespace balloon
