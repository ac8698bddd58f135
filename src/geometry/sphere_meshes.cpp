#include "balloon/geometry/sphere_meshes.hpp"

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "balloon/errors.hpp"
#include "balloon/geometry/measures.hpp"
#include "balloon/geometry/validation.hpp"
#include "balloon/geometry/weld.hpp"

namespace balloon {
namespace {

void check_radius(double r) {
  if (!(r > 0) || !std::isfinite(r)) throw InvalidInput("sphere radius must be a positive finite number, got " + std::to_string(r));
}

TriMesh finish(Vertices V, Faces F, const char* what) {
  if (enclosed_volume(V, F) < 0) F.col(1).swap(F.col(2));
  ValidationOptions o;
  o.self_intersections = V.rows() < 20000;
  const ValidationReport r = validate(V, F, o);
  if (!r.is_valid_envelope()) throw InvalidInput(std::string("internal: ") + what + " failed validation: " + r.summary());
  return TriMesh(std::move(V), std::move(F));
}

}  // namespace

TriMesh uv_sphere(int rings, int segments, double radius) {
  if (rings < 2 || segments < 3) throw InvalidInput("a UV sphere needs at least 2 rings and 3 segments");
  check_radius(radius);
  const double pi = 3.14159265358979323846;
  const int nv = (rings - 1) * segments + 2;
  Vertices V(nv, 3);
  V.row(0) << 0, 0, radius;
  for (int r = 1; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      const double th = pi * r / rings, ph = 2 * pi * s / segments;
      V.row(1 + (r - 1) * segments + s) << radius * std::sin(th) * std::cos(ph), radius * std::sin(th) * std::sin(ph),
          radius * std::cos(th);
    }
  V.row(nv - 1) << 0, 0, -radius;
  std::vector<std::array<int, 3>> f;
  auto at = [&](int r, int s) { return 1 + (r - 1) * segments + (s % segments); };
  for (int s = 0; s < segments; ++s) f.push_back({0, at(1, s), at(1, s + 1)});
  for (int r = 1; r + 1 < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      f.push_back({at(r, s), at(r + 1, s), at(r + 1, s + 1)});
      f.push_back({at(r, s), at(r + 1, s + 1), at(r, s + 1)});
    }
  for (int s = 0; s < segments; ++s) f.push_back({nv - 1, at(rings - 1, s + 1), at(rings - 1, s)});
  Faces F(static_cast<Eigen::Index>(f.size()), 3);
  for (size_t i = 0; i < f.size(); ++i) F.row(static_cast<Eigen::Index>(i)) << f[i][0], f[i][1], f[i][2];
  return finish(std::move(V), std::move(F), "uv_sphere");
}

TriMesh octahedron_sphere(int n, double radius) {
  if (n < 1) throw InvalidInput("octahedron_sphere needs n >= 1");
  check_radius(radius);
  const Eigen::RowVector3d p[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  const int tri[8][3] = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  std::vector<Eigen::RowVector3d> pts;
  std::vector<std::vector<int>> polys;
  for (const auto& t : tri) {
    const Eigen::RowVector3d a = p[t[0]], b = p[t[1]], c = p[t[2]];
    std::vector<std::vector<int>> id(static_cast<size_t>(n) + 1);
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= n - i; ++j) {
        // Integer barycentric weights: shared edge points come out bit-identical from both faces.
        const Eigen::RowVector3d q = (static_cast<double>(n - i - j) * a + static_cast<double>(i) * b + static_cast<double>(j) * c);
        id[static_cast<size_t>(i)].push_back(static_cast<int>(pts.size()));
        pts.push_back(radius * q.normalized());
      }
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n - i; ++j) {
        polys.push_back({id[i][j], id[i + 1][j], id[i][j + 1]});
        if (j + 1 < n - i) polys.push_back({id[i + 1][j], id[i + 1][j + 1], id[i][j + 1]});
      }
  }
  Vertices V(static_cast<Eigen::Index>(pts.size()), 3);
  for (size_t i = 0; i < pts.size(); ++i) V.row(static_cast<Eigen::Index>(i)) = pts[i];
  Faces F = triangulate(V, polys);
  WeldResult w = weld_vertices(V, 1e-12 * radius);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) F(f, k) = w.map[static_cast<size_t>(F(f, k))];
  return finish(std::move(w.V), std::move(F), "octahedron_sphere");
}

}  // namespace balloon
