#pragma once
// Private to the balloon binary: the speed-against-accuracy studies behind `balloon bench`.

#include <string>
#include <vector>

#include "balloon/physics/envelope.hpp"
#include "balloon/io/scene.hpp"

namespace balloon::cli {

/// Integrators: error against wall time on (a) a damped inflation measured against the static
/// solver and (b) a rising, drifting balloon against a fine-dt reference; and the largest stable
/// dt per integrator and level by bisection next to 2/ω_max. Writes CSVs into `dir`.
/// `material`: "springs" (uniform k = 300 N/m) or "neo_hookean" (μ = 4e5 Pa, H0 = 0.2 mm).
void study_integrators(const std::string& dir, int min_level, int max_level, bool quick,
                       const std::string& material = "springs");

/// The study's party balloon at an icosphere level: R0 0.15 m, 4 g, of `material` (as above).
/// Throws InvalidInput for another material name.
EnvelopeModel study_balloon(int level, const std::string& material);

/// Drag area: error against cost of sphere, face projection and silhouette (several ray counts)
/// on a convex (ellipsoid) and concave envelopes (the project's meshes, if found under
/// `meshes_dir`); geometry: volume and area error and validation cost against icosphere level.
void study_drag_and_geometry(const std::string& dir, const std::string& meshes_dir);

/// Mesh type: icosphere against a UV sphere and a subdivided octahedron at (nearly) equal vertex
/// counts: rest volume error, and the spread of edge strain at the static equilibrium.
void study_mesh_types(const std::string& dir);

/// Renders every chart in `dir` with gnuplot (pngcairo) from the CSVs there.
/// Where each method fails: explicit Euler undamped, stiff springs at a soft envelope's dt, a very
/// soft envelope, a slack envelope pressurised at once. Prints a table; writes DIR/failures.csv.
void study_failures(const std::string& dir);

void render_charts(const std::string& dir);

/// Writes `script` to DIR/NAME.gp and runs gnuplot on it in `dir` (which writes the PNG the script
/// names). Throws IoError if gnuplot fails.
void run_gnuplot(const std::string& dir, const std::string& name, const std::string& script);

/// What `balloon bench envelopes` measures.
struct EnvelopeCostArgs {
  std::vector<std::string> meshes;  ///< mesh files or "icosphere:L"; empty: icosphere:3, then every mesh in the folders below
  std::string meshes_dir = "meshes";
  std::string real_dir;             ///< the real corpus (../shared/meshes/real or $BALLOON_REAL_MESHES), or ""
  std::string material = "springs";  ///< springs or neo_hookean
  std::string integrator = "implicit_euler";
  double dt = 0.002;
  int steps = 150;
  int repeats = 3;
  int threads = 1;
  std::string csv;  ///< also write the table here ("" : no)
};

/// The default scene on `mesh` (a file scaled to the volume of a sphere of radius 0.15 m, or an
/// icosphere), with springs or a neo-Hookean membrane (μ = 4e5 Pa, H0 = 0.2 mm). Throws as
/// scene_mesh does for a mesh that is not a valid envelope.
Scene envelope_cost_scene(const std::string& mesh, const std::string& material);

/// Cost per step (Newton and CG per step, ms per step, µs per vertex, ratio to the icosphere's)
/// on each mesh that is a valid envelope, printed as a table (and as CSV when asked).
int study_envelope_cost(const EnvelopeCostArgs& args);

/// What `balloon bench scaling` measures: ms per step and per simulated second against the
/// icosphere level, per integrator, one thread (src/cli/scaling.cpp).
struct ScalingArgs {
  int min_level = 2, max_level = 7;
  int repeats = 9;            ///< batches per row (median); fewer once a row has taken row_seconds
  double row_seconds = 60;    ///< time budget of one row's batches, s (at least one batch)
  double batch_seconds = 0.2; ///< an explicit batch's length, s, by the warm-up's cost per step
  double implicit_dt = 1.0 / 240;
  std::string material = "springs";
  std::string out = "docs/bench";
  bool charts = true;
  bool chart_only = false;  ///< run nothing: draw the chart from OUT/scaling.csv
};

/// Runs it: prints the table and the per-vertex ratios to level 4's, writes OUT/scaling.csv and
/// (with charts) OUT/scaling.png. Throws InvalidInput for levels out of range.
int study_scaling(const ScalingArgs& args);

/// What `balloon bench threads` measures: ms per step against the thread count on one level.
struct ThreadsArgs {
  int level = 6;
  std::vector<int> threads = {1, 2, 4};
  int repeats = 9;  ///< turns (each count one batch per turn; medians)
  double batch_seconds = 0.2;  ///< an explicit batch's length with the first count, s
  double implicit_dt = 1.0 / 240;
  std::string material = "springs";
  std::string out = "docs/bench";
  bool charts = true;
  bool chart_only = false;  ///< run nothing: draw the chart from OUT/threads.csv
  bool append = false;      ///< keep OUT/threads.csv's rows of other OMP_WAIT_POLICY values
};

/// Runs it: speed-up against the first count and the largest position difference from the
/// first count's run (0 when the results do not depend on the thread count); writes
/// OUT/threads.csv and (with charts) OUT/threads.png.
int study_threads(const ThreadsArgs& args);

/// Renders scaling.png and threads.png from the CSVs in `dir` that exist (gnuplot, pngcairo).
/// Throws IoError when `only` names a CSV that is not there, or gnuplot fails.
void render_scaling_charts(const std::string& dir, const std::string& only = "");

}  // namespace balloon::cli
