#pragma once
/// \file scene.hpp
/// Scenes: everything a run needs, read from JSON (schema in docs/scene.md), with defaults.

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "balloon/io/export.hpp"
#include "balloon/io/frame_format.hpp"
#include "balloon/io/import.hpp"
#include "balloon/physics/atmosphere.hpp"
#include "balloon/physics/contact.hpp"
#include "balloon/physics/tether.hpp"
#include "balloon/physics/envelope.hpp"
#include "balloon/physics/gas.hpp"
#include "balloon/physics/simulation.hpp"
#include "balloon/physics/world.hpp"

namespace balloon {

/// SceneTether's "attach" keywords.
constexpr int kAttachBottom = -1, kAttachTop = -2;

struct Scene {
  std::string name = "party balloon";

  // envelope
  std::string mesh = "icosphere:3";   ///< "icosphere:LEVEL" or a mesh file (relative to the scene)
  double radius = 0.15;               ///< icosphere radius, m
  double scale = 1.0;                 ///< factor applied to a mesh file's coordinates (to metres)
  int subdivide = 0;                  ///< midpoint subdivisions of the envelope (0..4), after import
  ImportOptions import;               ///< weld / repair options for a mesh file
  double envelope_mass = 0.004;       ///< kg
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< vertex centroid at start, m (z = altitude)
  Material material;                  ///< springs (k, or E and h) or a hyperelastic membrane
  /// kg/m³ (0: unset): the envelope's mass is then density × thickness × rest area, in place of
  /// envelope_mass.
  double material_density = 0.0;

  // gas
  Gas gas;                            ///< law, temperature, gamma, molar mass (moles set from the fill)
  enum class Fill { Overpressure, Moles } fill = Fill::Overpressure;
  double fill_overpressure = 0.0;     ///< Pa above ambient at the rest shape
  double fill_moles = 0.0;            ///< mol

  // surroundings
  Environment environment;
  std::string drag_area = "sphere";   ///< sphere | projection | silhouette | auto
  double drag_accuracy = 1e-3;        ///< relative accuracy asked of the silhouette
  double drag_recompute_angle = 1.0;  ///< degrees the flow may turn before A⊥ is recomputed
  double drag_recompute_shape = 0.005;  ///< relative vertex motion before A⊥ is recomputed

  // solver
  SimulationOptions solver;
  double duration = 5.0;              ///< simulated time, s
  /// Relative accuracy asked of the run (0: off). When set, the mesh level of an icosphere, the
  /// drag-area method, the integrator and dt are chosen to meet it (model_selection.hpp).
  double tolerance = 0.0;
  bool stop_at_pop = true;            ///< false: the deflated envelope falls on until `duration`

  // output
  int frame_every = 0;                ///< write a mesh frame every N steps (0: none)
  FrameFormat frame_format = FrameFormat::Ply;  ///< ply, ply_ascii, obj, vtu, pc2 or glb (frame_format.hpp)
  int series_every = 1;               ///< write a time-series row every N steps
  bool render = false;                ///< also draw every frame as a PNG (coloured by strain)

  /// Folder the scene file was in (mesh paths are relative to it); "" for built-in scenes.
  std::string base_dir;

  /// One body of a scene with several (`bodies: [...]`): the keys of a one-body scene's body,
  /// i.e. its `name`, `envelope`, `material` (with its damping and pop_stretch) and `gas` (with
  /// its fill and inflow). The world, ambient, drag, solver and output keys are the scene's.
  struct Body {
    std::string name;
    std::string mesh = "icosphere:3";
    double radius = 0.15, scale = 1.0;
    int subdivide = 0;
    ImportOptions import;
    double envelope_mass = 0.004;
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    Material material;
    double material_density = 0.0;
    double edge_damping = 0.02, air_damping = 0.0, pop_stretch = 2.0;
    Gas gas;
    Fill fill = Fill::Overpressure;
    double fill_overpressure = 0.0, fill_moles = 0.0;
    double inflow = 1.0;  ///< mol/s
  };
  /// Empty for a one-body scene (its body is the fields above, which a scene with bodies leaves
  /// at their defaults).
  std::vector<Body> bodies;
  /// Gas connections between bodies (indices into `bodies`), checked when parsed.
  std::vector<GasConnection> connections;
  /// Static colliders (`colliders: [...]`) and the barrier's settings (`contact: {...}`); every
  /// body touches every collider. Needs an implicit integrator.
  Colliders colliders;
  /// Each collider as the scene gave it, in its order (for --print-scene and for the mesh
  /// files, which scene_colliders() loads: `colliders` holds the planes and boxes only).
  struct ColliderSpec {
    enum class Kind { Plane, Box, Mesh } kind = Kind::Plane;
    std::string name;
    double friction = 0.0;
    Eigen::Vector3d point = Eigen::Vector3d::Zero(), normal = Eigen::Vector3d::UnitZ();  ///< plane
    Eigen::Vector3d min = Eigen::Vector3d::Zero(), max = Eigen::Vector3d::Ones();        ///< box
    bool open_top = false;                                                              ///< box
    std::string file;                                                                   ///< mesh
    Eigen::Vector3d position = Eigen::Vector3d::Zero();                                 ///< mesh
    double scale = 1.0;                                                                 ///< mesh
  };
  std::vector<ColliderSpec> collider_specs;
  /// A tether of the scene (`tethers: [...]`): Tether's keys, with the body it ties and its
  /// vertex (kAttachBottom: "bottom", the lowest vertex along gravity at the start;
  /// kAttachTop: "top", the highest), and the payload as an index into the scene's `payloads`.
  struct SceneTether {
    Tether tether;    ///< vertex, payload: as below
    int body = 0;     ///< index into bodies (0 for a one-body scene)
    int vertex = -1;  ///< the envelope vertex, kAttachBottom or kAttachTop
  };
  std::vector<SceneTether> tethers;
  /// A tether between two bodies (`"to": {"body": B, "attach": ...}`): BodyTether's keys, with
  /// each end's vertex as SceneTether's (resolved by make_scene_world).
  struct SceneBodyTether {
    BodyTether tether;
    int vertex_a = -1, vertex_b = -1;
  };
  std::vector<SceneBodyTether> body_tethers;
  std::vector<Payload> payloads;  ///< held by tethers (`payloads: [...]`)
};

/// Body i of a scene with bodies, as a one-body scene: the scene's own keys with the body's
/// (name, envelope, material, gas) in place of its body fields, and no bodies or connections.
/// For a scene without bodies and i = 0, the scene itself. Throws InvalidInput for i out of range.
Scene body_scene(const Scene& scene, std::size_t i);

/// A tether end's vertex: `attach` itself when ≥ 0, else the lowest (kAttachBottom) or highest
/// (kAttachTop) vertex of `start` (#V by 3) along gravity (−z without it).
int attach_vertex(int attach, const Vertices& start, const Eigen::Vector3d& gravity);

/// Body i's rigging: its tethers (the "bottom" vertex resolved on `rest_positions`, #V by 3 at
/// the start, along gravity, or −z without it) and the payloads they hold (renumbered). Throws
/// InvalidInput for a vertex out of range.
Rigging body_rigging(const Scene& scene, std::size_t i, const Vertices& start_positions);
/// How many bodies a scene has: bodies.size(), or 1 for a one-body scene.
inline std::size_t body_count(const Scene& scene) { return scene.bodies.empty() ? 1 : scene.bodies.size(); }

/// The built-in default scene: a latex party balloon (icosphere level 3, radius 0.15 m, 4 g,
/// k = 300 N/m) filled with helium by a steady inflow until it pops, rising as it swells.
Scene default_scene();

/// Parses a scene from JSON text. Every key is optional (defaults above); unknown keys, wrong
/// types and non-physical values are rejected. Throws InvalidInput naming `name`, the key's path
/// ("gas.fill.overpressure") and the reason, or the line and column of a JSON syntax error.
Scene parse_scene(const std::string& text, const std::string& name);

/// Reads and parses a scene file. Throws IoError if it cannot be read, InvalidInput as above.
Scene load_scene(const std::string& path);

/// The scene as JSON text (every key, with its value as resolved, e.g. the constant ambient's
/// density from the ideal gas law; ASCII only, \u escapes for the rest): what
/// `balloon simulate --print-scene` shows.
std::string scene_to_json(const Scene& scene);

/// The envelope mesh of a scene: an icosphere, or the imported file (scaled). Throws
/// InvalidInput / IoError from the importer, naming the file.
TriMesh scene_mesh(const Scene& scene, ImportReport* report = nullptr);

/// The scene's colliders with its mesh files loaded (relative to the scene's folder; open
/// meshes are fine), scaled and placed: the planes, then the boxes and meshes in the scene's
/// order. Throws IoError / InvalidInput naming the file.
Colliders scene_colliders(const Scene& scene);
/// A box's surface as 12 triangles (10 with an open top, z = max), #V 8.
MeshCollider box_collider(const Eigen::Vector3d& min, const Eigen::Vector3d& max, bool open_top);
/// The envelope's mass in kg: envelope_mass, or material.density × thickness × rest area (m²).
double scene_envelope_mass(const Scene& scene, double rest_area);

/// The scene's envelope model on `mesh` (scene_mesh's, possibly refined): its material and mass.
/// Throws InvalidInput for a non-physical material or mass.
EnvelopeModel scene_envelope(const Scene& scene, TriMesh mesh);

}  // namespace balloon
