// `balloon bench ...`: timing studies. Medians of repeated runs in one process; ratios compare
// within the same run. Machines are shared and noisy: read the medians, not single runs.

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <vector>

#include "balloon/errors.hpp"
#include "balloon/geometry/icosphere.hpp"
#include "balloon/geometry/silhouette.hpp"
#include "balloon/physics/drag.hpp"
#include "balloon/physics/equilibrium.hpp"
#include "balloon/physics/simulation.hpp"
#include "cli/commands.hpp"
#include "cli/study.hpp"

namespace balloon::cli {
namespace {

struct BenchArgs {
  std::string material = "springs";
  int level = 5;
  int repeats = 15;
  int min_level = 2, max_level = 4;
  bool quick = false;
  std::string out = "docs/bench";
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

int bench_silhouette(const BenchArgs& a) {
  const TriMesh m = icosphere(a.level, 0.15);
  // A deformed balloon (so the refit has work to do): squashed and bulged a little.
  Vertices X = m.V();
  for (Eigen::Index i = 0; i < X.rows(); ++i) {
    X(i, 2) *= 0.9 + 0.05 * std::sin(7 * X(i, 0) / 0.15);
    X(i, 0) *= 1.1;
  }
  const Eigen::Vector3d dir = Eigen::Vector3d(0.3, -0.4, 0.87).normalized();
  SilhouetteCaster caster(m.F(), m.num_vertices());
  SilhouetteOptions ref;
  ref.grid = 1024;
  ref.refine = 16;
  const double reference = caster.area(X, dir, ref).area;
  std::printf("silhouette of an icosphere level %d (%d vertices, %d faces), %d repeats, median times;\n"
              "each evaluation = upload + BVH refit + cast; reference area %.8g m^2 (grid 1024, refine 16)\n\n",
              a.level, m.num_vertices(), m.num_faces(), a.repeats, reference);
  std::printf("%-22s %10s %12s %12s %12s\n", "sampling", "cast", "refit+cast", "area error", "estimate");
  std::vector<double> refit_only;
  for (int r = 0; r < a.repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    caster.update(X);
    refit_only.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  struct Row {
    int grid, refine;
  };
  for (const Row row : {Row{128, 1}, Row{256, 1}, Row{512, 1}, Row{64, 8}, Row{128, 8}}) {
    SilhouetteOptions o;
    o.grid = row.grid;
    o.refine = row.refine;
    std::vector<double> cast_t, both_t, err;
    SilhouetteResult res;
    for (int r = 0; r < a.repeats; ++r) {
      o.seed = static_cast<unsigned>(r + 1);
      const auto t0 = std::chrono::steady_clock::now();
      caster.update(X);
      const auto t1 = std::chrono::steady_clock::now();
      res = caster.area(dir, o);
      const auto t2 = std::chrono::steady_clock::now();
      cast_t.push_back(std::chrono::duration<double>(t2 - t1).count());
      both_t.push_back(std::chrono::duration<double>(t2 - t0).count());
      err.push_back(std::abs(res.area / reference - 1.0));
    }
    char label[64];
    if (row.refine > 1) std::snprintf(label, sizeof label, "grid %d, outline x%d^2", row.grid, row.refine);
    else std::snprintf(label, sizeof label, "grid %d", row.grid);
    std::printf("%-22s %8.2f ms %9.2f ms %12.2e %12.2e   (%ld rays)\n", label, 1e3 * median(cast_t), 1e3 * median(both_t),
                median(err), res.error_estimate / reference, res.rays);
  }
  std::printf("\nrefit alone: %.3f ms median; face projection (for comparison): ", 1e3 * median(refit_only));
  std::vector<double> proj;
  double p = 0;
  for (int r = 0; r < a.repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    p = face_projection_area(X, m.F(), dir);
    proj.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  std::printf("%.3f ms, error %.2e (convex shape)\n", 1e3 * median(proj), std::abs(p / reference - 1.0));
  return kOk;
}

/// A party balloon at level L, inflated to its static equilibrium and breathing slightly.
Simulation bench_balloon(int level, Integrator integrator, double dt, int threads = 1,
                         const std::string& material = "springs") {
  EnvelopeModel env = study_balloon(level, material);
  Gas gas;
  gas.moles = 2.0 * 101325.0 * env.rest_volume / (kGasConstant * gas.temperature);
  Environment e;
  SimulationOptions o;
  o.integrator = integrator;
  o.dt = dt;
  o.edge_damping = 0.0005;
  o.threads = threads;
  const EquilibriumResult eq = solve_equilibrium(env, gas, 101325.0);
  Simulation sim(env, gas, e, o);
  sim.set_state(1.01 * eq.X, Vertices::Zero(eq.X.rows(), 3));
  return sim;
}

int bench_step(const BenchArgs& a) {
  std::printf("one step of a level-%d party balloon of %s (inflated, breathing), median of %d batches\n\n", a.level,
              a.material == "springs" ? "springs (k 300 N/m)" : "neo-Hookean membrane (mu 4e5 Pa, H0 0.2 mm)", a.repeats);
  double limit = 0;
  {
    Simulation probe = bench_balloon(a.level, Integrator::SymplecticEuler, 1e-6, 1, a.material);
    limit = probe.stability_limit();
  }
  std::printf("explicit stability limit 2/w_max = %.3g s\n", limit);
  std::printf("%-18s %8s %12s %14s %16s\n", "integrator", "threads", "dt (s)", "ms per step", "ms per sim. s");
  struct Row {
    Integrator integrator;
    double dt;
    int batch, threads;
  };
  const Row rows[] = {{Integrator::ExplicitEuler, 0.05 * limit, 100, 1},  {Integrator::SymplecticEuler, 0.5 * limit, 100, 1},
                      {Integrator::VelocityVerlet, 0.5 * limit, 100, 1},  {Integrator::ExplicitEuler, 0.05 * limit, 100, 2},
                      {Integrator::SymplecticEuler, 0.5 * limit, 100, 2}, {Integrator::VelocityVerlet, 0.5 * limit, 100, 2},
                      {Integrator::ImplicitEuler, 1.0 / 240, 24, 1}};  // batches of 0.1 s: mostly settled steps
  for (const Row row : rows) {
    Simulation sim = bench_balloon(a.level, row.integrator, row.dt, row.threads, a.material);
    std::vector<double> per_step;
    for (int r = 0; r < a.repeats; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      for (int k = 0; k < row.batch; ++k) sim.step();
      per_step.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / row.batch);
    }
    const double ms = 1e3 * median(per_step);
    std::printf("%-18s %8d %12.3g %14.4f %16.1f\n", integrator_name(row.integrator).c_str(), row.threads, row.dt, ms, ms / row.dt);
  }
  return kOk;
}

}  // namespace

void add_bench_command(CLI::App& app, std::function<int()>& run) {
  auto a = std::make_shared<BenchArgs>();
  CLI::App* cmd = app.add_subcommand("bench", "Timing studies (medians of repeated runs)");
  cmd->require_subcommand(1);
  CLI::App* sil = cmd->add_subcommand("silhouette", "Cost and error of one silhouette evaluation against ray count");
  sil->add_option("--level", a->level, "Icosphere level")->capture_default_str()->check(CLI::Range(0, kMaxIcosphereLevel));
  sil->add_option("--repeats", a->repeats, "Repeats per configuration")->capture_default_str()->check(CLI::Range(1, 1000));
  sil->callback([a, &run] { run = [a] { return bench_silhouette(*a); }; });
  CLI::App* step = cmd->add_subcommand("step", "Cost of one step per integrator");
  step->add_option("--level", a->level, "Icosphere level")->capture_default_str()->check(CLI::Range(0, kMaxIcosphereLevel));
  step->add_option("--repeats", a->repeats, "Batches per integrator")->capture_default_str()->check(CLI::Range(1, 1000));
  step->add_option("--material", a->material, "springs or neo_hookean")->capture_default_str()->check(CLI::IsMember({"springs", "neo_hookean"}));
  step->callback([a, &run] { run = [a] { return bench_step(*a); }; });
  CLI::App* integ = cmd->add_subcommand("integrators", "Error against wall time per integrator and level, and stability limits (CSV + charts)");
  integ->add_option("--min-level", a->min_level, "Smallest icosphere level")->capture_default_str()->check(CLI::Range(0, kMaxIcosphereLevel));
  integ->add_option("--max-level", a->max_level, "Largest icosphere level")->capture_default_str()->check(CLI::Range(0, kMaxIcosphereLevel));
  integ->add_option("--out", a->out, "Folder for the CSVs and PNG charts")->capture_default_str();
  integ->add_flag("--quick", a->quick, "Shorter runs (for a smoke test)");
  integ->add_option("--material", a->material, "springs or neo_hookean")->capture_default_str()->check(CLI::IsMember({"springs", "neo_hookean"}));
  CLI::App* drag = cmd->add_subcommand("drag", "Drag-area error against cost per method, and geometry error and validation cost (CSV + charts)");
  drag->add_option("--out", a->out, "Folder for the CSVs and PNG charts")->capture_default_str();
  drag->callback([a, &run] {
    run = [a] {
      study_drag_and_geometry(a->out, "meshes");
      render_charts(a->out);
      return kOk;
    };
  });
  CLI::App* meshes = cmd->add_subcommand("meshes", "Icosphere against UV sphere and subdivided octahedron: volume error, strain spread");
  meshes->add_option("--out", a->out, "Folder for the CSV")->capture_default_str();
  meshes->callback([a, &run] {
    run = [a] {
      study_mesh_types(a->out);
      return kOk;
    };
  });
  auto ec = std::make_shared<EnvelopeCostArgs>();
  if (const char* real = std::getenv("BALLOON_REAL_MESHES")) ec->real_dir = real;
  else ec->real_dir = "../shared/meshes/real";
  CLI::App* env = cmd->add_subcommand("envelopes", "Cost of a step on every mesh against the icosphere's (Newton, CG, ms per step and per vertex)");
  env->add_option("meshes", ec->meshes, "Mesh files or icosphere:L (default: icosphere:3, meshes/ and the real corpus)");
  env->add_option("--material", ec->material, "springs or neo_hookean")->capture_default_str();
  env->add_option("--integrator", ec->integrator, "Integrator")->capture_default_str();
  env->add_option("--dt", ec->dt, "Time step, s")->capture_default_str()->check(CLI::PositiveNumber);
  env->add_option("--steps", ec->steps, "Steps per run")->capture_default_str()->check(CLI::Range(1, 100000));
  env->add_option("--repeats", ec->repeats, "Runs per mesh (median)")->capture_default_str()->check(CLI::Range(1, 100));
  env->add_option("--threads", ec->threads, "Threads (0: automatic)")->capture_default_str()->check(CLI::Range(0, 64));
  env->add_option("--csv", ec->csv, "Also write the table as CSV here");
  env->callback([ec, &run] {
    run = [ec] { return study_envelope_cost(*ec); };
  });
  auto sc = std::make_shared<ScalingArgs>();
  CLI::App* scaling = cmd->add_subcommand("scaling", "ms per step and per simulated second against vertices, per integrator (CSV + chart)");
  scaling->add_option("--min-level", sc->min_level, "Smallest icosphere level")->capture_default_str()->check(CLI::Range(0, kMaxIcosphereLevel));
  scaling->add_option("--max-level", sc->max_level, "Largest icosphere level")->capture_default_str()->check(CLI::Range(0, kMaxIcosphereLevel));
  scaling->add_option("--repeats", sc->repeats, "Timed batches per row (median)")->capture_default_str()->check(CLI::Range(1, 1000));
  scaling->add_option("--row-seconds", sc->row_seconds, "Stop a row's batches after this long (at least one)")->capture_default_str()->check(CLI::PositiveNumber);
  scaling->add_option("--batch-seconds", sc->batch_seconds, "Length of an explicit batch, s (by the warm-up's cost per step)")->capture_default_str()->check(CLI::PositiveNumber);
  scaling->add_option("--implicit-dt", sc->implicit_dt, "Implicit Euler's dt, s")->capture_default_str()->check(CLI::PositiveNumber);
  scaling->add_option("--material", sc->material, "springs or neo_hookean")->capture_default_str()->check(CLI::IsMember({"springs", "neo_hookean"}));
  scaling->add_option("--out", sc->out, "Folder for scaling.csv and scaling.png")->capture_default_str();
  scaling->add_flag("!--no-chart", sc->charts, "Write the CSV only");
  scaling->add_flag("--chart-only", sc->chart_only, "Run nothing: draw OUT/scaling.png from OUT/scaling.csv");
  scaling->callback([sc, &run] { run = [sc] { return study_scaling(*sc); }; });
  auto th = std::make_shared<ThreadsArgs>();
  CLI::App* threads = cmd->add_subcommand("threads", "Speed-up of a step against the thread count on one level, and whether results change (CSV + chart)");
  threads->add_option("--level", th->level, "Icosphere level")->capture_default_str()->check(CLI::Range(0, kMaxIcosphereLevel));
  threads->add_option("--threads", th->threads, "Thread counts, the first the baseline (e.g. 1,2,4)")->delimiter(',')->capture_default_str()->check(CLI::Range(1, 256));
  threads->add_option("--repeats", th->repeats, "Turns (one batch per count per turn; medians)")->capture_default_str()->check(CLI::Range(1, 1000));
  threads->add_option("--batch-seconds", th->batch_seconds, "Length of an explicit batch with the first count, s")->capture_default_str()->check(CLI::PositiveNumber);
  threads->add_option("--implicit-dt", th->implicit_dt, "Implicit Euler's dt, s")->capture_default_str()->check(CLI::PositiveNumber);
  threads->add_option("--material", th->material, "springs or neo_hookean")->capture_default_str()->check(CLI::IsMember({"springs", "neo_hookean"}));
  threads->add_option("--out", th->out, "Folder for threads.csv and threads.png")->capture_default_str();
  threads->add_flag("!--no-chart", th->charts, "Write the CSV only");
  threads->add_flag("--chart-only", th->chart_only, "Run nothing: draw OUT/threads.png from OUT/threads.csv");
  threads->add_flag("--append", th->append, "Keep OUT/threads.csv's rows of other OMP_WAIT_POLICY values (replace this one's)");
  threads->callback([th, &run] { run = [th] { return study_threads(*th); }; });
  CLI::App* fail = cmd->add_subcommand("failures", "Where each method fails: one run per case (CSV)");
  fail->add_option("--out", a->out, "Folder for the CSV")->capture_default_str();
  fail->callback([a, &run] {
    run = [a] {
      study_failures(a->out);
      return kOk;
    };
  });
  integ->callback([a, &run] {
    run = [a] {
      study_integrators(a->out, a->min_level, a->max_level, a->quick, a->material);
      render_charts(a->out);
      return kOk;
    };
  });
}

}  // namespace balloon::cli
