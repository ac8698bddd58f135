// The Python module `balloon._balloon` (pybind11): checks, imports, scenes, simulations and the
// static solver of the library, for Debian's python3. The package python/balloon/__init__.py
// re-exports it with docstrings; docs/python.md is the user's page.
//
// Conventions: arrays are copies (numpy, #V×3 float64 positions, #F×3 int32 faces); reports
// are the JSON texts the command line prints, parsed by Python's json module, so a dict here and
// `balloon ... --json` agree key for key. The GIL is released around every call into the library
// that may take a while (imports, checks, solves, steps). balloon's errors become the module's
// exceptions: Error (a RuntimeError) and its subclasses InvalidInput (also a ValueError),
// OutOfModelRange (an InvalidInput), IoError (also an OSError) and SolverDiverged.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <Python.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <system_error>
#include <vector>

#include "balloon/errors.hpp"
#include "balloon/geometry/tri_mesh.hpp"
#include "balloon/io/check_report.hpp"
#include "balloon/io/equilibrium_report.hpp"
#include "balloon/io/import.hpp"
#include "balloon/io/model_selection.hpp"
#include "balloon/io/runner.hpp"
#include "balloon/io/scene.hpp"
#include "balloon/physics/simulation.hpp"
#include "balloon/version.hpp"
#include "io/runner_internal.hpp"

namespace py = pybind11;

namespace balloon::python {
namespace {

static_assert(sizeof(int) == sizeof(std::int32_t), "Faces hold int32 indices");

// --- exceptions ------------------------------------------------------------------------------
// Created once at import; the module keeps them alive (one reference each is never released).
PyObject* g_error = nullptr;
PyObject* g_invalid_input = nullptr;
PyObject* g_out_of_model_range = nullptr;
PyObject* g_io_error = nullptr;
PyObject* g_solver_diverged = nullptr;

PyObject* new_exception(py::module_& m, const char* name, py::tuple bases, const char* doc) {
  const std::string full = std::string("balloon.") + name;
  PyObject* type = PyErr_NewExceptionWithDoc(full.c_str(), doc, bases.ptr(), nullptr);
  if (!type) throw py::error_already_set();
  m.attr(name) = py::handle(type);  // the attribute holds a reference; `type` is the module's own
  return type;
}

void register_exceptions(py::module_& m) {
  g_error = new_exception(m, "Error", py::make_tuple(py::handle(PyExc_RuntimeError)),
                          "Base of every error balloon raises on purpose (C++ balloon::Error).");
  g_invalid_input = new_exception(
      m, "InvalidInput", py::make_tuple(py::handle(g_error), py::handle(PyExc_ValueError)),
      "The input (a mesh, a scene, an argument) breaks a documented precondition; the message names "
      "the input, the defect and the fix.");
  g_out_of_model_range = new_exception(
      m, "OutOfModelRange", py::make_tuple(py::handle(g_invalid_input)),
      "A value outside the range a model is defined in (e.g. an altitude outside the standard "
      "atmosphere); an InvalidInput, as in C++.");
  g_io_error = new_exception(m, "IoError", py::make_tuple(py::handle(g_error), py::handle(PyExc_OSError)),
                             "A file could not be read or written (missing, unreadable, malformed, disk full).");
  g_solver_diverged = new_exception(
      m, "SolverDiverged", py::make_tuple(py::handle(g_error)),
      "A simulation or solve became unstable or did not converge; the message says what to change.");
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const OutOfModelRange& e) {
      PyErr_SetString(g_out_of_model_range, e.what());
    } catch (const InvalidInput& e) {
      PyErr_SetString(g_invalid_input, e.what());
    } catch (const IoError& e) {
      PyErr_SetString(g_io_error, e.what());
    } catch (const SolverDiverged& e) {
      PyErr_SetString(g_solver_diverged, e.what());
    } catch (const Error& e) {
      PyErr_SetString(g_error, e.what());
    }
  });
}

// --- conversions -----------------------------------------------------------------------------
py::object json_loads(const std::string& text) { return py::module_::import("json").attr("loads")(text); }

py::array_t<double> vertices_array(const Vertices& V) {
  py::array_t<double> a({static_cast<py::ssize_t>(V.rows()), static_cast<py::ssize_t>(3)});
  if (V.size() > 0) std::memcpy(a.mutable_data(), V.data(), sizeof(double) * static_cast<std::size_t>(V.size()));
  return a;  // Vertices are row-major, as numpy's default
}

py::array_t<std::int32_t> faces_array(const Faces& F) {
  py::array_t<std::int32_t> a({static_cast<py::ssize_t>(F.rows()), static_cast<py::ssize_t>(3)});
  if (F.size() > 0) std::memcpy(a.mutable_data(), F.data(), sizeof(std::int32_t) * static_cast<std::size_t>(F.size()));
  return a;
}

py::tuple vec3(const Eigen::Vector3d& v) { return py::make_tuple(v.x(), v.y(), v.z()); }

py::dict diagnostics_dict(const Diagnostics& d) {
  py::dict r;
  r["time"] = d.time;
  r["volume"] = d.volume;
  r["area"] = d.area;
  r["pressure"] = d.pressure;
  r["gauge"] = d.gauge;
  r["moles"] = d.moles;
  r["max_strain"] = d.max_strain;
  r["max_strain_edge"] = d.max_strain_edge;
  r["max_strain_triangle"] = d.max_strain_triangle;
  r["centroid"] = vec3(d.centroid);
  r["velocity"] = vec3(d.velocity);
  r["drag_area"] = d.drag_area;
  r["kinetic"] = d.kinetic;
  r["potential"] = d.potential;
  r["gravity_energy"] = d.gravity_energy;
  r["energy"] = d.energy;
  r["momentum"] = vec3(d.momentum);
  return r;
}

py::object pop_dict(const std::optional<PopEvent>& pop) {
  if (!pop) return py::none();
  return json_loads(detail::pop_event_json(*pop));  // summary.json's "pop", key for key
}

py::dict model_dict(const ModelChoice& m) {
  py::dict r;
  r["tolerance"] = m.tolerance;
  r["level"] = m.level;
  r["subdivide"] = m.subdivide;
  r["predicted_mesh_error"] = m.predicted_mesh_error;
  r["mesh_reason"] = m.mesh_reason;
  r["drag_area"] = m.drag_area;
  r["drag_accuracy"] = m.drag_accuracy;
  r["drag_reason"] = m.drag_reason;
  r["integrator"] = integrator_name(m.integrator);
  r["dt"] = m.dt;
  r["predicted_time_error"] = m.predicted_time_error;
  r["time_reason"] = m.time_reason;
  r["selection_seconds"] = m.selection_seconds;
  py::list alternatives;
  for (const ModelAlternative& a : m.alternatives) {
    py::dict d;
    d["integrator"] = a.integrator;
    d["dt"] = a.dt;
    d["predicted_wall_time"] = a.usable ? py::object(py::float_(a.predicted_wall_time)) : py::none();
    d["predicted_time_error"] = a.predicted_time_error;
    d["usable"] = a.usable;
    d["problem"] = a.problem;
    d["piloted"] = a.piloted;
    d["chosen"] = a.chosen;
    alternatives.append(d);
  }
  r["alternatives"] = alternatives;
  return r;
}

// --- options shared by check() and import_mesh() ----------------------------------------------
std::vector<std::string> repair_list(const py::object& repair) {
  std::vector<std::string> out;
  if (repair.is_none()) return out;
  auto split = [&out](const std::string& s) {  // "degenerate,stitch" as --repair takes it
    std::string::size_type start = 0;
    for (;;) {
      const auto comma = s.find(',', start);
      out.push_back(s.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
  };
  if (py::isinstance<py::str>(repair)) {
    split(repair.cast<std::string>());
  } else {
    for (const py::handle item : repair) {
      if (!py::isinstance<py::str>(item))
        throw InvalidInput("repair takes a string or a list of strings (degenerate, stitch, all), not " +
                           printable(py::str(py::type::of(item)).cast<std::string>(), 60));
      split(item.cast<std::string>());
    }
  }
  return out;
}

MeshReader parse_reader(const std::string& reader) {
  if (reader == "auto") return MeshReader::Auto;
  if (reader == "native") return MeshReader::Native;
  if (reader == "assimp") return MeshReader::Assimp;
  throw InvalidInput("reader takes auto, native or assimp, not '" + printable(reader, 40) + "'");
}

void check_import_numbers(double weld_tolerance, long max_faces) {
  if (!(weld_tolerance >= 0) || !std::isfinite(weld_tolerance))
    throw InvalidInput("weld_tolerance must be a non-negative finite fraction of the bounding-box diagonal, got " +
                       std::to_string(weld_tolerance));
  if (max_faces <= 0) throw InvalidInput("max_faces must be positive, got " + std::to_string(max_faces));
}

ImportOptions import_options(bool weld, double weld_tolerance, const py::object& repair, bool keep_largest,
                             const std::string& reader, long max_faces) {
  check_import_numbers(weld_tolerance, max_faces);
  ImportOptions o;
  o.weld = weld;
  o.weld_tolerance = weld_tolerance;
  for (const std::string& r : repair_list(repair)) {
    if (r == "degenerate") o.remove_degenerate = true;
    else if (r == "stitch") o.stitch = true;
    else if (r == "all") o.remove_degenerate = o.stitch = true;
    else throw InvalidInput("repair takes degenerate, stitch or all, not '" + printable(r, 40) + "'");
  }
  o.keep_largest = keep_largest;
  o.reader = parse_reader(reader);
  o.limits.max_faces = max_faces;
  return o;
}

// --- the functions ---------------------------------------------------------------------------
py::object check(const std::string& mesh, double radius, bool weld, double weld_tolerance, const py::object& repair,
                 bool keep_largest, const std::string& reader, long max_faces, bool self_intersections,
                 const std::string& threads) {
  check_import_numbers(weld_tolerance, max_faces);
  CheckOptions o;
  o.radius = radius;
  o.weld = weld;
  o.weld_tolerance = weld_tolerance;
  o.repairs = repair_list(repair);
  o.keep_largest = keep_largest;
  o.reader = parse_reader(reader);
  o.max_faces = max_faces;
  o.self_intersections = self_intersections;
  if (threads == "auto") o.threads = ValidationOptions::Threads::Auto;
  else if (threads == "sequential") o.threads = ValidationOptions::Threads::Sequential;
  else if (threads == "parallel") o.threads = ValidationOptions::Threads::Parallel;
  else throw InvalidInput("threads takes auto, sequential or parallel, not '" + printable(threads, 40) + "'");
  std::string text;
  {
    py::gil_scoped_release release;
    text = check_report_json(check_mesh(mesh, o));
  }
  return json_loads(text);
}

py::tuple import_mesh_arrays(const std::string& path, bool weld, double weld_tolerance, const py::object& repair,
                             bool keep_largest, const std::string& reader, long max_faces, bool require_valid) {
  ImportOptions o = import_options(weld, weld_tolerance, repair, keep_largest, reader, max_faces);
  Vertices V;
  Faces F;
  {
    py::gil_scoped_release release;
    if (require_valid) {
      o.self_intersections = true;
      const TriMesh mesh = load_envelope(path, o);  // InvalidInput with the import's account
      V = mesh.V();
      F = mesh.F();
    } else {
      o.self_intersections = false;  // the costly test decides nothing here
      ImportResult r = import_mesh(path, o);
      V = std::move(r.V);
      F = std::move(r.F);
    }
  }
  return py::make_tuple(vertices_array(V), faces_array(F));
}

Scene load_scene_file(const std::string& path) {
  py::gil_scoped_release release;
  return load_scene(path);
}

Scene parse_scene_text(const std::string& text, const std::string& name, const std::string& base_dir) {
  Scene s = parse_scene(text, name);
  s.base_dir = base_dir;
  return s;
}

py::object equilibrium(const std::optional<Scene>& scene, const std::optional<std::string>& out) {
  const Scene s = scene ? *scene : default_scene();
  std::string text;
  {
    py::gil_scoped_release release;
    SceneEquilibrium st = solve_scene_equilibrium(s, s.name);
    if (out) {
      namespace fs = std::filesystem;
      std::error_code ec;
      fs::create_directories(*out, ec);
      if (ec || !fs::is_directory(*out))
        throw IoError(printable(*out) + ": cannot create the output directory (" +
                      (ec ? ec.message() : "not a directory") + "); choose another out");
      write_equilibrium_mesh(st, *out);
      text = equilibrium_json(st);
      write_file_atomically((fs::path(*out) / "equilibrium.json").string(), text + "\n");
    } else {
      text = equilibrium_json(st);
    }
  }
  return json_loads(text);
}

// --- Simulation ------------------------------------------------------------------------------
/// A one-body scene's simulation, set up as `balloon simulate` sets it up. Every access to the
/// simulation holds `mutex` and runs without the GIL (so a step in another thread never waits for
/// the GIL while holding the mutex).
class PySimulation {
 public:
  explicit PySimulation(const Scene& asked) {
    py::gil_scoped_release release;
    if (asked.tolerance > 0) {
      ModelChoice choice;
      scene_ = choose_model(asked, asked.tolerance, &choice);  // as run_scene does
      model_ = choice;
    } else {
      scene_ = asked;
    }
    sim_ = std::make_unique<Simulation>(make_scene_simulation(scene_, &drag_reason_));
  }

  long step(long n, std::optional<bool> stop_at_pop) {
    if (n < 0) throw InvalidInput("step(n): n must be >= 0, got " + std::to_string(n));
    const bool stop = stop_at_pop.value_or(scene_.stop_at_pop);
    long done = 0;
    while (done < n) {
      bool finished = false;
      {
        py::gil_scoped_release release;
        std::lock_guard<std::mutex> lock(mutex_);
        const auto start = std::chrono::steady_clock::now();
        do {
          if (stop && sim_->popped()) {
            finished = true;
            break;
          }
          sim_->step();
          ++done;
        } while (done < n && std::chrono::steady_clock::now() - start < std::chrono::milliseconds(50));
      }
      if (finished) break;
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();  // Ctrl-C between steps
    }
    return done;
  }

  template <class F>
  auto locked(F&& f) const {
    py::gil_scoped_release release;
    std::lock_guard<std::mutex> lock(mutex_);
    return f(*sim_);
  }

  py::array_t<double> positions() const {
    return vertices_array(locked([](const Simulation& s) { return Vertices(s.positions()); }));
  }
  py::array_t<double> velocities() const {
    return vertices_array(locked([](const Simulation& s) { return Vertices(s.velocities()); }));
  }
  py::array_t<std::int32_t> faces() const {
    return faces_array(locked([](const Simulation& s) { return Faces(s.envelope().rest.F()); }));
  }
  py::array_t<double> rest_positions() const {
    return vertices_array(locked([](const Simulation& s) { return Vertices(s.envelope().rest.V()); }));
  }
  py::dict diagnostics() const {
    return diagnostics_dict(locked([](const Simulation& s) { return s.diagnostics(); }));
  }
  double time() const {
    return locked([](const Simulation& s) { return s.time(); });
  }
  long steps() const {
    return locked([](const Simulation& s) { return s.steps(); });
  }
  bool popped() const {
    return locked([](const Simulation& s) { return s.popped(); });
  }
  py::object pop_event() const {
    return pop_dict(locked([](const Simulation& s) { return s.pop_event(); }));
  }
  double stability_limit() const {
    return locked([](const Simulation& s) { return s.stability_limit(); });
  }
  std::string drag_method() const {
    return locked([](const Simulation& s) { return s.drag_method(); });
  }
  /// The steps `balloon simulate` runs: ceil(duration / dt).
  long total_steps() const {
    return static_cast<long>(std::ceil(scene_.duration / scene_.solver.dt - 1e-9));
  }
  const Scene& scene() const { return scene_; }
  const std::string& drag_reason() const { return drag_reason_; }
  py::object model() const { return model_ ? py::object(model_dict(*model_)) : py::none(); }

 private:
  Scene scene_;
  std::optional<ModelChoice> model_;
  std::string drag_reason_;
  std::unique_ptr<Simulation> sim_;
  mutable std::mutex mutex_;
};

std::string scene_repr(const Scene& s) {
  std::string r = "<balloon.Scene '" + printable(s.name, 60) + "': ";
  if (s.bodies.empty()) r += printable(s.mesh, 60);
  else r += std::to_string(s.bodies.size()) + " bodies";
  return r + ", " + integrator_name(s.solver.integrator) + " dt " + std::to_string(s.solver.dt) + " s, " +
         std::to_string(s.duration) + " s>";
}

}  // namespace
}  // namespace balloon::python

PYBIND11_MODULE(_balloon, m) {
  using namespace balloon;
  using namespace balloon::python;
  m.doc() = "balloon: deformable balloon envelopes on verified triangle meshes (the C++ library's bindings)";
  m.attr("__version__") = BALLOON_VERSION_STRING;
  register_exceptions(m);

  py::class_<Scene>(m, "Scene", "A scene: everything a run needs (docs/scene.md). Make one with load_scene, "
                                "parse_scene or default_scene.")
      .def_property_readonly("name", [](const Scene& s) { return s.name; })
      .def_property_readonly("mesh", [](const Scene& s) { return s.mesh; },
                             "envelope.mesh: icosphere:LEVEL or a mesh file (relative to base_dir)")
      .def_property_readonly("base_dir", [](const Scene& s) { return s.base_dir; },
                             "the folder mesh paths are relative to (the scene file's; '' for built-in scenes)")
      .def_property_readonly("duration", [](const Scene& s) { return s.duration; }, "solver.duration, s")
      .def_property_readonly("dt", [](const Scene& s) { return s.solver.dt; }, "solver.dt, s")
      .def_property_readonly("integrator", [](const Scene& s) { return integrator_name(s.solver.integrator); })
      .def_property_readonly("tolerance", [](const Scene& s) { return s.tolerance; }, "solver.tolerance (0: off)")
      .def_property_readonly("series_every", [](const Scene& s) { return s.series_every; },
                             "output.series_every: steps between rows of timeseries.csv")
      .def_property_readonly("stop_at_pop", [](const Scene& s) { return s.stop_at_pop; },
                             "solver.after_pop is 'stop'")
      .def_property_readonly("body_count", [](const Scene& s) { return static_cast<long>(body_count(s)); })
      .def("to_json", [](const Scene& s) { return scene_to_json(s); },
           "The scene as JSON text, every key as resolved (what `balloon simulate --print-scene` prints)")
      .def("__repr__", &scene_repr);

  m.def("default_scene", &default_scene, "The built-in default scene (the party balloon of `balloon simulate`).");
  m.def("load_scene", &load_scene_file, py::arg("path"),
        "Reads a scene file. Raises IoError if it cannot be read, InvalidInput naming the key otherwise.");
  m.def("parse_scene", &parse_scene_text, py::arg("text"), py::arg("name") = "<string>", py::arg("base_dir") = "",
        "A scene from JSON text; `name` is used in messages (and as the scene's name if the text gives none), "
        "`base_dir` is the folder mesh paths are relative to. Raises InvalidInput naming the key.");

  m.def("check", &check, py::arg("mesh"), py::kw_only(), py::arg("radius") = 1.0, py::arg("weld") = true,
        py::arg("weld_tolerance") = 0.0, py::arg("repair") = py::none(), py::arg("keep_largest") = false,
        py::arg("reader") = "auto", py::arg("max_faces") = 20'000'000L, py::arg("self_intersections") = true,
        py::arg("threads") = "auto",
        "The report of `balloon check --json MESH` as a dict (MESH a file or icosphere:LEVEL).");
  m.def("import_mesh", &import_mesh_arrays, py::arg("path"), py::kw_only(), py::arg("weld") = true,
        py::arg("weld_tolerance") = 0.0, py::arg("repair") = py::none(), py::arg("keep_largest") = false,
        py::arg("reader") = "auto", py::arg("max_faces") = 20'000'000L, py::arg("require_valid") = false,
        "(V, F): the mesh file through balloon's import policy, V #V x 3 float64, F #F x 3 int32.");
  m.def("equilibrium", &equilibrium, py::arg("scene") = py::none(), py::kw_only(), py::arg("out") = py::none(),
        "The static equilibrium of a one-body scene as a dict (`balloon equilibrium --json`).");

  py::class_<PySimulation>(m, "Simulation", "A one-body scene's simulation, set up as `balloon simulate` sets it up.")
      .def(py::init<const Scene&>(), py::arg("scene"))
      .def("step", &PySimulation::step, py::arg("n") = 1, py::arg("stop_at_pop") = py::none(),
           "Advances n steps (without the GIL); returns the number taken (fewer after a pop when stopping at it).")
      .def_property_readonly("positions", &PySimulation::positions)
      .def_property_readonly("velocities", &PySimulation::velocities)
      .def_property_readonly("faces", &PySimulation::faces)
      .def_property_readonly("rest_positions", &PySimulation::rest_positions)
      .def_property_readonly("time", &PySimulation::time)
      .def_property_readonly("steps", &PySimulation::steps)
      .def_property_readonly("total_steps", &PySimulation::total_steps)
      .def_property_readonly("popped", &PySimulation::popped)
      .def_property_readonly("pop_event", &PySimulation::pop_event)
      .def_property_readonly("drag_method", &PySimulation::drag_method)
      .def_property_readonly("drag_reason", &PySimulation::drag_reason)
      .def_property_readonly("scene", [](const PySimulation& s) { return Scene(s.scene()); },
                             "the scene as run (after choose_model when it has a tolerance)")
      .def_property_readonly("model", &PySimulation::model)
      .def("stability_limit", &PySimulation::stability_limit)
      .def("diagnostics", &PySimulation::diagnostics);
}
