// run_scene for a scene with several bodies (runner.hpp): the World loop and its outputs.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "balloon/errors.hpp"
#include "balloon/geometry/measures.hpp"
#include "balloon/io/export.hpp"
#include "balloon/io/frame_writers.hpp"
#include "balloon/io/render.hpp"
#include "balloon/io/rig_output.hpp"
#include "balloon/io/runner.hpp"
#include "io/runner_internal.hpp"

namespace balloon {
namespace {

/// The one-body columns (after t), each once per body with the suffix _i.
const char* const kBodyColumns[] = {"volume", "area", "pressure", "gauge", "moles", "max_strain", "cx", "cy",
                                    "cz",     "vx",   "vy",       "vz",    "drag_area", "energy"};

std::string csv_header(std::size_t bodies) {
  std::string h = "t,moles_total";
  for (std::size_t i = 0; i < bodies; ++i)
    for (const char* c : kBodyColumns) h += std::string(",") + c + "_" + std::to_string(i);
  return h;  // payload columns may follow
}

void csv_row(std::string& out, double t, double total, const std::vector<Diagnostics>& ds) {
  char buf[512];
  std::snprintf(buf, sizeof buf, "%.9g,%.15g", t, total);
  out += buf;
  for (const Diagnostics& d : ds) {
    std::snprintf(buf, sizeof buf, ",%.9g,%.9g,%.9g,%.9g,%.15g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.12g", d.volume,
                  d.area, d.pressure, d.gauge, d.moles, d.max_strain, d.centroid.x(), d.centroid.y(), d.centroid.z(),
                  d.velocity.x(), d.velocity.y(), d.velocity.z(), d.drag_area, d.energy);
    out += buf;
  }
}

}  // namespace

RunSummary detail::run_bodies(const Scene& scene, const RunOptions& options) {
  namespace fs = std::filesystem;
  const auto t_start = std::chrono::steady_clock::now();
  std::error_code ec;
  fs::create_directories(options.out_dir, ec);
  if (ec || !fs::is_directory(options.out_dir))
    throw IoError(printable(options.out_dir) + ": cannot create the output directory (" + ec.message() + ")");

  std::string drag_reason;
  World world = make_scene_world(scene, &drag_reason);
  const std::size_t nb = world.size();
  RunSummary s;
  s.scene = scene.name;
  s.integrator = integrator_name(scene.solver.integrator);
  s.dt = scene.solver.dt;
  s.substeps = scene.solver.substeps;
  s.drag_area = world.body(0).drag_method();
  s.drag_reason = drag_reason;
  s.out_dir = options.out_dir;
  s.bodies.resize(nb);
  s.stability_limit = 0;
  // The frames' faces: every body's, offset by the vertices before it.
  Eigen::Index total_vertices = 0, total_faces = 0;
  for (std::size_t i = 0; i < nb; ++i) {
    const Simulation& b = world.body(i);
    BodySummary& bs = s.bodies[i];
    bs.name = scene.bodies[i].name;
    bs.mesh = scene.bodies[i].mesh;
    bs.vertices = b.envelope().rest.num_vertices();
    bs.faces = b.envelope().rest.num_faces();
    s.mesh += (i ? ", " : "") + bs.mesh;
    total_vertices += bs.vertices;
    total_faces += bs.faces;
    const double limit = b.stability_limit();
    s.stability_limit = i == 0 ? limit : std::min(s.stability_limit, limit);
  }
  s.vertices = total_vertices;
  s.faces = total_faces;
  Faces F(total_faces, 3);
  Eigen::VectorXi vertex_body(total_vertices);
  {
    Eigen::Index v0 = 0, f0 = 0;
    for (std::size_t i = 0; i < nb; ++i) {
      const Faces& Fi = world.body(i).envelope().rest.F();
      F.middleRows(f0, Fi.rows()) = Fi.array() + static_cast<int>(v0);
      vertex_body.segment(v0, world.body(i).positions().rows()).setConstant(static_cast<int>(i));
      v0 += world.body(i).positions().rows();
      f0 += Fi.rows();
    }
  }
  s.initial_moles = world.total_moles();

  AtomicWriter series_file((fs::path(options.out_dir) / "timeseries.csv").string());
  // every body's payloads, body by body
  std::size_t payloads = 0;
  for (std::size_t i = 0; i < nb; ++i) payloads += world.body(i).rigging().payloads.size();
  payloads += world.payloads().size();  // then the world's (held by several bodies)
  series_file.write(csv_header(nb) + payload_columns(payloads) + "\n");
  std::string series;
  bool series_lost = false;
  double series_time = -1;
  std::vector<Diagnostics> ds(nb);
  auto add_row = [&]() {
    for (std::size_t i = 0; i < nb; ++i) {
      ds[i] = world.body(i).diagnostics();
      BodySummary& b = s.bodies[i];
      b.max_volume = std::max(b.max_volume, ds[i].volume);
      b.peak_gauge = std::max(b.peak_gauge, ds[i].gauge);
      b.max_strain = std::max(b.max_strain, ds[i].max_strain);
      s.max_volume = std::max(s.max_volume, ds[i].volume);
      s.peak_gauge = std::max(s.peak_gauge, ds[i].gauge);
      s.max_strain = std::max(s.max_strain, ds[i].max_strain);
    }
    csv_row(series, world.time(), world.total_moles(), ds);
    for (std::size_t i = 0; i < nb && payloads > 0; ++i) append_payload_values(series, world.body(i).payload_positions());
    if (!world.payloads().empty()) append_payload_values(series, world.payload_positions());
    series += "\n";
    series_time = world.time();
    try {
      series_file.write(series);
    } catch (...) {
      series_lost = true;
      throw;
    }
    series.clear();
  };
  double frame_time = -1;
  std::vector<std::string> names;
  for (const Scene::Body& b : scene.bodies) names.push_back(b.name);
  double pop = 0;
  for (const Scene::Body& b : scene.bodies) pop = std::max(pop, b.pop_stretch);
  FrameWriter frames(options.out_dir, scene.frame_format, total_vertices, F, vertex_body, names, pop - 1.0);
  auto write_frame = [&]() {
    Vertices X(total_vertices, 3), vel(total_vertices, 3);
    Eigen::VectorXd strain(total_vertices);
    Eigen::Index v0 = 0;
    for (std::size_t i = 0; i < nb; ++i) {
      const Simulation& b = world.body(i);
      const Eigen::Index n = b.positions().rows();
      X.middleRows(v0, n) = b.positions();
      vel.middleRows(v0, n) = b.velocities();
      strain.segment(v0, n) = vertex_strains(b.envelope(), b.positions());
      v0 += n;
    }
    Frame fr;
    fr.time = world.time();
    fr.positions = &X;
    fr.strain = &strain;
    fr.velocities = &vel;
    char comment[128];
    std::snprintf(comment, sizeof comment, "balloon frame t = %.6f s, %zu bodies", world.time(), nb);
    fr.comment = comment;
    frames.write(fr);
    std::vector<Vertices> strings;
    for (std::size_t i = 0; i < nb; ++i)
      for (Vertices& l : world.body(i).tether_polylines()) strings.push_back(std::move(l));
    for (Vertices& l : world.body_tether_polylines()) strings.push_back(std::move(l));
    if (!strings.empty())
      write_file_atomically((fs::path(options.out_dir) / (FrameWriter::frame_stem(frames.frames() - 1) + "_tethers.obj")).string(),
                            tethers_obj(strings, comment));
    s.frames = frames.frames();
    frame_time = world.time();
    if (scene.render) {
      RenderOptions ro;
      ro.strain_max = pop - 1.0;
      ro.lines = strings;
      for (std::size_t i = 0; i < nb; ++i)
        for (const Eigen::Vector3d& y : world.body(i).payload_positions()) ro.points.push_back(y);
      for (const Eigen::Vector3d& y : world.payload_positions()) ro.points.push_back(y);
      for (const PlaneCollider& p : scene.colliders.planes) ro.planes.emplace_back(p.point, p.normal);
      collider_lines(world.body(0).colliders(), ro.lines);
      const fs::path png = fs::path(options.out_dir) / (FrameWriter::frame_stem(s.frames - 1) + ".png");
      render_png(png.string(), X, F, &strain, ro);
    }
  };
  auto any_popped = [&] {
    for (std::size_t i = 0; i < nb; ++i)
      if (world.body(i).popped()) return true;
    return false;
  };

  add_row();
  if (scene.frame_every > 0) write_frame();
  const long total_steps = static_cast<long>(std::ceil(scene.duration / scene.solver.dt - 1e-9));
  s.status = "completed";
  bool output_failed = false;
  try {
    for (long n = 1; n <= total_steps; ++n) {
      std::vector<bool> was(nb);
      for (std::size_t i = 0; i < nb; ++i) was[i] = world.body(i).popped();
      world.step();
      bool popped_now = false;
      for (std::size_t i = 0; i < nb; ++i) popped_now = popped_now || (world.body(i).popped() && !was[i]);
      const bool last = n == total_steps || (popped_now && scene.stop_at_pop);
      const bool stopping = options.stop && options.stop->load();
      if (n % scene.series_every == 0 || last || popped_now || stopping) add_row();
      if (stopping) {
        if (scene.frame_every > 0) write_frame();
        s.status = "interrupted";
        break;
      }
      if (scene.frame_every > 0 && (n % scene.frame_every == 0 || last || popped_now)) write_frame();
      if (options.progress && (n % 20 == 0 || last))
        options.progress(static_cast<double>(n) / static_cast<double>(total_steps), world.body(0).diagnostics());
      if (popped_now && scene.stop_at_pop) break;
    }
  } catch (const SolverDiverged& e) {
    s.status = "diverged";
    s.message = e.what();
  } catch (const std::exception& e) {
    output_failed = detail::record_failure(s, e, world.time(), world.steps(), total_steps,
                                           "start the envelopes where their flights stay in the range");
  }
  const bool stopped_early = s.status == "diverged" || s.status == "failed";
  try {
    if (stopped_early) {
      if (!series_lost && world.time() > series_time) add_row();
      if (!output_failed && scene.frame_every > 0 && world.time() > frame_time) write_frame();
    }
    frames.finish();  // frames.pc2 in place, with every frame written
    s.frame_times = frames.times();
    Diagnostics& whole = s.final_state;
    whole.time = world.time();
    whole.moles = world.total_moles();
    double first_pop = 0;
    for (std::size_t i = 0; i < nb; ++i) {
      const Simulation& b = world.body(i);
      BodySummary& bs = s.bodies[i];
      bs.final_state = b.diagnostics();
      whole.volume += bs.final_state.volume;
      whole.area += bs.final_state.area;
      if (b.popped()) {
        bs.pop = b.pop_event();
        if (!s.pop || bs.pop->time < first_pop) {
          s.pop = bs.pop;
          s.pop_body = static_cast<int>(i);
          first_pop = bs.pop->time;
        }
      }
      s.drag_requests += b.drag_requests();
      s.drag_evaluations += b.drag_evaluations();
      s.halved_steps += b.implicit_halved_steps();
      detail::add_contact(s, b);
    }
    if (any_popped() && s.status == "completed") s.status = "popped";
    if (s.status == "interrupted") s.message = "interrupted by a signal after " + std::to_string(world.steps()) + " steps";
    s.steps = world.steps();
    s.simulated_time = world.time();
    s.max_exchange_substeps = world.max_exchange_substeps();
    s.max_exchange_number = world.max_exchange_number();
    s.bodies_pass_through = world.size() > 1 && !world.body_contact();
    s.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    if (!series_lost) {
      series_file.write(series);
      series_file.commit();
    } else {
      s.message += "; the time series could not be written either, and was removed";
    }
    write_file_atomically((fs::path(options.out_dir) / "summary.json").string(), summary_json(s));
  } catch (const IoError& e) {
    if (stopped_early) throw IoError(s.message + "; and the outputs could not be written: " + e.what());
    throw;
  }
  return s;
}

}  // namespace balloon
