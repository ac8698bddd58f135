#pragma once
/// \file icosphere.hpp
/// The subdivided icosahedron, the default balloon envelope.

#include <string>

#include "balloon/geometry/tri_mesh.hpp"

namespace balloon {

/// Largest icosphere level balloon builds (163842 vertices, 327680 faces; level 6 has 40962).
constexpr int kMaxIcosphereLevel = 7;

/// Icosphere of the given level and radius, centred at the origin, outward oriented.
///
/// Built as a CGAL Surface_mesh: a regular icosahedron, then `level` 1→4 midpoint splits, each new
/// vertex projected onto the sphere. The result is validated (closed, manifold, outward, no
/// self-intersection, no degenerate face) before it is returned as a TriMesh.
/// Level L has 10·4^L + 2 vertices, 20·4^L faces and 30·4^L edges.
///
/// Throws InvalidInput if level is outside 0..kMaxIcosphereLevel or radius is not a positive
/// finite number.
TriMesh icosphere(int level, double radius = 1.0);

/// The level of a mesh spec "icosphere:LEVEL", or -1 when `spec` does not start with
/// "icosphere:" (it names a file). Throws InvalidInput for "icosphere:" followed by anything but
/// a whole number (the range is checked by icosphere()).
int icosphere_spec_level(const std::string& spec);

}  // namespace balloon
