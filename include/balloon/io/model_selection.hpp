#pragma once
/// \file model_selection.hpp
/// Choosing no more model than a scene needs: from a relative tolerance, the icosphere level,
/// the drag-area method, the integrator and its dt, with the reasons and the predicted cost of
/// the alternatives.
///
/// The tolerance is first split in three equal shares, one per error source, each from its own
/// model; then the mesh and dt are chosen together (below):
///  - mesh: an icosphere of level L misses the sphere's volume by e(L) = 0.55 · 4^−L (fitted to
///    `balloon check icosphere:L` for L = 3..6: 8.6e−3, 2.2e−3, 5.4e−4, 1.4e−4); the coarsest L
///    in 2..6 with e(L) ≤ tol/3. An imported mesh keeps its surface; the number of midpoint
///    subdivisions (0..2 more) comes from the same fit carried over by edge length,
///    e = 0.376 (h/R)² (level L has mean edge h = 1.2 R 2^−L; R = sqrt(A/4π), h halving per
///    subdivision). That is a model, not a measurement: for the bear it predicts 2.0e−3; an
///    interim pilot pair of 0.1 s runs with and without one more subdivision measured 1.0e−3,
///    but cost 20 s of selection, so it was dropped;
///  - drag area: the equal-volume sphere where it is within tol/3 of the silhouette along the
///    coarse pilot's flow (about 20 samples, each error weighted by the sample's drag |u|² A
///    against the largest; at rest along the axes and a diagonal where the pilot saw no flow),
///    else the face projection where that is (a convex envelope), else the silhouette cast for
///    an accuracy of tol/3;
///  - time: implicit Euler is first order, so its error is C·dt. C is measured on the scene
///    itself: a pilot runs the scene (at icosphere level 2 for an icosphere: the study shows the
///    trajectory error of implicit Euler does not depend on the level; the imported mesh itself
///    otherwise, over at most 0.1 s; the pilots use the sphere's drag area) at dt0 and dt0/2, and the difference of their volume, gauge
///    pressure and centroid series is C·dt0/2 (Richardson). dt = (tol/3) / C, at most dt0 (dt0
///    starts at 8 ms and halves until the pilot runs). Symplectic Euler at half its stability
///    limit is the alternative, piloted the same way (a slack envelope can wrinkle and pop under
///    it); the cheaper of the two by predicted wall time is chosen, from per-step costs timed at
///    the chosen mesh. BDF2 is piloted too where implicit Euler needs a dt below the pilot's: its
///    error e2 at dt0 from a pilot pair of its own, taken to fall only in proportion to dt below
///    dt0 (one pair cannot show second order), and a candidate only where e2 is below implicit
///    Euler's C dt0; the cheapest candidate by predicted wall time is chosen.
/// The mesh and dt together: the three errors add at worst, so with the drag method's own error
/// e_d at rest (the silhouette's accuracy for the silhouette), every mesh offered (icosphere
/// levels 2..6, or 0..2 more subdivisions) leaves tol − e_mesh − e_d for the time, dt = that / C
/// (at most dt0), and the one of least predicted work, vertices / dt, is chosen (equal thirds chose
/// 8.8x the work the default scene needed at 5%; model_selection_test sweeps mesh and dt against a
/// fine reference and checks the chosen model is within 2x of the cheapest that meets the
/// tolerance, by counted work).
/// The errors are measured on V(t), the gauge pressure p(t) − p_amb and the centroid x(t),
/// relative to max V, max |gauge| and max(radius, distance travelled), over the time both runs
/// are intact (the pop time itself is set by the largest edge strain, which depends on the mesh).

#include <string>
#include <vector>

#include "balloon/io/scene.hpp"

namespace balloon {

struct ModelAlternative {
  std::string integrator;
  double dt = 0;                    ///< s
  double predicted_wall_time = 0;   ///< s, for the whole scene
  double predicted_time_error = 0;  ///< relative
  bool chosen = false;
  bool usable = true;               ///< false: it failed in the pilot (see problem)
  std::string problem;              ///< why it is not usable, or ""
  bool piloted = true;              ///< false: not run in a pilot, being the slower by its timed cost
};

struct ModelChoice {
  double tolerance = 0;
  int level = -1;                   ///< icosphere level chosen; −1 for an imported mesh
  int subdivide = 0;                ///< midpoint subdivisions chosen for an imported mesh
  double predicted_mesh_error = 0;  ///< relative, from the e(L) model (0 when not modelled)
  std::string mesh_reason;
  std::string drag_area;            ///< sphere | projection | silhouette
  double drag_accuracy = 0;         ///< asked of the silhouette
  std::string drag_reason;
  Integrator integrator = Integrator::ImplicitEuler;
  double dt = 0;
  double predicted_time_error = 0;  ///< relative
  std::string time_reason;
  std::vector<ModelAlternative> alternatives;
  double selection_seconds = 0;     ///< wall time spent choosing (pilots and timings)
};

/// Relative difference of two runs' series: max over the times both hold (before either pops)
/// of |ΔV| / max V, |Δgauge| / max |gauge| and |Δx| / max(radius, distance travelled).
struct SeriesSample {
  double time = 0, volume = 0, gauge = 0;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
};
double series_difference(const std::vector<SeriesSample>& a, const std::vector<SeriesSample>& reference, double radius);

/// What a run cost, counted rather than timed (so it does not depend on the machine's load):
/// steps, Newton iterations and CG products, and passes = vertices × (2 substeps + 2 Newton
/// iterations + CG products) for an implicit run (each substep sets up and evaluates its start,
/// each Newton iteration a linearisation and a line-search gradient, each CG product a Hessian
/// product: about one pass over the mesh each), vertices × substeps for an explicit one.
struct RunWork {
  long vertices = 0, steps = 0, newton = 0, cg = 0;
  double passes = 0;
};

/// Runs `scene` (through make_scene_simulation) and samples it every `every` seconds until its
/// duration or its pop; with `work`, what the run cost. Throws SolverDiverged as the simulation
/// does.
std::vector<SeriesSample> sample_run(const Scene& scene, double every, RunWork* work = nullptr);

/// The scene with its model chosen for `tolerance` (0 < tolerance < 1), and the choice. The
/// output intervals (frame_every, series_every, in steps) are rescaled to the chosen dt, so they
/// keep their simulated time. Throws InvalidInput for a tolerance outside (0, 1), whatever the
/// scene's mesh import throws, and SolverDiverged when implicit Euler fails in every pilot
/// (`balloon simulate` then prints the message and exits with status 3, writing nothing).
Scene choose_model(const Scene& scene, double tolerance, ModelChoice* choice = nullptr);

/// The choice as a few lines for the terminal report.
std::string format_choice(const ModelChoice& choice);

}  // namespace balloon
