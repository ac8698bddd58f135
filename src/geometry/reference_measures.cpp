#include "balloon/geometry/reference_measures.hpp"

#include <CGAL/Gmpq.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>

#include <array>
#include <vector>

#include "balloon/errors.hpp"
#include "geometry/cgal_mesh.hpp"

namespace balloon {

ReferenceMeasures cgal_reference_measures(const Vertices& V, const Faces& F, bool exact) {
  namespace PMP = CGAL::Polygon_mesh_processing;
  std::vector<cgal::Point> points;
  std::vector<std::array<int, 3>> polygons;
  cgal::to_soup(V, F, points, polygons);
  for (const auto& p : polygons)
    for (int i : p)
      if (i < 0 || static_cast<size_t>(i) >= points.size())
        throw InvalidInput("a face refers to vertex " + std::to_string(i) + " of " +
                           std::to_string(points.size()));
  if (!PMP::is_polygon_soup_a_polygon_mesh(polygons))
    throw InvalidInput("CGAL cannot hold these faces as a polygon mesh (non-manifold or "
                       "inconsistently oriented): validate and repair the mesh first");
  cgal::Mesh mesh;
  PMP::polygon_soup_to_polygon_mesh(points, polygons, mesh);

  ReferenceMeasures m;
  m.area = PMP::area(mesh);
  m.volume = CGAL::is_closed(mesh) ? PMP::volume(mesh) : 0.0;
  if (exact) {
    // Σ det[a; b; c] / 6 over faces, every product and sum exact.
    CGAL::Gmpq six_volume = 0;
    for (const auto& p : polygons) {
      const cgal::Point& a = points[p[0]];
      const cgal::Point& b = points[p[1]];
      const cgal::Point& c = points[p[2]];
      const CGAL::Gmpq ax = a.x(), ay = a.y(), az = a.z(), bx = b.x(), by = b.y(), bz = b.z(),
                       cx = c.x(), cy = c.y(), cz = c.z();
      six_volume += ax * (by * cz - bz * cy) - ay * (bx * cz - bz * cx) + az * (bx * cy - by * cx);
    }
    m.exact_volume = CGAL::to_double(six_volume / 6);
  }
  return m;
}

}  // namespace balloon
