#include "support/test_meshes.hpp"

#include <cmath>

#include "balloon/geometry/icosphere.hpp"

namespace balloon::test {

Soup tetrahedron() {
  Soup s;
  s.V.resize(4, 3);
  s.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  s.F.resize(4, 3);
  s.F << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3;
  return s;
}

Soup cube(double side) {
  Soup s;
  s.V.resize(8, 3);
  for (int i = 0; i < 8; ++i)
    s.V.row(i) << side * (i & 1), side * ((i >> 1) & 1), side * ((i >> 2) & 1);
  s.F.resize(12, 3);
  s.F << 0, 2, 1, 1, 2, 3,  // z = 0, normal -z
      4, 5, 6, 5, 7, 6,     // z = s, normal +z
      0, 1, 4, 1, 5, 4,     // y = 0, normal -y
      2, 6, 3, 3, 6, 7,     // y = s, normal +y
      0, 4, 2, 2, 4, 6,     // x = 0, normal -x
      1, 3, 5, 3, 7, 5;     // x = s, normal +x
  return s;
}

Soup ellipsoid(int level, double a, double b, double c) {
  const TriMesh m = icosphere(level, 1.0);
  Soup s{m.V(), m.F()};
  s.V.col(0) *= a;
  s.V.col(1) *= b;
  s.V.col(2) *= c;
  return s;
}

Soup open_cone(int n) {
  Soup s;
  s.V.resize(n + 1, 3);
  s.V.row(0) << 0, 0, 1;
  for (int i = 0; i < n; ++i) {
    const double t = 2.0 * 3.14159265358979323846 * i / n;
    s.V.row(i + 1) << std::cos(t), std::sin(t), 0;
  }
  s.F.resize(n, 3);
  for (int i = 0; i < n; ++i) s.F.row(i) << 0, 1 + i, 1 + (i + 1) % n;
  return s;
}

Soup non_manifold_fan() {
  Soup s;
  s.V.resize(5, 3);
  s.V << 0, 0, 0, 0, 0, 1, 1, 0, 0, -1, 1, 0, -1, -1, 0;
  s.F.resize(3, 3);
  s.F << 0, 1, 2, 0, 3, 1, 1, 4, 0;
  return s;
}

Soup bowtie_tetrahedra() {
  Soup a = tetrahedron();
  Soup s;
  s.V.resize(7, 3);
  s.V.topRows(4) = a.V;
  // Second tetrahedron mirrored through the origin, sharing vertex 0.
  s.V.row(4) << -1, 0, 0;
  s.V.row(5) << 0, -1, 0;
  s.V.row(6) << 0, 0, -1;
  s.F.resize(8, 3);
  s.F.topRows(4) = a.F;
  // Mirroring through a point flips orientation, so reverse the winding: map 1,2,3 -> 4,5,6.
  for (int f = 0; f < 4; ++f) {
    Eigen::RowVector3i t = a.F.row(f);
    for (int k = 0; k < 3; ++k)
      if (t(k) > 0) t(k) += 3;
    s.F.row(4 + f) << t(0), t(2), t(1);
  }
  return s;
}

Soup two_spheres(int level, double distance) {
  const TriMesh m = icosphere(level, 1.0);
  const auto nv = m.num_vertices();
  Soup s;
  s.V.resize(2 * nv, 3);
  s.V.topRows(nv) = m.V();
  s.V.bottomRows(nv) = m.V();
  s.V.bottomRows(nv).col(0).array() += distance;
  s.F.resize(2 * m.num_faces(), 3);
  s.F.topRows(m.num_faces()) = m.F();
  s.F.bottomRows(m.num_faces()) = m.F().array() + nv;
  return s;
}

Soup flipped(Soup s) {
  s.F.col(1).swap(s.F.col(2));
  return s;
}

Soup flip_face(Soup s, int f) {
  std::swap(s.F(f, 1), s.F(f, 2));
  return s;
}

Soup translated(Soup s, const Eigen::Vector3d& t) {
  s.V.rowwise() += t.transpose();
  return s;
}

}  // namespace balloon::test
