#include "balloon/io/import.hpp"

#include <cmath>
#include <sstream>

#include "balloon/errors.hpp"
#include "balloon/geometry/repair.hpp"
#include "balloon/geometry/weld.hpp"

namespace balloon {
namespace {

/// What changed between two validations, as a phrase ("" if nothing got worse).
std::string worsened(const ValidationReport& a, const ValidationReport& b) {
  std::string out;
  auto add = [&out](long before, long after, const char* what) {
    if (after > before) {
      if (!out.empty()) out += ", ";
      out += std::to_string(after - before) + " more " + what;
    }
  };
  add(a.boundary_edges, b.boundary_edges, "boundary edges");
  add(a.non_manifold_edges, b.non_manifold_edges, "non-manifold edges");
  add(a.non_manifold_vertices, b.non_manifold_vertices, "pinched vertices");
  add(a.degenerate_faces, b.degenerate_faces, "degenerate faces");
  add(a.orientation_conflicts, b.orientation_conflicts, "orientation conflicts");
  return out;
}

}  // namespace

const char* repair_hint(DefectKind kind) {
  switch (kind) {
    case DefectKind::DegenerateFaces: return "--repair degenerate";
    case DefectKind::BoundaryEdges: return "--repair stitch (if the open borders coincide) or --weld-tolerance";
    case DefectKind::MultipleComponents: return "--keep-largest";
    case DefectKind::DuplicateVertices: return "--weld-tolerance";
    default: return nullptr;
  }
}

std::string ImportReport::describe() const {
  std::ostringstream s;
  s << printable(path) << " (" << printable(format) << ", read by " << reader << "): " << file_vertices << " vertices, "
    << file_polygons << " polygons";
  if (parts > 1) s << " in " << parts << " parts";
  s << "\n";
  for (const ImportStep& st : steps) s << "  " << st.name << ": " << st.detail << "\n";
  if (accepted()) {
    s << "  verdict: valid envelope (" << final.vertices << " vertices, " << final.faces
      << " faces, genus " << final.genus
      << (final.self_intersections_checked() ? ")" : "; self-intersections not checked)");
  } else {
    s << "  verdict: NOT a valid envelope";
    for (const Defect& d : final.defects) {
      s << "\n    - " << d.message;
      if (const char* opt = repair_hint(d.kind)) s << " [balloon can try: " << opt << "]";
    }
  }
  return s.str();
}

ImportResult import_soup(PolygonSoup soup, const std::string& name, const ImportOptions& options) {
  ImportResult out;
  ImportReport& rep = out.report;
  rep.path = name;
  rep.format = soup.format;
  rep.reader = soup.reader;
  rep.file_vertices = static_cast<long>(soup.V.rows());
  rep.file_polygons = static_cast<long>(soup.polygons.size());
  rep.skipped_elements = soup.skipped_elements;
  rep.parts = soup.parts;

  Vertices V = std::move(soup.V);
  Faces F = triangulate(V, soup.polygons, &rep.non_triangle_polygons);
  soup.polygons.clear();
  if (rep.non_triangle_polygons > 0)
    rep.steps.push_back({"triangulate", rep.non_triangle_polygons,
                         std::to_string(rep.non_triangle_polygons) +
                             " polygons with more than three corners split into triangles (" +
                             std::to_string(F.rows()) + " triangles)"});
  if (rep.skipped_elements > 0)
    rep.steps.push_back({"skip", rep.skipped_elements,
                         std::to_string(rep.skipped_elements) +
                             " points, lines or faces with fewer than three corners ignored"});

  ValidationOptions cheap;
  cheap.self_intersections = false;
  rep.as_stored = validate(V, F, cheap);

  if (options.weld && V.rows() > 0) {
    double tol = 0.0;
    if (options.weld_tolerance > 0.0) {
      const double diag = (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();
      tol = options.weld_tolerance * diag;
    }
    WeldResult w = weld_vertices(V, tol);
    if (w.merged > 0) {
      for (Eigen::Index f = 0; f < F.rows(); ++f)
        for (int k = 0; k < 3; ++k) F(f, k) = w.map[static_cast<size_t>(F(f, k))];
      V = std::move(w.V);
      ValidationReport after = validate(V, F, cheap);
      std::string detail = std::to_string(w.merged) + " vertices merged by position" +
                           (tol > 0 ? " (within " + std::to_string(tol) + " m)" : " (exact)") +
                           ", " + std::to_string(rep.file_vertices) + " -> " +
                           std::to_string(V.rows());
      // Blame the weld only where the file as stored was closed: welding an unshared soup (STL,
      // per-face normals) of course reveals the defects of the surface it describes.
      const std::string worse = worsened(rep.as_stored, after);
      if (!worse.empty()) {
        detail += rep.as_stored.closed
                      ? "; welding caused " + worse + " that the file as stored (closed) did not have"
                      : "; after welding: " + worse + " than in the file as stored";
      }
      rep.steps.push_back({"weld", w.merged, detail});
    }
  }
  if (const long unused = remove_unused_vertices(V, F); unused > 0)
    rep.steps.push_back({"remove_unused", unused, std::to_string(unused) + " vertices no face uses removed"});

  rep.welded = validate(V, F, cheap);
  ValidationReport cur = rep.welded;

  if (options.remove_degenerate && cur.degenerate_faces > 0) {
    const long n = remove_degenerate_faces(V, F);
    remove_unused_vertices(V, F);
    rep.steps.push_back({"remove_degenerate", n, std::to_string(n) + " degenerate or duplicate faces removed (CGAL repair_polygon_soup, remove_degenerate_faces)"});
    cur = validate(V, F, cheap);
  }
  if (options.stitch && cur.boundary_edges > 0) {
    if (cur.non_manifold_edges > 0 || cur.orientation_conflicts > 0) {
      rep.steps.push_back({"stitch", 0, "not attempted: stitching needs a manifold, consistently oriented surface"});
    } else {
      const long n = stitch_borders(V, F);
      remove_unused_vertices(V, F);
      cur = validate(V, F, cheap);
      rep.steps.push_back({"stitch", n, std::to_string(n) + " pairs of coincident boundary edges stitched (CGAL stitch_borders); " +
                                            std::to_string(cur.boundary_edges) + " boundary edges remain"});
    }
  }
  if (cur.closed && cur.orientation_conflicts == 0 && cur.inward_components > 0 &&
      cur.inward_components == cur.components) {
    flip_all_faces(F);
    rep.steps.push_back({"flip", static_cast<long>(F.rows()),
                         "the closed surface was wound inward (volume " + std::to_string(cur.signed_volume) +
                             "); every face flipped"});
    cur = validate(V, F, cheap);
  } else if (cur.closed && (cur.orientation_conflicts > 0 || cur.inward_components > 0)) {
    try {
      const long n = orient_outward(V, F);
      remove_unused_vertices(V, F);
      rep.steps.push_back({"orient", n, std::to_string(n) + " faces re-wound so the surface is consistent and outward "
                                        "(CGAL orient_polygon_soup + orient_to_bound_a_volume)"});
      cur = validate(V, F, cheap);
    } catch (const InvalidInput& e) {
      rep.steps.push_back({"orient", 0, std::string("not possible: ") + e.what()});
    }
  }
  if (options.keep_largest && cur.components > 1) {
    const long n = keep_largest_component(F);
    remove_unused_vertices(V, F);
    rep.steps.push_back({"keep_largest", n, std::to_string(n) + " smaller components dropped; the largest (" +
                                                std::to_string(F.rows()) + " faces) kept"});
  }

  ValidationOptions full;
  full.self_intersections = options.self_intersections;
  rep.final = validate(V, F, full);
  out.V = std::move(V);
  out.F = std::move(F);
  return out;
}

ImportResult import_mesh(const std::string& path, const ImportOptions& options) {
  return import_soup(read_mesh_file(path, options.reader, options.limits), path, options);
}

TriMesh load_envelope(const std::string& path, const ImportOptions& options, ImportReport* report) {
  ImportResult r = import_mesh(path, options);
  if (report) *report = r.report;
  if (!r.report.accepted()) throw InvalidInput(r.report.describe());
  return TriMesh(std::move(r.V), std::move(r.F));
}

}  // namespace balloon
