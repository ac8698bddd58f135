#pragma once
// Meshes built in code for tests: each one small, exact, and with a known answer.

#include <Eigen/Core>
#include <string>

#include "balloon/geometry/tri_mesh.hpp"

namespace balloon::test {

struct Soup {
  Vertices V;
  Faces F;
};

/// Regular-ish tetrahedron (0,0,0), (1,0,0), (0,1,0), (0,0,1): volume 1/6, outward.
Soup tetrahedron();
/// Axis-aligned cube [0, s]³ with 12 triangles, outward: volume s³, area 6 s².
Soup cube(double side = 1.0);
/// Icosphere of level L scaled by (a, b, c): an ellipsoid mesh.
Soup ellipsoid(int level, double a, double b, double c);
/// Open cone: apex plus a ring of n vertices, no base: n boundary edges.
Soup open_cone(int n = 8);
/// Three triangles sharing one edge (a non-manifold fan): one non-manifold edge.
Soup non_manifold_fan();
/// Two tetrahedra sharing only one vertex (a bowtie): one pinched vertex.
Soup bowtie_tetrahedra();
/// Two icospheres of radius 1 whose centres are `distance` apart, as one mesh.
Soup two_spheres(int level, double distance);
/// Every face of s flipped.
Soup flipped(Soup s);
/// Face f of s flipped.
Soup flip_face(Soup s, int f);
/// s translated by t.
Soup translated(Soup s, const Eigen::Vector3d& t);

}  // namespace balloon::test
