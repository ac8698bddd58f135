#include "cli/study.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "balloon/errors.hpp"
#include "balloon/geometry/icosphere.hpp"
#include "balloon/io/export.hpp"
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
                           Integrator::ImplicitEuler};

}  // namespace

void study_integrators(const std::string& dir, int min_level, int max_level, bool quick) {
  namespace fs = std::filesystem;
  fs::create_directories(dir);
  std::string inflation = "level,integrator,dt,dt_over_limit,wall_seconds,volume_error,status\n";
  std::string rising = "level,integrator,dt,dt_over_limit,wall_seconds,position_error,status\n";
  std::string stability = "level,integrator,limit_estimate,largest_stable_dt,ratio\n";
  char row[256];
  for (int level = min_level; level <= max_level; ++level) {
    const EnvelopeModel env = party(level);
    // (a) damped inflation to the static equilibrium, from the equilibrium shape shrunk by 3%
    // (the membrane already in tension: starting from the slack rest shape under a sudden
    // overpressure excites the zero-tension wrinkling instability, which every explicit
    // integrator resolves into a pop; see README).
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
    std::printf("level %d: %d vertices, stability limit 2/w_max %.3g s, static volume %.6g m^3\n", level,
                env.rest.num_vertices(), limit, eq.volume);
    for (Integrator in : kAll) {
      std::vector<double> dts;
      if (in == Integrator::ImplicitEuler) dts = {2e-2, 1e-2, 5e-3, 2e-3, 1e-3};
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
    // (b) a balloon rising and drifting in a wind, against a fine-dt reference.
    const Gas lift = fill(env, 1.02);
    Environment air = still_air(true);
    air.wind = Eigen::Vector3d(2.0, 0.0, 0.0);
    SimulationOptions rb;
    rb.edge_damping = 0.0005;
    rb.integrator = Integrator::SymplecticEuler;
    rb.dt = 0.05 * limit;
    const double rise_time = quick ? 0.2 : 0.5;
    const RunResult ref = run(env, lift, air, rb, rise_time);
    for (Integrator in : kAll) {
      std::vector<double> dts;
      if (in == Integrator::ImplicitEuler) dts = {2e-2, 1e-2, 5e-3, 2e-3, 1e-3};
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
  auto plot = [&](const std::string& name, const std::string& script) {
    const fs::path gp = d / (name + ".gp");
    write_file_atomically(gp.string(), script);
    const std::string cmd = "cd '" + d.string() + "' && gnuplot '" + gp.filename().string() + "'";
    if (std::system(cmd.c_str()) != 0) throw IoError(gp.string() + ": gnuplot failed (is gnuplot-nox installed?)");
    std::printf("wrote %s\n", (d / (name + ".png")).string().c_str());
  };
  const std::string head = "set terminal pngcairo size 900,560 font 'sans,10' noenhanced\nset datafile separator ','\nset key outside right\nset grid\nset logscale xy\n";
  auto series = [&](const std::string& file, int xcol, int ycol) {
    std::string s = "plot ";
    const char* names[] = {"explicit_euler", "symplectic_euler", "velocity_verlet", "implicit_euler"};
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
  if (fs::exists(d / "stability.csv"))
    plot("stability", "set terminal pngcairo size 900,560 font 'sans,10' noenhanced\nset datafile separator ','\nset grid\nset output 'stability.png'\nset key top left\n"
                      "set title 'Largest stable dt (bisection, undamped) against the estimate 2/w_max'\nset xlabel 'icosphere level'\nset ylabel 'largest stable dt / (2/w_max)'\nset xtics 1\nset yrange [0:*]\n"
                      "plot 'stability.csv' using ((strcol(2) eq 'explicit_euler') ? $1 : 1/0):5 with linespoints title 'explicit Euler', \\\n"
                      "     'stability.csv' using ((strcol(2) eq 'symplectic_euler') ? $1 : 1/0):5 with linespoints title 'symplectic Euler', \\\n"
                      "     'stability.csv' using ((strcol(2) eq 'velocity_verlet') ? $1 : 1/0):5 with linespoints title 'velocity Verlet', \\\n"
                      "     1 with lines dt 2 title 'estimate'\n");
}

}  // namespace balloon::cli
