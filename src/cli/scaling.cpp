// `balloon bench scaling` and `balloon bench threads`: the cost of a step against the number of
// vertices (icosphere levels), and against the number of threads on one level. The scene is
// `bench step`'s: the study's party balloon filled to 2 × ambient, started at 1.01 × its static
// shape (breathing), in still air with gravity, buoyancy and drag (Environment{}).
// Timings are medians of batches of steps in one process; this machine is shared, so read ratios
// measured in one run.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "balloon/errors.hpp"
#include "balloon/geometry/icosphere.hpp"
#include "balloon/io/export.hpp"
#include "balloon/physics/equilibrium.hpp"
#include "balloon/physics/simulation.hpp"
#include "cli/study.hpp"

namespace balloon::cli {
namespace {

/// The comma-separated fields of one CSV line (the bench's own files: no quoting).
std::vector<std::string> split_csv(const std::string& line) {
  std::stringstream ss(line);
  std::vector<std::string> fields;
  for (std::string x; std::getline(ss, x, ',');) fields.push_back(x);
  return fields;
}

constexpr double kAmbient = 101325.0;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

/// One level's balloon: the envelope, its gas and the breathing start (1.01 × the static shape).
struct LevelScene {
  int level = 0;
  EnvelopeModel env;
  Gas gas;
  Vertices start;
  double limit = 0;  // 2/ω_max at the start
  double setup_seconds = 0;
};

LevelScene level_scene(int level, const std::string& material) {
  const auto t0 = Clock::now();
  LevelScene s{level, study_balloon(level, material), Gas{}, Vertices{}, 0, 0};
  s.gas.moles = 2.0 * kAmbient * s.env.rest_volume / (kGasConstant * s.gas.temperature);
  s.start = 1.01 * solve_equilibrium(s.env, s.gas, kAmbient).X;
  SimulationOptions o;
  Simulation probe(s.env, s.gas, Environment{}, o);
  probe.set_state(s.start, Vertices::Zero(s.start.rows(), 3));
  s.limit = probe.stability_limit();
  s.setup_seconds = seconds_since(t0);
  return s;
}

struct Method {
  Integrator integrator;
  double dt_factor;  // of the stability limit (explicit), or 0: implicit_dt
  bool restart;      // every batch from the start state, at most 100 steps
};

/// Each integrator at the dt it needs: symplectic Euler and Verlet at 0.9 × 2/ω_max, implicit
/// Euler at a fixed dt. Explicit Euler gains energy at every dt (it inverts this balloon within
/// 250 steps at 0.1 × the limit): it runs `bench step`'s 0.05 × the limit, each batch of at most
/// 100 steps from the start state, so its figures are the cost of its steps, not of a run it
/// could finish.
const Method kMethods[] = {{Integrator::ExplicitEuler, 0.05, true},
                           {Integrator::SymplecticEuler, 0.9, false},
                           {Integrator::VelocityVerlet, 0.9, false},
                           {Integrator::ImplicitEuler, 0.0, false}};

double method_dt(const Method& m, double limit, double implicit_dt) {
  return m.dt_factor > 0 ? m.dt_factor * limit : implicit_dt;
}

Simulation make_sim(const LevelScene& s, Integrator integrator, double dt, int threads) {
  SimulationOptions o;
  o.integrator = integrator;
  o.dt = dt;
  o.edge_damping = 0.0005;
  o.threads = threads;
  Simulation sim(s.env, s.gas, Environment{}, o);
  sim.set_state(s.start, Vertices::Zero(s.start.rows(), 3));
  return sim;
}

/// Steps per timed batch: implicit Euler 24 steps (0.1 s at dt 1/240: a breathing balloon's
/// settled and unsettled steps alike, as `bench step`), explicit steps as many as take about
/// `seconds` by the warm-up's cost (at least 10; at most 100 when each batch restarts).
int batch_size(const Method& m, double warm_seconds_per_step, double seconds) {
  if (m.integrator == Integrator::ImplicitEuler) return 24;
  return static_cast<int>(
      std::clamp(std::ceil(seconds / std::max(warm_seconds_per_step, 1e-7)), 10.0, m.restart ? 100.0 : 100000.0));
}

void restart(Simulation& sim, const LevelScene& s) { sim.set_state(s.start, Vertices::Zero(s.start.rows(), 3)); }

struct Timed {
  double ms = 0;            // per step, median of the batches
  int batches = 0, batch = 0;
  double newton = 0, cg = 0;  // per timed step (implicit)
};

/// One row of `bench scaling`: a simulation at its dt, warmed up, timed in batches. An explicit
/// row that diverges is rebuilt at 0.9 × its dt (down to 0.3 × the estimate 2/ω_max, which is a
/// little high on the finest levels: at level 7 symplectic Euler diverged at 0.9 × it) and its
/// batches start over.
class TimedRow {
 public:
  TimedRow(const LevelScene& s, const Method& m, double implicit_dt, double batch_seconds)
      : s_(&s), m_(m), implicit_dt_(implicit_dt), batch_seconds_(batch_seconds) {
    build();
  }
  /// One batch, unless the row has spent `budget` seconds on batches already (it keeps one).
  void batch(double budget) {
    if (!per_step_.empty() && spent_ >= budget) return;
    if (m_.restart) restart();
    try {
      const auto t0 = Clock::now();
      for (int k = 0; k < batch_; ++k) sim_->step();
      const double t = seconds_since(t0);
      spent_ += t;
      per_step_.push_back(t / batch_);
    } catch (const SolverDiverged&) {
      if (!lower()) throw;
      batch(budget);
    }
  }
  Timed result() const {
    Timed t;
    t.batches = static_cast<int>(per_step_.size());
    t.batch = batch_;
    t.ms = 1e3 * median(per_step_);
    const double steps = static_cast<double>(t.batches) * batch_;
    t.newton = (sim_->implicit_newton_iterations() - newton0_) / steps;
    t.cg = (sim_->implicit_cg_iterations() - cg0_) / steps;
    return t;
  }
  double dt() const { return method_dt(m_, s_->limit, implicit_dt_); }
  double dt_factor() const { return m_.dt_factor; }

 private:
  void restart() { sim_->set_state(s_->start, Vertices::Zero(s_->start.rows(), 3)); }
  bool lower() {
    if (!lower_factor()) return false;
    per_step_.clear();
    spent_ = 0;
    build();
    return true;
  }
  void build() {
    for (;;) {
      sim_ = std::make_unique<Simulation>(make_sim(*s_, m_.integrator, dt(), 1));
      // warm-up: implicit Euler 4 steps (the breathing start's hardest), explicit 50 (a dt
      // beyond the limit shows within about 30 at level 7)
      const int warm = m_.integrator == Integrator::ImplicitEuler ? 4 : 50;
      try {
        const auto t0 = Clock::now();
        for (int k = 0; k < warm; ++k) sim_->step();
        batch_ = batch_size(m_, seconds_since(t0) / warm, batch_seconds_);
        newton0_ = sim_->implicit_newton_iterations();
        cg0_ = sim_->implicit_cg_iterations();
        return;
      } catch (const SolverDiverged&) {
        if (!lower_factor()) throw;
      }
    }
  }
  bool lower_factor() {
    if (m_.restart || m_.dt_factor == 0 || m_.dt_factor * 0.9 < 0.3) return false;
    std::printf("      (level %d %s diverged at %.3g x 2/w_max: rebuilt at 0.9 x that dt)\n", s_->level,
                integrator_name(m_.integrator).c_str(), m_.dt_factor);
    m_.dt_factor *= 0.9;
    return true;
  }

  const LevelScene* s_;
  Method m_;
  double implicit_dt_, batch_seconds_;
  std::unique_ptr<Simulation> sim_;
  int batch_ = 1;
  int newton0_ = 0, cg0_ = 0;
  double spent_ = 0;
  std::vector<double> per_step_;
};

/// The 1-minute load average (/proc/loadavg), or -1 where there is none: the machine is shared,
/// and a busy second core is what a thread speed-up depends on most.
double load_average() {
  std::ifstream in("/proc/loadavg");
  double load = -1;
  if (!(in >> load)) return -1;
  return load;
}

void check_output_dir(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) throw IoError(printable(dir) + ": cannot create the output folder: " + ec.message());
}

struct ScalingRow {
  int level = 0;
  long vertices = 0;
  std::string integrator;
  double dt = 0, dt_factor = 0;  // dt / (2/ω_max), 0 for implicit Euler
  Timed t;
  double per_vertex_us = 0, ratio = 0;
};

}  // namespace

int study_scaling(const ScalingArgs& a) {
  if (a.chart_only) {
    render_scaling_charts(a.out, "scaling.csv");
    return 0;
  }
  if (a.min_level < 0 || a.max_level > kMaxIcosphereLevel || a.min_level > a.max_level)
    throw InvalidInput("--min-level and --max-level must satisfy 0 <= min <= max <= " + std::to_string(kMaxIcosphereLevel));
  if (a.repeats < 1) throw InvalidInput("--repeats must be at least 1");
  if (!(a.implicit_dt > 0) || !std::isfinite(a.implicit_dt)) throw InvalidInput("--implicit-dt must be a positive number of seconds");
  check_output_dir(a.out);
  // Per-vertex costs are compared with the reference level: 4 (the "from level 4 on"), or
  // the smallest level run when the run starts above it or ends below it.
  const int ref_level = (a.min_level <= 4 && a.max_level >= 4) ? 4 : a.min_level;
  std::printf("cost of a step against vertices: the study's party balloon (%s, 4 g, fill 2 x ambient) from 1.01 x its\n"
              "static shape, levels %d..%d, one thread; symplectic Euler and Verlet at 0.9 x 2/w_max, implicit Euler at\n"
              "dt %.4g s, explicit Euler at 0.05 x (unstable at every dt: batches of <= 100 steps, each from the start);\n"
              "median of up to %d batches per row, taken in turns over all rows (fewer once a row has spent %.0f s)\n\n",
              a.material == "springs" ? "springs, k 300 N/m" : "neo-Hookean membrane, mu 4e5 Pa, H0 0.2 mm", a.min_level,
              a.max_level, a.implicit_dt, a.repeats, a.row_seconds);
  std::vector<ScalingRow> rows;
  std::map<std::string, double> ref_per_vertex;
  const auto all0 = Clock::now();
  const double load0 = load_average();
  // Every level's rows first, then their batches in turns (one batch of each row per turn), so
  // that a change in the shared machine's load reaches every level alike.
  std::vector<std::unique_ptr<LevelScene>> scenes;
  std::vector<TimedRow> timed;
  for (int level = a.min_level; level <= a.max_level; ++level) {
    scenes.push_back(std::make_unique<LevelScene>(level_scene(level, a.material)));
    const LevelScene& s = *scenes.back();
    std::printf("level %d: %d vertices, setup %.1f s (mesh, validation, static solve), 2/w_max = %.3g s\n", level,
                s.env.rest.num_vertices(), s.setup_seconds, s.limit);
    std::fflush(stdout);
    for (const Method& m : kMethods) {
      timed.emplace_back(s, m, a.implicit_dt, a.batch_seconds);
      ScalingRow r;
      r.level = level;
      r.vertices = s.env.rest.num_vertices();
      r.integrator = integrator_name(m.integrator);
      rows.push_back(r);
    }
  }
  for (int turn = 0; turn < a.repeats; ++turn)
    for (TimedRow& t : timed) t.batch(a.row_seconds);
  std::printf("\n%5s %8s %-17s %10s %8s %11s %14s %10s %7s %7s\n", "level", "vertices", "integrator", "dt (s)", "batches", "ms/step",
              "ms/sim. s", "us/vertex", "newton", "cg");
  for (size_t i = 0; i < rows.size(); ++i) {
    ScalingRow& r = rows[i];
    r.t = timed[i].result();
    r.dt = timed[i].dt();
    r.dt_factor = timed[i].dt_factor();
    r.per_vertex_us = 1e3 * r.t.ms / static_cast<double>(r.vertices);
    if (r.level == ref_level) ref_per_vertex[r.integrator] = r.per_vertex_us;
    std::printf("%5d %8ld %-17s %10.3g %8d %11.4f %14.1f %10.4f %7.2f %7.1f\n", r.level, r.vertices, r.integrator.c_str(), r.dt,
                r.t.batches, r.t.ms, r.t.ms / r.dt, r.per_vertex_us, r.t.newton, r.t.cg);
  }
  for (ScalingRow& r : rows) r.ratio = r.per_vertex_us / ref_per_vertex[r.integrator];
  std::printf("\nper-vertex cost of a step (us per vertex) over level %d's: 1 = linear in the vertices\n%-17s", ref_level, "integrator");
  for (int level = a.min_level; level <= a.max_level; ++level) std::printf(" %8s", ("L" + std::to_string(level)).c_str());
  std::printf("   from level %d on\n", ref_level);
  for (const Method& m : kMethods) {
    const std::string name = integrator_name(m.integrator);
    std::printf("%-17s", name.c_str());
    double worst = 0;
    int at = ref_level;
    for (const ScalingRow& r : rows) {
      if (r.integrator != name) continue;
      std::printf(" %8.3f", r.ratio);
      if (r.level >= ref_level && r.ratio > worst) {
        worst = r.ratio;
        at = r.level;
      }
    }
    std::printf("   largest %.2f (level %d): %s\n", worst, at,
                worst <= 1.25 ? "no faster than linear (within 25%)" : "grows faster than linear");
  }
  std::string csv = "level,vertices,integrator,threads,dt,dt_over_limit,batches,steps_per_batch,ms_per_step,ms_per_sim_second,us_per_vertex_step,"
                    "per_vertex_ratio,ratio_level,newton_per_step,cg_per_step\n";
  char line[512];
  for (const ScalingRow& r : rows) {
    std::snprintf(line, sizeof line, "%d,%ld,%s,1,%.6g,%.4g,%d,%d,%.6g,%.6g,%.6g,%.6g,%d,%.4g,%.4g\n", r.level, r.vertices,
                  r.integrator.c_str(), r.dt, r.dt_factor, r.t.batches, r.t.batch, r.t.ms, r.t.ms / r.dt, r.per_vertex_us, r.ratio, ref_level,
                  r.t.newton, r.t.cg);
    csv += line;
  }
  const std::string path = (std::filesystem::path(a.out) / "scaling.csv").string();
  write_file_atomically(path, csv);
  std::printf("\nwrote %s (%.0f s in all; load average %.2f at the start, %.2f at the end)\n", path.c_str(), seconds_since(all0),
              load0, load_average());
  if (a.charts) render_scaling_charts(a.out, "scaling.csv");
  return 0;
}

int study_threads(const ThreadsArgs& a) {
  if (a.chart_only) {
    render_scaling_charts(a.out, "threads.csv");
    return 0;
  }
  if (a.level < 0 || a.level > kMaxIcosphereLevel)
    throw InvalidInput("--level must be 0.." + std::to_string(kMaxIcosphereLevel));
  if (a.threads.empty()) throw InvalidInput("--threads needs at least one count");
  for (int n : a.threads)
    if (n < 1) throw InvalidInput("--threads counts must be at least 1, got " + std::to_string(n));
  if (a.repeats < 1) throw InvalidInput("--repeats must be at least 1");
  check_output_dir(a.out);
  const char* policy_env = std::getenv("OMP_WAIT_POLICY");
  const std::string policy = policy_env && *policy_env ? printable(policy_env, 20) : "default";
  const std::string header =
      "level,vertices,integrator,dt,threads,hardware_threads,turns,steps_per_batch,ms_per_step,speedup,max_position_difference,"
      "omp_wait_policy\n";
  const std::string path = (std::filesystem::path(a.out) / "threads.csv").string();
  std::string csv = header;
  if (a.append && std::filesystem::exists(path)) {
    // keep the rows of other wait policies (this policy's are replaced)
    std::ifstream in(path);
    std::string line;
    std::getline(in, line);
    if (line + "\n" != header) throw InvalidInput(printable(path) + ": --append needs a threads.csv of this version (its header differs)");
    while (std::getline(in, line))
      if (!line.empty() && line.substr(line.rfind(',') + 1) != policy) csv += line + "\n";
  }
  const double load0 = load_average();
  const LevelScene s = level_scene(a.level, a.material);
  const unsigned hardware = std::thread::hardware_concurrency();
  std::printf("cost of a step against threads: level %d (%d vertices), the party balloon of `bench scaling`;\n"
              "%u hardware threads, OpenMP %s, OMP_WAIT_POLICY %s; the thread counts take turns (one batch each per turn), %d turns;\n"
              "'same' compares every vertex with the first count's run after the last turn (0: bit-identical)\n\n",
              a.level, s.env.rest.num_vertices(), hardware, Simulation::threads_available() ? "on" : "off (threads run serially)",
              policy.c_str(), a.repeats);
  std::printf("%-17s %10s %8s %11s %9s %12s\n", "integrator", "dt (s)", "threads", "ms/step", "speed-up", "max |dx| (m)");
  char line[512];
  for (const Method& m : kMethods) {
    const bool implicit = m.integrator == Integrator::ImplicitEuler;
    // explicit methods at no more than `bench step`'s 0.5 x 2/w_max: a step costs the same at
    // any dt, and no row may diverge here
    Method at = m;
    at.dt_factor = std::min(at.dt_factor, 0.5);
    const double dt = method_dt(at, s.limit, a.implicit_dt);
    std::vector<Simulation> sims;
    for (int n : a.threads) sims.push_back(make_sim(s, m.integrator, dt, n));
    // warm-up, and the batch size from the first count's warm-up
    int batch = 0;
    for (size_t i = 0; i < sims.size(); ++i) {
      const int warm = implicit ? 4 : 20;
      const auto t0 = Clock::now();
      for (int k = 0; k < warm; ++k) sims[i].step();
      if (i == 0) batch = batch_size(m, seconds_since(t0) / warm, a.batch_seconds);
    }
    std::vector<std::vector<double>> per_step(sims.size());
    for (int r = 0; r < a.repeats; ++r)
      for (size_t i = 0; i < sims.size(); ++i) {
        if (m.restart) restart(sims[i], s);
        const auto t0 = Clock::now();
        for (int k = 0; k < batch; ++k) sims[i].step();
        per_step[i].push_back(seconds_since(t0) / batch);
      }
    const double ms1 = 1e3 * median(per_step[0]);
    for (size_t i = 0; i < sims.size(); ++i) {
      const double ms = 1e3 * median(per_step[i]);
      const double diff = (sims[i].positions() - sims[0].positions()).cwiseAbs().maxCoeff();
      std::printf("%-17s %10.3g %8d %11.4f %9.3f %12.3g\n", integrator_name(m.integrator).c_str(), dt, a.threads[i], ms, ms1 / ms,
                  diff);
      std::snprintf(line, sizeof line, "%d,%d,%s,%.6g,%d,%u,%d,%d,%.6g,%.6g,%.6g,%s\n", a.level, s.env.rest.num_vertices(),
                    integrator_name(m.integrator).c_str(), dt, a.threads[i], hardware, a.repeats, batch, ms, ms1 / ms, diff,
                    policy.c_str());
      csv += line;
    }
    std::fflush(stdout);
  }
  write_file_atomically(path, csv);
  std::printf("\nspeed-up = ms per step with %d thread(s) / ms per step with N, medians of the turns;\n"
              "load average %.2f at the start, %.2f at the end\nwrote %s\n",
              a.threads[0], load0, load_average(), path.c_str());
  if (a.charts) render_scaling_charts(a.out, "threads.csv");
  return 0;
}

void render_scaling_charts(const std::string& dir, const std::string& only) {
  namespace fs = std::filesystem;
  const fs::path d(dir);
  if (!only.empty() && !fs::exists(d / only)) throw IoError(printable((d / only).string()) + ": no such file to draw a chart from");
  auto plot = [&](const std::string& name, const std::string& script) { run_gnuplot(dir, name, script); };
  const char* names[] = {"explicit_euler", "symplectic_euler", "velocity_verlet", "implicit_euler"};
  if (fs::exists(d / "scaling.csv") && (only.empty() || only == "scaling.csv")) {
    // One datablock per integrator (the CSV interleaves them by level, and gnuplot breaks a line
    // at every skipped row): vertices, ms per step, ms per simulated second, and the same with
    // the per-vertex cost held at the reference level's (the dashed "linear" guides).
    std::map<std::string, std::string> blocks;
    int lo = 99, hi = -1;
    std::string ref = "?";
    {
      std::ifstream in(d / "scaling.csv");
      std::string line;
      std::getline(in, line);
      while (std::getline(in, line)) {
        const std::vector<std::string> f = split_csv(line);
        if (f.size() < 13) continue;
        lo = std::min(lo, std::atoi(f[0].c_str()));
        hi = std::max(hi, std::atoi(f[0].c_str()));
        ref = f[12];
        const double ratio = std::atof(f[11].c_str());
        if (!(ratio > 0)) continue;
        char row[256];
        std::snprintf(row, sizeof row, "%s %s %s %.6g %.6g\n", f[1].c_str(), f[8].c_str(), f[9].c_str(),
                      std::atof(f[8].c_str()) / ratio, std::atof(f[9].c_str()) / ratio);
        blocks[f[2]] += row;
      }
    }
    std::string s = "set terminal pngcairo size 1200,520 font 'sans,10' noenhanced\nset output 'scaling.png'\n";
    for (int i = 0; i < 4; ++i) s += "$d" + std::to_string(i) + " << EOD\n" + blocks[names[i]] + "EOD\n";
    s += "set multiplot layout 1,2 title 'Cost of a step against vertices (icosphere levels " + std::to_string(lo) + ".." + std::to_string(hi) +
         ", one thread; dashed: the per-vertex cost held at level " + ref + "''s)'\n"
         "set grid\nset logscale xy\nset autoscale xfix\nset offsets graph 0.03, graph 0.03, 0, 0\nset key top left font ',8'\nset xlabel 'vertices'\nset format y '%g'\n";
    auto panel = [&](const std::string& title, const std::string& ylabel, int col) {
      std::string p = "set title '" + title + "'\nset ylabel '" + ylabel + "'\nplot ";
      for (int i = 0; i < 4; ++i) {
        if (blocks[names[i]].empty()) continue;
        if (p.back() != ' ') p += ", \\\n     ";
        const std::string lt = std::to_string(i + 1), block = "$d" + std::to_string(i);
        p += block + " using 1:" + std::to_string(col) + " with linespoints lt " + lt + " pt 7 title '" + names[i] + "', \\\n     " +
             block + " using 1:" + std::to_string(col + 2) + " with lines lt " + lt + " dt 2 notitle";
      }
      return p + "\n";
    };
    s += panel("ms per step", "ms per step (median)", 2);
    s += panel("ms per simulated second (explicit at their stable dt, implicit Euler at its fixed dt)", "ms per simulated second", 3);
    plot("scaling", s + "unset multiplot\n");
  }
  if (fs::exists(d / "threads.csv") && (only.empty() || only == "threads.csv")) {
    // one datablock per integrator and OpenMP wait policy: threads, speed-up
    std::string level = "?", hardware = "?";
    std::vector<std::string> keys;  // in the file's order
    std::map<std::string, std::string> blocks;
    {
      std::ifstream in(d / "threads.csv");
      std::string line;
      std::getline(in, line);
      while (std::getline(in, line)) {
        const std::vector<std::string> f = split_csv(line);
        if (f.size() < 12) continue;
        level = f[0] + " (" + f[1] + " vertices)";
        hardware = f[5];
        const std::string key = f[2] + ", OMP_WAIT_POLICY " + f[11];
        if (!blocks.count(key)) keys.push_back(key);
        blocks[key] += f[4] + " " + f[9] + "\n";
      }
    }
    std::string s = "set terminal pngcairo size 900,560 font 'sans,10' noenhanced\nset output 'threads.png'\nset grid\n";
    for (size_t i = 0; i < keys.size(); ++i) s += "$t" + std::to_string(i) + " << EOD\n" + blocks[keys[i]] + "EOD\n";
    s += "set title 'Speed-up of a step against threads, icosphere level " + level + ", " + hardware + " hardware threads'\n"
         "set xlabel 'threads asked for'\nset ylabel 'speed-up (ms per step with 1 thread / with N)'\nset key top right font ',8'\n"
         "set xrange [0.5:*]\nset yrange [0:" + std::to_string(std::max(2, std::atoi(hardware.c_str())) + 1) + "]\nset xtics 1\n"
         "plot (x < " + hardware + " ? x : " + hardware + ") with lines dt 2 lc rgb 'gray' title 'ideal on " + hardware + " cores', \\\n"
         "     1 with lines dt 3 lc rgb 'black' title 'no speed-up'";
    for (size_t i = 0; i < keys.size(); ++i) {
      const bool spinning = keys[i].find("default") != std::string::npos || keys[i].find("active") != std::string::npos;
      int lt = 1;  // one colour per integrator, a line style per wait policy
      for (int k = 0; k < 4; ++k)
        if (keys[i].rfind(names[k], 0) == 0) lt = k + 1;
      s += ", \\\n     $t" + std::to_string(i) + " using 1:2 with linespoints lt " + std::to_string(lt) + " pt " + (spinning ? "6" : "7") +
           " dt " + (spinning ? "4" : "1") + " title '" + keys[i] + "'";
    }
    plot("threads", s + "\n");
  }
}

}  // namespace balloon::cli
