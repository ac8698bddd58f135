// `balloon check MESH|icosphere:LEVEL`: validate an envelope and print our measures next to CGAL's.

#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "balloon/errors.hpp"
#include "balloon/geometry/icosphere.hpp"
#include "balloon/geometry/measures.hpp"
#include "balloon/geometry/reference_measures.hpp"
#include "balloon/geometry/validation.hpp"
#include "balloon/io/import.hpp"
#include "cli/commands.hpp"

namespace balloon::cli {
namespace {

struct CheckArgs {
  std::string mesh = "icosphere:3";
  double radius = 1.0;
  bool json = false;
  bool no_self_intersections = false;
  bool no_weld = false;
  bool sequential = false;
  bool parallel = false;
  double weld_tolerance = 0.0;
  std::vector<std::string> repairs;
  bool keep_largest = false;
  std::string reader = "auto";
  long max_faces = 20'000'000;
};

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

double rel_diff(double a, double b) {
  const double scale = std::max(std::abs(a), std::abs(b));
  return scale == 0.0 ? 0.0 : std::abs(a - b) / scale;
}

std::string yes_no(bool b) { return b ? "yes" : "no"; }

/// The one-line verdict: never claims the full check when self-intersections were skipped.
std::string verdict_line(const ValidationReport& report) {
  const char* unchecked = report.self_intersections_checked() ? "" : "self-intersections not checked";
  if (report.is_valid_envelope())
    return report.self_intersections_checked() ? "valid envelope"
                                               : std::string("valid envelope (") + unchecked + ")";
  std::string s = "NOT a valid envelope (" + std::to_string(report.defects.size()) + " defect kinds";
  if (!report.self_intersections_checked()) s += std::string("; ") + unchecked;
  return s + ")";
}

int run_check(const CheckArgs& args) {
  const auto t0 = std::chrono::steady_clock::now();
  const int level = icosphere_spec_level(args.mesh);
  Vertices V;
  Faces F;
  ImportReport import_report;
  const bool from_file = level < 0;
  if (!from_file) {
    const TriMesh ico = icosphere(level, args.radius);
    V = ico.V();
    F = ico.F();
  } else {
    ImportOptions opt;
    opt.weld = !args.no_weld;
    opt.weld_tolerance = args.weld_tolerance;
    opt.keep_largest = args.keep_largest;
    opt.limits.max_faces = args.max_faces;
    opt.self_intersections = false;  // run below, timed on its own
    for (const std::string& r : args.repairs) {
      if (r == "degenerate") opt.remove_degenerate = true;
      else if (r == "stitch") opt.stitch = true;
      else if (r == "all") opt.remove_degenerate = opt.stitch = true;
      else throw InvalidInput("--repair takes degenerate, stitch or all, not '" + printable(r, 40) + "'");
    }
    opt.reader = args.reader == "native" ? MeshReader::Native
                 : args.reader == "assimp" ? MeshReader::Assimp
                                           : MeshReader::Auto;
    ImportResult imported = import_mesh(args.mesh, opt);
    V = std::move(imported.V);
    F = std::move(imported.F);
    import_report = std::move(imported.report);
  }
  const auto t1 = std::chrono::steady_clock::now();
  ValidationOptions vopt;
  vopt.self_intersections = !args.no_self_intersections;
  if (args.sequential) vopt.threads = ValidationOptions::Threads::Sequential;
  if (args.parallel) vopt.threads = ValidationOptions::Threads::Parallel;
  const ValidationReport report = validate(V, F, vopt);
  const auto t2 = std::chrono::steady_clock::now();
  const MeshMeasures ours = measure(V, F);
  const auto t3 = std::chrono::steady_clock::now();
  const bool can_reference = report.closed && report.consistently_oriented && report.manifold;
  ReferenceMeasures ref;
  if (can_reference) ref = cgal_reference_measures(V, F, /*exact=*/true);
  const auto t4 = std::chrono::steady_clock::now();
  auto secs = [](auto a, auto b) { return std::chrono::duration<double>(b - a).count(); };

  const double pi = 3.14159265358979323846;
  const double r = args.radius;
  const double sphere_volume = 4.0 / 3.0 * pi * r * r * r;
  const double sphere_area = 4.0 * pi * r * r;
  const double closure = ours.area_vector.norm() / std::max(ours.area, 1e-300);

  if (args.json) {
    nlohmann::json j;
    j["mesh"] = args.mesh;
    // "valid": no defect among the checks that ran; "self_intersections_checked" says whether
    // those included CGAL's self-intersection test (false with --no-self-intersections).
    j["valid"] = report.is_valid_envelope();
    j["self_intersections_checked"] = report.self_intersections_checked();
    j["verdict"] = verdict_line(report);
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
    if (can_reference)
      j["cgal"] = {{"volume", ref.volume}, {"area", ref.area}, {"exact_volume", ref.exact_volume}};
    if (from_file) {
      nlohmann::json steps = nlohmann::json::array();
      for (const ImportStep& st : import_report.steps)
        steps.push_back({{"step", st.name}, {"count", st.count}, {"detail", st.detail}});
      j["import"] = {{"format", import_report.format},
                     {"reader", import_report.reader},
                     {"file_vertices", import_report.file_vertices},
                     {"file_polygons", import_report.file_polygons},
                     {"non_triangle_polygons", import_report.non_triangle_polygons},
                     {"parts", import_report.parts},
                     {"steps", steps},
                     {"as_stored", counts_json(import_report.as_stored)},
                     {"welded", counts_json(import_report.welded)}};
    } else {
      j["sphere"] = {{"radius", r},
                   {"volume", sphere_volume},
                   {"area", sphere_area},
                   {"volume_error", (ours.volume - sphere_volume) / sphere_volume},
                   {"area_error", (ours.area - sphere_area) / sphere_area}};
    }
    j["seconds"] = {{"load", secs(t0, t1)}, {"validate", secs(t1, t2)},
                    {"measure", secs(t2, t3)}, {"cgal_reference", secs(t3, t4)}};
    std::cout << j.dump(2, ' ', true, nlohmann::json::error_handler_t::replace) << "\n";  // ASCII: safe on a terminal
    return report.is_valid_envelope() ? kOk : kInvalidMesh;
  }

  if (from_file) {
    std::printf("envelope   %s (%s, read by %s): %ld vertices, %ld polygons", printable(args.mesh).c_str(),
                printable(import_report.format).c_str(), import_report.reader.c_str(),
                import_report.file_vertices, import_report.file_polygons);
    if (import_report.parts > 1) std::printf(" in %d parts", import_report.parts);
    std::printf("\n");
    for (const ImportStep& st : import_report.steps)
      std::printf("import     %s: %s\n", st.name.c_str(), st.detail.c_str());
  } else {
    std::printf("envelope   %s (radius %g m)\n", printable(args.mesh).c_str(), r);
  }
  std::printf("size       %ld vertices, %ld faces, %ld edges, %ld component(s), genus %d\n",
              report.vertices, report.faces, report.edges, report.components, report.genus);
  const std::string pairs = report.self_intersections_checked()
                                ? std::to_string(report.self_intersecting_pairs)
                                : std::string("not checked");
  std::printf("checks     closed %s | manifold %s | consistently oriented %s | outward %s | "
              "self-intersecting pairs %s | degenerate faces %ld\n",
              yes_no(report.closed).c_str(), yes_no(report.manifold).c_str(),
              yes_no(report.consistently_oriented).c_str(), yes_no(report.outward).c_str(),
              pairs.c_str(), report.degenerate_faces);
  if (report.is_valid_envelope()) {
    std::printf("verdict    %s\n", verdict_line(report).c_str());
  } else {
    std::printf("verdict    %s:\n", verdict_line(report).c_str());
    for (const Defect& d : report.defects) std::printf("  - %s\n", d.message.c_str());
    if (from_file)
      for (const Defect& d : report.defects)
        if (const char* hint = repair_hint(d.kind)) std::printf("  try: %s\n", hint);
  }
  std::printf("\n%-16s %22s %22s %12s\n", "measure", "balloon", "CGAL", "rel. diff");
  if (can_reference) {
    std::printf("%-16s %22.15g %22.15g %12.2e\n", "volume [m^3]", ours.volume, ref.volume,
                rel_diff(ours.volume, ref.volume));
    std::printf("%-16s %22s %22.15g %12.2e\n", "  exact (GMP)", "", ref.exact_volume,
                rel_diff(ours.volume, ref.exact_volume));
    std::printf("%-16s %22.15g %22.15g %12.2e\n", "area [m^2]", ours.area, ref.area,
                rel_diff(ours.area, ref.area));
  } else {
    std::printf("%-16s %22.15g %22s\n", "volume [m^3]", ours.volume, "(not a closed manifold)");
    std::printf("%-16s %22.15g\n", "area [m^2]", ours.area);
  }
  std::printf("%-16s %22.3e   (|sum A_f n_f| / area; 0 for a closed surface)\n", "closure",
              closure);
  if (!from_file)
    std::printf("\nagainst the sphere of radius %g: volume error %+.3e, area error %+.3e\n", r,
                (ours.volume - sphere_volume) / sphere_volume, (ours.area - sphere_area) / sphere_area);
  std::printf("time       load %.3f s, validate %.3f s, measure %.6f s, CGAL reference %.3f s\n",
              secs(t0, t1), secs(t1, t2), secs(t2, t3), secs(t3, t4));
  return report.is_valid_envelope() ? kOk : kInvalidMesh;
}

}  // namespace

void add_check_command(CLI::App& app, std::function<int()>& run) {
  auto args = std::make_shared<CheckArgs>();
  CLI::App* cmd = app.add_subcommand(
      "check", "Validate an envelope mesh and compare our volume and area with CGAL's");
  cmd->footer(
      "Exit status: 0 when no defect was found (with --no-self-intersections: none among the "
      "checks that ran, and the verdict says \"self-intersections not checked\"), 1 for a mesh "
      "with defects, 2 for bad arguments or an unreadable file.");
  cmd->add_option("mesh", args->mesh,
                  "Mesh file (OBJ, PLY, STL, OFF natively; glTF/GLB and the rest through assimp), "
                  "or icosphere:LEVEL (0..6)")
      ->capture_default_str();
  cmd->add_option("--radius", args->radius, "Radius of an icosphere, m")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--json", args->json, "Print the report as JSON");
  auto* seq = cmd->add_flag("--sequential", args->sequential,
                            "Run the self-intersection test on one core");
  cmd->add_flag("--parallel", args->parallel,
                "Run the self-intersection test on all cores with TBB (default: only with 4+ "
                "hardware threads, where it pays)")
      ->excludes(seq);
  cmd->add_flag("--no-weld", args->no_weld, "Do not weld vertices by position (see the file as stored)");
  cmd->add_option("--weld-tolerance", args->weld_tolerance,
                  "Weld vertices closer than this fraction of the bounding-box diagonal (0 = exact)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--repair", args->repairs, "Explicit CGAL repairs: degenerate, stitch, all")
      ->delimiter(',');
  cmd->add_option("--max-faces", args->max_faces, "Refuse files with more faces than this")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--keep-largest", args->keep_largest, "Keep only the largest connected component");
  cmd->add_option("--reader", args->reader, "Mesh reader: auto, native, assimp")
      ->check(CLI::IsMember({"auto", "native", "assimp"}))
      ->capture_default_str();
  cmd->add_flag("--no-self-intersections", args->no_self_intersections,
                "Skip CGAL's self-intersection test (the costly check). The verdict then says "
                "\"self-intersections not checked\"; in --json, self_intersections_checked is "
                "false and counts.self_intersecting_pairs null. The exit status is still 0 when "
                "no other defect is found");
  cmd->callback([args, &run] { run = [args] { return run_check(*args); }; });
}

}  // namespace balloon::cli
