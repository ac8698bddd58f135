#include "balloon/io/check_report.hpp"

#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>

#include "balloon/errors.hpp"
#include "balloon/geometry/icosphere.hpp"

namespace balloon {
namespace {

nlohmann::json counts_json(const ValidationReport& report) {
  nlohmann::json counts;
  counts["vertices"] = report.vertices;
  counts["faces"] = report.faces;
  counts["edges"] = report.edges;
  counts["components"] = report.components;
  counts["non_triangle_faces"] = report.non_triangle_faces;
  counts["duplicate_vertices"] = report.duplicate_vertices;
  counts["unused_vertices"] = report.unused_vertices;
  counts["degenerate_faces"] = report.degenerate_faces;
  counts["boundary_edges"] = report.boundary_edges;
  counts["non_manifold_edges"] = report.non_manifold_edges;
  counts["non_manifold_vertices"] = report.non_manifold_vertices;
  counts["orientation_conflicts"] = report.orientation_conflicts;
  counts["inward_components"] = report.inward_components;
  // null, not -1, where the self-intersection test did not run.
  counts["self_intersecting_pairs"] = report.self_intersections_checked()
                                          ? nlohmann::json(report.self_intersecting_pairs)
                                          : nlohmann::json(nullptr);
  return counts;
}

}  // namespace

std::string check_verdict(const ValidationReport& report) {
  const char* unchecked = report.self_intersections_checked() ? "" : "self-intersections not checked";
  if (report.is_valid_envelope())
    return report.self_intersections_checked() ? "valid envelope"
                                               : std::string("valid envelope (") + unchecked + ")";
  std::string s = "NOT a valid envelope (" + std::to_string(report.defects.size()) + " defect kinds";
  if (!report.self_intersections_checked()) s += std::string("; ") + unchecked;
  return s + ")";
}

CheckResult check_mesh(const std::string& mesh, const CheckOptions& options) {
  using Clock = std::chrono::steady_clock;
  auto secs = [](Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); };
  CheckResult r;
  r.mesh = mesh;
  r.radius = options.radius;
  const auto t0 = Clock::now();
  const int level = icosphere_spec_level(mesh);
  r.from_file = level < 0;
  Vertices V;
  Faces F;
  if (!r.from_file) {
    const TriMesh ico = icosphere(level, options.radius);
    V = ico.V();
    F = ico.F();
  } else {
    ImportOptions opt;
    opt.weld = options.weld;
    opt.weld_tolerance = options.weld_tolerance;
    opt.keep_largest = options.keep_largest;
    opt.limits.max_faces = options.max_faces;
    opt.self_intersections = false;  // run below, timed on its own
    for (const std::string& name : options.repairs) {
      if (name == "degenerate") opt.remove_degenerate = true;
      else if (name == "stitch") opt.stitch = true;
      else if (name == "all") opt.remove_degenerate = opt.stitch = true;
      else throw InvalidInput("--repair takes degenerate, stitch or all, not '" + printable(name, 40) + "'");
    }
    opt.reader = options.reader;
    ImportResult imported = import_mesh(mesh, opt);
    V = std::move(imported.V);
    F = std::move(imported.F);
    r.import = std::move(imported.report);
  }
  const auto t1 = Clock::now();
  ValidationOptions vopt;
  vopt.self_intersections = options.self_intersections;
  vopt.threads = options.threads;
  r.report = validate(V, F, vopt);
  const auto t2 = Clock::now();
  r.measures = measure(V, F);
  const auto t3 = Clock::now();
  r.has_reference = r.report.closed && r.report.consistently_oriented && r.report.manifold;
  if (r.has_reference) r.reference = cgal_reference_measures(V, F, /*exact=*/true);
  const auto t4 = Clock::now();
  r.load_seconds = secs(t0, t1);
  r.validate_seconds = secs(t1, t2);
  r.measure_seconds = secs(t2, t3);
  r.reference_seconds = secs(t3, t4);
  return r;
}

std::string check_report_json(const CheckResult& r) {
  const ValidationReport& report = r.report;
  const MeshMeasures& ours = r.measures;
  const double pi = 3.14159265358979323846;
  const double sphere_volume = 4.0 / 3.0 * pi * r.radius * r.radius * r.radius;
  const double sphere_area = 4.0 * pi * r.radius * r.radius;
  nlohmann::json j;
  j["mesh"] = r.mesh;
  // "valid": no defect among the checks that ran; "self_intersections_checked" says whether
  // those included CGAL's self-intersection test (false with --no-self-intersections).
  j["valid"] = report.is_valid_envelope();
  j["self_intersections_checked"] = report.self_intersections_checked();
  j["verdict"] = check_verdict(report);
  j["vertices"] = report.vertices;
  j["faces"] = report.faces;
  j["edges"] = report.edges;
  j["components"] = report.components;
  j["genus"] = report.genus;
  j["closed"] = report.closed;
  j["manifold"] = report.manifold;
  j["consistently_oriented"] = report.consistently_oriented;
  j["outward"] = report.outward;
  j["mode"] = report.mode;
  j["counts"] = counts_json(report);
  j["defects"] = nlohmann::json::array();
  for (const Defect& d : report.defects)
    j["defects"].push_back({{"kind", defect_key(d.kind)}, {"count", d.count}, {"message", d.message}});
  j["measures"] = {{"volume", ours.volume},
                   {"area", ours.area},
                   {"centroid", {ours.centroid.x(), ours.centroid.y(), ours.centroid.z()}},
                   {"area_vector_norm", ours.area_vector.norm()}};
  if (r.has_reference)
    j["cgal"] = {{"volume", r.reference.volume}, {"area", r.reference.area}, {"exact_volume", r.reference.exact_volume}};
  if (r.from_file) {
    const ImportReport& ir = r.import;
    nlohmann::json steps = nlohmann::json::array();
    for (const ImportStep& st : ir.steps) steps.push_back({{"step", st.name}, {"count", st.count}, {"detail", st.detail}});
    j["import"] = {{"format", ir.format},
                   {"reader", ir.reader},
                   {"file_vertices", ir.file_vertices},
                   {"file_polygons", ir.file_polygons},
                   {"non_triangle_polygons", ir.non_triangle_polygons},
                   {"parts", ir.parts},
                   {"steps", steps},
                   {"as_stored", counts_json(ir.as_stored)},
                   {"welded", counts_json(ir.welded)}};
  } else {
    j["sphere"] = {{"radius", r.radius},
                   {"volume", sphere_volume},
                   {"area", sphere_area},
                   {"volume_error", (ours.volume - sphere_volume) / sphere_volume},
                   {"area_error", (ours.area - sphere_area) / sphere_area}};
  }
  j["seconds"] = {{"load", r.load_seconds},
                  {"validate", r.validate_seconds},
                  {"measure", r.measure_seconds},
                  {"cgal_reference", r.reference_seconds}};
  // ASCII (\u escapes), and invalid UTF-8 from a file replaced: safe on a terminal.
  return j.dump(2, ' ', true, nlohmann::json::error_handler_t::replace);
}

}  // namespace balloon
