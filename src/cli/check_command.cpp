// `balloon check MESH|icosphere:LEVEL`: validate an envelope and print our measures next to CGAL's.

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "balloon/errors.hpp"
#include "balloon/io/check_report.hpp"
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

double rel_diff(double a, double b) {
  const double scale = std::max(std::abs(a), std::abs(b));
  return scale == 0.0 ? 0.0 : std::abs(a - b) / scale;
}

std::string yes_no(bool b) { return b ? "yes" : "no"; }

int run_check(const CheckArgs& args) {
  CheckOptions opt;
  opt.radius = args.radius;
  opt.weld = !args.no_weld;
  opt.weld_tolerance = args.weld_tolerance;
  opt.repairs = args.repairs;
  opt.keep_largest = args.keep_largest;
  opt.max_faces = args.max_faces;
  opt.reader = args.reader == "native" ? MeshReader::Native
               : args.reader == "assimp" ? MeshReader::Assimp
                                         : MeshReader::Auto;
  opt.self_intersections = !args.no_self_intersections;
  if (args.sequential) opt.threads = ValidationOptions::Threads::Sequential;
  if (args.parallel) opt.threads = ValidationOptions::Threads::Parallel;
  const CheckResult result = check_mesh(args.mesh, opt);
  if (args.json) {
    std::cout << check_report_json(result) << "\n";
    return result.valid() ? kOk : kInvalidMesh;
  }

  const ValidationReport& report = result.report;
  const ImportReport& import_report = result.import;
  const MeshMeasures& ours = result.measures;
  const ReferenceMeasures& ref = result.reference;
  const bool from_file = result.from_file;
  const bool can_reference = result.has_reference;
  const double pi = 3.14159265358979323846;
  const double r = args.radius;
  const double sphere_volume = 4.0 / 3.0 * pi * r * r * r;
  const double sphere_area = 4.0 * pi * r * r;
  const double closure = ours.area_vector.norm() / std::max(ours.area, 1e-300);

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
    std::printf("verdict    %s\n", check_verdict(report).c_str());
  } else {
    std::printf("verdict    %s:\n", check_verdict(report).c_str());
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
              result.load_seconds, result.validate_seconds, result.measure_seconds, result.reference_seconds);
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
                  "or icosphere:LEVEL (0..7)")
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
