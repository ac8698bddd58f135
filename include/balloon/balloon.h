/* balloon.h: the C interface of balloon (libballoon_c), for Rust, C#, Godot, Unity, Bevy and C.
 *
 * A simulation is an opaque handle made from a scene (JSON text or file: docs/scene.md) or from
 * vertex and triangle arrays. Step it, copy its state into your own buffers, read its diagnostics
 * as a plain struct and poll its events. Units are SI (m, s, kg, Pa); z is up (altitude).
 *
 * Errors: every function that can fail returns a balloon_status. BALLOON_OK (0) is success;
 * otherwise balloon_last_error() holds one sentence naming the input, the defect and the fix.
 * No C++ exception crosses this interface.
 *
 * Threads: calls on different simulations may run on different threads at once. One simulation
 * must not be used by two threads at once (guard it yourself). balloon_last_error() is per
 * thread: it reports the last failing call made on the calling thread.
 *
 * Memory: the library allocates only the handle (freed by balloon_sim_destroy) and the error
 * text (owned by the library, valid until the next failing call on the same thread). Arrays
 * are the caller's; capacities count elements of the array's type (doubles, or int32_t).
 */
#ifndef BALLOON_BALLOON_H
#define BALLOON_BALLOON_H

#include <stddef.h>
#include <stdint.h>

#if defined(_WIN32)
#if defined(BALLOON_C_BUILDING)
#define BALLOON_C_API __declspec(dllexport)
#else
#define BALLOON_C_API __declspec(dllimport)
#endif
#else
#define BALLOON_C_API __attribute__((visibility("default")))
#endif

#ifdef __cplusplus
extern "C" {
#endif

/** What a call returned. Values are stable: bindings may rely on them. */
typedef enum balloon_status {
  BALLOON_OK = 0,                  /**< success */
  BALLOON_INVALID_INPUT = 1,       /**< a scene, mesh or option is malformed or non-physical */
  BALLOON_IO_ERROR = 2,            /**< a file could not be read */
  BALLOON_SOLVER_DIVERGED = 3,     /**< the integrator diverged: the state is the last good one */
  BALLOON_OUT_OF_MODEL_RANGE = 4,  /**< while stepping, the envelope left the air model's range (a
                                      start outside it is BALLOON_INVALID_INPUT) */
  BALLOON_BUFFER_TOO_SMALL = 5,    /**< a capacity is below what the copy needs (nothing copied) */
  BALLOON_NULL_ARGUMENT = 6,       /**< a required pointer was NULL */
  BALLOON_INTERNAL_ERROR = 7       /**< anything else (a bug, or out of memory) */
} balloon_status;

/** A simulation: one envelope, its gas and its surroundings. */
typedef struct balloon_sim balloon_sim;

/** The state of a simulation as plain numbers (SI units). */
typedef struct balloon_diagnostics {
  double time;         /**< simulated time, s */
  int64_t steps;       /**< steps taken */
  double volume;       /**< enclosed volume, m^3 */
  double area;         /**< surface area, m^2 */
  double pressure;     /**< gas pressure, Pa */
  double gauge;        /**< gas pressure minus ambient, Pa */
  double moles;        /**< gas, mol */
  double max_strain;   /**< largest stretch - 1 of an edge (springs) or a triangle (membranes) */
  double centroid[3];  /**< mass-weighted centroid, m */
  double velocity[3];  /**< mass-weighted velocity, m/s */
  double drag_area;    /**< area across the flow used for drag, m^2 */
  double kinetic;      /**< kinetic energy, J */
  double potential;    /**< elastic + gas energy, J */
  double gravity_energy; /**< gravitational potential energy of envelope and gas, J */
  double energy;       /**< kinetic + potential + gravity_energy, J */
  double momentum[3];  /**< sum of m_i v_i (envelope and gas), kg m/s */
  int32_t popped;      /**< 1 once the envelope has popped, else 0 */
  int32_t reserved;    /**< 0 (no hidden padding at the end) */
} balloon_diagnostics;

/** What balloon_sim_poll_event reports. */
typedef enum balloon_event_kind {
  BALLOON_EVENT_NONE = 0, /**< no event is waiting */
  BALLOON_EVENT_POP = 1   /**< the envelope tore */
} balloon_event_kind;

typedef struct balloon_event {
  int32_t kind;        /**< a balloon_event_kind */
  int32_t edge;        /**< the edge that tore (springs), or -1 */
  int32_t triangle;    /**< the triangle that tore (membranes), or -1 */
  int32_t reserved;    /**< 0 (keeps the doubles aligned with no hidden padding) */
  double time;         /**< s */
  double position[3];  /**< where it tore (edge midpoint or triangle centroid), m */
  double stretch;      /**< the stretch L/L0 (or principal stretch) at the tear */
} balloon_event;

/** The library's version, e.g. "0.2.0". */
BALLOON_C_API const char* balloon_version(void);

/** The last error on this thread (one sentence), or "" if no call on it has failed. */
BALLOON_C_API const char* balloon_last_error(void);

/** The name of a status ("BALLOON_OK", ...). */
BALLOON_C_API const char* balloon_status_name(balloon_status status);

/** Creates a simulation from scene JSON text (docs/scene.md; "{}" is the default party balloon).
 * Mesh paths in the scene are relative to the working directory. A scene with a tolerance gets
 * its model chosen first, as `balloon simulate` does. Scenes with several bodies are refused.
 * On failure *out is set to NULL. */
BALLOON_C_API balloon_status balloon_sim_create_json(const char* scene_json, balloon_sim** out);

/** Creates a simulation from a scene file (mesh paths relative to the file's folder). */
BALLOON_C_API balloon_status balloon_sim_create_file(const char* scene_path, balloon_sim** out);

/** Creates a simulation of your own mesh: `vertex_count` vertices (xyz, 3 doubles each, m) and
 * `triangle_count` triangles (3 vertex indices each, counter-clockwise seen from outside), with
 * every other setting from the scene JSON `options_json` (NULL or "{}": the defaults; its
 * envelope.mesh is ignored). The mesh must be a valid closed envelope as it is (checked as
 * `balloon check` does, with no welding or repairs): every vertex on a triangle, wound outward,
 * so the vertex and triangle order stay yours. Refused: a tolerance, envelope.subdivide, bodies. */
BALLOON_C_API balloon_status balloon_sim_create_mesh(const double* vertices, size_t vertex_count,
                                                     const int32_t* triangles, size_t triangle_count,
                                                     const char* options_json, balloon_sim** out);

/** Frees a simulation (NULL is allowed). */
BALLOON_C_API void balloon_sim_destroy(balloon_sim* sim);

/** Advances `steps` steps (>= 0) of the scene's dt. When the envelope pops and the scene stops at
 * a pop (after_pop "stop", the default), stepping stops there and later calls advance nothing;
 * diagnostics.popped says so. On BALLOON_SOLVER_DIVERGED or BALLOON_OUT_OF_MODEL_RANGE the state
 * is the last good one and the simulation may still be read (not stepped further). */
BALLOON_C_API balloon_status balloon_sim_step(balloon_sim* sim, int steps);

/** Number of vertices and of triangles of the envelope (0 for a NULL sim). */
BALLOON_C_API size_t balloon_sim_vertex_count(const balloon_sim* sim);
BALLOON_C_API size_t balloon_sim_triangle_count(const balloon_sim* sim);

/** Copies the triangles (3 int32 vertex indices each) into tri; capacity in int32_t values. */
BALLOON_C_API balloon_status balloon_sim_triangles(const balloon_sim* sim, int32_t* tri, size_t capacity);

/** Copy positions (m), velocities (m/s) and unit vertex normals (area-weighted, outward), xyz per
 * vertex, into the caller's buffer; capacity in doubles (at least 3 x vertex count). */
BALLOON_C_API balloon_status balloon_sim_positions(const balloon_sim* sim, double* xyz, size_t capacity);
BALLOON_C_API balloon_status balloon_sim_velocities(const balloon_sim* sim, double* xyz, size_t capacity);
BALLOON_C_API balloon_status balloon_sim_normals(const balloon_sim* sim, double* xyz, size_t capacity);

/** Copies each vertex's strain (the largest stretch - 1 of its edges or triangles, as the PLY
 * frames' `strain`); capacity in doubles (at least the vertex count). */
BALLOON_C_API balloon_status balloon_sim_strains(const balloon_sim* sim, double* strain, size_t capacity);

/** Reads the diagnostics of the current state. */
BALLOON_C_API balloon_status balloon_sim_diagnostics(const balloon_sim* sim, balloon_diagnostics* out);

/** Takes the oldest event not yet polled: out->kind is BALLOON_EVENT_NONE when there is none.
 * Each event is reported once. */
BALLOON_C_API balloon_status balloon_sim_poll_event(balloon_sim* sim, balloon_event* out);

#ifdef __cplusplus
}
#endif

#endif /* BALLOON_BALLOON_H */
