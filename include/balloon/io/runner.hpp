#pragma once
/// \file runner.hpp
/// Running a scene: the simulation loop with its outputs (summary.json, timeseries.csv, frames).

#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "balloon/io/model_selection.hpp"
#include "balloon/io/scene.hpp"
#include "balloon/physics/simulation.hpp"
#include "balloon/physics/world.hpp"

namespace balloon {

struct RunOptions {
  std::string out_dir = "balloon-out";  ///< created if missing
  /// Called every few steps with the fraction done (0..1) and the latest diagnostics.
  std::function<void(double, const Diagnostics&)> progress;
  /// When set (e.g. by a signal handler), the run finishes the current step and frame, writes
  /// its outputs with status "interrupted", and returns.
  const std::atomic<bool>* stop = nullptr;
};

/// One body of a run with several bodies, as written to summary.json's `bodies`.
struct BodySummary {
  std::string name;
  std::string mesh;
  long vertices = 0, faces = 0;
  std::optional<PopEvent> pop;
  double max_volume = 0, peak_gauge = 0, max_strain = 0;
  Diagnostics final_state;
};

/// What happened, as written to summary.json.
struct RunSummary {
  std::string status;        ///< "completed", "popped", "diverged", "failed" or "interrupted"
  std::string message;       ///< why a run diverged, failed or was interrupted, or ""
  std::string scene;
  std::string mesh;
  long vertices = 0, faces = 0;
  std::string integrator;
  double dt = 0;
  int substeps = 1;
  double stability_limit = 0;  ///< 2/ω_max at the start, s
  std::string drag_area;         ///< the method used
  std::string drag_reason;       ///< why (for auto), or ""
  long drag_requests = 0;        ///< times the integrator asked for A⊥
  long drag_evaluations = 0;     ///< times it was really computed
  /// A⊥ of the final shape along the final flow direction by every method (m²), so the error of
  /// the cheap ones shows next to the silhouette: sphere, projection, silhouette (0 if no flow).
  double final_sphere_area = 0, final_projection_area = 0, final_silhouette_area = 0;
  Eigen::Vector3d final_flow = Eigen::Vector3d::Zero();  ///< unit vector of (velocity − wind)
  long steps = 0;
  long halved_steps = 0;       ///< implicit substeps retried as two of h/2 (Newton failed at h)
  double simulated_time = 0;   ///< s
  double wall_time = 0;        ///< s
  std::optional<PopEvent> pop;
  double max_volume = 0, peak_gauge = 0, max_strain = 0;
  Diagnostics final_state;
  long frames = 0;
  std::vector<double> frame_times;  ///< each frame's time, s (frame i: frame_00000i.*, or sample i of frames.pc2)
  std::string out_dir;
  std::optional<ModelChoice> model;  ///< set when the scene asked for a tolerance
  /// A scene with `bodies`: each body's summary (empty for a one-body scene). The fields above
  /// then describe the whole: vertices and faces summed, the smallest stability limit, body 0's
  /// drag-area method, the first pop (pop_body), the largest max_volume / peak_gauge /
  /// max_strain of any body, and in final_state the time, the summed volume and area and the
  /// total moles (no drag-area comparison).
  std::vector<BodySummary> bodies;
  int pop_body = -1;            ///< which body popped first (several bodies), or -1
  double initial_moles = 0;     ///< several bodies: the total moles at the start
  int max_exchange_substeps = 0;  ///< several bodies: most substeps an exchange took
  double max_exchange_number = 0;  ///< several bodies: largest G dt Σ RT/V (World::max_exchange_number)
  /// With colliders: each collider's name and the force its contacts put on the envelopes at
  /// the end (N, summed over bodies), the smallest envelope–collider distance seen over the run
  /// (m), and the barrier's d̂ (m) and κ (N/m, body 0's).
  bool contact = false;  ///< contact was on (colliders, or bodies touching)
  /// Several bodies that pass through each other (contact.bodies false, or an explicit
  /// integrator, which has no contact).
  bool bodies_pass_through = false;
  std::vector<std::string> collider_names;
  std::vector<Eigen::Vector3d> collider_forces;
  double min_distance = 0, contact_distance = 0, contact_stiffness = 0;
};

/// The gas of a scene for its envelope: the fill (overpressure at the rest volume, or moles),
/// anchored for the adiabatic law. Throws InvalidInput for a fill below vacuum, OutOfModelRange
/// (an InvalidInput) for a start outside the standard atmosphere.
Gas scene_gas(const Scene& scene, const EnvelopeModel& env);

/// The scene's simulation, with its drag-area method (for "auto": the projection where it agrees
/// with the silhouette at rest, else the silhouette; the reason goes to *drag_reason), its
/// colliders (`colliders`, or when null scene_colliders(scene): mesh files are read then) and
/// its strings and payloads.
Simulation make_scene_simulation(const Scene& scene, const EnvelopeModel& env, const Gas& gas,
                                 std::string* drag_reason = nullptr, const Colliders* colliders = nullptr);

/// A one-body scene's simulation at its start, set up as run_scene sets it up: scene_mesh,
/// scene_envelope, scene_gas and the drag-area method above, with the model the scene names
/// (a tolerance is not applied here: choose_model does that). What the C API and the Python
/// module create from a scene. Throws InvalidInput for a scene with `bodies` (make_scene_world
/// runs those), and as scene_mesh, scene_envelope and scene_gas do.
Simulation make_scene_simulation(const Scene& scene, std::string* drag_reason = nullptr);

/// A scene's bodies (body_scene; scene_mesh, scene_envelope, scene_gas and make_scene_simulation
/// for each) with its connections. A one-body scene gives a world of one body. Errors name the
/// body ("bodies[1] (\"name\"): ...") and are thrown as for one body. *drag_reason: body 0's.
World make_scene_world(const Scene& scene, std::string* drag_reason = nullptr);

/// Runs the scene to its duration (or its pop, or a divergence), writing under options.out_dir.
/// With scene.tolerance > 0, the model is chosen first (choose_model) and the summary says how.
/// Outputs:
/// summary.json, timeseries.csv (t, volume, area, pressure, gauge, moles, max strain, centroid,
/// velocity, drag area, energy), and mesh frames every scene.frame_every steps in
/// scene.frame_format (FrameWriter: PLY with per-vertex strain, OBJ, VTU with frames.pvd, GLB, or
/// envelope.obj with frames.pc2). Every file is written whole (temporary + rename); frames.pc2 is
/// put in place wherever the run stops after its start (completed, popped, diverged, failed,
/// interrupted).
/// Errors in the set-up (the scene, its mesh, its start outside the air model, the output
/// directory, the first frame) are thrown as they are (InvalidInput, IoError), and nothing is left
/// behind but complete first frames. From the first step on, the run's own failures are reported,
/// not thrown: status "diverged" (SolverDiverged) or "failed" (any other error: the envelope left
/// the air model's range, a frame or the series could not be written, an internal error), with
/// the message (time, steps, cause); the series, a last frame and the summary then end at the last
/// good state (the series is missing only if writing it was what failed). Throws IoError (with
/// both causes) if even the summary cannot be written then.
/// A scene with `bodies` runs them together (World): the series has t, moles_total and every
/// one-body column once per body with the suffix _i (volume_0, gauge_0, moles_0, ...), every
/// frame holds all bodies (PLY property `body`, OBJ groups `o body_N`), summary.json has
/// `bodies`, and with after_pop "stop" the run stops when the first body pops. Throws
/// InvalidInput for a tolerance (the model choice is for one envelope).
RunSummary run_scene(const Scene& scene, const RunOptions& options);

/// A short report of the summary for the terminal.
std::string format_report(const RunSummary& summary);

}  // namespace balloon
