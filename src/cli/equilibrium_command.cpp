// `balloon equilibrium [SCENE.json] [--json] [--out DIR] [--sweep-fill A:B:N]`: the static solver
// on a scene's envelope and gas, one state or an inflation curve (issue 13).

#include <CLI/CLI.hpp>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <system_error>
#include <vector>

#include "balloon/errors.hpp"
#include "balloon/geometry/icosphere.hpp"
#include "balloon/io/equilibrium_report.hpp"
#include "balloon/io/export.hpp"
#include "balloon/io/runner.hpp"
#include "balloon/io/scene.hpp"
#include "balloon/physics/equilibrium.hpp"
#include "cli/commands.hpp"

namespace balloon::cli {
namespace {

namespace fs = std::filesystem;

constexpr double kPi = 3.14159265358979323846;

struct EquilibriumArgs {
  std::string scene;
  std::string out = "balloon-out";
  bool json = false;
  std::string sweep;  ///< "A:B:N" when sweeping
  bool sweeping = false;  ///< --sweep-fill was given (even as "")
};

struct Sweep {
  double from = 0, to = 0;
  int count = 0;
};

std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

[[noreturn]] void bad_sweep(const std::string& text, const std::string& why) {
  throw InvalidInput("--sweep-fill '" + printable(text, 80) + "': " + why +
                     "; expected A:B:N, N >= 2 fills from A to B (non-negative, finite; in the unit of the scene's "
                     "gas.fill: Pa of overpressure, or mol), e.g. --sweep-fill 20000:700000:7");
}

/// Parses "A:B:N" (A, B finite and non-negative, N an integer from 2 to 10000). Throws InvalidInput.
Sweep parse_sweep(const std::string& text) {
  std::vector<std::string> parts;
  std::string::size_type start = 0;
  for (;;) {
    const auto colon = text.find(':', start);
    parts.push_back(text.substr(start, colon == std::string::npos ? std::string::npos : colon - start));
    if (colon == std::string::npos) break;
    start = colon + 1;
  }
  if (parts.size() != 3) bad_sweep(text, "has " + std::to_string(parts.size()) + " field(s), not 3");
  auto number = [&](const std::string& s, const char* which) {
    if (s.empty()) bad_sweep(text, std::string(which) + " is empty");
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (end != s.c_str() + s.size()) bad_sweep(text, std::string(which) + " '" + printable(s, 40) + "' is not a number");
    if (!std::isfinite(v) || errno == ERANGE) bad_sweep(text, std::string(which) + " is not finite");
    if (v < 0) bad_sweep(text, std::string(which) + " " + num(v) + " is a negative fill");
    return v;
  };
  Sweep sw;
  sw.from = number(parts[0], "A");
  sw.to = number(parts[1], "B");
  const std::string& n = parts[2];
  char* end = nullptr;
  errno = 0;
  const long count = n.empty() ? 0 : std::strtol(n.c_str(), &end, 10);
  if (n.empty() || end != n.c_str() + n.size() || errno == ERANGE)
    bad_sweep(text, "N '" + printable(n, 40) + "' is not a whole number");
  if (count < 2) bad_sweep(text, "N is " + std::to_string(count) + ", a curve needs at least 2 fills");
  if (count > 10000) bad_sweep(text, "N is " + std::to_string(count) + ", more than 10000 fills");
  sw.count = static_cast<int>(count);
  return sw;
}

double analytic_gauge(const Material& m, double R0, double stretch) { return thin_sphere_gauge(m, R0, stretch); }

std::string material_text(const Material& m) {
  switch (m.kind) {
    case Material::Kind::UniformK:
      return "springs, k " + num(m.k) + " N/m";
    case Material::Kind::Modulus:
      return "springs, E " + num(m.young) + " Pa, h " + num(m.thickness) + " m (k = (sqrt 3/2) E h = " +
             num(lattice_k(m)) + " N/m)";
    case Material::Kind::Hyperelastic: {
      const MembraneMaterial& h = m.hyperelastic;
      std::string s = membrane_law_name(h.law);
      if (h.law == MembraneLaw::MooneyRivlin)
        s += ", c1 " + num(h.c1) + " Pa, c2 " + num(h.c2) + " Pa";
      else
        s += ", mu " + num(h.shear_modulus) + " Pa";
      if (h.law == MembraneLaw::Gent) s += ", Jm " + num(h.jm);
      return s + ", H0 " + num(h.thickness) + " m";
    }
  }
  return "";
}

using Setup = EquilibriumSetup;

Setup make_setup(const EquilibriumArgs& args) {
  return equilibrium_setup(args.scene.empty() ? default_scene() : load_scene(args.scene), args.scene);
}

void make_out_dir(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw IoError(printable(dir) + ": cannot create the output directory (" + (ec ? ec.message() : "not a directory") +
                  "); choose another --out");
}

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string gnuplot_string(const std::string& s) {  // a single-quoted gnuplot string
  std::string q = "'";
  for (char c : printable(s, 120)) q += c == '\'' ? std::string("''") : std::string(1, c);
  return q + "'";
}

int run_single(const EquilibriumArgs& args) {
  SceneEquilibrium st = solve_scene_equilibrium(args.scene.empty() ? default_scene() : load_scene(args.scene), args.scene);
  const Setup& s = st.setup;
  const Gas& gas = st.gas;
  const EquilibriumResult& r = st.result;  // SolverDiverged above: nothing written
  make_out_dir(args.out);
  write_equilibrium_mesh(st, args.out);
  const fs::path mesh_path = st.output;
  const std::string text = equilibrium_json(st);
  write_file_atomically((fs::path(args.out) / "equilibrium.json").string(), text + "\n");

  if (args.json) {
    std::cout << text << "\n";
    return kOk;
  }
  const double analytic = analytic_gauge(s.scene.material, s.rest_radius, r.stretch);
  std::printf("scene       %s\n", printable(s.scene.name, 80).c_str());
  std::printf("envelope    %s: %ld vertices, %ld faces; %s\n", printable(s.scene.mesh, 80).c_str(),
              static_cast<long>(s.env.rest.num_vertices()), static_cast<long>(s.env.rest.num_faces()),
              material_text(s.scene.material).c_str());
  std::printf("gas         %.6g mol, ambient %.6g Pa\n", gas.moles, s.ambient);
  std::printf("equilibrium volume %.6g m^3 (rest %.6g), stretch %.5f, gauge %.6g Pa (absolute %.6g Pa), max stretch %.5f\n",
              r.volume, s.env.rest_volume, r.stretch, r.gauge, r.pressure, r.max_stretch);
  char diff[64] = "";
  if (analytic != 0 && std::isfinite(analytic)) std::snprintf(diff, sizeof diff, " (solver %+.3f%%)", 100.0 * (r.gauge / analytic - 1.0));
  std::printf("analytic    thin sphere, R0 %.6g m%s: gauge %.6g Pa at this stretch%s\n", s.rest_radius,
              s.rest_radius_exact ? "" : " (equal-volume radius: approximate)", analytic, diff);
  std::printf("solver      converged in %d Newton iterations, |grad U| %.3g N (force scale %.3g N)\n", r.iterations,
              r.gradient_norm, r.force_scale);
  std::printf("output      %s, %s\n", printable(mesh_path.string()).c_str(),
              printable((fs::path(args.out) / "equilibrium.json").string()).c_str());
  return kOk;
}

using Point = EquilibriumPoint;

/// curve.gp beside curve.csv, then curve.png through a temporary name (gnuplot writes it, the
/// rename puts it in place whole). Throws IoError if gnuplot fails.
void plot_curve(const Setup& s, const std::vector<Point>& points, const fs::path& dir) {
  double top = 1.0;
  for (const Point& p : points)
    if (p.converged) top = std::max(top, p.result.stretch);
  top *= 1.05;
  std::string analytic;
  for (int i = 0; i <= 400; ++i) {
    const double lam = 1.0 + (top - 1.0) * i / 400.0;
    const double g = analytic_gauge(s.scene.material, s.rest_radius, lam);
    if (std::isfinite(g)) analytic += num(lam) + "," + num(g) + "\n";
  }
  const std::string r0 = "R0 = " + num(s.rest_radius) + " m" + (s.rest_radius_exact ? "" : ", equal-volume radius: approximate");
  std::string gp;
  gp += "# balloon equilibrium --sweep-fill: gauge against stretch, the static solver and the thin-sphere law\n";
  gp += "if (!exists('outfile')) outfile = 'curve.png'\n";
  gp += "set terminal pngcairo size 900,600 font 'sans,10' noenhanced\nset output outfile\n";
  gp += "set datafile separator ','\nset grid\nset key bottom right\n";
  gp += "set title " + gnuplot_string(s.scene.name + ": " + material_text(s.scene.material)) + "\n";
  gp += "set xlabel 'stretch (V / V_rest)^(1/3)'\nset ylabel 'gauge pressure (Pa)'\n";
  gp += "$analytic << EOD\n" + analytic + "EOD\n";
  gp += "plot $analytic using 1:2 with lines lw 2 lc rgb '#1f77b4' title " + gnuplot_string("analytic thin sphere, " + r0) +
        ", \\\n     'curve.csv' using 4:(strcol(7) eq 'true' ? $5 : 1/0) skip 1 with points pt 7 ps 1.3 lc rgb '#d62728' "
        "title " + gnuplot_string("static solver, " + s.scene.mesh) + "\n";
  write_file_atomically((dir / "curve.gp").string(), gp);
  const std::string tmp = ".curve.png.part";
  const std::string cmd = "cd " + shell_quote(dir.string()) + " && gnuplot -e \"outfile='" + tmp + "'\" curve.gp";
  const int status = std::system(cmd.c_str());
  std::error_code ec;
  if (status != 0) {
    fs::remove(dir / tmp, ec);
    throw IoError(printable((dir / "curve.gp").string()) + ": gnuplot failed (exit " + std::to_string(status) +
                  "), curve.png not written; is gnuplot-nox installed? curve.csv is complete");
  }
  fs::rename(dir / tmp, dir / "curve.png", ec);
  if (ec) {
    fs::remove(dir / tmp, ec);
    throw IoError(printable((dir / "curve.png").string()) + ": cannot put the chart in place (" + ec.message() + ")");
  }
}

int run_sweep(const EquilibriumArgs& args) {
  const Sweep sw = parse_sweep(args.sweep);  // before anything is read or written
  const Setup s = make_setup(args);
  if (s.scene.fill == Scene::Fill::Moles && (sw.from <= 0 || sw.to <= 0))
    throw InvalidInput("--sweep-fill '" + printable(args.sweep, 80) + "': a fill of 0 mol holds nothing open; the scene " +
                       printable(s.scene.name, 80) + " fills by gas.fill.moles, so A and B are moles and must be > 0");
  // every fill's gas first: a fill that leaves no positive absolute pressure is bad input
  std::vector<Point> points(sw.count);
  std::vector<Gas> gases;
  for (int i = 0; i < sw.count; ++i) {
    Point& p = points[i];
    p.fill = sw.from + (sw.to - sw.from) * i / (sw.count - 1);
    Scene at = s.scene;
    (at.fill == Scene::Fill::Moles ? at.fill_moles : at.fill_overpressure) = p.fill;
    gases.push_back(scene_gas(at, s.env));
    p.moles = gases.back().moles;
  }
  make_out_dir(args.out);
  const fs::path dir(args.out);

  if (!args.json)
    std::printf("%-12s %12s %12s %9s %12s %9s %12s\n", (std::string("fill (") + s.fill_unit + ")").c_str(), "moles",
                "volume m^3", "stretch", "gauge Pa", "max str.", "analytic Pa");
  int failed = 0;
  std::string failures;
  for (int i = 0; i < sw.count; ++i) {
    Point& p = points[i];
    try {
      p.result = solve_equilibrium(s.env, gases[i], s.ambient);
      p.converged = true;
    } catch (const SolverDiverged& e) {
      p.message = e.what();
      ++failed;
      failures += std::string(failures.empty() ? "" : "; ") + num(p.fill) + " " + s.fill_unit + " (" + p.message + ")";
    }
    if (!args.json) {
      if (p.converged)
        std::printf("%-12.6g %12.6g %12.6g %9.5f %12.6g %9.5f %12.6g\n", p.fill, p.moles, p.result.volume, p.result.stretch, p.result.gauge,
                    p.result.max_stretch, analytic_gauge(s.scene.material, s.rest_radius, p.result.stretch));
      else
        std::printf("%-12.6g %12.6g  no equilibrium: %s\n", p.fill, p.moles, printable(p.message, 200).c_str());
      std::fflush(stdout);
    }
  }

  std::string csv = "fill,moles,volume,stretch,gauge,max_stretch,converged,analytic_gauge\n";
  for (const Point& p : points) {
    char row[400];
    if (p.converged) {
      const double a = analytic_gauge(s.scene.material, s.rest_radius, p.result.stretch);
      std::snprintf(row, sizeof row, "%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,true,%.10g\n", p.fill, p.moles, p.result.volume,
                    p.result.stretch, p.result.gauge, p.result.max_stretch, a);
    } else {
      std::snprintf(row, sizeof row, "%.10g,%.10g,,,,,false,\n", p.fill, p.moles);
    }
    csv += row;
  }
  write_file_atomically((dir / "curve.csv").string(), csv);
  const bool any = failed < sw.count;
  if (any) plot_curve(s, points, dir);

  if (args.json) {
    std::cout << equilibrium_sweep_json(s, points) << "\n";
  } else {
    std::printf("analytic    thin sphere, R0 %.6g m%s; %s\n", s.rest_radius,
                s.rest_radius_exact ? "" : " (equal-volume radius: approximate)", material_text(s.scene.material).c_str());
    std::printf("output      %s%s\n", printable((dir / "curve.csv").string()).c_str(),
                any ? (", " + printable((dir / "curve.png").string())).c_str() : " (no chart: no fill converged)");
  }
  if (failed > 0)
    throw SolverDiverged(std::to_string(failed) + " of " + std::to_string(sw.count) + " fills (" + s.fill_key +
                         ") found no static equilibrium, recorded in " + printable((dir / "curve.csv").string()) +
                         " with converged false: " + failures + "; narrow the --sweep-fill range");
  return kOk;
}

}  // namespace

void add_equilibrium_command(CLI::App& app, std::function<int()>& run) {
  auto args = std::make_shared<EquilibriumArgs>();
  CLI::App* cmd = app.add_subcommand(
      "equilibrium", "Static equilibrium of a scene's envelope and gas (one state, or an inflation curve with --sweep-fill)");
  cmd->add_option("scene", args->scene, "Scene file (JSON; see docs/scene.md). Omit for the default scene");
  cmd->add_flag("--json", args->json, "Print the result as JSON (keys volume, rest_volume, stretch, gauge, pressure, "
                                      "max_stretch, converged, iterations, and more)");
  cmd->add_option("--out", args->out,
                  "Output directory (created if missing): equilibrium.ply (or .obj, .vtu, .glb by output.frame_format; "
                  ".obj for pc2) and "
                  "equilibrium.json; with --sweep-fill, curve.csv, curve.gp and curve.png")
      ->capture_default_str();
  CLI::Option* sweep = cmd->add_option("--sweep-fill", args->sweep,
                  "N >= 2 fills evenly from A to B, each solved at fixed moles, in the unit of the scene's own "
                  "fill: Pa for gas.fill.overpressure (the default), mol for gas.fill.moles")
      ->type_name("A:B:N");
  cmd->footer(
      "Solves from the rest shape at the scene's fill and its start altitude's ambient pressure, at fixed moles "
      "(gas.inflow, gravity, buoyancy and drag play no part). The analytic curve is the thin sphere's law of the "
      "material: R0 is the icosphere's radius, or for another mesh the equal-volume radius (approximate).\n"
      "Exit status: 0 done; 2 bad input (nothing written); 3 no equilibrium found (SolverDiverged; in a sweep, "
      "after every fill is tried and curve.csv records the failed ones with converged false).\n");
  cmd->callback([args, sweep, &run] {
    args->sweeping = sweep->count() > 0;
    run = [args] { return args->sweeping ? run_sweep(*args) : run_single(*args); };
  });
}

}  // namespace balloon::cli
