#include "balloon/geometry/validation.hpp"

#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <sstream>
#include <string>
#include <thread>

#include "balloon/errors.hpp"
#include "geometry/cgal_mesh.hpp"

namespace balloon {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;

/// Plain union-find with path halving.
struct DisjointSets {
  std::vector<int> parent;
  explicit DisjointSets(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int x) {
    while (parent[static_cast<size_t>(x)] != x) {
      parent[static_cast<size_t>(x)] = parent[static_cast<size_t>(parent[static_cast<size_t>(x)])];
      x = parent[static_cast<size_t>(x)];
    }
    return x;
  }
  void unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[static_cast<size_t>(std::max(a, b))] = std::min(a, b);
  }
};

std::string fmt_count(long n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

void add_defect(ValidationReport& r, DefectKind kind, long count, std::string message) {
  r.defects.push_back({kind, count, std::move(message)});
}

/// The sentences a user sees, one per defect kind, in DefectKind order.
void describe(ValidationReport& r) {
  r.defects.clear();
  if (r.faces == 0) {
    add_defect(r, DefectKind::Empty, 0,
               "the mesh has no faces: an envelope needs a closed, triangulated surface");
    return;
  }
  if (r.non_triangle_faces > 0)
    add_defect(r, DefectKind::NonTriangle, r.non_triangle_faces,
               fmt_count(r.non_triangle_faces, "polygon has", "polygons have") +
                   " more than three corners: triangulate the mesh (balloon's importer does it "
                   "for you)");
  if (r.duplicate_vertices > 0)
    add_defect(r, DefectKind::DuplicateVertices, r.duplicate_vertices,
               fmt_count(r.duplicate_vertices, "vertex sits", "vertices sit") +
                   " exactly on an earlier vertex: weld vertices by position so that "
                   "neighbouring faces share their corners");
  if (r.unused_vertices > 0)
    add_defect(r, DefectKind::UnusedVertices, r.unused_vertices,
               fmt_count(r.unused_vertices, "vertex belongs", "vertices belong") +
                   " to no face: remove the loose vertices");
  if (r.degenerate_faces > 0)
    add_defect(r, DefectKind::DegenerateFaces, r.degenerate_faces,
               fmt_count(r.degenerate_faces, "face has", "faces have") +
                   " zero area (collinear or repeated corners): remove or collapse the "
                   "degenerate faces");
  if (r.boundary_edges > 0)
    add_defect(r, DefectKind::BoundaryEdges, r.boundary_edges,
               fmt_count(r.boundary_edges, "boundary edge", "boundary edges") +
                   ": the surface is open (it has holes or unwelded seams) and cannot hold gas; "
                   "close the holes, or weld the seams if their vertices coincide");
  if (r.non_manifold_edges > 0)
    add_defect(r, DefectKind::NonManifoldEdges, r.non_manifold_edges,
               fmt_count(r.non_manifold_edges, "edge is", "edges are") +
                   " shared by three or more faces: the surface branches there; delete or "
                   "separate the extra faces");
  if (r.non_manifold_vertices > 0)
    add_defect(r, DefectKind::NonManifoldVertices, r.non_manifold_vertices,
               fmt_count(r.non_manifold_vertices, "vertex is", "vertices are") +
                   " pinched (pieces of surface meet only at that point): split the vertex or "
                   "pull the pieces apart");
  if (r.orientation_conflicts > 0)
    add_defect(r, DefectKind::OrientationConflicts, r.orientation_conflicts,
               fmt_count(r.orientation_conflicts, "edge is", "edges are") +
                   " used twice in the same direction: neighbouring faces are wound oppositely; "
                   "make the face winding consistent (recalculate normals outside)");
  if (r.inward_components > 0)
    add_defect(r, DefectKind::Inward, r.inward_components,
               std::string("the surface is wound inward (") +
                   (r.inward_components == 1 ? "it encloses"
                                             : fmt_count(r.inward_components, "piece encloses",
                                                         "pieces enclose")) +
                   " negative volume): flip every face so the normals point outward");
  if (r.self_intersecting_pairs > 0)
    add_defect(r, DefectKind::SelfIntersections, r.self_intersecting_pairs,
               fmt_count(r.self_intersecting_pairs, "pair", "pairs") +
                   " of faces intersect: the surface passes through itself and its volume is "
                   "not defined; remesh or separate the parts that cross");
  if (r.components > 1)
    add_defect(r, DefectKind::MultipleComponents, r.components,
               "the mesh has " + std::to_string(r.components) +
                   " separate pieces, but an envelope is one closed surface: keep one piece or "
                   "join them");
}

/// CGAL's self-intersection count (pairs of distinct faces). Builds a Surface_mesh from the soup
/// directly when it is a polygon mesh ("direct"), otherwise after CGAL's orient_polygon_soup,
/// which duplicates vertices at non-manifold places ("repaired").
long count_self_intersections(const Vertices& V, const Faces& F, bool parallel, std::string& mode) {
  std::vector<cgal::Point> points;
  std::vector<std::array<int, 3>> polygons;
  cgal::to_soup(V, F, points, polygons);
  // Faces that repeat a corner cannot enter a Surface_mesh; they are reported as degenerate.
  polygons.erase(std::remove_if(polygons.begin(), polygons.end(),
                                [](const std::array<int, 3>& p) {
                                  return p[0] == p[1] || p[1] == p[2] || p[2] == p[0];
                                }),
                 polygons.end());
  mode = "direct";
  if (polygons.size() != static_cast<size_t>(F.rows()) ||
      !PMP::is_polygon_soup_a_polygon_mesh(polygons)) {
    mode = "repaired";
    PMP::orient_polygon_soup(points, polygons);
  }
  cgal::Mesh mesh;
  PMP::polygon_soup_to_polygon_mesh(points, polygons, mesh);
  std::vector<std::pair<cgal::Mesh::Face_index, cgal::Mesh::Face_index>> pairs;
  if (parallel)
    PMP::self_intersections<CGAL::Parallel_if_available_tag>(mesh, std::back_inserter(pairs));
  else
    PMP::self_intersections<CGAL::Sequential_tag>(mesh, std::back_inserter(pairs));
  return std::count_if(pairs.begin(), pairs.end(),
                       [](const auto& p) { return p.first != p.second; });
}

}  // namespace

const char* defect_key(DefectKind kind) {
  switch (kind) {
    case DefectKind::Empty: return "empty";
    case DefectKind::NonTriangle: return "non_triangle_faces";
    case DefectKind::DuplicateVertices: return "duplicate_vertices";
    case DefectKind::UnusedVertices: return "unused_vertices";
    case DefectKind::DegenerateFaces: return "degenerate_faces";
    case DefectKind::BoundaryEdges: return "boundary_edges";
    case DefectKind::NonManifoldEdges: return "non_manifold_edges";
    case DefectKind::NonManifoldVertices: return "non_manifold_vertices";
    case DefectKind::OrientationConflicts: return "orientation_conflicts";
    case DefectKind::Inward: return "inward";
    case DefectKind::SelfIntersections: return "self_intersections";
    case DefectKind::MultipleComponents: return "multiple_components";
  }
  return "unknown";
}

bool ValidationReport::has(DefectKind kind) const {
  return std::any_of(defects.begin(), defects.end(),
                     [kind](const Defect& d) { return d.kind == kind; });
}

std::string ValidationReport::summary() const {
  if (defects.empty())
    return self_intersections_checked() ? "valid envelope"
                                        : "valid envelope (self-intersections not checked)";
  std::string s;
  for (const Defect& d : defects) {
    if (!s.empty()) s += "; ";
    s += d.message;
  }
  return s;
}

ValidationReport validate(const Vertices& V, const Faces& F, const ValidationOptions& options) {
  require_index_valid(V, F);
  ValidationReport r;
  const auto nv = static_cast<size_t>(V.rows());
  const auto nf = static_cast<size_t>(F.rows());
  r.vertices = static_cast<long>(nv);
  r.faces = static_cast<long>(nf);
  r.self_intersecting_pairs = options.self_intersections ? 0 : -1;  // -1: not checked
  if (nf == 0) {
    r.unused_vertices = r.vertices;
    describe(r);
    return r;
  }

  // Duplicate vertices: sort by position, count each vertex equal to an earlier one.
  {
    std::vector<int> order(nv);
    std::iota(order.begin(), order.end(), 0);
    auto less = [&V](int a, int b) {
      for (int k = 0; k < 3; ++k)
        if (V(a, k) != V(b, k)) return V(a, k) < V(b, k);
      return false;
    };
    std::sort(order.begin(), order.end(), less);
    for (size_t i = 1; i < nv; ++i)
      if (!less(order[i - 1], order[i])) ++r.duplicate_vertices;
  }

  // Unused vertices and degenerate faces (CGAL's exact collinearity predicate).
  // Faces that repeat a corner ("collapsed", e.g. after welding a sliver) are degenerate; their
  // remaining edges still count, as they do in CGAL's polygon-soup view.
  std::vector<char> used(nv, 0);
  for (size_t f = 0; f < nf; ++f) {
    const int a = F(f, 0), b = F(f, 1), c = F(f, 2);
    used[a] = used[b] = used[c] = 1;
    const bool collapsed = a == b || b == c || c == a;
    if (collapsed || CGAL::collinear(cgal::Point(V(a, 0), V(a, 1), V(a, 2)),
                                    cgal::Point(V(b, 0), V(b, 1), V(b, 2)),
                                    cgal::Point(V(c, 0), V(c, 1), V(c, 2))))
      ++r.degenerate_faces;
  }
  r.unused_vertices = static_cast<long>(std::count(used.begin(), used.end(), 0));

  // Edges: directed corner records grouped by undirected key.
  struct Corner {
    int lo, hi;
    int face, k;   // edge from corner k to corner k+1 of face
    bool forward;  // lo -> hi in the face's winding
  };
  std::vector<Corner> half;
  half.reserve(nf * 3);
  for (size_t f = 0; f < nf; ++f) {
    for (int k = 0; k < 3; ++k) {
      const int i = F(f, k), j = F(f, (k + 1) % 3);
      if (i == j) continue;
      half.push_back({std::min(i, j), std::max(i, j), static_cast<int>(f), k, i < j});
    }
  }
  std::sort(half.begin(), half.end(), [](const Corner& x, const Corner& y) {
    return x.lo != y.lo ? x.lo < y.lo : (x.hi != y.hi ? x.hi < y.hi : x.face < y.face);
  });

  DisjointSets face_sets(nf);        // components: faces joined across shared edges
  DisjointSets corner_sets(nf * 3);  // corners of one vertex joined across shared edges
  auto corner_of = [&F](int face, int vertex) {
    for (int k = 0; k < 3; ++k)
      if (F(face, k) == vertex) return face * 3 + k;
    return face * 3;
  };
  for (size_t g = 0; g < half.size();) {
    size_t h = g;
    while (h < half.size() && half[h].lo == half[g].lo && half[h].hi == half[g].hi) ++h;
    const size_t uses = h - g;
    ++r.edges;
    if (uses == 1) ++r.boundary_edges;
    if (uses >= 3) ++r.non_manifold_edges;
    if (uses == 2 && half[g].forward == half[g + 1].forward) ++r.orientation_conflicts;
    for (size_t x = g + 1; x < h; ++x) face_sets.unite(half[g].face, half[x].face);
    for (size_t x = g + 1; x < h; ++x) {
      for (int vtx : {half[g].lo, half[g].hi})
        corner_sets.unite(corner_of(half[g].face, vtx), corner_of(half[x].face, vtx));
    }
    g = h;
  }

  // Pinched vertices: the corners of one vertex fall into more than one fan.
  {
    std::vector<int> first_root(nv, -1);
    std::vector<char> pinched(nv, 0);
    for (size_t f = 0; f < nf; ++f) {
      for (int k = 0; k < 3; ++k) {
        const int v = F(f, k);
        if (corner_of(static_cast<int>(f), v) != static_cast<int>(f) * 3 + k) continue;
        const int root = corner_sets.find(static_cast<int>(f) * 3 + k);
        if (first_root[v] < 0) first_root[v] = root;
        else if (first_root[v] != root) pinched[v] = 1;
      }
    }
    r.non_manifold_vertices = static_cast<long>(std::count(pinched.begin(), pinched.end(), 1));
  }

  // Components.
  std::vector<int> component(nf, 0);
  {
    std::vector<int> label(nf, -1);
    for (size_t f = 0; f < nf; ++f) {
      const int root = face_sets.find(static_cast<int>(f));
      if (label[root] < 0) label[root] = static_cast<int>(r.components++);
      component[f] = label[root];
    }
  }

  r.closed = r.boundary_edges == 0 && r.non_manifold_edges == 0;
  r.manifold = r.non_manifold_edges == 0 && r.non_manifold_vertices == 0;
  r.consistently_oriented = r.orientation_conflicts == 0 && r.non_manifold_edges == 0;

  // Signed volume per component, each relative to its own vertex centroid.
  {
    const auto nc = static_cast<size_t>(r.components);
    std::vector<Eigen::Vector3d> ref(nc, Eigen::Vector3d::Zero());
    std::vector<double> count(nc, 0.0), six_volume(nc, 0.0);
    for (size_t f = 0; f < nf; ++f) {
      for (int k = 0; k < 3; ++k) ref[component[f]] += V.row(F(f, k)).transpose();
      count[component[f]] += 3;
    }
    for (size_t c = 0; c < nc; ++c) ref[c] /= count[c];
    const Eigen::Vector3d whole_ref = V.colwise().sum().transpose() / static_cast<double>(nv);
    double whole = 0;
    for (size_t f = 0; f < nf; ++f) {
      const Eigen::Vector3d a = V.row(F(f, 0)).transpose(), b = V.row(F(f, 1)).transpose(),
                            c = V.row(F(f, 2)).transpose();
      const Eigen::Vector3d& o = ref[component[f]];
      six_volume[component[f]] += (a - o).cross(b - o).dot(c - o);
      whole += (a - whole_ref).cross(b - whole_ref).dot(c - whole_ref);
    }
    r.signed_volume = whole / 6.0;
    if (r.closed && r.consistently_oriented) {
      r.inward_components =
          static_cast<long>(std::count_if(six_volume.begin(), six_volume.end(),
                                          [](double v) { return v < 0.0; }));
      r.outward = r.inward_components == 0 &&
                  std::all_of(six_volume.begin(), six_volume.end(),
                              [](double v) { return v > 0.0; });
    }
  }

  // Genus from the Euler characteristic of a closed manifold: chi = V - E + F = 2 (C - g).
  if (r.closed && r.manifold) {
    const long chi = (r.vertices - r.unused_vertices) - r.edges + r.faces;
    r.genus = static_cast<int>((2 * r.components - chi) / 2);
  }

  if (options.self_intersections) r.self_intersecting_pairs = count_self_intersections(
        V, F,
        options.threads == ValidationOptions::Threads::Parallel ||
            (options.threads == ValidationOptions::Threads::Auto &&
             std::thread::hardware_concurrency() >= 4),
        r.mode);

  describe(r);
  return r;
}

ValidationReport validate(const Vertices& V, const std::vector<std::vector<int>>& polygons,
                          const ValidationOptions& options) {
  long non_triangles = 0, too_small = 0;
  std::vector<std::array<int, 3>> tris;
  for (size_t p = 0; p < polygons.size(); ++p) {
    const auto& poly = polygons[p];
    for (int idx : poly) {
      if (idx < 0 || idx >= V.rows())
        throw InvalidInput("polygon " + std::to_string(p) + " refers to vertex " +
                           std::to_string(idx) + ", but there are only " +
                           std::to_string(V.rows()) + " vertices");
    }
    if (poly.size() < 3) {
      ++too_small;
      continue;
    }
    if (poly.size() > 3) ++non_triangles;
    for (size_t k = 1; k + 1 < poly.size(); ++k) tris.push_back({poly[0], poly[k], poly[k + 1]});
  }
  Faces F(static_cast<Eigen::Index>(tris.size()), 3);
  for (size_t t = 0; t < tris.size(); ++t) F.row(static_cast<Eigen::Index>(t)) << tris[t][0], tris[t][1], tris[t][2];
  ValidationReport r = validate(V, F, options);
  r.non_triangle_faces = non_triangles;
  r.degenerate_faces += too_small;
  describe(r);
  return r;
}

}  // namespace balloon
