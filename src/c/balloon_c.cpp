// The C interface (include/balloon/balloon.h) over the C++ library: every entry point catches
// everything, maps balloon's error types to a status and keeps the message per thread.

#include "balloon/balloon.h"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstring>
#include <deque>
#include <exception>
#include <new>
#include <string>
#include <utility>

#include "balloon/errors.hpp"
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

balloon_status fail(balloon_status status, std::string message) {
  last_error = std::move(message);
  return status;
}

// Runs f, turning every exception into a status and the thread's last error.
template <class F>
balloon_status guarded(F&& f) {
  try {
    return f();
  } catch (const balloon::SolverDiverged& e) {
    return fail(BALLOON_SOLVER_DIVERGED, e.what());
  } catch (const balloon::OutOfModelRange& e) {
    return fail(BALLOON_OUT_OF_MODEL_RANGE, e.what());
  } catch (const balloon::InvalidInput& e) {
    return fail(BALLOON_INVALID_INPUT, e.what());
  } catch (const balloon::IoError& e) {
    return fail(BALLOON_IO_ERROR, e.what());
  } catch (const std::bad_alloc&) {
    return fail(BALLOON_INTERNAL_ERROR, "out of memory");
  } catch (const std::exception& e) {
    return fail(BALLOON_INTERNAL_ERROR, std::string("internal error: ") + e.what());
  } catch (...) {
    return fail(BALLOON_INTERNAL_ERROR, "internal error: an unknown exception");
  }
}

balloon_status null_argument(const char* function, const char* argument) {
  return fail(BALLOON_NULL_ARGUMENT, std::string(function) + ": '" + argument + "' must not be NULL");
}

// The scene's model as `balloon simulate` runs it: chosen first when it asks for a tolerance.
balloon::Scene resolved(const balloon::Scene& scene) {
  if (scene.tolerance > 0) return balloon::choose_model(scene, scene.tolerance);
  return scene;
}

balloon_status create(const balloon::Scene& asked, balloon_sim** out) {
  const balloon::Scene scene = resolved(asked);
  balloon::Simulation sim = balloon::make_scene_simulation(scene);
  *out = new balloon_sim{std::move(sim), scene.stop_at_pop, {}, false};
  return BALLOON_OK;
}

balloon_status copy_rows(const char* function, const balloon_sim* sim, const Eigen::MatrixXd& M, double* xyz,
                         std::size_t capacity) {
  if (!sim) return null_argument(function, "sim");
  if (!xyz) return null_argument(function, "xyz");
  const std::size_t need = static_cast<std::size_t>(M.rows()) * 3;
  if (capacity < need)
    return fail(BALLOON_BUFFER_TOO_SMALL, std::string(function) + ": the buffer holds " + std::to_string(capacity) +
                                              " doubles and the envelope needs " + std::to_string(need) +
                                              " (3 x balloon_sim_vertex_count): pass a larger buffer");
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

const char* balloon_last_error(void) { return last_error.c_str(); }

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
  if (!out) return null_argument("balloon_sim_create_json", "out");
  *out = nullptr;
  if (!scene_json) return null_argument("balloon_sim_create_json", "scene_json");
  return guarded([&] { return create(balloon::parse_scene(scene_json, "scene JSON"), out); });
}

balloon_status balloon_sim_create_file(const char* scene_path, balloon_sim** out) {
  if (!out) return null_argument("balloon_sim_create_file", "out");
  *out = nullptr;
  if (!scene_path) return null_argument("balloon_sim_create_file", "scene_path");
  return guarded([&] { return create(balloon::load_scene(scene_path), out); });
}

balloon_status balloon_sim_create_mesh(const double* vertices, size_t vertex_count, const int32_t* triangles,
                                       size_t triangle_count, const char* options_json, balloon_sim** out) {
  static const char* fn = "balloon_sim_create_mesh";
  if (!out) return null_argument(fn, "out");
  *out = nullptr;
  if (!vertices) return null_argument(fn, "vertices");
  if (!triangles) return null_argument(fn, "triangles");
  return guarded([&]() -> balloon_status {
    const std::string name = "the arrays given to balloon_sim_create_mesh";
    balloon::Scene scene =
        resolved(balloon::parse_scene(options_json ? options_json : "{}", "options_json of " + std::string(fn)));
    if (!scene.bodies.empty())
      throw balloon::InvalidInput(std::string(fn) + ": options_json has 'bodies': give one envelope's options");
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
    balloon::ImportOptions o = scene.import;
    o.weld = false;  // the caller's vertex order is kept
    balloon::ImportResult r = balloon::import_soup(std::move(soup), name, o);
    if (!r.report.accepted()) throw balloon::InvalidInput(r.report.describe());
    balloon::TriMesh mesh(scene.scale * r.V, r.F);
    balloon::EnvelopeModel env = balloon::scene_envelope(scene, std::move(mesh));
    const balloon::Gas gas = balloon::scene_gas(scene, env);
    balloon::Simulation sim = balloon::make_scene_simulation(scene, env, gas);
    *out = new balloon_sim{std::move(sim), scene.stop_at_pop, {}, false};
    return BALLOON_OK;
  });
}

void balloon_sim_destroy(balloon_sim* sim) { delete sim; }

balloon_status balloon_sim_step(balloon_sim* sim, int steps) {
  if (!sim) return null_argument("balloon_sim_step", "sim");
  if (steps < 0)
    return fail(BALLOON_INVALID_INPUT,
                "balloon_sim_step: steps is " + std::to_string(steps) + ": pass 0 or a positive count");
  return guarded([&] {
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
  if (!sim) return null_argument("balloon_sim_triangles", "sim");
  if (!tri) return null_argument("balloon_sim_triangles", "tri");
  const balloon::Faces& F = sim->sim.envelope().rest.F();
  const std::size_t need = static_cast<std::size_t>(F.rows()) * 3;
  if (capacity < need)
    return fail(BALLOON_BUFFER_TOO_SMALL, "balloon_sim_triangles: the buffer holds " + std::to_string(capacity) +
                                              " int32 values and the envelope needs " + std::to_string(need) +
                                              " (3 x balloon_sim_triangle_count): pass a larger buffer");
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) tri[3 * f + k] = F(f, k);
  return BALLOON_OK;
}

balloon_status balloon_sim_positions(const balloon_sim* sim, double* xyz, size_t capacity) {
  if (!sim) return null_argument("balloon_sim_positions", "sim");
  return copy_rows("balloon_sim_positions", sim, sim->sim.positions(), xyz, capacity);
}

balloon_status balloon_sim_velocities(const balloon_sim* sim, double* xyz, size_t capacity) {
  if (!sim) return null_argument("balloon_sim_velocities", "sim");
  return copy_rows("balloon_sim_velocities", sim, sim->sim.velocities(), xyz, capacity);
}

balloon_status balloon_sim_normals(const balloon_sim* sim, double* xyz, size_t capacity) {
  if (!sim) return null_argument("balloon_sim_normals", "sim");
  return guarded([&] {
    const balloon::Vertices& X = sim->sim.positions();
    const balloon::Faces& F = sim->sim.envelope().rest.F();
    Eigen::MatrixXd N = Eigen::MatrixXd::Zero(X.rows(), 3);
    for (Eigen::Index f = 0; f < F.rows(); ++f) {
      const Eigen::RowVector3d a = X.row(F(f, 0));
      const Eigen::RowVector3d n = (X.row(F(f, 1)) - a).cross(X.row(F(f, 2)) - a);  // 2 A_f n_f
      for (int k = 0; k < 3; ++k) N.row(F(f, k)) += n;
    }
    for (Eigen::Index i = 0; i < N.rows(); ++i) {
      const double len = N.row(i).norm();
      if (len > 0) N.row(i) /= len;
    }
    return copy_rows("balloon_sim_normals", sim, N, xyz, capacity);
  });
}

balloon_status balloon_sim_strains(const balloon_sim* sim, double* strain, size_t capacity) {
  if (!sim) return null_argument("balloon_sim_strains", "sim");
  if (!strain) return null_argument("balloon_sim_strains", "strain");
  return guarded([&] {
    const std::size_t need = static_cast<std::size_t>(sim->sim.positions().rows());
    if (capacity < need)
      return fail(BALLOON_BUFFER_TOO_SMALL, "balloon_sim_strains: the buffer holds " + std::to_string(capacity) +
                                                " doubles and the envelope needs " + std::to_string(need) +
                                                " (balloon_sim_vertex_count): pass a larger buffer");
    const Eigen::VectorXd s = balloon::vertex_strains(sim->sim.envelope(), sim->sim.positions());
    for (std::size_t i = 0; i < need; ++i) strain[i] = s(static_cast<Eigen::Index>(i));
    return BALLOON_OK;
  });
}

balloon_status balloon_sim_diagnostics(const balloon_sim* sim, balloon_diagnostics* out) {
  if (!sim) return null_argument("balloon_sim_diagnostics", "sim");
  if (!out) return null_argument("balloon_sim_diagnostics", "out");
  return guarded([&] {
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
  if (!sim) return null_argument("balloon_sim_poll_event", "sim");
  if (!out) return null_argument("balloon_sim_poll_event", "out");
  *out = balloon_event{};
  out->kind = BALLOON_EVENT_NONE;
  out->edge = out->triangle = -1;
  if (!sim->events.empty()) {
    *out = sim->events.front();
    sim->events.pop_front();
  }
  return BALLOON_OK;
}

}  // extern "C"
