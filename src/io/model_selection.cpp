#include "balloon/io/model_selection.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>

#include "balloon/errors.hpp"
#include "balloon/geometry/icosphere.hpp"
#include "balloon/geometry/measures.hpp"
#include "balloon/geometry/silhouette.hpp"
#include "balloon/geometry/subdivide.hpp"
#include "balloon/io/runner.hpp"
#include "balloon/physics/drag.hpp"

namespace balloon {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kPi = 3.14159265358979323846;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::string fmt(const char* f, double a, double b = 0, double c = 0, double d = 0) {
  char buf[320];
  std::snprintf(buf, sizeof buf, f, a, b, c, d);
  return buf;
}

/// Relative volume error of an icosphere of level L against its sphere: 0.55 · 4^−L.
double mesh_error(int level) { return 0.55 * std::pow(4.0, -level); }

/// The envelopes choose_model's pilots run on, each imported (and validated) once: keyed by
/// mesh spec and subdivision count (mass and material are the scene's, the same for all).
class EnvelopeCache {
 public:
  const EnvelopeModel& of(const Scene& s) {
    const std::string key = s.mesh + "|" + std::to_string(s.subdivide);
    auto it = envelopes_.find(key);
    if (it != envelopes_.end()) return it->second;
    auto base = meshes_.find(s.mesh);
    if (base == meshes_.end()) {
      Scene plain = s;
      plain.subdivide = 0;
      base = meshes_.emplace(s.mesh, scene_mesh(plain)).first;
    }
    TriMesh m = base->second;
    for (int k = 0; k < s.subdivide; ++k) m = subdivide_midpoint(m);
    return envelopes_.emplace(key, scene_envelope(s, std::move(m))).first->second;
  }

 private:
  std::map<std::string, TriMesh> meshes_;
  std::map<std::string, EnvelopeModel> envelopes_;
};

/// Runs `scene` on `env` and samples it every `every` seconds until its duration or its pop.
/// With `on_sample`, it is called with the simulation at every sample.
std::vector<SeriesSample> sample_run(const Scene& scene, const EnvelopeModel& env, double every,
                                     RunWork* work = nullptr,
                                     const std::function<void(const Simulation&)>& on_sample = {}) {
  Simulation sim = make_scene_simulation(scene, env, scene_gas(scene, env));
  std::vector<SeriesSample> out;
  auto sample = [&] {
    const Diagnostics d = sim.diagnostics();
    out.push_back({d.time, d.volume, d.gauge, d.centroid});
    if (on_sample) on_sample(sim);
  };
  sample();
  const long samples = static_cast<long>(std::floor(scene.duration / every + 1e-9));
  for (long k = 1; k <= samples; ++k) {
    const double t = static_cast<double>(k) * every;
    while (sim.time() < t - 1e-9 * every && !sim.popped()) sim.step();
    if (sim.popped()) break;
    sample();
  }
  if (work) {
    work->vertices = sim.positions().rows();
    work->steps = sim.steps();
    work->newton = sim.implicit_newton_iterations();
    work->cg = sim.implicit_cg_iterations();
    const double substeps = static_cast<double>(work->steps) * scene.solver.substeps;
    const double per_vertex = is_implicit(scene.solver.integrator)
                                  ? 2.0 * substeps + 2.0 * static_cast<double>(work->newton) + static_cast<double>(work->cg)
                                  : substeps;
    work->passes = static_cast<double>(work->vertices) * per_vertex;
  }
  return out;
}

/// Median wall time of one step of `scene` over its first steps, s. Throws SolverDiverged as the
/// simulation does.
double time_per_step(const Scene& scene, const EnvelopeModel& env, int steps) {
  Simulation sim = make_scene_simulation(scene, env, scene_gas(scene, env));
  std::vector<double> t;
  for (int s = 0; s < steps && !sim.popped(); ++s) {
    const auto t0 = Clock::now();
    sim.step();
    t.push_back(seconds_since(t0));
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];  // steps >= 1, and the first step always runs
}

/// 2/ω_max of the scene's envelope at rest, s (0 when it cannot be estimated).
double stability_limit_of(const Scene& scene, const EnvelopeModel& env) {
  Scene probe = scene;
  probe.solver.dt = 1.0;  // any valid dt: only the state matters
  return Simulation(env, scene_gas(probe, env), probe.environment, probe.solver, probe.position).stability_limit();
}

/// frame_every / series_every (in steps) for the same simulated interval at the new dt.
int rescale_every(int every, double old_dt, double new_dt) {
  if (every <= 0) return every;
  const double steps = std::round(every * old_dt / new_dt);
  return static_cast<int>(std::clamp(steps, 1.0, 1e9));
}

}  // namespace

double series_difference(const std::vector<SeriesSample>& a, const std::vector<SeriesSample>& ref, double radius) {
  const size_t n = std::min(a.size(), ref.size());
  if (n == 0) return 0;
  double vmax = 0, gmax = 0, travel = radius;
  for (size_t k = 0; k < n; ++k) {
    vmax = std::max(vmax, std::abs(ref[k].volume));
    gmax = std::max(gmax, std::abs(ref[k].gauge));
    travel = std::max(travel, (ref[k].centroid - ref[0].centroid).norm());
  }
  double worst = 0;
  for (size_t k = 0; k < n; ++k) {
    worst = std::max(worst, std::abs(a[k].volume - ref[k].volume) / vmax);
    if (gmax > 0) worst = std::max(worst, std::abs(a[k].gauge - ref[k].gauge) / gmax);
    worst = std::max(worst, (a[k].centroid - ref[k].centroid).norm() / travel);
  }
  return worst;
}

std::vector<SeriesSample> sample_run(const Scene& scene, double every, RunWork* work) {
  const EnvelopeModel env = scene_envelope(scene, scene_mesh(scene));
  return sample_run(scene, env, every, work);
}

Scene choose_model(const Scene& scene, double tol, ModelChoice* out) {
  if (!(tol > 0 && tol < 1))
    throw InvalidInput("the tolerance must lie between 0 and 1 (a relative error, e.g. 0.01 for 1%), got " + fmt("%g", tol));
  const auto t0 = Clock::now();
  EnvelopeCache cache;
  ModelChoice c;
  c.tolerance = tol;
  const double share = tol / 3.0;
  Scene s = scene;
  s.tolerance = 0;  // the chosen scene is a plain scene
  s.frame_every = 0;
  s.render = false;

  // 1. The mesh.
  const int given = icosphere_spec_level(scene.mesh);
  double err0 = 0;        // imported: the error model's value unsubdivided (beyond scene.subdivide)
  double base_vertices = 0;  // imported: its vertices at scene.subdivide
  if (given >= 0) {
    int level = 2;
    while (level < kMaxIcosphereLevel && level < 6 && mesh_error(level) > share) ++level;
    c.level = level;
    c.predicted_mesh_error = mesh_error(level);
    c.mesh_reason = "icosphere level " + std::to_string(level) + ": its volume error 0.55 * 4^-L = " +
                    fmt("%.2g", mesh_error(level)) + (mesh_error(level) <= share ? " is within" : " is the finest offered, above") +
                    " the mesh's share tol/3 = " + fmt("%.2g", share);
    if (level > 2) c.mesh_reason += fmt(" (level %.0f: %.2g)", level - 1, mesh_error(level - 1));
    s.mesh = "icosphere:" + std::to_string(level);
    if (s.subdivide > 0) c.mesh_reason += " (the scene's envelope.subdivide is dropped: the level is the refinement here)";
    s.subdivide = 0;
  } else {
    // An imported envelope: its surface is given, but how finely it deforms is not. The
    // icosphere fit carried over by edge length: level L has mean edge h = 1.2 R 2^−L, so
    // e = 0.55 · 4^−L = 0.376 (h / R)², with R = sqrt(A / 4π) the radius of the envelope's area
    // (for a flat foil the volume's radius would be far too small); each subdivision halves h.
    const TriMesh& m0 = cache.of(s).rest;
    const double h = m0.rest_lengths().mean();
    const double R = std::sqrt(surface_area(m0.V(), m0.F()) / (4.0 * kPi));
    err0 = 0.376 * (h / R) * (h / R);
    base_vertices = static_cast<double>(m0.num_vertices());
    int extra = 0;
    while (extra < 2 && err0 * std::pow(4.0, -extra) > share && scene.subdivide + extra < 4) ++extra;
    s.subdivide = scene.subdivide + extra;
    c.subdivide = s.subdivide;
    c.predicted_mesh_error = err0 * std::pow(4.0, -extra);
    c.mesh_reason = fmt("imported mesh, %.0f more midpoint subdivision(s): mean edge %.3g of the area radius, so the icosphere "
                        "fit 0.376 (h/R)^2 puts the deformed shape's discretisation error at %.2g, %.2g chosen; the rest surface "
                        "itself is as imported",
                        extra, h / R, err0, c.predicted_mesh_error);
    c.mesh_reason.insert(c.mesh_reason.find("; the rest"), fmt(" (share %.2g)", share));
  }
  const EnvelopeModel& env = cache.of(s);

  // 2. The drag area, by the rest shape: sphere, else projection, else silhouette.
  double sphere_worst = 0, projection_worst = 0;
  {
    const Faces& F = env.rest.F();
    const Vertices& X0 = env.rest.V();
    SilhouetteCaster caster(F, env.rest.num_vertices());
    caster.update(X0);
    const double sphere = equal_volume_sphere_area(enclosed_volume(X0, F));
    const Eigen::Vector3d dirs[] = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(),
                                    Eigen::Vector3d(1, 1, 1).normalized()};
    const SilhouetteOptions fine = SilhouetteCaster::options_for_accuracy(std::min(1e-3, share / 4));
    for (const Eigen::Vector3d& d : dirs) {
      const double a = caster.area(d, fine).area;
      sphere_worst = std::max(sphere_worst, std::abs(sphere / a - 1.0));
      projection_worst = std::max(projection_worst, std::abs(face_projection_area(X0, F, d) / a - 1.0));
    }
  }

  // 3. Time: implicit Euler's C from a pilot pair, against symplectic Euler at half its limit.
  Scene pilot = s;
  if (given >= 0) pilot.mesh = "icosphere:2";
  else pilot.duration = std::min(s.duration, 0.1);
  pilot.drag_area = "sphere";  // cheap, and the same in every pilot
  pilot.solver.integrator = Integrator::ImplicitEuler;
  pilot.solver.substeps = 1;
  pilot.solver.implicit_tolerance = 1e-8;
  // dt0 from 8 ms down until the pilot pair runs (Newton may not converge on a buckling
  // envelope at large steps); the chosen dt never exceeds a dt0 the pilot ran at.
  double dt0 = std::min(8e-3, pilot.duration / 50);
  std::vector<SeriesSample> coarse, half;
  // The drag along the pilot run: at about 20 of its samples, the sphere's and the projection's
  // error against the silhouette along the flow (v − wind), each weighted by that sample's drag
  // |u|² A against the largest over the pilot, so an error where the balloon barely moves
  // through the air (a slack envelope filling in still air) counts for what it costs.
  struct DragSample {
    double weight, sphere, projection;
  };
  std::vector<DragSample> along;
  const SilhouetteOptions fine_along = SilhouetteCaster::options_for_accuracy(std::min(1e-3, share / 4));
  int probe_every = 1, probe_count = 0;
  std::unique_ptr<SilhouetteCaster> along_caster;
  auto drag_probe = [&](const Simulation& sim) {
    if (probe_count++ % probe_every != 0) return;
    const Faces& F = sim.envelope().rest.F();
    const Vertices& X = sim.positions();
    const Eigen::Vector3d u = sim.velocities().transpose() * sim.envelope().weight - pilot.environment.wind;
    if (!(u.squaredNorm() > 0)) return;
    if (!along_caster) along_caster = std::make_unique<SilhouetteCaster>(F, sim.envelope().rest.num_vertices());
    along_caster->update(X);
    const Eigen::Vector3d d = u.normalized();
    const double a = along_caster->area(d, fine_along).area;
    if (!(a > 0)) return;
    along.push_back({u.squaredNorm() * a, std::abs(equal_volume_sphere_area(enclosed_volume(X, F)) / a - 1.0),
                     std::abs(face_projection_area(X, F, d) / a - 1.0)});
  };
  for (int attempt = 0;; ++attempt) {
    try {
      pilot.solver.dt = dt0;
      along.clear();
      probe_count = 0;
      probe_every = std::max(1, static_cast<int>(pilot.duration / dt0 / 20));
      coarse = sample_run(pilot, cache.of(pilot), dt0, nullptr, drag_probe);
      pilot.solver.dt = dt0 / 2;
      half = sample_run(pilot, cache.of(pilot), dt0);
      break;
    } catch (const SolverDiverged&) {
      if (attempt >= 6) throw;
      dt0 /= 2;
    }
  }
  // The drag method: by the worst weighted error along the pilot (for an icosphere the whole run
  // at level 2; for an imported mesh its first 0.1 s), and by the rest shape where the pilot saw
  // no flow. The rest shape alone misjudged both ways: a slack envelope that fills into a sphere
  // is far from it at rest and close later, and a balloon that deforms in the wind the opposite.
  {
    double w_max = 0;
    for (const DragSample& d : along) w_max = std::max(w_max, d.weight);
    double sphere_along = 0, projection_along = 0;
    for (const DragSample& d : along) {
      sphere_along = std::max(sphere_along, d.sphere * d.weight / w_max);
      projection_along = std::max(projection_along, d.projection * d.weight / w_max);
    }
    const bool seen = w_max > 0;
    const double sphere_error = seen ? sphere_along : sphere_worst;
    const double projection_error = seen ? projection_along : projection_worst;
    const std::string where =
        seen ? fmt("along the pilot's flow (%.0f samples, each weighted by its drag; at rest along the axes: sphere %.2g, "
                   "projection %.2g)",
                   static_cast<double>(along.size()), sphere_worst, projection_worst)
             : std::string("at rest along the axes and a diagonal (the pilot saw no flow)");
    c.drag_accuracy = share;
    if (sphere_error <= share) {
      c.drag_area = "sphere";
      c.drag_reason = fmt("sphere: the equal-volume sphere is within %.2g of the silhouette (share %.2g) ", sphere_error, share) + where;
    } else if (projection_error <= share) {
      c.drag_area = "projection";
      c.drag_reason = fmt("projection: the sphere misses by %.2g, the face projection agrees with the silhouette to %.2g ",
                          sphere_error, projection_error) + where;
    } else {
      c.drag_area = "silhouette";
      c.drag_reason = fmt("silhouette at accuracy %.2g: the sphere misses by %.2g and the face projection by %.2g ", share,
                          sphere_error, projection_error) + where;
    }
    s.drag_area = c.drag_area;
    s.drag_accuracy = share;
    sphere_worst = sphere_error;
    projection_worst = projection_error;
  }
  const double radius = std::cbrt(3.0 * env.rest_volume / (4.0 * kPi));
  const double error0 = 2.0 * series_difference(coarse, half, radius);  // first order: e(dt0) = 2 |q(dt0) − q(dt0/2)|
  const double C = std::max(error0 / dt0, 1e-12);

  // 3b. The mesh and dt together. The three errors add (at worst), so the tolerance need not be
  // split in equal thirds: with the drag's own error e_d (what the chosen method missed along the
  // pilot, above; the silhouette's accuracy), every mesh offered (icosphere levels 2..6, or 0..2 more midpoint
  // subdivisions, which keep the surface and so e_d) leaves tol − e_mesh − e_d for the time,
  // dt = that / C (at most dt0), and the predicted work is its vertices / dt: the least work is
  // chosen. (Equal thirds chose level 3 at dt 8 ms for the default scene at 5%, 8.8x the work of
  // level 2 at 16 ms, which met it too: model_selection_test's sweep.) Where no mesh leaves
  // room, the tol/3 choice above stands, with the time's share.
  const double drag_error = c.drag_area == "sphere" ? sphere_worst : c.drag_area == "projection" ? projection_worst : share;
  const double dt_floor = std::min(1e-5, dt0);
  auto dt_for = [&](double budget) { return std::min(std::clamp(budget / C, dt_floor, dt0), s.duration / 20); };
  double time_share = share;
  {
    struct MeshOption {
      int level, extra;
      double error, vertices;
    };
    std::vector<MeshOption> options;
    if (given >= 0) {
      for (int L = 2; L <= std::min(6, kMaxIcosphereLevel); ++L)
        options.push_back({L, 0, mesh_error(L), 10.0 * std::pow(4.0, L) + 2.0});
    } else {
      for (int extra = 0; extra <= 2 && scene.subdivide + extra < 4; ++extra)
        options.push_back({-1, extra, err0 * std::pow(4.0, -extra), base_vertices * std::pow(4.0, extra)});
    }
    const MeshOption* best = nullptr;
    double best_work = 0;
    for (const MeshOption& o : options) {
      const double budget = tol - o.error - drag_error;
      if (!(budget > 0)) continue;
      const double work = o.vertices / dt_for(budget);
      if (!best || work < best_work) {
        best = &o;
        best_work = work;
      }
    }
    if (best) {
      time_share = tol - best->error - drag_error;
      const std::string joint = fmt("; with the drag's %.2g and the time's C dt, the least work within %.3g in all is ", drag_error, tol);
      if (given >= 0 && best->level != c.level) {
        c.mesh_reason = fmt("icosphere level %.0f: its volume error 0.55 * 4^-L = %.2g leaves %.2g for the time", best->level,
                            best->error, time_share) +
                        joint + fmt("there (the equal share tol/3 = %.2g would take level %.0f)", share, c.level);
        c.level = best->level;
        c.predicted_mesh_error = best->error;
        s.mesh = "icosphere:" + std::to_string(best->level);
      } else if (given < 0 && scene.subdivide + best->extra != c.subdivide) {
        c.mesh_reason += joint + fmt("%.0f more subdivision(s), error %.2g", best->extra, best->error);
        s.subdivide = scene.subdivide + best->extra;
        c.subdivide = s.subdivide;
        c.predicted_mesh_error = best->error;
      }
    }
  }
  double dt_implicit = dt_for(time_share);

  Scene implicit_scene = s;
  implicit_scene.solver.integrator = Integrator::ImplicitEuler;
  implicit_scene.solver.substeps = 1;
  implicit_scene.solver.implicit_tolerance = std::clamp(share * 1e-3, 1e-9, 1e-6);
  // The pilot ran on a coarser mesh: if Newton does not converge at this dt on the chosen one,
  // halve it (which only lowers the error).
  double implicit_step_cost = 0;
  for (int attempt = 0;; ++attempt) {
    implicit_scene.solver.dt = dt_implicit;
    try {
      implicit_step_cost = time_per_step(implicit_scene, cache.of(implicit_scene), 5);
      break;
    } catch (const SolverDiverged&) {
      if (attempt >= 6) throw;
      dt_implicit /= 2;
    }
  }
  const double implicit_cost = implicit_step_cost * (s.duration / dt_implicit);

  // Symplectic Euler at half the stability limit: timed on the chosen mesh, and, only when that
  // makes it the cheaper one, piloted too (a slack envelope under sudden load wrinkles and pops
  // under explicit integrators), against the finer implicit pilot.
  std::string explicit_problem;
  auto symplectic = [&explicit_problem, &cache](Scene sc) {
    sc.solver.integrator = Integrator::SymplecticEuler;
    sc.solver.substeps = 1;
    const double limit = stability_limit_of(sc, cache.of(sc));
    if (!(limit > 0) && explicit_problem.empty()) explicit_problem = "has no stability limit estimate for this envelope";
    sc.solver.dt = limit > 0 ? 0.5 * limit : 1.0;
    return sc;
  };
  const Scene explicit_scene = symplectic(s);
  double explicit_cost = 0;
  if (explicit_problem.empty()) {
    try {
      explicit_cost = time_per_step(explicit_scene, cache.of(explicit_scene), 20) * (s.duration / explicit_scene.solver.dt);
    } catch (const SolverDiverged&) {
      explicit_problem = "diverged on the chosen mesh";
    }
  }
  const bool explicit_piloted = explicit_problem.empty() && explicit_cost < implicit_cost;
  if (explicit_piloted) {
    const Scene sp = symplectic(pilot);
    std::vector<SeriesSample> run;
    try {
      run = sample_run(sp, cache.of(sp), dt0);
    } catch (const SolverDiverged&) {
      explicit_problem = "diverged in the pilot";
    }
    if (explicit_problem.empty() && run.size() < half.size())
      explicit_problem = fmt("popped in the pilot at t = %.3g s, where implicit Euler did not", run.empty() ? 0.0 : run.back().time);
    else if (explicit_problem.empty()) {
      const double e = series_difference(run, half, radius);
      if (e > time_share + error0 / 2) explicit_problem = fmt("differed from the implicit pilot by %.2g in the pilot", e);
    }
  }

  // BDF2, second order: its error at dt0 from a pilot pair of its own, e2 = 4/3 |q(dt0) −
  // q(dt0/2)|. One pair cannot show that the pilot is in the range where the error falls with dt²
  // (on a stiff scene at dt0 it is not: the heart in a side wind took 0.11 for a predicted 0.017),
  // so below dt0 its error is taken to fall only with dt: e2 dt / dt0, which BDF2 beats where it
  // is second order, and it is a candidate only where its pilot error is below implicit Euler's
  // at dt0. Piloted only when implicit Euler's dt is below dt0: at the cap BDF2 could take no
  // larger step, and its step costs more.
  Scene bdf2_scene = implicit_scene;
  bdf2_scene.solver.integrator = Integrator::Bdf2;
  ModelAlternative bdf{integrator_name(Integrator::Bdf2), dt_implicit, 0.0, 0.0, false, false,
                       "was not piloted: implicit Euler already takes the pilot's dt", false};
  double e2 = 0;
  if (dt_implicit < dt0 * (1 - 1e-12)) {
    Scene bp = pilot;
    bp.solver.integrator = Integrator::Bdf2;
    try {
      bp.solver.dt = dt0;
      const std::vector<SeriesSample> b1 = sample_run(bp, cache.of(bp), dt0);
      bp.solver.dt = dt0 / 2;
      const std::vector<SeriesSample> b2 = sample_run(bp, cache.of(bp), dt0);
      e2 = std::max(4.0 / 3.0 * series_difference(b1, b2, radius), 1e-12 * dt0);
      if (e2 < C * dt0) {
        bdf2_scene.solver.dt = std::min(std::clamp(time_share / e2 * dt0, dt_floor, dt0), s.duration / 20);
        const double cost = time_per_step(bdf2_scene, cache.of(bdf2_scene), 5) * (s.duration / bdf2_scene.solver.dt);
        bdf = {bdf.integrator, bdf2_scene.solver.dt, cost, e2 * bdf2_scene.solver.dt / dt0, false, true, "", true};
      } else {
        // no sign of its second order at the pilot's dt (the heart in a side wind: 0.34 against
        // implicit Euler's 0.25; at the dt the linear prediction then chose it missed a share of
        // 0.017 by 6x): not a candidate
        bdf.piloted = true;
        bdf.problem = fmt("had a pilot error of %.3g at dt %.3g, not below implicit Euler's %.3g there", e2, dt0, C * dt0);
      }
    } catch (const SolverDiverged&) {
      bdf.piloted = true;
      bdf.problem = "diverged in the pilot";
    }
  }

  ModelAlternative imp{integrator_name(Integrator::ImplicitEuler), dt_implicit, implicit_cost, C * dt_implicit, false, true, ""};
  ModelAlternative sym{integrator_name(Integrator::SymplecticEuler), explicit_scene.solver.dt, explicit_cost, 0.0, false,
                       explicit_problem.empty(), explicit_problem, explicit_piloted};
  const bool pick_implicit = !explicit_problem.empty() || implicit_cost <= explicit_cost;
  const bool pick_bdf2 = bdf.usable && bdf.predicted_wall_time < (pick_implicit ? implicit_cost : explicit_cost);
  (pick_bdf2 ? bdf : pick_implicit ? imp : sym).chosen = true;
  c.alternatives = {imp, bdf, sym};
  const Scene& chosen = pick_bdf2 ? bdf2_scene : pick_implicit ? implicit_scene : explicit_scene;
  c.integrator = chosen.solver.integrator;
  c.dt = chosen.solver.dt;
  c.predicted_time_error = pick_bdf2 ? bdf.predicted_time_error : pick_implicit ? C * dt_implicit : 0.0;
  c.time_reason = fmt("implicit Euler error C dt with C = %.3g /s (pilot at dt %.3g and %.3g)", C, dt0, dt0 / 2) +
                  fmt(": dt %.3g for the time's share %.2g", dt_implicit, time_share) +
                  (dt_implicit >= dt0 * (1 - 1e-12) ? " (capped at the pilot's dt)" : "") +
                  (explicit_problem.empty()
                       ? fmt("; predicted %.3g s against %.3g s for symplectic Euler at half its limit (dt %.3g)", implicit_cost,
                             explicit_cost, explicit_scene.solver.dt) +
                             (explicit_piloted ? "" : ", which was not piloted, being the slower")
                       : fmt("; predicted %.3g s; symplectic Euler at half its limit (dt %.3g) ", implicit_cost,
                             explicit_scene.solver.dt) +
                             explicit_problem);
  if (!pick_implicit)
    c.time_reason = fmt("symplectic Euler at half its stability limit (dt %.3g): predicted %.3g s against %.3g s for implicit Euler",
                        explicit_scene.solver.dt, explicit_cost, implicit_cost) +
                    fmt(" at dt %.3g (C = %.3g /s from the pilot)", dt_implicit, C);
  if (bdf.usable)
    c.time_reason += fmt("; BDF2 error %.3g at dt %.3g (its own pilot pair), taken as falling with dt: dt %.3g, predicted %.3g s", e2,
                         dt0, bdf.dt, bdf.predicted_wall_time) +
                     (pick_bdf2 ? ", the cheapest" : "");
  else if (bdf.piloted)
    c.time_reason += "; BDF2 is not used: it " + bdf.problem;
  c.selection_seconds = seconds_since(t0);
  if (out) *out = c;
  Scene result = chosen;
  result.frame_every = rescale_every(scene.frame_every, scene.solver.dt, chosen.solver.dt);
  result.series_every = rescale_every(scene.series_every, scene.solver.dt, chosen.solver.dt);
  result.render = scene.render;
  return result;
}

std::string format_choice(const ModelChoice& c) {
  std::string r = fmt("model for tolerance %.3g (chosen in %.2f s):\n", c.tolerance, c.selection_seconds);
  r += "  mesh: " + c.mesh_reason + "\n";
  r += "  drag: " + c.drag_reason + "\n";
  r += "  time: " + c.time_reason + "\n";
  for (const ModelAlternative& a : c.alternatives)
    r += "    " + std::string(a.chosen ? "* " : "  ") + a.integrator +
         (a.usable ? fmt(" dt %.3g s: predicted wall time %.3g s", a.dt, a.predicted_wall_time) +
                         (a.piloted ? "\n" : " (not piloted)\n")
                   : fmt(" dt %.3g s: not usable, it ", a.dt) + a.problem + "\n");
  return r;
}

}  // namespace balloon
