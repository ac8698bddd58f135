// The C interface (include/balloon/balloon.h) over the C++ library: every entry point catches
// everything, maps balloon's error types to a status and keeps the message per thread.

#include "balloon/balloon.h"

#include <Eigen/Core>
#include <cstring>
#include <deque>
#include <exception>
#include <new>
#include <string>
#include <utility>

#include "balloon/errors.hpp"
#include "balloon/geometry/measures.hpp"
#include "balloon/io/import.hpp"
#include "balloon/io/mesh_reader.hpp"
#include "balloon/io/model_selection.hpp"
#include "balloon/io/runner.hpp"
#include "balloon/io/scene.hpp"
#include "balloon/physics/envelope.hpp"
#include "balloon/physics/simulation.hpp"
#include "balloon/version.hpp"

struct balloon_sim {
  balloon::Simulation sim;
  bool stop_at_pop = true;
  std::deque<balloon_event> events;
  bool pop_reported = false;
};

namespace {

thread_local std::string last_error;
thread_local bool last_error_lost = false;  // the message could not be stored (out of memory)

balloon_status fail(balloon_status status, const char* message) noexcept {
  try {
    last_error.assign(message);
    last_error_lost = false;
  } catch (...) {
    last_error_lost = true;
  }
  return status;
}
balloon_status fail(balloon_status status, const std::string& message) noexcept {
  return fail(status, message.c_str());
}

// What a failure becomes: a status, with its message kept for balloon_last_error.
struct Failure {
  balloon_status status;
  std::string message;
};

// Runs f, turning every exception into a status and the thread's last error: nothing thrown
// leaves (the handlers only call fail, which cannot throw). `creating`: the call builds a
// simulation, where a start outside the air model is bad input, not a run that left it.
template <class F>
balloon_status guarded(F&& f, bool creating = false) noexcept {
  try {
    return f();
  } catch (const Failure& e) {
    return fail(e.status, e.message);
  } catch (const balloon::SolverDiverged& e) {
    return fail(BALLOON_SOLVER_DIVERGED, e.what());
  } catch (const balloon::OutOfModelRange& e) {
    return fail(creating ? BALLOON_INVALID_INPUT : BALLOON_OUT_OF_MODEL_RANGE, e.what());
  } catch (const balloon::InvalidInput& e) {
    return fail(BALLOON_INVALID_INPUT, e.what());
  } catch (const balloon::IoError& e) {
    return fail(BALLOON_IO_ERROR, e.what());
  } catch (const std::bad_alloc&) {
    return fail(BALLOON_INTERNAL_ERROR, "out of memory");
  } catch (const std::exception& e) {
    fail(BALLOON_INTERNAL_ERROR, "internal error: ");
    try {
      last_error += e.what();
    } catch (...) {
    }
    return BALLOON_INTERNAL_ERROR;
  } catch (...) {
    return fail(BALLOON_INTERNAL_ERROR, "internal error: an unknown exception");
  }
}

[[noreturn]] void null_argument(const char* function, const char* argument) {
  throw Failure{BALLOON_NULL_ARGUMENT, std::string(function) + ": '" + argument + "' must not be NULL"};
}

// The scene's model as `balloon simulate` runs it: chosen first when it asks for a tolerance.
balloon::Scene resolved(const balloon::Scene& scene) {
  if (scene.tolerance > 0) return balloon::choose_model(scene, scene.tolerance);
  return scene;
}

balloon_status create(const balloon::Scene& asked, balloon_sim** out) {
  if (!asked.bodies.empty()) balloon::make_scene_simulation(asked);  // refuses it, saying why
  const balloon::Scene scene = resolved(asked);
  balloon::Simulation sim = balloon::make_scene_simulation(scene);
  *out = new balloon_sim{std::move(sim), scene.stop_at_pop, {}, false};
  return BALLOON_OK;
}

void need_capacity(const char* function, std::size_t capacity, std::size_t need, const char* unit, const char* what) {
  if (capacity < need)
    throw Failure{BALLOON_BUFFER_TOO_SMALL, std::string(function) + ": the buffer holds " + std::to_string(capacity) +
                                                " " + unit + " and the envelope needs " + std::to_string(need) + " (" +
                                                what + "): pass a larger buffer"};
}

balloon_status copy_rows(const char* function, const Eigen::MatrixXd& M, double* xyz, std::size_t capacity) {
  if (!xyz) null_argument(function, "xyz");
  const std::size_t need = static_cast<std::size_t>(M.rows()) * 3;
  need_capacity(function, capacity, need, "doubles", "3 x balloon_sim_vertex_count");
  for (Eigen::Index i = 0; i < M.rows(); ++i)
    for (int k = 0; k < 3; ++k) xyz[3 * i + k] = M(i, k);
  return BALLOON_OK;
}

void note_pop(balloon_sim& s) {
  if (s.pop_reported || !s.sim.popped()) return;
  const balloon::PopEvent& p = *s.sim.pop_event();
  balloon_event e{};
  e.kind = BALLOON_EVENT_POP;
  e.time = p.time;
  for (int k = 0; k < 3; ++k) e.position[k] = p.position[k];
  e.stretch = p.stretch;
  e.edge = p.edge;
  e.triangle = p.triangle;
  s.events.push_back(e);
  s.pop_reported = true;
}

}  // namespace

extern "C" {

const char* balloon_version(void) { return BALLOON_VERSION_STRING; }

const char* balloon_last_error(void) {
  return last_error_lost ? "out of memory (the error message could not be stored)" : last_error.c_str();
}

const char* balloon_status_name(balloon_status status) {
  switch (status) {
    case BALLOON_OK: return "BALLOON_OK";
    case BALLOON_INVALID_INPUT: return "BALLOON_INVALID_INPUT";
    case BALLOON_IO_ERROR: return "BALLOON_IO_ERROR";
    case BALLOON_SOLVER_DIVERGED: return "BALLOON_SOLVER_DIVERGED";
    case BALLOON_OUT_OF_MODEL_RANGE: return "BALLOON_OUT_OF_MODEL_RANGE";
    case BALLOON_BUFFER_TOO_SMALL: return "BALLOON_BUFFER_TOO_SMALL";
    case BALLOON_NULL_ARGUMENT: return "BALLOON_NULL_ARGUMENT";
    case BALLOON_INTERNAL_ERROR: return "BALLOON_INTERNAL_ERROR";
  }
  return "unknown balloon_status";
}

balloon_status balloon_sim_create_json(const char* scene_json, balloon_sim** out) {
  return guarded(
      [&] {
        if (!out) null_argument("balloon_sim_create_json", "out");
        *out = nullptr;
        if (!scene_json) null_argument("balloon_sim_create_json", "scene_json");
        return create(balloon::parse_scene(scene_json, "scene JSON"), out);
      },
      true);
}

balloon_status balloon_sim_create_file(const char* scene_path, balloon_sim** out) {
  return guarded(
      [&] {
        if (!out) null_argument("balloon_sim_create_file", "out");
        *out = nullptr;
        if (!scene_path) null_argument("balloon_sim_create_file", "scene_path");
        return create(balloon::load_scene(scene_path), out);
      },
      true);
}

balloon_status balloon_sim_create_mesh(const double* vertices, size_t vertex_count, const int32_t* triangles,
                                       size_t triangle_count, const char* options_json, balloon_sim** out) {
  static const char* fn = "balloon_sim_create_mesh";
  return guarded(
      [&]() -> balloon_status {
        if (!out) null_argument(fn, "out");
        *out = nullptr;
        if (!vertices) null_argument(fn, "vertices");
        if (!triangles) null_argument(fn, "triangles");
        const std::string name = "the arrays given to balloon_sim_create_mesh";
        balloon::Scene scene = balloon::parse_scene(options_json ? options_json : "{}", "options_json of " + std::string(fn));
        if (!scene.bodies.empty())
          throw balloon::InvalidInput(std::string(fn) + ": options_json has 'bodies': give one envelope's options");
        if (scene.tolerance > 0)
          throw balloon::InvalidInput(std::string(fn) + ": options_json asks for a tolerance, which chooses the model for "
                                      "its own envelope.mesh, not for these arrays: set solver.integrator and solver.dt");
        const balloon::ReadLimits& limits = scene.import.limits;
        if (vertex_count > static_cast<std::size_t>(limits.max_vertices) ||
            triangle_count > static_cast<std::size_t>(limits.max_faces))
          throw balloon::InvalidInput(name + ": " + std::to_string(vertex_count) + " vertices and " +
                                      std::to_string(triangle_count) + " triangles, over the limits of " +
                                      std::to_string(limits.max_vertices) + " and " + std::to_string(limits.max_faces) +
                                      ": raise envelope.import.max_vertices / max_faces in options_json");
        balloon::PolygonSoup soup;
        soup.V.resize(static_cast<Eigen::Index>(vertex_count), 3);
        for (std::size_t i = 0; i < vertex_count; ++i)
          for (int k = 0; k < 3; ++k) soup.V(static_cast<Eigen::Index>(i), k) = vertices[3 * i + k];
        soup.polygons.reserve(triangle_count);
        for (std::size_t f = 0; f < triangle_count; ++f) {
          for (int k = 0; k < 3; ++k) {
            const int32_t v = triangles[3 * f + k];
            if (v < 0 || static_cast<std::size_t>(v) >= vertex_count)
              throw balloon::InvalidInput(name + ": triangle " + std::to_string(f) + " names vertex " + std::to_string(v) +
                                          ", outside 0.." + std::to_string(vertex_count) +
                                          " - 1: indices are 0-based into the vertex array");
          }
          soup.polygons.push_back({triangles[3 * f], triangles[3 * f + 1], triangles[3 * f + 2]});
        }
        soup.format = "arrays";
        soup.reader = "balloon";
        // Validation only: no welding or repairs, so the vertices and triangles stay the caller's.
        balloon::ImportOptions o = scene.import;
        o.weld = false;
        o.remove_degenerate = o.stitch = o.keep_largest = false;
        balloon::ImportResult r = balloon::import_soup(std::move(soup), name, o);
        if (!r.report.accepted()) throw balloon::InvalidInput(r.report.describe());
        // The policy still drops unused vertices and turns inward shells outward: refuse both,
        // since the caller's buffers would no longer match.
        bool same = r.V.rows() == static_cast<Eigen::Index>(vertex_count) &&
                    r.F.rows() == static_cast<Eigen::Index>(triangle_count);
        for (Eigen::Index f = 0; same && f < r.F.rows(); ++f)
          for (int k = 0; k < 3; ++k) same = same && r.F(f, k) == triangles[3 * f + k];
        if (!same) {
          std::string why;
          for (const balloon::ImportStep& step : r.report.steps)
            if (step.count > 0) why += " " + step.detail;
          throw balloon::InvalidInput(name + ": the envelope is valid only after changing the arrays (" +
                                      std::to_string(r.V.rows()) + " vertices and " + std::to_string(r.F.rows()) +
                                      " triangles kept):" + why +
                                      " Give every vertex a triangle and wind the triangles counter-clockwise seen "
                                      "from outside.");
        }
        if (scene.subdivide > 0)
          throw balloon::InvalidInput(std::string(fn) + ": options_json has envelope.subdivide " +
                                      std::to_string(scene.subdivide) +
                                      ", which would change the vertex count: subdivide the arrays yourself");
        balloon::TriMesh mesh(scene.scale * r.V, r.F);
        balloon::EnvelopeModel env = balloon::scene_envelope(scene, std::move(mesh));
        const balloon::Gas gas = balloon::scene_gas(scene, env);
        balloon::Simulation sim = balloon::make_scene_simulation(scene, env, gas);
        *out = new balloon_sim{std::move(sim), scene.stop_at_pop, {}, false};
        return BALLOON_OK;
      },
      true);
}

void balloon_sim_destroy(balloon_sim* sim) { delete sim; }

balloon_status balloon_sim_step(balloon_sim* sim, int steps) {
  return guarded([&] {
    if (!sim) null_argument("balloon_sim_step", "sim");
    if (steps < 0)
      throw balloon::InvalidInput("balloon_sim_step: steps is " + std::to_string(steps) +
                                  ": pass 0 or a positive count");
    for (int n = 0; n < steps; ++n) {
      if (sim->stop_at_pop && sim->sim.popped()) break;
      try {
        sim->sim.step();
      } catch (...) {
        note_pop(*sim);
        throw;
      }
      note_pop(*sim);
    }
    return BALLOON_OK;
  });
}

size_t balloon_sim_vertex_count(const balloon_sim* sim) {
  return sim ? static_cast<size_t>(sim->sim.positions().rows()) : 0;
}

size_t balloon_sim_triangle_count(const balloon_sim* sim) {
  return sim ? static_cast<size_t>(sim->sim.envelope().rest.num_faces()) : 0;
}

balloon_status balloon_sim_triangles(const balloon_sim* sim, int32_t* tri, size_t capacity) {
  return guarded([&] {
    if (!sim) null_argument("balloon_sim_triangles", "sim");
    if (!tri) null_argument("balloon_sim_triangles", "tri");
    const balloon::Faces& F = sim->sim.envelope().rest.F();
    need_capacity("balloon_sim_triangles", capacity, static_cast<std::size_t>(F.rows()) * 3, "int32 values",
                  "3 x balloon_sim_triangle_count");
    for (Eigen::Index f = 0; f < F.rows(); ++f)
      for (int k = 0; k < 3; ++k) tri[3 * f + k] = F(f, k);
    return BALLOON_OK;
  });
}

balloon_status balloon_sim_positions(const balloon_sim* sim, double* xyz, size_t capacity) {
  return guarded([&] {
    if (!sim) null_argument("balloon_sim_positions", "sim");
    return copy_rows("balloon_sim_positions", sim->sim.positions(), xyz, capacity);
  });
}

balloon_status balloon_sim_velocities(const balloon_sim* sim, double* xyz, size_t capacity) {
  return guarded([&] {
    if (!sim) null_argument("balloon_sim_velocities", "sim");
    return copy_rows("balloon_sim_velocities", sim->sim.velocities(), xyz, capacity);
  });
}

balloon_status balloon_sim_normals(const balloon_sim* sim, double* xyz, size_t capacity) {
  return guarded([&] {
    if (!sim) null_argument("balloon_sim_normals", "sim");
    if (!xyz) null_argument("balloon_sim_normals", "xyz");
    const balloon::Vertices& X = sim->sim.positions();
    need_capacity("balloon_sim_normals", capacity, static_cast<std::size_t>(X.rows()) * 3, "doubles",
                  "3 x balloon_sim_vertex_count");
    const Eigen::MatrixXd N = balloon::vertex_normals(X, sim->sim.envelope().rest.F());
    return copy_rows("balloon_sim_normals", N, xyz, capacity);
  });
}

balloon_status balloon_sim_strains(const balloon_sim* sim, double* strain, size_t capacity) {
  return guarded([&] {
    if (!sim) null_argument("balloon_sim_strains", "sim");
    if (!strain) null_argument("balloon_sim_strains", "strain");
    const std::size_t need = static_cast<std::size_t>(sim->sim.positions().rows());
    need_capacity("balloon_sim_strains", capacity, need, "doubles", "balloon_sim_vertex_count");
    const Eigen::VectorXd s = balloon::vertex_strains(sim->sim.envelope(), sim->sim.positions());
    for (std::size_t i = 0; i < need; ++i) strain[i] = s(static_cast<Eigen::Index>(i));
    return BALLOON_OK;
  });
}

balloon_status balloon_sim_diagnostics(const balloon_sim* sim, balloon_diagnostics* out) {
  return guarded([&] {
    if (!sim) null_argument("balloon_sim_diagnostics", "sim");
    if (!out) null_argument("balloon_sim_diagnostics", "out");
    const balloon::Diagnostics d = sim->sim.diagnostics();
    balloon_diagnostics r{};
    r.time = d.time;
    r.steps = sim->sim.steps();
    r.volume = d.volume;
    r.area = d.area;
    r.pressure = d.pressure;
    r.gauge = d.gauge;
    r.moles = d.moles;
    r.max_strain = d.max_strain;
    for (int k = 0; k < 3; ++k) {
      r.centroid[k] = d.centroid[k];
      r.velocity[k] = d.velocity[k];
      r.momentum[k] = d.momentum[k];
    }
    r.drag_area = d.drag_area;
    r.kinetic = d.kinetic;
    r.potential = d.potential;
    r.gravity_energy = d.gravity_energy;
    r.energy = d.energy;
    r.popped = sim->sim.popped() ? 1 : 0;
    *out = r;
    return BALLOON_OK;
  });
}

balloon_status balloon_sim_poll_event(balloon_sim* sim, balloon_event* out) {
  return guarded([&] {
    if (!sim) null_argument("balloon_sim_poll_event", "sim");
    if (!out) null_argument("balloon_sim_poll_event", "out");
    balloon_event e{};
    e.kind = BALLOON_EVENT_NONE;
    e.edge = e.triangle = -1;
    if (!sim->events.empty()) {
      e = sim->events.front();
      sim->events.pop_front();
    }
    *out = e;
    return BALLOON_OK;
  });
}

}  // extern "C"
