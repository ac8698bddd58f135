#pragma once
/// \file repair.hpp
/// Repairs CGAL can make, each a named, explicit step (balloon never repairs silently).
/// Every function takes V (#V by 3) and F (#F by 3) by reference, changes them in place, and
/// returns a count of what it changed. Preconditions: F indexes rows of V.

#include "balloon/geometry/tri_mesh.hpp"

namespace balloon {

/// Orients a closed soup consistently and outward: CGAL's orient_polygon_soup (which can leave a
/// closed surface wound inward, and duplicates vertices where the surface is pinched) followed by
/// orient_to_bound_a_volume. Returns the number of faces whose winding changed.
/// Throws InvalidInput if the result is not a closed polygon mesh CGAL can orient.
long orient_outward(Vertices& V, Faces& F);

/// Reverses the winding of every face. Returns #F.
long flip_all_faces(Faces& F);

/// Removes faces with a repeated corner and exact duplicates of another face (CGAL's
/// repair_polygon_soup), then collapses the remaining zero-area faces of a valid mesh with
/// CGAL's remove_degenerate_faces. Returns the number of faces removed.
long remove_degenerate_faces(Vertices& V, Faces& F);

/// Stitches boundary edges whose end points coincide (CGAL's stitch_borders), merging their
/// vertices. Returns the number of edge pairs stitched. Throws InvalidInput if the faces are not a
/// polygon mesh CGAL can hold (non-manifold).
long stitch_borders(Vertices& V, Faces& F);

/// Keeps the connected component (across shared edges) with the most faces. Returns the number
/// of components removed; the vertices they used stay (see remove_unused_vertices).
long keep_largest_component(Faces& F);

}  // namespace balloon
