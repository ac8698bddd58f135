#include "balloon/io/runner.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "balloon/errors.hpp"
#include "balloon/geometry/measures.hpp"
#include "balloon/geometry/silhouette.hpp"
#include "balloon/io/export.hpp"
#include "balloon/io/frame_writers.hpp"
#include "balloon/io/render.hpp"
#include "balloon/io/rig_output.hpp"
#include "balloon/physics/drag.hpp"
#include "io/runner_internal.hpp"

namespace balloon {
namespace {

// without the line end: payload columns may follow
std::string csv_header() {
  return "t,volume,area,pressure,gauge,moles,max_strain,cx,cy,cz,vx,vy,vz,drag_area,energy";
}

void csv_row(std::string& out, const Diagnostics& d) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.12g", d.time,
                d.volume, d.area, d.pressure, d.gauge, d.moles, d.max_strain, d.centroid.x(),
                d.centroid.y(), d.centroid.z(), d.velocity.x(), d.velocity.y(), d.velocity.z(),
                d.drag_area, d.energy);
  out += buf;
}

nlohmann::json vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::json pop_json(const std::optional<PopEvent>& pop) {
  if (!pop) return nullptr;
  return {{"time", pop->time},
          {"edge", pop->edge},          // -1 for a membrane: it pops at a triangle
          {"triangle", pop->triangle},  // -1 for springs
          {"position", vec(pop->position)},
          {"stretch", pop->stretch},
          {"strain", pop->strain}};
}

nlohmann::json final_json(const Diagnostics& d) {
  return {{"time", d.time},
          {"volume", d.volume},
          {"area", d.area},
          {"pressure", d.pressure},
          {"gauge_pressure", d.gauge},
          {"moles", d.moles},
          {"altitude", d.centroid.z()},
          {"centroid", vec(d.centroid)},
          {"velocity", vec(d.velocity)},
          {"speed", d.velocity.norm()},
          {"max_strain", d.max_strain}};
}

}  // namespace

bool detail::record_failure(RunSummary& s, const std::exception& e, double time, long steps, long total_steps,
                            const char* fix) {
  s.status = "failed";
  char where[160];
  std::snprintf(where, sizeof where, "the run stopped at t = %.6g s, after %ld of its %ld steps: ", time, steps,
                total_steps);
  s.message = where;
  if (!dynamic_cast<const Error*>(&e)) s.message += "internal error: ";
  s.message += e.what();
  if (dynamic_cast<const OutOfModelRange*>(&e))
    s.message += std::string(" (to go on, ") + fix + ", or end the run sooner with solver.duration)";
  return dynamic_cast<const IoError*>(&e) != nullptr;
}

void detail::add_contact(RunSummary& s, const Simulation& sim) {
  const ContactReport& r = sim.contact_report();
  const Colliders& cs = sim.colliders();
  if (!(r.distance > 0)) return;  // contact off for this body
  if (!s.contact) {
    s.contact = true;
    for (const PlaneCollider& p : cs.planes) s.collider_names.push_back(p.name);
    for (const MeshCollider& m : cs.meshes) s.collider_names.push_back(m.name);
    s.collider_forces.assign(s.collider_names.size(), Eigen::Vector3d::Zero());
    s.min_distance = r.min_distance;
    s.contact_distance = r.distance;
    s.contact_stiffness = r.stiffness;
  }
  for (std::size_t c = 0; c < r.force.size() && c < s.collider_forces.size(); ++c) s.collider_forces[c] += r.force[c];
  s.min_distance = std::min(s.min_distance, r.min_distance);
}

std::string detail::pop_event_json(const PopEvent& pop) { return pop_json(pop).dump(); }

std::string detail::summary_json(const RunSummary& s) {
  nlohmann::json j;
  j["status"] = s.status;
  j["message"] = s.message;
  j["scene"] = s.scene;
  j["envelope"] = {{"mesh", s.mesh}, {"vertices", s.vertices}, {"faces", s.faces}};
  j["solver"] = {{"integrator", s.integrator},
                 {"dt", s.dt},
                 {"substeps", s.substeps},
                 {"halved_steps", s.halved_steps},
                 {"stability_limit", s.stability_limit}};
  j["drag_area"] = {{"method", s.drag_area},
                    {"reason", s.drag_reason},
                    {"requests", s.drag_requests},
                    {"evaluations", s.drag_evaluations}};
  if (s.final_silhouette_area > 0) {
    const double sil = s.final_silhouette_area;
    j["drag_area"]["final_comparison"] = {
        {"flow_direction", vec(s.final_flow)},
        {"silhouette", sil},
        {"sphere", s.final_sphere_area},
        {"projection", s.final_projection_area},
        {"sphere_error", s.final_sphere_area / sil - 1.0},
        {"projection_error", s.final_projection_area / sil - 1.0}};
  }
  j["steps"] = s.steps;
  j["simulated_time"] = s.simulated_time;
  j["wall_time"] = s.wall_time;
  j["pop"] = pop_json(s.pop);
  j["max_volume"] = s.max_volume;
  j["peak_gauge_pressure"] = s.peak_gauge;
  j["max_strain"] = s.max_strain;
  const Diagnostics& d = s.final_state;
  if (s.bodies.empty()) {
    j["final"] = final_json(d);
  } else {
    // the whole: each body's own state is under bodies[i].final
    if (s.pop) j["pop"]["body"] = s.pop_body;
    j["final"] = {{"time", d.time}, {"volume", d.volume}, {"area", d.area}, {"moles", d.moles}};
    j["initial_moles"] = s.initial_moles;
    j["max_exchange_substeps"] = s.max_exchange_substeps;
    j["max_exchange_number"] = s.max_exchange_number;
    j["exchange_paced"] = s.max_exchange_number <= 0.1;  // the flow at its physical pace
    nlohmann::json bodies = nlohmann::json::array();
    for (const BodySummary& b : s.bodies)
      bodies.push_back({{"name", b.name},
                        {"mesh", b.mesh},
                        {"vertices", b.vertices},
                        {"faces", b.faces},
                        {"pop", pop_json(b.pop)},
                        {"max_volume", b.max_volume},
                        {"peak_gauge_pressure", b.peak_gauge},
                        {"max_strain", b.max_strain},
                        {"final", final_json(b.final_state)}});
    j["bodies"] = bodies;
  }
  if (s.contact) {
    nlohmann::json colliders = nlohmann::json::array();
    for (std::size_t c = 0; c < s.collider_names.size(); ++c)
      colliders.push_back({{"name", s.collider_names[c]}, {"force", vec(s.collider_forces[c])}});
    j["colliders"] = colliders;
    j["min_distance"] = std::isfinite(s.min_distance) ? nlohmann::json(s.min_distance) : nlohmann::json(nullptr);
    j["contact"] = {{"distance", s.contact_distance}, {"stiffness", s.contact_stiffness}};
  }
  if (!s.bodies.empty()) {
    j["bodies_touch"] = !s.bodies_pass_through;
  }
  j["frames"] = s.frames;
  j["frame_times"] = s.frame_times;
  if (s.model) {
    const ModelChoice& m = *s.model;
    nlohmann::json alts = nlohmann::json::array();
    for (const ModelAlternative& a : m.alternatives)
      alts.push_back({{"integrator", a.integrator},
                      {"dt", a.dt},
                      {"predicted_wall_time", a.usable ? nlohmann::json(a.predicted_wall_time) : nlohmann::json(nullptr)},
                      {"predicted_time_error", a.predicted_time_error},
                      {"usable", a.usable},
                      {"problem", a.problem},
                      {"piloted", a.piloted},
                      {"chosen", a.chosen}});
    j["model"] = {{"tolerance", m.tolerance},
                  {"mesh", {{"level", m.level}, {"subdivide", m.subdivide}, {"predicted_error", m.predicted_mesh_error}, {"reason", m.mesh_reason}}},
                  {"drag", {{"method", m.drag_area}, {"accuracy", m.drag_accuracy}, {"reason", m.drag_reason}}},
                  {"time", {{"integrator", integrator_name(m.integrator)}, {"dt", m.dt}, {"predicted_error", m.predicted_time_error},
                            {"reason", m.time_reason}}},
                  {"alternatives", alts},
                  {"selection_seconds", m.selection_seconds}};
  }
  return j.dump(2) + "\n";
}

Gas scene_gas(const Scene& scene, const EnvelopeModel& env) {
  Gas gas = scene.gas;
  AirState air;
  try {
    air = scene.environment.ambient.at(scene.position.z());
  } catch (const OutOfModelRange& e) {
    throw OutOfModelRange(printable(scene.name, 80) + ": 'envelope.position' starts the envelope outside the air model: " + e.what() +
                          "; move it into the range");
  }
  if (scene.fill == Scene::Fill::Moles) {
    gas.moles = scene.fill_moles;
  } else {
    const double p = air.pressure + scene.fill_overpressure;
    if (!(p > 0))
      throw InvalidInput(printable(scene.name, 80) + ": 'gas.fill.overpressure' " + std::to_string(scene.fill_overpressure) +
                         " Pa leaves no positive absolute pressure (ambient " + std::to_string(air.pressure) + " Pa)");
    gas.moles = p * env.rest_volume / (kGasConstant * gas.temperature);
  }
  if (gas.moles <= 0) gas.moles = 1e-9;  // an empty envelope waiting for its inflow
  if (gas.law == Gas::Law::Adiabatic) {
    // Anchor p V^γ at the fill: the pressure the isothermal law gives at the rest volume.
    Gas iso = gas;
    iso.law = Gas::Law::Isothermal;
    gas.anchor_adiabatic(iso.pressure(env.rest_volume), env.rest_volume);
  }
  return gas;
}

Simulation make_scene_simulation(const Scene& scene, const EnvelopeModel& env, const Gas& gas, std::string* drag_reason,
                                 const Colliders* colliders) {
  const Faces& F = env.rest.F();
  const Vertices& X0 = env.rest.V();
  const Eigen::Index nv = env.rest.num_vertices();
  Simulation sim(env, gas, scene.environment, scene.solver, scene.position);
  if (!scene.collider_specs.empty()) {
    try {
      sim.set_colliders(colliders ? *colliders : scene_colliders(scene));
    } catch (const InvalidInput& e) {
      throw InvalidInput(printable(scene.name, 80) + ": " + e.what());
    }
  }
  if (!scene.tethers.empty()) {
    try {
      sim.set_rigging(body_rigging(scene, 0, sim.positions()));
    } catch (const InvalidInput& e) {
      throw InvalidInput(printable(scene.name, 80) + ": " + e.what());
    }
  }
  std::string reason;
  {
    constexpr double kDeg = 3.14159265358979323846 / 180.0;
    const SilhouetteOptions so = SilhouetteCaster::options_for_accuracy(scene.drag_accuracy);
    auto silhouette = [&] {
      return make_cached_area(make_silhouette_area(F, nv, so), scene.drag_recompute_angle * kDeg,
                              scene.drag_recompute_shape);
    };
    std::string method = scene.drag_area;
    if (method == "auto") {
      // The face projection is exact (and cheap) for convex shapes: use it where it agrees with
      // the silhouette along the axes and a diagonal; otherwise the silhouette.
      SilhouetteCaster caster(F, nv);
      caster.update(X0);
      double worst = 0;
      const Eigen::Vector3d dirs[] = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(),
                                      Eigen::Vector3d(1, 1, 1).normalized()};
      for (const Eigen::Vector3d& d : dirs) {
        SilhouetteOptions fine = so;
        fine.grid *= 2;
        const double s = caster.area(d, fine).area;
        worst = std::max(worst, std::abs(face_projection_area(X0, F, d) / s - 1.0));
      }
      char why[200];
      if (worst <= 2 * scene.drag_accuracy) {
        method = "projection";
        std::snprintf(why, sizeof why, "auto: the face projection agrees with the silhouette to %.1e at rest (convex envelope), and costs less", worst);
      } else {
        method = "silhouette";
        std::snprintf(why, sizeof why, "auto: the face projection overcounts this concave envelope by up to %.1f%% at rest", 100 * worst);
      }
      reason = why;
    }
    if (method == "projection") sim.set_drag_area(make_projection_area());
    else if (method == "silhouette") sim.set_drag_area(silhouette());
  }

  if (drag_reason) *drag_reason = reason;
  return sim;
}

Simulation make_scene_simulation(const Scene& scene, std::string* drag_reason) {
  if (!scene.bodies.empty())
    throw InvalidInput(printable(scene.name, 80) + ": the scene has " + std::to_string(scene.bodies.size()) +
                       " bodies and this drives one envelope: run it with `balloon simulate` (make_scene_world), "
                       "or give the scene one envelope");
  EnvelopeModel env = scene_envelope(scene, scene_mesh(scene));
  const Gas gas = scene_gas(scene, env);
  return make_scene_simulation(scene, env, gas, drag_reason);
}

World make_scene_world(const Scene& scene, std::string* drag_reason) {
  std::vector<Simulation> bodies;
  const Colliders colliders = scene_colliders(scene);  // (mesh files read once for all bodies)
  for (std::size_t i = 0; i < body_count(scene); ++i) {
    const Scene one = body_scene(scene, i);
    const std::string who = scene.bodies.empty()
                                ? std::string()
                                : printable(scene.name, 80) + ": bodies[" + std::to_string(i) + "] (\"" +
                                      printable(one.name, 60) + "\"): ";
    try {
      EnvelopeModel env = scene_envelope(one, scene_mesh(one));
      const Gas gas = scene_gas(one, env);
      std::string reason;
      bodies.push_back(make_scene_simulation(one, env, gas, &reason, &colliders));
      if (i == 0 && drag_reason) *drag_reason = reason;
    } catch (const OutOfModelRange& e) {
      if (who.empty()) throw;
      throw OutOfModelRange(who + e.what());
    } catch (const InvalidInput& e) {
      if (who.empty()) throw;
      throw InvalidInput(who + e.what());
    } catch (const IoError& e) {
      if (who.empty()) throw;
      throw IoError(who + "'envelope.mesh': " + e.what());
    }
  }
  World world(std::move(bodies), scene.connections);
  if (world.size() > 1 && scene.colliders.options.bodies && is_implicit(scene.solver.integrator)) {
    try {
      world.enable_body_contact(scene.colliders.options.body_joint);
    } catch (const InvalidInput& e) {
      throw InvalidInput(printable(scene.name, 80) + ": " + e.what());
    }
  }
  if (!scene.body_tethers.empty()) {
    // strings between bodies ("bottom" and "top" on each body as it starts)
    const Eigen::Vector3d g = scene.environment.gravity;
    std::vector<BodyTether> ties;
    std::vector<Payload> payloads;  // the world's: held by several bodies, in order of first use
    std::vector<int> renumber(scene.payloads.size(), -1);
    for (const Scene::SceneBodyTether& bt : scene.body_tethers) {
      BodyTether t = bt.tether;
      t.vertex_a = attach_vertex(bt.vertex_a, world.body(static_cast<std::size_t>(t.a)).positions(), g);
      if (t.payload >= 0) {
        int& k = renumber[static_cast<std::size_t>(t.payload)];
        if (k < 0) {
          k = static_cast<int>(payloads.size());
          payloads.push_back(scene.payloads[static_cast<std::size_t>(t.payload)]);
        }
        t.payload = k;
      } else {
        t.vertex_b = attach_vertex(bt.vertex_b, world.body(static_cast<std::size_t>(t.b)).positions(), g);
      }
      ties.push_back(t);
    }
    try {
      world.set_body_tethers(std::move(ties), std::move(payloads));
    } catch (const InvalidInput& e) {
      throw InvalidInput(printable(scene.name, 80) + ": " + e.what());
    }
  }
  return world;
}

RunSummary run_scene(const Scene& asked, const RunOptions& options) {
  namespace fs = std::filesystem;
  if (!asked.bodies.empty()) {
    if (asked.tolerance > 0)
      throw InvalidInput(printable(asked.name, 80) + ": a tolerance (solver.tolerance or --tolerance) chooses the model "
                         "for one envelope and does not apply to a scene with 'bodies': set solver.integrator and "
                         "solver.dt instead");
    return detail::run_bodies(asked, options);
  }
  if (asked.tolerance > 0 && (!asked.collider_specs.empty() || !asked.tethers.empty()))
    throw InvalidInput(printable(asked.name, 80) + ": a tolerance (solver.tolerance or --tolerance) does not choose the model "
                       "of a scene with colliders or tethers yet: set solver.integrator (implicit_euler) and solver.dt instead");
  const auto t_start = std::chrono::steady_clock::now();
  std::optional<ModelChoice> model;
  Scene chosen_scene;
  if (asked.tolerance > 0) {
    ModelChoice choice;
    chosen_scene = choose_model(asked, asked.tolerance, &choice);
    model = choice;
  }
  const Scene& scene = model ? chosen_scene : asked;
  std::error_code ec;
  fs::create_directories(options.out_dir, ec);
  if (ec || !fs::is_directory(options.out_dir))
    throw IoError(printable(options.out_dir) + ": cannot create the output directory (" + ec.message() + ")");

  TriMesh mesh = scene_mesh(scene);
  EnvelopeModel env = scene_envelope(scene, std::move(mesh));
  const Gas gas = scene_gas(scene, env);
  const Faces F = env.rest.F();
  const Eigen::Index nv = env.rest.num_vertices();
  std::string drag_reason;
  Simulation sim = make_scene_simulation(scene, env, gas, &drag_reason);
  RunSummary s;
  s.scene = scene.name;
  s.mesh = scene.mesh;
  s.vertices = env.rest.num_vertices();
  s.faces = env.rest.num_faces();
  s.integrator = integrator_name(scene.solver.integrator);
  s.dt = scene.solver.dt;
  s.substeps = scene.solver.substeps;
  s.stability_limit = sim.stability_limit();
  s.drag_area = sim.drag_method();
  s.drag_reason = drag_reason;
  s.out_dir = options.out_dir;
  s.model = model;

  AtomicWriter series_file((fs::path(options.out_dir) / "timeseries.csv").string());
  const std::size_t payloads = sim.rigging().payloads.size();
  series_file.write(csv_header() + payload_columns(payloads) + "\n");
  std::string series;  // rows since the last hand-over to series_file
  bool series_lost = false;  // a write to series_file failed: it removed its file
  double series_time = -1;   // time of the last row
  auto record = [&](const Diagnostics& d) {
    s.max_volume = std::max(s.max_volume, d.volume);
    s.peak_gauge = std::max(s.peak_gauge, d.gauge);
    s.max_strain = std::max(s.max_strain, d.max_strain);
  };
  auto add_row = [&](const Diagnostics& d) {
    record(d);
    csv_row(series, d);
    if (payloads > 0) append_payload_values(series, sim.payload_positions());
    series += "\n";
    series_time = d.time;
    try {
      series_file.write(series);
    } catch (...) {
      series_lost = true;
      throw;
    }
    series.clear();
  };
  double frame_time = -1;  // time of the last frame written
  FrameWriter frames(options.out_dir, scene.frame_format, nv, F, {}, {scene.name}, scene.solver.pop_stretch - 1.0);
  auto write_frame = [&]() {
    const Eigen::VectorXd strain = vertex_strains(sim.envelope(), sim.positions());
    Frame fr;
    fr.time = sim.time();
    fr.positions = &sim.positions();
    fr.strain = &strain;
    fr.velocities = &sim.velocities();
    char comment[128];
    std::snprintf(comment, sizeof comment, "balloon frame t = %.6f s", sim.time());
    fr.comment = comment;
    frames.write(fr);
    if (!sim.rigging().tethers.empty())
      write_file_atomically((fs::path(options.out_dir) / (FrameWriter::frame_stem(frames.frames() - 1) + "_tethers.obj")).string(),
                            tethers_obj(sim.tether_polylines(), comment));
    s.frames = frames.frames();
    frame_time = sim.time();
    if (scene.render) {
      RenderOptions ro;
      ro.strain_max = scene.solver.pop_stretch - 1.0;  // one scale for the whole sequence
      ro.lines = sim.tether_polylines();
      ro.points = sim.payload_positions();
      for (const PlaneCollider& p : scene.colliders.planes) ro.planes.emplace_back(p.point, p.normal);
      collider_lines(sim.colliders(), ro.lines);
      const fs::path png = fs::path(options.out_dir) / (FrameWriter::frame_stem(s.frames - 1) + ".png");
      render_png(png.string(), sim.positions(), sim.envelope().rest.F(), &strain, ro);
    }
  };

  // Everything up to here is the set-up: an error in it is bad input (or an unwritable output
  // directory) and leaves nothing behind. From the first step on, an error is the run failing:
  // the outputs keep everything up to the last good state.
  Diagnostics d = sim.diagnostics();
  add_row(d);
  if (scene.frame_every > 0) write_frame();
  const long total_steps = static_cast<long>(std::ceil(scene.duration / scene.solver.dt - 1e-9));
  s.status = "completed";
  bool output_failed = false;  // the failure was writing an output (no frame retried then)
  try {
    for (long n = 1; n <= total_steps; ++n) {
      const bool was_popped = sim.popped();
      sim.step();
      const bool popped_now = sim.popped() && !was_popped;
      const bool last = n == total_steps || (popped_now && scene.stop_at_pop);
      const bool stopping = options.stop && options.stop->load();
      if (n % scene.series_every == 0 || last || popped_now || stopping) {
        d = sim.diagnostics();
        add_row(d);
      }
      if (stopping) {
        if (scene.frame_every > 0) write_frame();
        s.status = "interrupted";
        break;
      }
      if (scene.frame_every > 0 && (n % scene.frame_every == 0 || last || popped_now)) write_frame();
      if (options.progress && (n % 20 == 0 || last)) options.progress(static_cast<double>(n) / static_cast<double>(total_steps), sim.diagnostics());
      if (popped_now && scene.stop_at_pop) break;
    }
  } catch (const SolverDiverged& e) {
    s.status = "diverged";
    s.message = e.what();
  } catch (const std::exception& e) {
    // Any other error after the start: the air model's range left (OutOfModelRange), a frame or
    // the series that could not be written (IoError), or an internal error. The simulation holds
    // its last good state (Simulation::step rolls back the failed substep).
    output_failed = detail::record_failure(s, e, sim.time(), sim.steps(), total_steps,
                                           "start the envelope where its flight stays in the range");
  }
  const bool stopped_early = s.status == "diverged" || s.status == "failed";
  try {
    s.final_state = sim.diagnostics();  // the last good state: the summary's, and the series' last row
    if (stopped_early) {
      // The series (and, unless writing was what failed, a frame) end at the last good state, the
      // state the summary reports.
      if (!series_lost && sim.time() > series_time) add_row(s.final_state);
      if (!output_failed && scene.frame_every > 0 && sim.time() > frame_time) write_frame();
    }
    frames.finish();  // frames.pc2 in place, with every frame written
    s.frame_times = frames.times();
    if (sim.popped()) {
      s.pop = sim.pop_event();
      if (s.status == "completed") s.status = "popped";
    }
    if (s.status == "interrupted") s.message = "interrupted by a signal after " + std::to_string(sim.steps()) + " steps";
    s.steps = sim.steps();
    s.halved_steps = sim.implicit_halved_steps();
    s.simulated_time = sim.time();
    detail::add_contact(s, sim);
    {
      // Every drag-area method on the final shape, along the final relative flow.
      const Eigen::Vector3d u = s.final_state.velocity - scene.environment.wind;
      if (u.norm() > 0) {
        s.final_flow = u.normalized();
        s.final_sphere_area = equal_volume_sphere_area(s.final_state.volume);
        s.final_projection_area = face_projection_area(sim.positions(), F, s.final_flow);
        SilhouetteCaster caster(F, nv);
        SilhouetteOptions fine = SilhouetteCaster::options_for_accuracy(1e-4);
        s.final_silhouette_area = caster.area(sim.positions(), s.final_flow, fine).area;
      }
    }
    s.drag_requests = sim.drag_requests();
    s.drag_evaluations = sim.drag_evaluations();
    s.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    if (!series_lost) {
      series_file.write(series);
      series_file.commit();
    } else {
      s.message += "; the time series could not be written either, and was removed";
    }
    write_file_atomically((fs::path(options.out_dir) / "summary.json").string(), detail::summary_json(s));
  } catch (const IoError& e) {
    // Not even the summary could be written: one message with both causes (the frames already
    // written stay; nothing is half-written).
    if (stopped_early) throw IoError(s.message + "; and the outputs could not be written: " + e.what());
    throw;
  }
  return s;
}

std::string format_report(const RunSummary& s) {
  std::ostringstream o;
  char line[512];
  std::snprintf(line, sizeof line, "scene      %s\nenvelope   %s: %ld vertices, %ld faces\n", printable(s.scene, 120).c_str(),
                printable(s.mesh, 200).c_str(), s.vertices, s.faces);
  o << line;
  std::snprintf(line, sizeof line, "solver     %s, dt %.3g s x %d substeps (explicit stability limit 2/w_max %.3g s)\n",
                s.integrator.c_str(), s.dt, s.substeps, s.stability_limit);
  o << line;
  std::snprintf(line, sizeof line, "drag area  %s, computed %ld times for %ld requests%s%s\n", s.drag_area.c_str(),
                s.drag_evaluations, s.drag_requests, s.drag_reason.empty() ? "" : "; ", s.drag_reason.c_str());
  o << line;
  if (s.model) o << format_choice(*s.model);
  if (s.status == "popped" && s.pop->triangle >= 0) {
    std::snprintf(line, sizeof line, "result     POPPED at t = %.4f s: triangle %d reached a principal stretch of %.3f (strain %.3f) at (%.3f, %.3f, %.3f) m\n",
                  s.pop->time, s.pop->triangle, s.pop->stretch, s.pop->strain, s.pop->position.x(), s.pop->position.y(), s.pop->position.z());
  } else if (s.status == "popped") {
    std::snprintf(line, sizeof line, "result     POPPED at t = %.4f s: edge %d stretched to %.3f x its rest length (strain %.3f) at (%.3f, %.3f, %.3f) m\n",
                  s.pop->time, s.pop->edge, s.pop->stretch, s.pop->strain, s.pop->position.x(), s.pop->position.y(), s.pop->position.z());
  } else if (s.status == "interrupted") {
    std::snprintf(line, sizeof line, "result     INTERRUPTED after %ld steps (t = %.4f s); the outputs hold everything up to there\n", s.steps, s.simulated_time);
  } else if (s.status == "diverged" || s.status == "failed") {
    std::snprintf(line, sizeof line, "result     %s after %ld steps (t = %.4f s); the outputs hold everything up to there:\n  ",
                  s.status == "diverged" ? "DIVERGED" : "FAILED", s.steps, s.simulated_time);
    o << line << s.message << "\n";
    line[0] = '\0';
  } else {
    std::snprintf(line, sizeof line, "result     completed %.4f s%s\n", s.simulated_time, s.pop ? " (popped on the way)" : "");
  }
  o << line;
  if (s.final_silhouette_area > 0) {
    const double sil = s.final_silhouette_area;
    std::snprintf(line, sizeof line,
                  "drag now   A_perp along the flow: silhouette %.4g m^2; sphere %.4g (%+.1f%%), projection %.4g (%+.1f%%)\n",
                  sil, s.final_sphere_area, 100 * (s.final_sphere_area / sil - 1), s.final_projection_area,
                  100 * (s.final_projection_area / sil - 1));
    o << line;
  }
  const Diagnostics& d = s.final_state;
  if (s.bodies.empty()) {
    std::snprintf(line, sizeof line,
                  "peak       volume %.4g m^3, gauge pressure %.4g Pa, strain %.3f\n"
                  "final      volume %.4g m^3, gauge %.4g Pa, altitude %.3f m, speed %.3f m/s\n",
                  s.max_volume, s.peak_gauge, s.max_strain, d.volume, d.gauge, d.centroid.z(), d.velocity.norm());
    o << line;
  } else {
    if (s.pop_body >= 0) o << "           (the first pop: body " << s.pop_body << ")\n";
    for (std::size_t i = 0; i < s.bodies.size(); ++i) {
      const BodySummary& b = s.bodies[i];
      const Diagnostics& f = b.final_state;
      std::snprintf(line, sizeof line,
                    "body %-5zu %s (%s, %ld vertices): final volume %.4g m^3 (radius %.4g m), gauge %.4g Pa, %.6g mol%s\n", i,
                    printable(b.name, 60).c_str(), printable(b.mesh, 60).c_str(), b.vertices, f.volume,
                    std::cbrt(3.0 * f.volume / (4.0 * 3.14159265358979323846)), f.gauge, f.moles, b.pop ? ", POPPED" : "");
      o << line;
    }
    std::snprintf(line, sizeof line, "gas        %.9g mol in all bodies (%.9g at the start), exchange in up to %d substeps a step\n",
                  d.moles, s.initial_moles, s.max_exchange_substeps);
    o << line;
    if (s.max_exchange_number > 0.1) {
      std::snprintf(line, sizeof line,
                    "note       the gas exchange reached G dt sum(RT/V) = %.3g (above 0.1): the end state is right, but the flow ran\n"
                    "           at the explicit exchange's pace, slower than its physical one; for that pace use solver.dt <= %.3g s\n",
                    s.max_exchange_number, 0.1 * s.dt / s.max_exchange_number);
      o << line;
    }
  }
  for (std::size_t c = 0; c < s.collider_names.size(); ++c) {
    const Eigen::Vector3d& f = s.collider_forces[c];
    std::snprintf(line, sizeof line, "%-10s %s: force on the envelopes at the end (%.4g, %.4g, %.4g) N\n",
                  c == 0 ? "contact" : "", printable(s.collider_names[c], 40).c_str(), f.x(), f.y(), f.z());
    o << line;
  }
  if (s.contact) {
    std::snprintf(line, sizeof line, "%-10s smallest gap between surfaces over the run %.4g m (the barrier acts below %.4g m)\n", s.collider_names.empty() ? "contact" : "",
                  s.min_distance, s.contact_distance);
    o << line;
  }
  if (s.bodies_pass_through)
    o << "note       the bodies pass through each other: contact between bodies needs solver.integrator implicit_euler\n"
         "           (or bdf2) and contact.bodies true\n";
  if (s.halved_steps > 0) {
    std::snprintf(line, sizeof line,
                  "note       %ld implicit steps were taken in halves (their Newton solve failed at the whole step); a smaller\n"
                  "           dt avoids the retries where they are many\n",
                  s.halved_steps);
    o << line;
  }
  std::snprintf(line, sizeof line, "cost       %ld steps in %.2f s wall (%.3f ms per step)\noutput     %s/: summary.json, timeseries.csv, %ld frames\n",
                s.steps, s.wall_time, s.steps ? 1e3 * s.wall_time / static_cast<double>(s.steps) : 0.0, printable(s.out_dir).c_str(), s.frames);
  o << line;
  return o.str();
}

}  // namespace balloon
