#pragma once
/// \file equilibrium_report.hpp
/// What `balloon equilibrium` does, as library calls: the static solver on a one-body scene's
/// envelope and gas, the thin-sphere law of its material next to it, and the results as the JSON
/// text `balloon equilibrium --json` prints. The command line and the Python module share it.

#include <string>
#include <vector>

#include "balloon/io/scene.hpp"
#include "balloon/physics/envelope.hpp"
#include "balloon/physics/equilibrium.hpp"
#include "balloon/physics/gas.hpp"

namespace balloon {

/// Everything the solves of one scene share: the scene, its envelope, the air, the analytic law's R0.
struct EquilibriumSetup {
  Scene scene;
  EnvelopeModel env;
  double ambient = 0;              ///< Pa, at the scene's start altitude
  double rest_radius = 0;          ///< R0 of the thin-sphere law, m
  bool rest_radius_exact = false;  ///< the icosphere's radius (else the equal-volume radius)
  const char* fill_unit = "Pa";    ///< of the scene's fill: "Pa" or "mol"
  const char* fill_key = "gas.fill.overpressure";  ///< or "gas.fill.moles"
};

/// The set-up of `scene` (scene_mesh, scene_envelope; scene_gas is run to validate the fill and
/// the start altitude). Throws InvalidInput for a scene with `bodies` (naming `source`, e.g. the
/// scene file) and as scene_mesh, scene_envelope and scene_gas do; IoError for an unreadable mesh.
EquilibriumSetup equilibrium_setup(const Scene& scene, const std::string& source);

/// The thin-sphere law of a material at rest radius R0 and stretch λ, Pa: the ideal lattice
/// 2√3 k (λ − 1)/(R0 λ²) for springs (k = (√3/2) E h for young_modulus springs), the membrane's
/// H0 W'(λ)/(R0 λ²) otherwise (sphere_gauge). NaN where the law is not defined (past Gent's limit).
double thin_sphere_gauge(const Material& material, double rest_radius, double stretch);

/// The springs' k of the ideal lattice: k itself, or (√3/2) E h for young_modulus springs
/// (meaningless for a membrane).
double lattice_k(const Material& material);

/// One solved state of a scene.
struct SceneEquilibrium {
  EquilibriumSetup setup;
  Gas gas;                  ///< at the scene's fill
  EquilibriumResult result;
  std::string output;       ///< the mesh file written by write_equilibrium_mesh, or ""
};

/// Solves the scene at its fill (equilibrium_setup, scene_gas, solve_equilibrium). Throws as
/// equilibrium_setup does, and SolverDiverged when no equilibrium is found.
SceneEquilibrium solve_scene_equilibrium(const Scene& scene, const std::string& source);

/// Writes the equilibrium shape into `out_dir` (created if missing) as equilibrium.ply or
/// equilibrium.obj (by the scene's output.frame_format; per-vertex strain and normals) and sets
/// `state.output` to its path. Throws IoError if the directory or the file cannot be written.
void write_equilibrium_mesh(SceneEquilibrium& state, const std::string& out_dir);

/// The state as the JSON text `balloon equilibrium --json` prints (indented by 2, ASCII only, no
/// trailing newline; what equilibrium.json holds): volume, rest_volume, stretch, gauge, pressure,
/// max_stretch, converged, iterations, moles, ambient_pressure, analytic_gauge (null where the law
/// is not defined), rest_radius, rest_radius_from, gradient_norm, force_scale, scene, mesh,
/// vertices, material, and output (only when state.output is set).
std::string equilibrium_json(const SceneEquilibrium& state);

/// One fill of a sweep (`--sweep-fill`): solved, or not, with SolverDiverged's message.
struct EquilibriumPoint {
  double fill = 0;   ///< in setup.fill_unit
  double moles = 0;
  bool converged = false;
  EquilibriumResult result;  ///< when converged
  std::string message;       ///< when not
};

/// A sweep as the JSON text `balloon equilibrium --sweep-fill A:B:N --json` prints: scene, mesh,
/// material, fill_unit, fill_key, rest_volume, rest_radius, rest_radius_from, and points (each a
/// state as above with its fill, or fill, moles, converged false and message).
std::string equilibrium_sweep_json(const EquilibriumSetup& setup, const std::vector<EquilibriumPoint>& points);

}  // namespace balloon
