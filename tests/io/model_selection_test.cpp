#include "balloon/io/model_selection.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "balloon/errors.hpp"
#include "balloon/geometry/icosphere.hpp"
#include "balloon/io/export.hpp"
#include "support/files.hpp"

using namespace balloon;

namespace {
/// The reference for a chosen scene: a finer mesh (one icosphere level up), a quarter of the
/// chosen dt with implicit Euler at a strict Newton tolerance, and the silhouette at 1e-3.
Scene fine_reference(const Scene& chosen) {
  Scene ref = chosen;
  const int level = icosphere_spec_level(chosen.mesh);
  // An imported mesh keeps its subdivision: one more makes the reference 4x larger at a quarter
  // of the dt, too slow for a unit test; its mesh share is the carried-over icosphere model.
  if (level >= 0) ref.mesh = "icosphere:" + std::to_string(level + 1);
  ref.solver.integrator = Integrator::ImplicitEuler;
  ref.solver.dt = std::min(chosen.solver.dt / 4, 2e-3);
  ref.solver.substeps = 1;
  ref.solver.implicit_tolerance = 1e-10;
  ref.drag_area = "silhouette";
  ref.drag_accuracy = 1e-3;
  return ref;
}

/// About 40 samples over the run, each a whole number of the chosen run's steps (the reference
/// takes four steps for each of them).
double sample_interval(const Scene& chosen) {
  return chosen.solver.dt * std::max(1.0, std::round(chosen.duration / 40 / chosen.solver.dt));
}

void check_meets(const Scene& asked, double tol) {
  ModelChoice c;
  const Scene chosen = choose_model(asked, tol, &c);
  std::cout << format_choice(c);
  const Scene ref = fine_reference(chosen);
  const double every = sample_interval(chosen);
  const auto a = sample_run(chosen, every);
  const auto b = sample_run(ref, every);
  REQUIRE(a.size() > 10);
  const double radius = std::cbrt(3.0 * a.front().volume / (4.0 * 3.14159265358979323846));
  const double err = series_difference(a, b, radius);
  INFO(asked.name << ": chosen " << chosen.mesh << ", " << integrator_name(chosen.solver.integrator) << " dt "
                  << chosen.solver.dt << ", drag " << chosen.drag_area << "; error against the fine reference " << err
                  << " over " << std::min(a.size(), b.size()) << " samples; tolerance " << tol);
  std::cout << "  error against the fine reference: " << err << " (tolerance " << tol << ")\n";
  CHECK(err <= tol);
}
}  // namespace

TEST_CASE("The model chosen for a tolerance meets it against a fine reference: default scene", "[io][model]") {
  Scene s = default_scene();
  s.duration = 1.0;  // inflating and rising, before the pop
  check_meets(s, 0.05);
}

TEST_CASE("The model chosen for a tolerance meets it against a fine reference: neo-Hookean party balloon", "[io][model][membrane]") {
  // the default scene's inflow and rise with a neo-Hookean membrane for its rubber (peak gauge
  // 1.239 mu H0 / R0 = 661 Pa at a stretch of 1.383)
  Scene s = parse_scene(R"({"name": "neo-Hookean party balloon",
                           "material": {"model": "neo_hookean", "shear_modulus": 4e5, "thickness": 2e-4}})",
                        "neo_hookean.json");
  s.duration = 1.0;
  check_meets(s, 0.05);
}

TEST_CASE("The model chosen for a tolerance meets it against a fine reference: imported heart in a side wind", "[io][model]") {
  Scene s = load_scene(std::string(BALLOON_SOURCE_DIR) + "/scenes/heart_foil.json");
  s.duration = 0.05;  // the foil unfolding: its fastest part
  check_meets(s, 0.05);
}

TEST_CASE("A tighter tolerance chooses a finer mesh and a smaller dt", "[io][model]") {
  Scene s = default_scene();
  s.duration = 1.0;
  ModelChoice loose, tight;
  choose_model(s, 0.05, &loose);
  choose_model(s, 0.002, &tight);
  CHECK(tight.level > loose.level);
  CHECK(tight.predicted_mesh_error <= 0.002 / 3);
  // The integrator is chosen by timed cost, so it may differ between machines and builds; the
  // implicit alternative's dt is set by accuracy alone, and it must shrink.
  auto implicit = [](const ModelChoice& c) {
    for (const ModelAlternative& a : c.alternatives)
      if (a.integrator == "implicit_euler") return a;
    FAIL("no implicit alternative");
    return ModelAlternative{};
  };
  CHECK(implicit(tight).dt > 0);
  CHECK(implicit(tight).dt < implicit(loose).dt);  // 0.002 / 3 / C lies below the pilot's cap

  CHECK_THROWS_AS(choose_model(s, 0.0), InvalidInput);
  CHECK_THROWS_AS(choose_model(s, 1.5), InvalidInput);
}

TEST_CASE("An imported envelope gets the midpoint subdivisions its edge length needs", "[io][model]") {
  // A level-2 icosphere written to a file is an imported mesh: mean edge 0.30 of its radius, so
  // the carried-over fit 0.376 (h/R)^2 gives 3.4e-2 unsubdivided, 8.6e-3 with one subdivision and
  // 2.1e-3 with two. The chosen count must be the fewest within a third of the tolerance, and
  // the model must reproduce the icosphere fit 0.55 * 4^-L it was carried over from.
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "balloon_model_subdivide";
  fs::create_directories(dir);
  const std::string file = (dir / "sphere2.ply").string();
  const TriMesh ico = icosphere(2, 0.15);
  write_mesh(file, ico.V(), ico.F(), ExportOptions{});
  Scene s = default_scene();
  s.mesh = file;
  s.duration = 0.2;
  ModelChoice c;
  const Scene chosen = choose_model(s, 0.03, &c);
  CHECK(c.level == -1);
  CHECK(c.subdivide == 1);
  CHECK(chosen.subdivide == 1);
  CHECK(c.predicted_mesh_error <= 0.01);
  CHECK(c.predicted_mesh_error == Approx(0.55 * std::pow(4.0, -3)).epsilon(0.25));  // level 2 once subdivided ~ level 3
  ModelChoice tighter;
  choose_model(s, 0.009, &tighter);
  CHECK(tighter.subdivide == 2);
  fs::remove_all(dir);
}

namespace {
/// One model of a sweep: its error against a fixed fine reference and what it cost.
struct SweepRow {
  std::string model;
  double error = 0;
  RunWork work;
};

/// The sweep the issue asks for: every candidate (mesh × dt, implicit Euler) and the chosen model
/// run against one fine reference; the cheapest candidate within the tolerance (by counted work)
/// is what a perfect selection would pick, and the chosen model must meet the tolerance at no more
/// than twice its work. Counted work, not time: a unit test must not depend on the machine's load
/// (`passes` in RunWork; the wall times agree with it within the run-to-run noise).
void check_against_sweep(const Scene& asked, double tol, const std::vector<std::string>& meshes,
                         const std::vector<double>& dts, const Scene& reference) {
  ModelChoice c;
  const Scene chosen = choose_model(asked, tol, &c);
  std::cout << format_choice(c);
  const double every = 0.01;
  const auto ref = sample_run(reference, every);
  REQUIRE(ref.size() > 10);
  const double radius = std::cbrt(3.0 * ref.front().volume / (4.0 * 3.14159265358979323846));
  auto run = [&](const Scene& s, const std::string& label) {
    SweepRow r;
    r.model = label;
    const auto a = sample_run(s, every, &r.work);
    r.error = series_difference(a, ref, radius);
    std::printf("  %-44s error %.4f  steps %6ld  newton %6ld  cg %7ld  passes %.3g\n", label.c_str(), r.error,
                r.work.steps, r.work.newton, r.work.cg, r.work.passes);
    return r;
  };
  std::vector<SweepRow> rows;
  for (const std::string& mesh : meshes)
    for (double dt : dts) {
      Scene s = chosen;
      s.mesh = mesh;
      s.solver.integrator = Integrator::ImplicitEuler;
      s.solver.dt = dt;
      s.solver.substeps = 1;
      rows.push_back(run(s, mesh + " implicit_euler dt " + std::to_string(dt)));
    }
  const SweepRow mine = run(chosen, "chosen: " + chosen.mesh + " " + integrator_name(chosen.solver.integrator) +
                                        " dt " + std::to_string(chosen.solver.dt));
  const SweepRow* cheapest = nullptr;
  for (const SweepRow& r : rows)
    if (r.error <= tol && (!cheapest || r.work.passes < cheapest->work.passes)) cheapest = &r;
  REQUIRE(cheapest != nullptr);  // the sweep reaches the tolerance somewhere
  INFO(asked.name << ": chosen error " << mine.error << " (tolerance " << tol << "), " << mine.work.passes
                  << " passes; cheapest in the sweep within the tolerance: " << cheapest->model << ", "
                  << cheapest->work.passes << " passes, error " << cheapest->error);
  std::printf("  chosen / cheapest within the tolerance (%s): %.2f x the work\n", cheapest->model.c_str(),
              mine.work.passes / cheapest->work.passes);
  CHECK(mine.error <= tol);
  CHECK(mine.work.passes <= 2.0 * cheapest->work.passes);
}
}  // namespace

TEST_CASE("The model chosen for a tolerance meets it at no more than twice the cheapest model's work: default scene", "[io][model][sweep]") {
  Scene s = default_scene();
  s.duration = 1.0;
  // the reference: finer than every candidate in mesh and dt, strict Newton, the silhouette
  Scene ref = s;
  ref.mesh = "icosphere:4";
  ref.solver.integrator = Integrator::ImplicitEuler;
  ref.solver.dt = 5e-4;
  ref.solver.implicit_tolerance = 1e-10;
  ref.drag_area = "silhouette";
  ref.drag_accuracy = 1e-3;
  check_against_sweep(s, 0.05, {"icosphere:2", "icosphere:3"}, {0.016, 0.008, 0.004, 0.002}, ref);
}

TEST_CASE("The model chosen for a tolerance meets it at no more than twice the cheapest model's work: imported bear in a breeze", "[io][model][sweep]") {
  Scene s = load_scene(std::string(BALLOON_SOURCE_DIR) + "/scenes/bear_breeze.json");
  s.duration = 0.15;
  // the reference: the mesh as imported (one more subdivision would make it 4x larger at a
  // quarter of the dt: too slow for a unit test), a quarter of the finest candidate's dt
  Scene ref = s;
  ref.solver.dt = 2.5e-4;
  ref.solver.implicit_tolerance = 1e-10;
  ref.drag_area = "silhouette";
  ref.drag_accuracy = 1e-3;
  check_against_sweep(s, 0.05, {s.mesh}, {0.004, 0.002, 0.001}, ref);
}

TEST_CASE("The model chosen for a tolerance meets it against a fine reference: a flattened envelope filling up with its drag judged along the run", "[io][model]") {
  // An icosphere squashed to 0.35 of its height, filled from slack and rising: at rest the
  // equal-volume sphere misses its silhouette by half, along the pilot's flow (weighted by the
  // drag) by much less, since the envelope rounds out as it starts to move. The drag method
  // must say it was judged along the run, and the chosen model must meet the tolerance against
  // a reference that uses the silhouette.
  const std::filesystem::path dir = test::scratch_dir("model_flat");
  const std::string file = (dir / "flat.ply").string();
  TriMesh ico = icosphere(3, 0.15);
  Vertices V = ico.V();
  V.col(2) *= 0.35;
  write_mesh(file, V, ico.F(), ExportOptions{});
  Scene s = default_scene();
  s.mesh = file;
  s.duration = 0.3;  // before its pop at about 0.46 s
  ModelChoice c;
  choose_model(s, 0.05, &c);
  INFO(c.drag_reason);
  CHECK_THAT(c.drag_reason, Catch::Contains("along the pilot's flow"));
  check_meets(s, 0.05);
  std::filesystem::remove_all(dir);
}
