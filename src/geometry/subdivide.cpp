#include "balloon/geometry/subdivide.hpp"

namespace balloon {

TriMesh subdivide_midpoint(const TriMesh& mesh) {
  const Eigen::Index nv = mesh.num_vertices(), ne = mesh.num_edges(), nf = mesh.num_faces();
  const Edges& E = mesh.edges();
  const Faces& F = mesh.F();
  const Faces& FE = mesh.face_edges();  // (f, k): the edge from corner k to corner k + 1
  Vertices V(nv + ne, 3);
  V.topRows(nv) = mesh.V();
  for (Eigen::Index e = 0; e < ne; ++e) V.row(nv + e) = 0.5 * (mesh.V().row(E(e, 0)) + mesh.V().row(E(e, 1)));
  Faces G(4 * nf, 3);
  for (Eigen::Index f = 0; f < nf; ++f) {
    const int a = F(f, 0), b = F(f, 1), c = F(f, 2);
    const int ab = static_cast<int>(nv) + FE(f, 0), bc = static_cast<int>(nv) + FE(f, 1), ca = static_cast<int>(nv) + FE(f, 2);
    G.row(4 * f) << a, ab, ca;
    G.row(4 * f + 1) << ab, b, bc;
    G.row(4 * f + 2) << ca, bc, c;
    G.row(4 * f + 3) << ab, bc, ca;
  }
  return TriMesh(std::move(V), std::move(G));
}

}  // namespace balloon
