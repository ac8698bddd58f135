#include "balloon/geometry/repair.hpp"

#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_degeneracies.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/stitch_borders.h>

#include <array>
#include <map>
#include <vector>

#include "balloon/errors.hpp"
#include "geometry/cgal_mesh.hpp"

namespace balloon {
namespace {
namespace PMP = CGAL::Polygon_mesh_processing;

cgal::Mesh to_mesh(const Vertices& V, const Faces& F, const char* what) {
  std::vector<cgal::Point> points;
  std::vector<std::array<int, 3>> polygons;
  cgal::to_soup(V, F, points, polygons);
  if (!PMP::is_polygon_soup_a_polygon_mesh(polygons))
    throw InvalidInput(std::string("cannot ") + what +
                       ": the faces are not a manifold, consistently oriented polygon mesh");
  cgal::Mesh mesh;
  PMP::polygon_soup_to_polygon_mesh(points, polygons, mesh);
  return mesh;
}

void from_mesh(cgal::Mesh& mesh, Vertices& V, Faces& F) {
  mesh.collect_garbage();
  cgal::to_arrays(mesh, V, F);
}

}  // namespace

long flip_all_faces(Faces& F) {
  F.col(1).swap(F.col(2));
  return static_cast<long>(F.rows());
}

long orient_outward(Vertices& V, Faces& F) {
  std::vector<cgal::Point> points;
  std::vector<std::array<int, 3>> polygons;
  cgal::to_soup(V, F, points, polygons);
  const std::vector<std::array<int, 3>> before = polygons;
  PMP::orient_polygon_soup(points, polygons);
  if (!PMP::is_polygon_soup_a_polygon_mesh(polygons))
    throw InvalidInput("cannot orient the surface: CGAL could not make it a polygon mesh");
  cgal::Mesh mesh;
  PMP::polygon_soup_to_polygon_mesh(points, polygons, mesh);
  if (!CGAL::is_closed(mesh))
    throw InvalidInput("cannot orient the surface outward: it is not closed");
  PMP::orient_to_bound_a_volume(mesh);
  // polygon_soup_to_polygon_mesh keeps point and face order, so faces compare one to one.
  Vertices V2;
  Faces F2;
  from_mesh(mesh, V2, F2);
  long changed = 0;
  if (static_cast<size_t>(F2.rows()) == before.size()) {
    for (Eigen::Index f = 0; f < F2.rows(); ++f) {
      const auto& b = before[static_cast<size_t>(f)];
      // Same winding iff the cyclic order of positions agrees.
      auto pos = [&](int i) { return V2.row(i); };
      const bool same = (pos(F2(f, 0)) == V.row(b[0]) && pos(F2(f, 1)) == V.row(b[1])) ||
                        (pos(F2(f, 0)) == V.row(b[1]) && pos(F2(f, 1)) == V.row(b[2])) ||
                        (pos(F2(f, 0)) == V.row(b[2]) && pos(F2(f, 1)) == V.row(b[0]));
      changed += same ? 0 : 1;
    }
  }
  V = std::move(V2);
  F = std::move(F2);
  return changed;
}

long remove_degenerate_faces(Vertices& V, Faces& F) {
  const long before = static_cast<long>(F.rows());
  std::vector<cgal::Point> points;
  std::vector<std::array<int, 3>> tri;
  cgal::to_soup(V, F, points, tri);
  std::vector<std::vector<int>> polygons;
  polygons.reserve(tri.size());
  for (const auto& t : tri) polygons.push_back({t[0], t[1], t[2]});
  PMP::repair_polygon_soup(points, polygons);
  Vertices V2(static_cast<Eigen::Index>(points.size()), 3);
  for (size_t i = 0; i < points.size(); ++i)
    V2.row(static_cast<Eigen::Index>(i)) << points[i].x(), points[i].y(), points[i].z();
  Faces F2(static_cast<Eigen::Index>(polygons.size()), 3);
  Eigen::Index n = 0;
  for (const auto& p : polygons)
    if (p.size() == 3) F2.row(n++) << p[0], p[1], p[2];
  F2.conservativeResize(n, 3);
  // Zero-area faces with three distinct corners: CGAL collapses or flips them on a valid mesh.
  std::vector<std::array<int, 3>> check;
  std::vector<cgal::Point> pts;
  cgal::to_soup(V2, F2, pts, check);
  if (PMP::is_polygon_soup_a_polygon_mesh(check)) {
    cgal::Mesh mesh;
    PMP::polygon_soup_to_polygon_mesh(pts, check, mesh);
    PMP::remove_degenerate_faces(mesh);
    from_mesh(mesh, V2, F2);
  }
  V = std::move(V2);
  F = std::move(F2);
  return before - static_cast<long>(F.rows());
}

long stitch_borders(Vertices& V, Faces& F) {
  cgal::Mesh mesh = to_mesh(V, F, "stitch borders");
  const auto stitched = PMP::stitch_borders(mesh);
  from_mesh(mesh, V, F);
  return static_cast<long>(stitched);
}

long keep_largest_component(Faces& F) {
  // Components across shared edges on the soup (works for any index-valid faces).
  std::map<std::pair<int, int>, std::vector<int>> edge_faces;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      edge_faces[{std::min(a, b), std::max(a, b)}].push_back(static_cast<int>(f));
    }
  std::vector<int> parent(static_cast<size_t>(F.rows()));
  for (size_t i = 0; i < parent.size(); ++i) parent[i] = static_cast<int>(i);
  auto find = [&](int x) {
    while (parent[static_cast<size_t>(x)] != x) x = parent[static_cast<size_t>(x)] = parent[static_cast<size_t>(parent[static_cast<size_t>(x)])];
    return x;
  };
  for (const auto& [e, fs] : edge_faces)
    for (size_t k = 1; k < fs.size(); ++k) parent[static_cast<size_t>(find(fs[k]))] = find(fs[0]);
  std::map<int, long> size;
  for (Eigen::Index f = 0; f < F.rows(); ++f) ++size[find(static_cast<int>(f))];
  if (size.size() <= 1) return 0;
  int best = size.begin()->first;
  for (const auto& [root, n] : size)
    if (n > size[best]) best = root;
  Faces kept(size[best], 3);
  Eigen::Index n = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    if (find(static_cast<int>(f)) == best) kept.row(n++) = F.row(f);
  F = std::move(kept);
  return static_cast<long>(size.size()) - 1;
}

}  // namespace balloon
