// CGAL's verdict on a mesh, asked through CGAL's own algorithms only (see the header): the
// reference the tests hold validate() against. Nothing here is shared with validation.cpp.

#include "balloon/geometry/reference_validation.hpp"

#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polygon_mesh_processing/shape_predicates.h>
#include <CGAL/boost/graph/helpers.h>

#include <cmath>
#include <cstddef>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "balloon/errors.hpp"
#include "geometry/cgal_mesh.hpp"

namespace balloon {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using Polygon = std::vector<std::size_t>;
using Points = std::vector<cgal::Point>;
using Polygons = std::vector<Polygon>;

/// Collects what CGAL's polygon-soup orienter reports (PMPPolygonSoupOrientationVisitor).
struct OrientationRecord {
  std::set<std::pair<std::size_t, std::size_t>> non_manifold_edges;
  std::set<std::size_t> non_manifold_vertices;
  std::set<std::size_t> reversed;
};

struct RecordingVisitor : PMP::Default_orientation_visitor {
  explicit RecordingVisitor(OrientationRecord* r) : record(r) {}
  OrientationRecord* record;
  void non_manifold_edge(std::size_t a, std::size_t b, std::size_t) {
    record->non_manifold_edges.insert({std::min(a, b), std::max(a, b)});
  }
  void non_manifold_vertex(std::size_t v, std::size_t) { record->non_manifold_vertices.insert(v); }
  void polygon_orientation_reversed(std::size_t p) { record->reversed.insert(p); }
};

}  // namespace

ReferenceVerdict cgal_reference_verdict(const Vertices& V,
                                        const std::vector<std::vector<int>>& input,
                                        bool self_intersections) {
  ReferenceVerdict r;
  r.points = static_cast<long>(V.rows());
  r.polygons = static_cast<long>(input.size());
  Points points;
  points.reserve(static_cast<std::size_t>(V.rows()));
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(V(i, k)))
        throw InvalidInput("vertex " + std::to_string(i) + " has a coordinate that is not finite");
    points.emplace_back(V(i, 0), V(i, 1), V(i, 2));
  }
  Polygons polygons;
  polygons.reserve(input.size());
  for (std::size_t p = 0; p < input.size(); ++p) {
    Polygon poly;
    std::set<int> seen;
    for (int idx : input[p]) {
      if (idx < 0 || idx >= V.rows())
        throw InvalidInput("polygon " + std::to_string(p) + " refers to vertex " +
                           std::to_string(idx) + ", but there are only " +
                           std::to_string(V.rows()) + " vertices");
      seen.insert(idx);
      poly.push_back(static_cast<std::size_t>(idx));
    }
    if (poly.size() < 3 || seen.size() != poly.size()) {
      ++r.dropped_polygons;
      continue;
    }
    polygons.push_back(std::move(poly));
  }

  // The soup.
  {
    Points p = points;
    Polygons q = polygons;
    r.duplicate_points = static_cast<long>(PMP::merge_duplicate_points_in_polygon_soup(p, q));
  }
  {
    Points p = points;
    Polygons q = polygons;
    r.isolated_points = static_cast<long>(PMP::remove_isolated_points_in_polygon_soup(p, q));
  }
  r.soup_is_polygon_mesh = PMP::is_polygon_soup_a_polygon_mesh(polygons);

  // CGAL's orienter, step by step as orient_polygon_soup runs it, so that the edges it marks
  // (non-manifold, or cut for want of a compatible orientation) can be counted.
  Points oriented_points = points;
  Polygons oriented = polygons;
  OrientationRecord record;
  {
    RecordingVisitor visitor(&record);
    PMP::internal::Polygon_soup_orienter<Points, Polygons, RecordingVisitor> orienter(
        oriented_points, oriented, visitor);
    orienter.fill_edge_map();
    const std::size_t marked_before = orienter.marked_edges.size();
    orienter.orient();
    r.orientation_cut_edges = static_cast<long>(orienter.marked_edges.size() - marked_before);
    orienter.duplicate_singular_vertices();
  }
  r.non_manifold_edges = static_cast<long>(record.non_manifold_edges.size());
  r.non_manifold_vertices = static_cast<long>(record.non_manifold_vertices.size());
  r.reversed_polygons = static_cast<long>(record.reversed.size());
  r.oriented_without_duplication = oriented_points.size() == points.size();

  // The Surface_mesh.
  cgal::Mesh mesh;
  if (r.soup_is_polygon_mesh) {
    r.mode = "direct";
    PMP::polygon_soup_to_polygon_mesh(points, polygons, mesh);
  } else {
    r.mode = r.oriented_without_duplication ? "oriented" : "duplicated";
    if (!PMP::is_polygon_soup_a_polygon_mesh(oriented)) {
      r.mode = "none";  // CGAL could not make a polygon mesh of it: no mesh-level answers
      return r;
    }
    PMP::polygon_soup_to_polygon_mesh(oriented_points, oriented, mesh);
  }
  r.triangle_mesh = CGAL::is_triangle_mesh(mesh);
  r.closed = CGAL::is_closed(mesh);
  for (auto v : mesh.vertices())
    if (!mesh.is_isolated(v)) ++r.mesh_vertices;
  r.mesh_edges = static_cast<long>(mesh.number_of_edges());
  r.mesh_faces = static_cast<long>(mesh.number_of_faces());
  for (auto e : mesh.edges())
    if (CGAL::is_border(e, mesh)) ++r.border_edges;
  auto component_of = mesh.add_property_map<cgal::Mesh::Face_index, std::size_t>("f:cc", 0).first;
  r.components = static_cast<long>(PMP::connected_components(mesh, component_of));
  if (r.closed) {
    const long chi = r.mesh_vertices - r.mesh_edges + r.mesh_faces;
    r.genus = static_cast<int>((2 * r.components - chi) / 2);
  }
  if (r.triangle_mesh) {
    long degenerate = r.dropped_polygons;
    for (auto f : mesh.faces())
      if (PMP::is_degenerate_triangle_face(f, mesh)) ++degenerate;
    r.degenerate_faces = degenerate;
  }
  if (self_intersections && r.triangle_mesh) r.self_intersects = PMP::does_self_intersect(mesh);

  // is_outward_oriented needs a closed triangle mesh free from self-intersections: ask it per
  // component, and only of components that do not self-intersect.
  if (r.mode == "direct" && r.closed && r.triangle_mesh && r.self_intersects.has_value() &&
      mesh.number_of_faces() > 0) {
    std::vector<cgal::Mesh> parts;
    PMP::split_connected_components(mesh, parts);
    bool answerable = true;
    if (*r.self_intersects)
      for (const cgal::Mesh& part : parts)
        if (PMP::does_self_intersect(part)) answerable = false;
    if (answerable) {
      long inward = 0;
      for (const cgal::Mesh& part : parts)
        if (!PMP::is_outward_oriented(part)) ++inward;
      r.inward_components = inward;
      r.outward = inward == 0;
    }
    if (!*r.self_intersects) r.bounds_volume = PMP::does_bound_a_volume(mesh);
  }
  return r;
}

ReferenceVerdict cgal_reference_verdict(const Vertices& V, const Faces& F,
                                        bool self_intersections) {
  std::vector<std::vector<int>> polygons(static_cast<std::size_t>(F.rows()));
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    polygons[static_cast<std::size_t>(f)] = {F(f, 0), F(f, 1), F(f, 2)};
  return cgal_reference_verdict(V, polygons, self_intersections);
}

}  // namespace balloon
