// The thin `balloon` binary: parses the command line and dispatches to a subcommand.

#include <CLI/CLI.hpp>

#include <iostream>

#include "balloon/errors.hpp"
#include "cli/commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"balloon: deformable balloon envelopes on verified triangle meshes"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "balloon 0.1.0");
  std::function<int()> run;
  balloon::cli::add_check_command(app, run);
  balloon::cli::add_simulate_command(app, run);
  balloon::cli::add_render_command(app, run);
  balloon::cli::add_bench_command(app, run);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : balloon::cli::kBadInput;
  }
  try {
    return run ? run() : balloon::cli::kBadInput;
  } catch (const balloon::InvalidInput& e) {
    std::cerr << "balloon: " << e.what() << "\n";
    return balloon::cli::kBadInput;
  } catch (const balloon::IoError& e) {
    std::cerr << "balloon: " << e.what() << "\n";
    return balloon::cli::kBadInput;
  } catch (const balloon::SolverDiverged& e) {
    std::cerr << "balloon: " << e.what() << "\n";
    return balloon::cli::kFailure;
  } catch (const std::exception& e) {
    std::cerr << "balloon: internal error: " << e.what() << "\n";
    return balloon::cli::kFailure;
  }
}
