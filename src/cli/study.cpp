#include "cli/study.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "balloon/errors.hpp"
#include "balloon/geometry/icosphere.hpp"
#include "balloon/geometry/measures.hpp"
#include "balloon/geometry/silhouette.hpp"
#include "balloon/geometry/sphere_meshes.hpp"
#include "balloon/geometry/validation.hpp"
#include "balloon/io/export.hpp"
#include "balloon/io/import.hpp"
#include "balloon/physics/drag.hpp"
#include "balloon/physics/equilibrium.hpp"
#include "balloon/physics/simulation.hpp"

namespace balloon::cli {
namespace {

constexpr double kAmbient = 101325.0;

EnvelopeModel party(int level) {
  Material m;
  m.k = 300;
  return make_envelope(icosphere(level, 0.15), 0.004, m);
}

}  // namespace

EnvelopeModel study_balloon(int level, const std::string& material) {
  if (material == "springs") return party(level);
  if (material != "neo_hookean")
    throw InvalidInput("--material must be springs or neo_hookean, got \"" + printable(material, 40) + "\"");
  Material m;
  m.kind = Material::Kind::Hyperelastic;
  m.hyperelastic.law = MembraneLaw::NeoHookean;
  m.hyperelastic.shear_modulus = 4e5;
  m.hyperelastic.thickness = 2e-4;
  return make_envelope(icosphere(level, 0.15), 0.004, m);
}

namespace {

Gas fill(const EnvelopeModel& env, double f) {
  Gas g;
  g.moles = f * kAmbient * env.rest_volume / (kGasConstant * g.temperature);
  return g;
}

Environment still_air(bool gravity) {
  Environment e;
  if (!gravity) {
    e.gravity.setZero();
    e.buoyancy = false;
    e.drag_coefficient = 0;
  }
  return e;
}

struct RunResult {
  bool ok = false;
  double seconds = 0;
  Diagnostics end;
  std::string why;
};

RunResult run(const EnvelopeModel& env, const Gas& gas, const Environment& e, SimulationOptions o, double duration,
              const Vertices* start = nullptr) {
  RunResult r;
  Simulation sim(env, gas, e, o);
  if (start) sim.set_state(*start, Vertices::Zero(start->rows(), 3));
  const long steps = static_cast<long>(std::ceil(duration / o.dt - 1e-9));
  const auto t0 = std::chrono::steady_clock::now();
  try {
    for (long s = 0; s < steps && !sim.popped(); ++s) sim.step();
    r.ok = !sim.popped();
    if (sim.popped()) r.why = "popped";
  } catch (const SolverDiverged& ex) {
    r.why = "diverged";
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.end = sim.diagnostics();
  return r;
}

const Integrator kAll[] = {Integrator::ExplicitEuler, Integrator::SymplecticEuler, Integrator::VelocityVerlet,
                           Integrator::ImplicitEuler, Integrator::Bdf2};

}  // namespace

void study_integrators(const std::string& dir, int min_level, int max_level, bool quick, const std::string& material) {
  namespace fs = std::filesystem;
  fs::create_directories(dir);
  std::string inflation = "level,integrator,dt,dt_over_limit,wall_seconds,volume_error,status\n";
  std::string rising = "level,integrator,dt,dt_over_limit,wall_seconds,position_error,status\n";
  std::string stability = "level,integrator,limit_estimate,largest_stable_dt,ratio\n";
  char row[256];
  for (int level = min_level; level <= max_level; ++level) {
    const EnvelopeModel env = study_balloon(level, material);
    // (a) damped inflation to the static equilibrium, from the equilibrium shape shrunk by 3%
    // (the membrane already in tension: starting from the slack rest shape under a sudden
    // overpressure excites the zero-tension wrinkling instability, which every explicit
    // integrator resolves into a pop; see docs/study.md).
    const Gas gas = fill(env, 1.3);
    const EquilibriumResult eq = solve_equilibrium(env, gas, kAmbient);
    Vertices shrunk = eq.X;
    {
      const Eigen::RowVector3d c = shrunk.colwise().mean();
      shrunk.rowwise() -= c;
      shrunk *= 0.97;
      shrunk.rowwise() += c;
    }
    SimulationOptions base;
    base.edge_damping = 0.0005;
    base.air_damping = 40.0;
    const double limit = Simulation(env, gas, still_air(false), base).stability_limit();
    const double duration = quick ? 0.3 : 0.6;
    std::printf("level %d (%s): %d vertices, stability limit 2/w_max %.3g s, static volume %.6g m^3\n", level,
                material.c_str(), env.rest.num_vertices(), limit, eq.volume);
    for (Integrator in : kAll) {
      std::vector<double> dts;
      if (is_implicit(in)) dts = {2e-2, 1e-2, 5e-3, 2e-3, 1e-3};
      else for (double f : {0.9, 0.5, 0.25}) dts.push_back(f * limit);
      if (in == Integrator::ExplicitEuler) dts = {0.1 * limit, 0.05 * limit};
      for (double dt : dts) {
        SimulationOptions o = base;
        o.integrator = in;
        o.dt = dt;
        const RunResult r = run(env, gas, still_air(false), o, duration, &shrunk);
        const double err = std::abs(r.end.volume / eq.volume - 1.0);
        std::snprintf(row, sizeof row, "%d,%s,%.6g,%.4g,%.6g,%.6g,%s\n", level, integrator_name(in).c_str(), dt, dt / limit,
                      r.seconds, err, r.ok ? "ok" : r.why.c_str());
        inflation += row;
        std::printf("  inflation %-16s dt %.3g (%.3g x limit): %s, volume error %.3g, %.3f s\n", integrator_name(in).c_str(), dt,
                    dt / limit, r.ok ? "ok" : r.why.c_str(), err, r.seconds);
      }
    }
    // (b) a balloon rising and drifting in a wind, against a fine-dt reference: velocity Verlet
    // at 0.05 x the limit (first order like the others once drag acts, at a 5-18x smaller dt).
    const Gas lift = fill(env, 1.02);
    Environment air = still_air(true);
    air.wind = Eigen::Vector3d(2.0, 0.0, 0.0);
    SimulationOptions rb;
    rb.edge_damping = 0.0005;
    rb.integrator = Integrator::VelocityVerlet;
    rb.dt = 0.05 * limit;
    const double rise_time = quick ? 0.2 : 0.5;
    const RunResult ref = run(env, lift, air, rb, rise_time);
    for (Integrator in : kAll) {
      std::vector<double> dts;
      if (is_implicit(in)) dts = {2e-2, 1e-2, 5e-3, 2e-3, 1e-3};
      else for (double f : {0.9, 0.5, 0.25}) dts.push_back(f * limit);
      if (in == Integrator::ExplicitEuler) dts = {0.1 * limit};
      for (double dt : dts) {
        SimulationOptions o = rb;
        o.integrator = in;
        o.dt = dt;
        const RunResult r = run(env, lift, air, o, rise_time);
        const double err = (r.end.centroid - ref.end.centroid).norm();
        std::snprintf(row, sizeof row, "%d,%s,%.6g,%.4g,%.6g,%.6g,%s\n", level, integrator_name(in).c_str(), dt, dt / limit,
                      r.seconds, err, r.ok ? "ok" : r.why.c_str());
        rising += row;
      }
    }
    // Stability: the largest dt that runs 400 substeps without divergence, by bisection.
    for (Integrator in : {Integrator::ExplicitEuler, Integrator::SymplecticEuler, Integrator::VelocityVerlet}) {
      double lo = 0.01 * limit, hi = 10 * limit;
      for (int it = 0; it < (quick ? 8 : 12); ++it) {
        const double mid = std::sqrt(lo * hi);
        SimulationOptions o;
        o.integrator = in;
        o.dt = mid;  // undamped: the bare integrator
        const EquilibriumResult& start = eq;
        Simulation sim(env, gas, still_air(false), o);
        sim.set_state(start.X * 1.001, Vertices::Zero(start.X.rows(), 3));
        bool stable = true;
        try {
          for (int s = 0; s < 400; ++s) sim.step();
        } catch (const SolverDiverged&) {
          stable = false;
        }
        (stable ? lo : hi) = mid;
      }
      std::snprintf(row, sizeof row, "%d,%s,%.6g,%.6g,%.4g\n", level, integrator_name(in).c_str(), limit, lo, lo / limit);
      stability += row;
      std::printf("  stability %-16s largest stable dt %.3g s = %.3g x 2/w_max\n", integrator_name(in).c_str(), lo, lo / limit);
    }
  }
  write_file_atomically((fs::path(dir) / "integrators_inflation.csv").string(), inflation);
  write_file_atomically((fs::path(dir) / "integrators_rising.csv").string(), rising);
  write_file_atomically((fs::path(dir) / "stability.csv").string(), stability);
}

void study_drag_and_geometry(const std::string& dir, const std::string& meshes_dir) {
  namespace fs = std::filesystem;
  fs::create_directories(dir);
  auto seconds = [](auto&& f, int repeats) {
    std::vector<double> t;
    for (int r = 0; r < repeats; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      f();
      t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    std::sort(t.begin(), t.end());
    return t[t.size() / 2];
  };
  // Shapes: an ellipsoid (convex) and the project's concave envelopes, each seen from its side.
  struct Shape {
    std::string name;
    Vertices X;
    Faces F;
    Eigen::Vector3d dir;
  };
  std::vector<Shape> shapes;
  {
    TriMesh m = icosphere(5, 1.0);
    Vertices X = m.V();
    X.col(0) *= 0.3;
    X.col(1) *= 0.2;
    X.col(2) *= 0.1;
    shapes.push_back({"ellipsoid (convex)", X, m.F(), Eigen::Vector3d(0.2, 0.3, 0.93).normalized()});
  }
  for (const char* f : {"bear.obj", "twisty_long.obj", "heart_foil.obj"}) {
    const fs::path p = fs::path(meshes_dir) / f;
    if (!fs::exists(p)) continue;
    ImportResult r = import_mesh(p.string());
    shapes.push_back({std::string(f) + " (concave)", r.V, r.F, Eigen::Vector3d(0.1, 1.0, 0.2).normalized()});
  }
  std::string csv = "shape,method,rays,seconds,area,relative_error\n";
  char row[320];
  for (const Shape& s : shapes) {
    SilhouetteCaster caster(s.F, s.X.rows());
    caster.update(s.X);
    SilhouetteOptions fine;
    fine.grid = 1024;
    fine.refine = 16;
    const double ref = caster.area(s.dir, fine).area;
    const double V = enclosed_volume(s.X, s.F);
    double a = 0;
    double t = seconds([&] { a = equal_volume_sphere_area(enclosed_volume(s.X, s.F)); }, 9);
    std::snprintf(row, sizeof row, "%s,sphere,0,%.6g,%.8g,%.6g\n", s.name.c_str(), t, a, a / ref - 1);
    csv += row;
    t = seconds([&] { a = face_projection_area(s.X, s.F, s.dir); }, 9);
    std::snprintf(row, sizeof row, "%s,projection,0,%.6g,%.8g,%.6g\n", s.name.c_str(), t, a, a / ref - 1);
    csv += row;
    for (int refine : {1, 8}) {
      for (int grid : {16, 32, 64, 128, 256, 512}) {
        SilhouetteOptions o;
        o.grid = grid;
        o.refine = refine;
        SilhouetteResult res;
        t = seconds([&] { caster.update(s.X); res = caster.area(s.dir, o); }, 5);
        std::snprintf(row, sizeof row, "%s,%s,%ld,%.6g,%.8g,%.6g\n", s.name.c_str(), refine > 1 ? "silhouette_refined" : "silhouette",
                      res.rays, t, res.area, res.area / ref - 1);
        csv += row;
      }
    }
    (void)V;
    std::printf("drag area: %s done (reference %.6g m^2)\n", s.name.c_str(), ref);
  }
  write_file_atomically((fs::path(dir) / "drag_area.csv").string(), csv);

  std::string geo = "level,vertices,faces,volume_error,area_error,validate_seconds,measure_seconds\n";
  for (int level = 0; level <= 6; ++level) {
    const TriMesh m = icosphere(level, 1.0);
    const double pi = 3.14159265358979323846;
    double vol = 0, area = 0;
    const double tm = seconds([&] { vol = enclosed_volume(m); area = surface_area(m); }, 9);
    const double tv = seconds([&] { validate(m); }, level >= 5 ? 3 : 7);
    std::snprintf(row, sizeof row, "%d,%d,%d,%.6g,%.6g,%.6g,%.6g\n", level, m.num_vertices(), m.num_faces(),
                  std::abs(vol / (4.0 / 3.0 * pi) - 1), std::abs(area / (4 * pi) - 1), tv, tm);
    geo += row;
  }
  write_file_atomically((fs::path(dir) / "geometry.csv").string(), geo);
}

void study_mesh_types(const std::string& dir) {
  namespace fs = std::filesystem;
  fs::create_directories(dir);
  struct Candidate {
    std::string type;
    TriMesh mesh;
  };
  const double r = 0.15, pi = 3.14159265358979323846;
  std::vector<Candidate> all;
  all.push_back({"icosphere L3", icosphere(3, r)});
  all.push_back({"uv_sphere 21x32", uv_sphere(21, 32, r)});
  all.push_back({"octahedron n13", octahedron_sphere(13, r)});
  all.push_back({"icosphere L4", icosphere(4, r)});
  all.push_back({"uv_sphere 41x64", uv_sphere(41, 64, r)});
  all.push_back({"octahedron n25", octahedron_sphere(25, r)});
  std::string csv = "mesh,vertices,volume_error,rest_edge_max_over_min,strain_min,strain_max,strain_max_over_min,strain_cv,stretch,lattice_deviation\n";
  std::printf("%-18s %8s %12s %10s %10s %10s %9s %8s %10s\n", "mesh", "vertices", "vol. error", "L0 max/min", "strain min", "strain max", "max/min", "cv", "vs lattice");
  for (const Candidate& c : all) {
    Material m;
    m.k = 300;
    const EnvelopeModel env = make_envelope(c.mesh, 0.004, m);
    const Gas gas = fill(env, 2.0);
    const EquilibriumResult eq = solve_equilibrium(env, gas, kAmbient);
    const Eigen::VectorXd strain = edge_strains(env.rest, eq.X);
    const double mean = strain.mean();
    const double cv = std::sqrt((strain.array() - mean).square().mean()) / mean;
    const double verr = enclosed_volume(c.mesh) / (4.0 / 3.0 * pi * r * r * r) - 1.0;
    const double lattice = 2.0 * std::sqrt(3.0) * 300.0 * (eq.stretch - 1.0) / (r * eq.stretch * eq.stretch);
    const double l0ratio = c.mesh.rest_lengths().maxCoeff() / c.mesh.rest_lengths().minCoeff();
    char row[400];
    std::snprintf(row, sizeof row, "%s,%d,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g\n", c.type.c_str(), c.mesh.num_vertices(), verr, l0ratio,
                  strain.minCoeff(), strain.maxCoeff(), strain.maxCoeff() / strain.minCoeff(), cv, eq.stretch, eq.gauge / lattice - 1.0);
    csv += row;
    std::printf("%-18s %8d %12.3e %10.3f %10.4f %10.4f %9.3f %8.3f %+9.2f%%\n", c.type.c_str(), c.mesh.num_vertices(), verr, l0ratio,
                strain.minCoeff(), strain.maxCoeff(), strain.maxCoeff() / strain.minCoeff(), cv, 100 * (eq.gauge / lattice - 1.0));
  }
  write_file_atomically((fs::path(dir) / "mesh_types.csv").string(), csv);
}

void run_gnuplot(const std::string& dir, const std::string& name, const std::string& script) {
  namespace fs = std::filesystem;
  const fs::path d(dir);
  const fs::path gp = d / (name + ".gp");
  write_file_atomically(gp.string(), script);
  const std::string cmd = "cd '" + d.string() + "' && gnuplot '" + gp.filename().string() + "'";
  if (std::system(cmd.c_str()) != 0) throw IoError(printable(gp.string()) + ": gnuplot failed (is gnuplot-nox installed?)");
  std::printf("wrote %s\n", (d / (name + ".png")).string().c_str());
}

void render_charts(const std::string& dir) {
  namespace fs = std::filesystem;
  const fs::path d(dir);
  // Levels present in a CSV (first column).
  auto levels_in = [&](const std::string& file) {
    std::set<int> levels;
    std::ifstream in(d / file);
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line))
      if (!line.empty()) levels.insert(std::atoi(line.c_str()));
    return levels;
  };
  auto plot = [&](const std::string& name, const std::string& script) { run_gnuplot(dir, name, script); };
  const std::string head = "set terminal pngcairo size 900,560 font 'sans,10' noenhanced\nset datafile separator ','\nset key outside right font ',8'\nset grid\nset logscale xy\n";
  auto series = [&](const std::string& file, int xcol, int ycol) {
    std::string s = "plot ";
    const char* names[] = {"explicit_euler", "symplectic_euler", "velocity_verlet", "implicit_euler", "bdf2"};
    bool first = true;
    for (int level : levels_in(file))
      for (const char* n : names) {
        if (!first) s += ", \\\n     ";
        first = false;
        s += "'" + file + "' using (($1==" + std::to_string(level) + " && strcol(2) eq '" + n + "' && strcol(7) eq 'ok') ? $" +
             std::to_string(xcol) + " : 1/0):" + std::to_string(ycol) + " with linespoints title '" + n + " L" + std::to_string(level) + "'";
      }
    return s + "\n";
  };
  if (fs::exists(d / "integrators_inflation.csv"))
    plot("integrators_inflation", head + "set output 'integrators_inflation.png'\nset title 'Damped inflation: volume error against the static solver vs wall time'\nset xlabel 'wall time (s)'\nset ylabel '|V/V_static - 1|'\n" +
                                      series("integrators_inflation.csv", 5, 6));
  if (fs::exists(d / "integrators_rising.csv"))
    plot("integrators_rising", head + "set output 'integrators_rising.png'\nset title 'Rising, drifting balloon: centroid error against a fine-dt reference vs wall time'\nset xlabel 'wall time (s)'\nset ylabel 'position error (m)'\n" +
                                  series("integrators_rising.csv", 5, 6));
  if (fs::exists(d / "drag_area.csv")) {
    std::string script = head + "set output 'drag_area.png'\nset title 'Drag area: |error| against cost (reference: silhouette, 1024 grid, 16x16 outline)'\n"
                                "set xlabel 'seconds per evaluation (median)'\nset ylabel '|A/A_ref - 1|'\nset yrange [1e-7:2]\nplot ";
    std::set<std::string> shapes;
    {
      std::ifstream in(d / "drag_area.csv");
      std::string line;
      std::getline(in, line);
      while (std::getline(in, line)) shapes.insert(line.substr(0, line.find(',')));
    }
    bool first = true;
    for (const std::string& sh : shapes)
      for (const char* m : {"sphere", "projection", "silhouette", "silhouette_refined"}) {
        if (!first) script += ", \\\n     ";
        first = false;
        script += "'drag_area.csv' using ((strcol(1) eq '" + sh + "' && strcol(2) eq '" + m + "') ? $4 : 1/0):(abs($6) < 1e-7 ? 1e-7 : abs($6)) with linespoints title '" + sh + ": " + m + "'";
      }
    plot("drag_area", script + "\n");
  }
  if (fs::exists(d / "geometry.csv"))
    plot("geometry", head + "set output 'geometry.png'\nset title 'Icosphere: volume and area error, and the cost of validation, against size'\n"
                            "set xlabel 'faces'\nset ylabel 'relative error / seconds'\n"
                            "plot 'geometry.csv' using 3:4 with linespoints title 'volume error', \\\n"
                            "     'geometry.csv' using 3:5 with linespoints title 'area error', \\\n"
                            "     'geometry.csv' using 3:6 with linespoints title 'validation (s: topology checks and CGAL self-intersections)', \\\n"
                            "     'geometry.csv' using 3:7 with linespoints title 'volume + area (s, ours)'\n");
  if (fs::exists(d / "stability.csv"))
    plot("stability", "set terminal pngcairo size 900,560 font 'sans,10' noenhanced\nset datafile separator ','\nset grid\nset output 'stability.png'\nset key top left\n"
                      "set title 'Largest stable dt (bisection, undamped) against the estimate 2/w_max'\nset xlabel 'icosphere level'\nset ylabel 'largest stable dt / (2/w_max)'\nset xtics 1\nset yrange [0:*]\n"
                      "plot 'stability.csv' using ((strcol(2) eq 'explicit_euler') ? $1 : 1/0):5 with linespoints title 'explicit Euler', \\\n"
                      "     'stability.csv' using ((strcol(2) eq 'symplectic_euler') ? $1 : 1/0):5 with linespoints title 'symplectic Euler', \\\n"
                      "     'stability.csv' using ((strcol(2) eq 'velocity_verlet') ? $1 : 1/0):5 with linespoints title 'velocity Verlet', \\\n"
                      "     1 with lines dt 2 title 'estimate'\n");
}

}  // namespace balloon::cli

namespace balloon::cli {

void study_failures(const std::string& dir) {
  namespace fs = std::filesystem;
  fs::create_directories(dir);
  std::string csv = "case,integrator,k,dt,dt_over_limit,steps,status,detail\n";
  char row[512];
  auto report = [&](const char* name, Integrator in, double k, double dt, double limit, long steps, const std::string& status,
                    const std::string& detail) {
    std::printf("%-44s %-17s k %6.0f  dt %9.3g (%7.3g x limit)  %6ld steps  %-9s %s\n", name, integrator_name(in).c_str(), k, dt,
                dt / limit, steps, status.c_str(), detail.c_str());
    std::snprintf(row, sizeof row, "%s,%s,%g,%g,%g,%ld,%s,\"%s\"\n", name, integrator_name(in).c_str(), k, dt, dt / limit, steps,
                  status.c_str(), detail.c_str());
    csv += row;
  };
  auto model = [](double k) {
    Material m;
    m.k = k;
    return make_envelope(icosphere(3, 0.15), 0.004, m);
  };
  // Runs `steps` steps from `start` (at rest); returns status and a detail.
  auto go = [](Simulation& sim, long steps, long* done, std::string* detail) {
    try {
      for (*done = 0; *done < steps && !sim.popped(); ++*done) sim.step();
    } catch (const SolverDiverged& e) {
      *detail = e.what();
      const size_t cut = detail->find(". Step h");
      if (cut != std::string::npos) detail->resize(cut);
      return std::string("diverged");
    }
    if (sim.popped()) {
      char b[160];
      std::snprintf(b, sizeof b, "popped at t = %.4g s, L/L0 = %.3f", sim.pop_event()->time, sim.pop_event()->stretch);
      *detail = b;
      return std::string("popped");
    }
    return std::string("ok");
  };
  std::printf("where each method fails (icosphere level 3, 4 g; one run per row)\n\n");
  {
    // 1. Explicit Euler, undamped, below the limit: its energy grows at every step.
    const EnvelopeModel env = model(300);
    const Gas gas = fill(env, 2.0);
    const EquilibriumResult eq = solve_equilibrium(env, gas, kAmbient);
    for (Integrator in : {Integrator::ExplicitEuler, Integrator::SymplecticEuler}) {
      SimulationOptions o;
      o.integrator = in;
      Simulation probe(env, gas, still_air(false), o);
      probe.set_state(eq.X, Vertices::Zero(eq.X.rows(), 3));
      const double limit = probe.stability_limit();
      o.dt = 0.1 * limit;
      Simulation sim(env, gas, still_air(false), o);
      sim.set_state(1.01 * eq.X, Vertices::Zero(eq.X.rows(), 3));
      const double e0 = sim.diagnostics().energy;
      long done = 0;
      std::string detail;
      const std::string status = go(sim, 3000, &done, &detail);
      if (status == "ok") {
        char b[160];
        std::snprintf(b, sizeof b, "energy after %ld steps: %+.3g J (from %.6g J)", done, sim.diagnostics().energy - e0, e0);
        detail = b;
      }
      report("undamped, breathing, 0.1 x limit", in, 300, o.dt, limit, done, status, detail);
    }
  }
  {
    // 2. Stiff springs at the dt of soft ones: 10x k shrinks the limit by about sqrt(10).
    const EnvelopeModel soft = model(300), stiff = model(3000);
    const Gas gas = fill(soft, 1.3);
    SimulationOptions o;
    o.integrator = Integrator::SymplecticEuler;
    o.edge_damping = 0.0005;
    const double soft_limit = Simulation(soft, gas, still_air(false), o).stability_limit();
    const double stiff_limit = Simulation(stiff, gas, still_air(false), o).stability_limit();
    o.dt = 0.8 * soft_limit;
    for (Integrator in : {Integrator::SymplecticEuler, Integrator::ImplicitEuler}) {
      o.integrator = in;
      Simulation sim(stiff, gas, still_air(false), o);
      long done = 0;
      std::string detail;
      const std::string status = go(sim, 2000, &done, &detail);
      if (status == "ok") {
        char b[160];
        std::snprintf(b, sizeof b, "volume %.5g m^3 after %.3g s", sim.diagnostics().volume, sim.time());
        detail = b;
      }
      report("stiff springs (10 x k) at 0.8 x the soft limit", in, 3000, o.dt, stiff_limit, done, status, detail);
    }
  }
  // Symplectic Euler at half its stability limit against implicit Euler at 2 ms, for `duration`.
  auto both = [&](const char* name, double k, const EnvelopeModel& env, const Gas& gas, const Vertices* start, double duration,
                  const std::function<std::string(const Simulation&)>& ok_detail) {
    for (Integrator in : {Integrator::SymplecticEuler, Integrator::ImplicitEuler}) {
      SimulationOptions o;
      o.integrator = in;
      o.edge_damping = 0.0005;
      const double limit = Simulation(env, gas, still_air(false), o).stability_limit();
      o.dt = in == Integrator::ImplicitEuler ? 2e-3 : 0.5 * limit;
      Simulation sim(env, gas, still_air(false), o);
      if (start) sim.set_state(*start, Vertices::Zero(start->rows(), 3));
      long done = 0;
      std::string detail;
      const std::string status = go(sim, static_cast<long>(std::ceil(duration / o.dt)), &done, &detail);
      if (status == "ok") detail = ok_detail(sim);
      report(name, in, k, o.dt, limit, done, status, detail);
    }
  };
  {
    // 3. A very soft envelope (100x softer), started from its own equilibrium, breathing: the
    // gas, not the springs, now sets the stiffest mode, and the membrane's tension is low.
    const EnvelopeModel env = model(3);
    const Gas gas = fill(env, 1.3);
    const EquilibriumResult eq = solve_equilibrium(env, gas, kAmbient);
    const Vertices start = 1.01 * eq.X;
    both("very soft envelope (k = 3 N/m), fill 1.3 x", 3, env, gas, &start, 0.6, [&eq](const Simulation& sim) {
      const Diagnostics d = sim.diagnostics();
      char b[200];
      std::snprintf(b, sizeof b, "after %.3g s: volume %.5g m^3 (static %.5g), max strain %.3g (static %.3g)", sim.time(), d.volume,
                    eq.volume, d.max_strain, eq.max_stretch - 1.0);
      return std::string(b);
    });
  }
  {
    // 4. A slack envelope pressurised at once: explicit integrators wrinkle it into a pop.
    const EnvelopeModel env = model(300);
    both("slack rest shape, fill 1.3 x at once", 300, env, fill(env, 1.3), nullptr, 0.6, [](const Simulation& sim) {
      char b[160];
      std::snprintf(b, sizeof b, "inflated to %.5g m^3 in %.3g s", sim.diagnostics().volume, sim.time());
      return std::string(b);
    });
  }
  write_file_atomically((fs::path(dir) / "failures.csv").string(), csv);
}

}  // namespace balloon::cli
