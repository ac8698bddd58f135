// `balloon simulate [SCENE.json]`: run a scene (or the built-in default) and write its outputs.

#include <CLI/CLI.hpp>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <memory>
#include <unistd.h>

#include "balloon/errors.hpp"
#include "balloon/io/runner.hpp"
#include "balloon/io/scene.hpp"
#include "cli/commands.hpp"

namespace balloon::cli {
namespace {

std::atomic<bool> g_stop{false};
volatile std::sig_atomic_t g_signal = 0;
extern "C" void on_signal(int sig) {
  g_signal = sig;
  g_stop.store(true);
}

struct SimulateArgs {
  std::string scene;
  std::string out = "balloon-out";
  bool quiet = false;
  bool print_scene = false;
  bool render = false;
  double tolerance = -1;
};

int run_simulate(const SimulateArgs& args) {
  Scene scene = args.scene.empty() ? default_scene() : load_scene(args.scene);
  if (args.render) scene.render = true;
  if (args.tolerance >= 0) {
    if (!(args.tolerance < 1))
      throw InvalidInput("--tolerance must be a relative error below 1 (e.g. 0.01 for 1%), or 0 for off; got " + std::to_string(args.tolerance));
    scene.tolerance = args.tolerance;
  }
  if (args.print_scene) {
    std::cout << scene_to_json(scene) << "\n";
    return kOk;
  }
  RunOptions ro;
  ro.out_dir = args.out;
  ro.stop = &g_stop;
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  const bool bar = !args.quiet && ::isatty(2);
  if (bar) {
    ro.progress = [](double fraction, const Diagnostics& d) {
      const int width = 30, filled = static_cast<int>(fraction * width);
      std::fprintf(stderr, "\r[%.*s%.*s] %3.0f%%  t %.3f s  V %.4g m^3  gauge %.4g Pa  strain %.3f  z %.3f m ",
                   filled, "##############################", width - filled, "..............................",
                   100 * fraction, d.time, d.volume, d.gauge, d.max_strain, d.centroid.z());
      std::fflush(stderr);
    };
  }
  const RunSummary s = run_scene(scene, ro);
  if (bar) std::fprintf(stderr, "\r%*s\r", 110, "");
  if (!args.quiet) std::cout << format_report(s);
  if (s.status == "interrupted") return 128 + (g_signal ? static_cast<int>(g_signal) : SIGINT);
  if (s.status == "failed") return kRunFailed;
  return s.status == "diverged" ? kFailure : kOk;
}

}  // namespace

void add_simulate_command(CLI::App& app, std::function<int()>& run) {
  auto args = std::make_shared<SimulateArgs>();
  CLI::App* cmd = app.add_subcommand("simulate", "Run a scene (default: the built-in party balloon) and write its outputs");
  cmd->add_option("scene", args->scene, "Scene file (JSON; see docs/scene.md). Omit for the default scene");
  cmd->add_option("--out", args->out, "Output directory (created if missing)")->capture_default_str();
  cmd->add_flag("--quiet", args->quiet, "No progress bar and no report");
  cmd->add_flag("--render", args->render, "Also draw every frame as a PNG, coloured by strain");
  cmd->add_option("--tolerance", args->tolerance,
                  "Relative accuracy to meet (e.g. 0.01): choose mesh level, drag area, integrator and dt for it (0: off; "
                  "overrides solver.tolerance)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--print-scene", args->print_scene, "Print the scene with every default filled in, and exit");
  cmd->footer(
      "Exit status: 0 completed or popped; 2 bad input (nothing written); 3 the solver diverged; 4 the run failed "
      "after it started (e.g. the envelope left the standard atmosphere, or a frame could not be written); "
      "130 / 143 interrupted. With 3, 4 and 130 / 143 the outputs hold everything up to the last good state.\n");
  cmd->callback([args, &run] { run = [args] { return run_simulate(*args); }; });
}

}  // namespace balloon::cli
