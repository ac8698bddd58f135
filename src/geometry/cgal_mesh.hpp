#pragma once
// Private: the CGAL types balloon uses and the conversions between them and TriMesh arrays.
// Only src/ includes this; public headers never see CGAL.

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <array>
#include <vector>

#include "balloon/geometry/tri_mesh.hpp"

namespace balloon::cgal {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;

/// Surface_mesh -> (V, F). Requires a pure triangle mesh; vertices are renumbered densely in
/// iteration order (garbage is skipped).
inline void to_arrays(const Mesh& mesh, Vertices& V, Faces& F) {
  V.resize(static_cast<Eigen::Index>(mesh.number_of_vertices()), 3);
  std::vector<int> index(mesh.num_vertices(), -1);
  int n = 0;
  for (auto v : mesh.vertices()) {
    const Point& p = mesh.point(v);
    V.row(n) << p.x(), p.y(), p.z();
    index[v.idx()] = n++;
  }
  F.resize(static_cast<Eigen::Index>(mesh.number_of_faces()), 3);
  int f = 0;
  for (auto fd : mesh.faces()) {
    int k = 0;
    for (auto v : CGAL::vertices_around_face(mesh.halfedge(fd), mesh)) {
      if (k < 3) F(f, k) = index[v.idx()];
      ++k;
    }
    ++f;
  }
}

/// (points, polygons) as CGAL's polygon-soup containers.
inline void to_soup(const Vertices& V, const Faces& F, std::vector<Point>& points,
                    std::vector<std::array<int, 3>>& polygons) {
  points.clear();
  polygons.clear();
  points.reserve(static_cast<size_t>(V.rows()));
  for (Eigen::Index i = 0; i < V.rows(); ++i) points.emplace_back(V(i, 0), V(i, 1), V(i, 2));
  polygons.reserve(static_cast<size_t>(F.rows()));
  for (Eigen::Index f = 0; f < F.rows(); ++f) polygons.push_back({F(f, 0), F(f, 1), F(f, 2)});
}

}  // namespace balloon::cgal
