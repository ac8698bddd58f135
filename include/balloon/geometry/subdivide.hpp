#pragma once
/// \file subdivide.hpp
/// Midpoint subdivision: the "remeshing level" of an imported envelope.

#include "balloon/geometry/tri_mesh.hpp"

namespace balloon {

/// Splits every triangle into four at its edge midpoints (one new vertex per edge, at
/// (x_i + x_j) / 2; faces keep their orientation). The surface, and so its volume and area, is
/// unchanged; the envelope gets 4× the faces to deform with. #V' = #V + #E, #F' = 4 #F.
/// Precondition: `mesh` is index-valid (any TriMesh is).
TriMesh subdivide_midpoint(const TriMesh& mesh);

}  // namespace balloon
