#pragma once
/// \file sphere_meshes.hpp
/// Other sphere meshes, for comparison with the icosphere (the speed-against-accuracy study).

#include "balloon/geometry/tri_mesh.hpp"

namespace balloon {

/// Latitude–longitude sphere: a pole vertex at each end, rings − 1 rings of `segments` vertices,
/// triangle fans at the poles and quads split in two between rings; (rings − 1) segments + 2
/// vertices. Outward, validated. Throws InvalidInput for rings < 2, segments < 3 or a bad radius.
TriMesh uv_sphere(int rings, int segments, double radius = 1.0);

/// Octahedron with every face divided into n² triangles (n-frequency), vertices projected to the
/// sphere: 4 n² + 2 vertices. Outward, validated. Throws InvalidInput for n < 1 or a bad radius.
TriMesh octahedron_sphere(int n, double radius = 1.0);

}  // namespace balloon
