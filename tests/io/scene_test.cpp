#include "balloon/io/scene.hpp"

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <unistd.h>

#include "balloon/errors.hpp"
#include "balloon/io/export.hpp"
#include "balloon/io/mesh_reader.hpp"
#include "balloon/io/runner.hpp"
#include "support/printable_check.hpp"

using namespace balloon;
namespace fs = std::filesystem;

namespace {
/// What parse_scene says refusing `text` as the file `name`, or "(accepted)".
std::string refusal(const std::string& text, const std::string& name = "bad.json") {
  try {
    parse_scene(text, name);
  } catch (const InvalidInput& e) {
    return std::string(e.what());
  }
  return std::string("(accepted)");
}
}  // namespace

TEST_CASE("An empty scene is the default scene, and printing and re-reading changes nothing", "[scene]") {
  const Scene s = parse_scene("{}", "empty.json");
  const Scene d = default_scene();
  CHECK(s.mesh == d.mesh);
  CHECK(s.material.k == d.material.k);
  CHECK(s.solver.dt == d.solver.dt);
  CHECK(s.solver.inflow == d.solver.inflow);
  const std::string text = scene_to_json(d);
  const Scene again = parse_scene(text, "printed.json");
  // The name is the file's unless the scene gives one; everything else round-trips exactly.
  CHECK(again.name == d.name);
  CHECK(scene_to_json(again) == text);
}

TEST_CASE("Scene keys are read with their units and choices", "[scene]") {
  const Scene s = parse_scene(R"({
    "envelope": {"mesh": "icosphere:2", "radius": 0.3, "mass": 0.01, "position": [0, 0, 100]},
    "material": {"young_modulus": 2e6, "thickness": 1e-4, "edge_damping": 0.1, "pop_stretch": 3},
    "gas": {"law": "isothermal", "temperature": 280, "fill": {"moles": 2.5}},
    "ambient": {"model": "standard_atmosphere"},
    "world": {"wind": [3, 0, 0]},
    "drag": {"cd": 0.5, "area": "projection"},
    "solver": {"integrator": "velocity_verlet", "dt": 1e-5, "substeps": 4, "duration": 0.5, "after_pop": "continue"},
    "output": {"frame_every": 10, "frame_format": "obj", "series_every": 2}
  })", "full.json");
  CHECK(s.radius == 0.3);
  CHECK(s.position.z() == 100);
  CHECK(s.material.kind == Material::Kind::Modulus);
  CHECK(s.material.young == 2e6);
  CHECK(s.solver.pop_stretch == 3);
  CHECK(s.fill == Scene::Fill::Moles);
  CHECK(s.fill_moles == 2.5);
  CHECK(s.environment.ambient.model == Ambient::Model::StandardAtmosphere);
  CHECK(s.environment.wind.x() == 3);
  CHECK(s.drag_area == "projection");
  CHECK(s.solver.integrator == Integrator::VelocityVerlet);
  CHECK(s.solver.substeps == 4);
  CHECK_FALSE(s.stop_at_pop);
  CHECK(s.frame_format == FrameFormat::Obj);
}

TEST_CASE("Bad scenes are rejected with the key's path and the reason", "[scene]") {
  auto msg = [](const std::string& text) { return refusal(text); };
  CHECK_THAT(msg(R"({"gas": {"fil": {}}})"), Catch::Contains("bad.json") && Catch::Contains("'gas.fil' is not a known key"));
  CHECK_THAT(msg(R"({"solver": {"dt": "fast"}})"), Catch::Contains("'solver.dt' must be a number, got a string"));
  CHECK_THAT(msg(R"({"solver": {"dt": 0}})"), Catch::Contains("'solver.dt' must be > 0"));
  CHECK_THAT(msg(R"({"envelope": {"mass": -0.002}})"), Catch::Contains("'envelope.mass' must be > 0"));
  CHECK_THAT(msg(R"({"material": {"pop_stretch": 0.9}})"), Catch::Contains("'material.pop_stretch' must exceed 1"));
  CHECK_THAT(msg(R"({"material": {"k": 300, "thickness": 1e-4}})"), Catch::Contains("choose one"));
  CHECK_THAT(msg(R"({"solver": {"integrator": "rk4"}})"), Catch::Contains("must be one of"));
  CHECK_THAT(msg(R"({"world": {"wind": [1, 2]}})"), Catch::Contains("'world.wind' must be an array of three numbers"));
  CHECK_THAT(msg(R"({"gas": {"law": "adiabatic", "inflow": 1}})"), Catch::Contains("'gas.inflow' needs the isothermal law"));
  CHECK_THAT(msg(R"({"solver": {"substeps": 1.5}})"), Catch::Contains("'solver.substeps' must be a whole number"));
  CHECK_THAT(msg("[]"), Catch::Contains("must be an object"));
  // Syntax errors: line and column.
  CHECK_THAT(msg("{\n  \"solver\": {\n    \"dt\": 1e-3,\n  }\n}"), Catch::Contains("line 4, column 3") && Catch::Contains("not valid JSON"));
  CHECK_THROWS_AS(load_scene("/nonexistent/scene.json"), IoError);
}

TEST_CASE("A short run writes a complete summary, series and frames", "[scene][runner]") {
  Scene s = parse_scene(R"({
    "envelope": {"mesh": "icosphere:1"},
    "gas": {"inflow": 0.5},
    "solver": {"duration": 0.05, "dt": 0.002},
    "output": {"frame_every": 5, "series_every": 1}
  })", "short.json");
  const fs::path out = fs::temp_directory_path() / ("balloon_run_" + std::to_string(::getpid()));
  fs::remove_all(out);
  RunOptions o;
  o.out_dir = out.string();
  const RunSummary r = run_scene(s, o);
  CHECK(r.status == "completed");
  CHECK(r.steps == 25);
  CHECK(r.frames == 6);  // frame 0 and every 5 steps
  std::ifstream csv(out / "timeseries.csv");
  std::string line;
  int rows = -1;
  while (std::getline(csv, line)) {
    ++rows;
    CHECK(line.find("nan") == std::string::npos);
  }
  CHECK(rows == 26);
  const auto summary = nlohmann::json::parse(std::ifstream(out / "summary.json"));
  CHECK(summary["status"] == "completed");
  CHECK(summary["steps"] == 25);
  CHECK(summary["final"]["moles"].get<double>() > r.final_state.moles - 1e-12);
  const PolygonSoup frame = read_mesh_file((out / "frame_000005.ply").string());
  CHECK(frame.V.rows() == 42);
  fs::remove_all(out);
}

TEST_CASE("after_pop continue: the deflated envelope falls on after the pop", "[scene][runner]") {
  Scene s = parse_scene(R"({
    "envelope": {"mesh": "icosphere:1"},
    "material": {"pop_stretch": 1.3},
    "gas": {"inflow": 3},
    "solver": {"duration": 1.5, "dt": 0.002, "after_pop": "continue"},
    "output": {"frame_every": 0, "series_every": 10}
  })", "fall.json");
  const fs::path out = fs::temp_directory_path() / ("balloon_fall_" + std::to_string(::getpid()));
  RunOptions o;
  o.out_dir = out.string();
  const RunSummary r = run_scene(s, o);
  REQUIRE(r.pop.has_value());
  CHECK(r.status == "popped");
  CHECK(r.simulated_time == Approx(1.5));  // ran on to the end
  CHECK(r.pop->time < 1.5);
  CHECK(r.final_state.gauge == 0.0);        // no gas forces after the pop
  CHECK(r.final_state.velocity.z() < 0.0);  // no buoyancy: it falls
  fs::remove_all(out);
}

TEST_CASE("A run that falls out of the standard atmosphere fails, keeping its outputs up to the last good state", "[scene][runner][atmosphere]") {
  // Popped 0.5 m above the bottom of the standard atmosphere (-5 km), the envelope falls out of it.
  const std::string text = R"({
    "envelope": {"mesh": "icosphere:1", "position": [0, 0, -4999.5]},
    "material": {"pop_stretch": 1.3},
    "gas": {"inflow": 3},
    "ambient": {"model": "standard_atmosphere"},
    "solver": {"duration": 10, "dt": 0.002, "after_pop": "continue"},
    "output": {"frame_every": 100, "series_every": 7}
  })";
  const fs::path out = fs::temp_directory_path() / ("balloon_out_of_air_" + std::to_string(::getpid()));
  fs::remove_all(out);
  RunOptions o;
  o.out_dir = out.string();
  const RunSummary r = run_scene(parse_scene(text, "fall.json"), o);
  CHECK(r.status == "failed");
  CHECK_THAT(r.message, Catch::Contains("below the range of the standard atmosphere") && Catch::Contains("-5 km to 86 km") &&
                            Catch::Contains("the run stopped at t = "));
  REQUIRE(r.pop.has_value());
  CHECK(r.simulated_time < 10.0);
  CHECK(r.simulated_time > r.pop->time);
  CHECK(r.final_state.centroid.z() >= kStandardAtmosphereBottom);
  CHECK(r.final_state.centroid.z() < -4999.99);  // it failed at the bottom, not elsewhere
  CHECK(r.final_state.time == r.simulated_time);
  // The series: complete rows, finite, ending at the summary's final state (also off the
  // series_every grid); the summary says "failed" with the message; the last frame is that state.
  std::ifstream csv(out / "timeseries.csv");
  std::string line, last;
  int rows = -1;
  while (std::getline(csv, line)) {
    ++rows;
    CHECK(line.find("nan") == std::string::npos);
    CHECK(line.find("inf") == std::string::npos);
    last = line;
  }
  CHECK(rows > 10);
  CHECK(std::stod(last.substr(0, last.find(','))) == Approx(r.simulated_time).margin(1e-8));
  const auto summary = nlohmann::json::parse(std::ifstream(out / "summary.json"));
  CHECK(summary["status"] == "failed");
  CHECK(summary["message"] == r.message);
  CHECK(summary["final"]["altitude"].get<double>() >= -5000.0);
  const PolygonSoup frame = read_mesh_file((out / frame_file_name(r.frames - 1, MeshFormat::PlyBinary)).string());
  CHECK((frame.V.colwise().mean().z()) == Approx(r.final_state.centroid.z()).margin(1e-6));
  for (const auto& f : fs::directory_iterator(out)) CHECK(f.path().filename().string()[0] != '.');
  CHECK_THAT(format_report(r), Catch::Contains("FAILED after") && Catch::Contains("below the range"));
  fs::remove_all(out);
  // Starting outside the range is bad input, refused before anything is written.
  const fs::path out2 = out.string() + "_start";
  o.out_dir = out2.string();
  std::string below = text;
  below.replace(below.find("-4999.5"), 7, "-5000.5");
  CHECK_THROWS_WITH(run_scene(parse_scene(below, "below.json"), o), Catch::Contains("'envelope.position' starts the envelope outside"));
  CHECK_THROWS_AS(run_scene(parse_scene(below, "below.json"), o), InvalidInput);
  CHECK((!fs::exists(out2) || fs::is_empty(out2)));
  fs::remove_all(out2);
}

TEST_CASE("drag.area auto picks the projection for a convex balloon and the silhouette for a concave one", "[scene][runner][silhouette]") {
  const fs::path out = fs::temp_directory_path() / ("balloon_auto_" + std::to_string(::getpid()));
  RunOptions o;
  o.out_dir = out.string();
  Scene round = parse_scene(R"({"envelope": {"mesh": "icosphere:2"}, "drag": {"area": "auto"},
                               "solver": {"duration": 0.02}, "output": {"frame_every": 0}})", "round.json");
  const RunSummary a = run_scene(round, o);
  CHECK(a.drag_area == "projection");
  CHECK_THAT(a.drag_reason, Catch::Contains("convex"));
  Scene bear = parse_scene(R"({"envelope": {"mesh": "../meshes/bear.obj"}, "drag": {"area": "auto"},
                              "gas": {"inflow": 0, "fill": {"overpressure": 300}},
                              "solver": {"duration": 0.004}, "output": {"frame_every": 0}})", "bear.json");
  bear.base_dir = std::string(BALLOON_SOURCE_DIR) + "/scenes";
  const RunSummary b = run_scene(bear, o);
  CHECK(b.drag_area == "silhouette");
  CHECK_THAT(b.drag_reason, Catch::Contains("overcounts"));
  CHECK(b.drag_evaluations <= b.drag_requests);
  CHECK(b.final_silhouette_area > 0);
  fs::remove_all(out);
}

TEST_CASE("envelope.subdivide splits every face of the scene mesh in four, and out-of-range values are refused", "[io][scene]") {
  Scene s = parse_scene(R"({"envelope": {"mesh": "icosphere:1", "subdivide": 2}})", "sub.json");
  const TriMesh m = scene_mesh(s);
  CHECK(m.num_faces() == 80 * 16);
  CHECK_THROWS_WITH(parse_scene(R"({"envelope": {"subdivide": 5}})", "bad.json"), Catch::Contains("envelope.subdivide"));
  CHECK_THROWS_WITH(parse_scene(R"({"envelope": {"subdivide": -1}})", "bad.json"), Catch::Contains("envelope.subdivide"));
}

TEST_CASE("The new solver and envelope keys round-trip with non-default values", "[io][scene]") {
  const Scene s = parse_scene(R"({"envelope": {"subdivide": 2}, "solver": {"threads": 2, "tolerance": 0.01}})", "keys.json");
  CHECK(s.subdivide == 2);
  CHECK(s.solver.threads == 2);
  CHECK(s.tolerance == 0.01);
  const Scene again = parse_scene(scene_to_json(s), "again.json");
  CHECK(again.subdivide == 2);
  CHECK(again.solver.threads == 2);
  CHECK(again.tolerance == 0.01);
  CHECK_THROWS_WITH(parse_scene(R"({"solver": {"tolerance": 1.5}})", "bad.json"), Catch::Contains("solver.tolerance"));
}

namespace {
// The ideal gas law for dry air, written out here: rho = p M / (R T), with the 1976 standard's
// M = 0.0289644 kg/mol and R* = 8.31432 J/(mol K).
double air_density(double p, double T) { return p * 0.0289644 / (8.31432 * T); }
}  // namespace

TEST_CASE("Constant ambient air obeys the ideal gas law: density follows pressure and temperature", "[scene][ambient]") {
  // Nothing given: the standard sea-level air, 101325 Pa, 288.15 K and the law's density, which
  // is the 1976 standard's own sea-level density, 1.2250 kg/m^3 (its Table I).
  const AirState d = parse_scene("{}", "d.json").environment.ambient.constant;
  CHECK(d.pressure == 101325.0);
  CHECK(d.temperature == 288.15);
  CHECK(d.density == Approx(air_density(101325.0, 288.15)).epsilon(1e-12));
  CHECK(d.density == Approx(1.2250).epsilon(1e-5));
  CHECK(parse_scene("{}", "d.json").environment.ambient.constant.density == default_scene().environment.ambient.constant.density);

  const AirState hot = parse_scene(R"({"ambient": {"temperature": 313.15}})", "hot.json").environment.ambient.constant;
  CHECK(hot.pressure == 101325.0);
  CHECK(hot.density == Approx(air_density(101325.0, 313.15)).epsilon(1e-9));
  CHECK(hot.density == Approx(1.12720).epsilon(1e-5));  // a 40 C day: 8% thinner than at 15 C

  const AirState high = parse_scene(R"({"ambient": {"pressure": 70000, "temperature": 268.15}})", "high.json").environment.ambient.constant;
  CHECK(high.density == Approx(air_density(70000.0, 268.15)).epsilon(1e-9));
  const AirState low_p = parse_scene(R"({"ambient": {"pressure": 80000}})", "p.json").environment.ambient.constant;
  CHECK(low_p.temperature == 288.15);
  CHECK(low_p.density == Approx(air_density(80000.0, 288.15)).epsilon(1e-9));

  // Density given: it is used as given, and the temperature follows from it and the pressure.
  const AirState thin = parse_scene(R"({"ambient": {"density": 1.0}})", "rho.json").environment.ambient.constant;
  CHECK(thin.density == 1.0);
  CHECK(thin.pressure == 101325.0);
  CHECK(air_density(thin.pressure, thin.temperature) == Approx(1.0).epsilon(1e-9));
  CHECK(thin.temperature == Approx(352.97).epsilon(1e-4));

  // All three given and agreeing within 1%: kept as given (1.2 is 0.6% below the law's 1.2073).
  const AirState near = parse_scene(R"({"ambient": {"pressure": 101325, "temperature": 292.4, "density": 1.2}})", "ok.json")
                            .environment.ambient.constant;
  CHECK(near.density == 1.2);
  CHECK(near.temperature == 292.4);
}

TEST_CASE("Ambient pressure, temperature and density that disagree with the ideal gas law are refused", "[scene][ambient]") {
  auto msg = [](const std::string& text) { return refusal(text, "air.json"); };
  // 1.3 kg/m^3 at 101325 Pa and 288.15 K is 6.1% above the law's 1.2250.
  const std::string m = msg(R"({"ambient": {"pressure": 101325, "temperature": 288.15, "density": 1.3}})");
  CHECK_THAT(m, Catch::StartsWith("air.json: 'ambient.density' 1.3 kg/m^3 is 6.12% above what the ideal gas law gives"));
  CHECK_THAT(m, Catch::Contains("give only two of ambient.pressure, ambient.temperature and ambient.density"));
  // The default pressure counts: density and temperature alone must agree with it too.
  CHECK_THAT(msg(R"({"ambient": {"temperature": 250, "density": 1.225}})"),
             Catch::Contains("'ambient.density' 1.225 kg/m^3 is 13.2% below") && Catch::Contains("101325 Pa (the default)"));
  // Just inside and just outside 1%.
  const double law = air_density(90000, 280);
  auto scene = [](double rho) {
    return R"({"ambient": {"pressure": 90000, "temperature": 280, "density": )" + std::to_string(rho) + "}}";
  };
  CHECK(msg(scene(law * 1.0099)) == "(accepted)");
  CHECK(msg(scene(law * 0.9901)) == "(accepted)");
  CHECK_THAT(msg(scene(law * 1.0101)), Catch::Contains("'ambient.density'"));
  CHECK_THAT(msg(scene(law * 0.9899)), Catch::Contains("'ambient.density'"));
  // The standard atmosphere computes all three from altitude.
  CHECK_THAT(msg(R"({"ambient": {"model": "standard_atmosphere", "temperature": 300}})"), Catch::Contains("standard atmosphere computes"));
}

TEST_CASE("The printed scene (--print-scene) shows the resolved ambient air, which reads back unchanged", "[scene][ambient]") {
  const Scene s = parse_scene(R"({"ambient": {"temperature": 303.15}})", "warm.json");
  const auto j = nlohmann::json::parse(scene_to_json(s));
  CHECK(j["ambient"]["pressure"].get<double>() == 101325.0);
  CHECK(j["ambient"]["temperature"].get<double>() == 303.15);
  CHECK(j["ambient"]["density"].get<double>() == Approx(air_density(101325.0, 303.15)).epsilon(1e-9));
  const Scene again = parse_scene(scene_to_json(s), "again.json");
  CHECK(again.environment.ambient.constant.density == s.environment.ambient.constant.density);
  CHECK(scene_to_json(again) == scene_to_json(s));
  const Scene thin = parse_scene(R"({"ambient": {"density": 0.9}})", "thin.json");
  CHECK(scene_to_json(parse_scene(scene_to_json(thin), "again.json")) == scene_to_json(thin));
}

TEST_CASE("The ambient density is the air the balloon feels: buoyancy scales with it", "[scene][ambient][runner]") {
  // A sealed balloon with no rubber weight to speak of, no drag: its initial upward acceleration
  // is (rho_air V g - m g) / m, so doubling the temperature at the same pressure halves rho_air.
  auto lift = [](const std::string& ambient) {
    Scene s = parse_scene(R"({"envelope": {"mesh": "icosphere:1", "mass": 0.004},
                              "gas": {"inflow": 0, "molar_mass": 0, "fill": {"overpressure": 0}},
                              "drag": {"cd": 0}, "ambient": )" + ambient + R"(,
                              "solver": {"duration": 0.002, "dt": 0.002}})", "lift.json");
    const EnvelopeModel env = make_envelope(scene_mesh(s), s.envelope_mass, s.material);
    Simulation sim = make_scene_simulation(s, env, scene_gas(s, env));
    const double v0 = sim.diagnostics().velocity.z();
    sim.step();
    const double V = sim.diagnostics().volume;
    return std::make_pair((sim.diagnostics().velocity.z() - v0) / 0.002, V);
  };
  const auto [a15, V15] = lift(R"({"temperature": 288.15})");
  const auto [a30, V30] = lift(R"({"temperature": 576.3})");
  const double g = 9.80665, m = 0.004;
  CHECK(a15 == Approx((air_density(101325, 288.15) * V15 * g - m * g) / m).epsilon(0.02));
  CHECK(a30 == Approx((air_density(101325, 576.3) * V30 * g - m * g) / m).epsilon(0.02));
}

TEST_CASE("Scene messages quote keys, values, file names and JSON errors as printable text", "[scene][printable]") {
  auto msg = [](const std::string& text, const std::string& name = "bad.json") { return refusal(text, name); };
  const std::string key = msg(R"({"solver": {"d\u001b[31mt": 1}})");
  CHECK_THAT(key, Catch::Contains("'solver.d\\x1b[31mt' is not a known key"));
  CHECK(test::printable_ascii(key));
  const std::string choice = msg(R"({"drag": {"area": "\r\u001b]0;x\u0007\u00e9"}})");
  CHECK_THAT(choice, Catch::Contains("got \"\\r\\x1b]0;x\\x07\\xc3\\xa9\""));
  CHECK(test::printable_ascii(choice));
  const std::string syntax = msg("{\"a\": \x1b[31m}");
  CHECK_THAT(syntax, Catch::Contains("line 1, column 7: the scene is not valid JSON (syntax error while parsing value"));
  CHECK_THAT(syntax, Catch::Contains("<U+001B>"));
  CHECK(test::printable_ascii(syntax));
  const std::string utf8 = msg("{\"a\": \"\xff\"}");
  CHECK_THAT(utf8, Catch::Contains("ill-formed UTF-8 byte; last read: '\"\\xff'"));
  const std::string name = msg(R"({"solver": {"dt": 0}})", "evil\x1b[2J\r.json");
  CHECK_THAT(name, Catch::StartsWith("evil\\x1b[2J\\r.json: 'solver.dt' must be > 0"));
  CHECK(test::printable_ascii(name));
  const Scene named = parse_scene(R"({"name": "\u001b[31mred\u009b"})", "n.json");
  const std::string printed = scene_to_json(named);
  CHECK_THAT(printed, Catch::Contains(R"("name": "\u001b[31mred\u009b")"));
  CHECK(parse_scene(printed, "again.json").name == named.name);
}

TEST_CASE("Ambient values beyond what the ideal gas law can relate are refused, not overflowed", "[scene][ambient]") {
  // Under the test main's floating-point traps an overflow would abort here.
  CHECK_THROWS_WITH(parse_scene(R"({"ambient": {"density": 1e-320}})", "tiny.json"),
                    Catch::StartsWith("tiny.json: 'ambient.density' makes air the ideal gas law cannot hold"));
  CHECK_THROWS_WITH(parse_scene(R"({"ambient": {"pressure": 1e308, "temperature": 1e-300}})", "huge.json"),
                    Catch::Contains("'ambient.temperature' makes air the ideal gas law cannot hold"));
  CHECK_THROWS_WITH(parse_scene(R"({"ambient": {"pressure": 1e308, "temperature": 1e-300, "density": 1}})", "all.json"),
                    Catch::Contains("'ambient.density' makes air the ideal gas law cannot hold"));
}

TEST_CASE("material.model picks a membrane law with its own keys, and the latex preset is Gent", "[scene][membrane]") {
  Scene s = parse_scene(R"({"material": {"model": "neo_hookean", "shear_modulus": 4e5, "thickness": 3e-4}})", "nh.json");
  REQUIRE(s.material.kind == Material::Kind::Hyperelastic);
  CHECK(s.material.hyperelastic.law == MembraneLaw::NeoHookean);
  CHECK(s.material.hyperelastic.shear_modulus == 4e5);
  CHECK(s.material.hyperelastic.thickness == 3e-4);
  s = parse_scene(R"({"material": {"model": "mooney_rivlin", "c1": 1.8e5, "c2": 1.8e4}})", "mr.json");
  CHECK(s.material.hyperelastic.law == MembraneLaw::MooneyRivlin);
  CHECK(s.material.hyperelastic.c1 == 1.8e5);
  CHECK(s.material.hyperelastic.c2 == 1.8e4);
  s = parse_scene(R"({"material": {"model": "gent", "shear_modulus": 3e5, "jm": 40}})", "gent.json");
  CHECK(s.material.hyperelastic.law == MembraneLaw::Gent);
  CHECK(s.material.hyperelastic.jm == 40);
  // the preset: Treloar's fit (tools/treloar/README.md: mu = 401.2 kPa, Jm = 172.7)
  s = parse_scene(R"({"material": {"model": "latex", "thickness": 1e-4}})", "latex.json");
  CHECK(s.material.hyperelastic.law == MembraneLaw::Gent);
  CHECK(s.material.hyperelastic.shear_modulus == 401.2e3);
  CHECK(s.material.hyperelastic.jm == 172.7);
  CHECK(s.material.hyperelastic.thickness == 1e-4);
  // printed and read back: the same membrane (the preset prints as the Gent law it is)
  const Scene back = parse_scene(scene_to_json(s), "printed.json");
  CHECK(back.material.kind == Material::Kind::Hyperelastic);
  CHECK(back.material.hyperelastic.law == MembraneLaw::Gent);
  CHECK(back.material.hyperelastic.shear_modulus == 401.2e3);
  CHECK(back.material.hyperelastic.jm == 172.7);
  CHECK(back.material.hyperelastic.thickness == 1e-4);
  // a scene that says nothing keeps the springs
  CHECK(parse_scene("{}", "empty.json").material.kind == Material::Kind::UniformK);
}

TEST_CASE("Bad membrane values are refused with the key and the reason", "[scene][membrane]") {
  CHECK_THAT(refusal(R"({"material": {"model": "neo_hookean", "shear_modulus": 0}})"),
             Catch::Contains("'material.shear_modulus' must be > 0"));
  CHECK_THAT(refusal(R"({"material": {"model": "gent", "jm": -2}})"), Catch::Contains("'material.jm' must be > 0"));
  CHECK_THAT(refusal(R"({"material": {"model": "mooney_rivlin", "c1": 0, "c2": 0}})"),
             Catch::Contains("c1 + c2 > 0"));
  CHECK_THAT(refusal(R"({"material": {"model": "mooney_rivlin", "c1": -1}})"), Catch::Contains("'material.c1' must be >= 0"));
  CHECK_THAT(refusal(R"({"material": {"model": "neo_hookean", "k": 300}})"),
             Catch::Contains("'material.k' does not apply to material.model \"neo_hookean\""));
  CHECK_THAT(refusal(R"({"material": {"model": "latex", "shear_modulus": 1e5}})"),
             Catch::Contains("'material.shear_modulus' does not apply to material.model \"latex\""));
  CHECK_THAT(refusal(R"({"material": {"model": "springs", "jm": 3}})"),
             Catch::Contains("'material.jm' does not apply"));
  CHECK_THAT(refusal(R"({"material": {"model": "rubber"}})"), Catch::Contains("'material.model' must be one of"));
  // Gent's limit with jm = 1 is at the equibiaxial stretch 2 l^2 + l^-4 - 3 = 1: l = 1.2599 (l^2 = 2^(2/3)
  // solves 2 x + 1/x^2 = 4 within 1e-4), before the default pop_stretch 2
  const std::string gent = refusal(R"({"material": {"model": "gent", "jm": 1}})");
  CHECK_THAT(gent, Catch::Contains("'material.pop_stretch'") && Catch::Contains("Gent") && Catch::Contains("raise jm"));
  CHECK_THAT(refusal(R"({"material": {"model": "gent", "jm": 1, "pop_stretch": 1.2}})"), Catch::Equals("(accepted)"));
  CHECK_THAT(refusal(R"({"envelope": {"mass": 0.003}, "material": {"model": "neo_hookean", "density": 950}})"),
             Catch::Contains("'material.density' and envelope.mass both"));
  CHECK_THAT(refusal(R"({"material": {"k": 300, "density": 950}})"), Catch::Contains("'material.density' needs a thickness"));
}

TEST_CASE("material.density sets the envelope's mass from its thickness and area", "[scene][membrane]") {
  // rho H0 times the sphere's area 4 pi r^2: the level-3 icosphere's area is 0.48% short of it (SPEC)
  const Scene s = parse_scene(
      R"({"envelope": {"mesh": "icosphere:3", "radius": 0.2}, "material": {"model": "neo_hookean", "thickness": 2.5e-4, "density": 940}})",
      "dense.json");
  const EnvelopeModel env = scene_envelope(s, scene_mesh(s));
  const double sphere = 940 * 2.5e-4 * 4 * M_PI * 0.2 * 0.2;
  CHECK(env.total_mass == Approx(sphere * (1 - 4.8e-3)).epsilon(5e-4));
  CHECK(env.membrane.has_value());
}

TEST_CASE("Every scene in scenes/ runs its first steps", "[scene][runner]") {
  // The shipped scenes are what a new user runs first: each must load and step (the heart foil
  // once diverged at its second step, at its own dt).
  int scenes = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(BALLOON_SOURCE_DIR) / "scenes")) {
    if (entry.path().extension() != ".json") continue;
    Scene s = load_scene(entry.path().string());
    s.duration = 6 * s.solver.dt;
    s.tolerance = 0;
    const fs::path out = fs::temp_directory_path() / ("balloon_scenes_" + entry.path().stem().string() + "_" + std::to_string(::getpid()));
    RunOptions ro;
    ro.out_dir = out.string();
    const RunSummary r = run_scene(s, ro);
    INFO(entry.path().filename().string() << ": " << r.status << " " << r.message);
    CHECK((r.status == "completed" || r.status == "popped"));
    CHECK(r.steps == 6);
    fs::remove_all(out);
    ++scenes;
  }
  CHECK(scenes >= 10);
}

TEST_CASE("An implicit step whose Newton solve fails at h is taken as two steps of h/2: the heart foil at 6 ms", "[scene][runner][implicit]") {
  // The foil, filled to 400 Pa in a side wind, unfolds in its first steps; at h = 6 ms Newton
  // does not converge from x~ within 50 iterations in one of them (at the scene's own 2 ms it
  // did in its second step under block Jacobi; the multigrid preconditioner now gets through).
  // That step must be two steps of h/2 from the same state: the same as a run at dt = h/2
  // started from the state before it.
  Scene s = load_scene(std::string(BALLOON_SOURCE_DIR) + "/scenes/heart_foil.json");
  s.drag_area = "sphere";  // no drag-area cache whose history differs between the two routes
  // The unfolding foil is soft: at the default Newton tolerance (1e-9 of a force scale each run
  // takes at its own start) two solves of the same step end up to 5e-5 m apart, a sixth of the
  // step's motion; at 1e-10 they agree to 2e-9 m.
  s.solver.implicit_tolerance = 1e-10;
  s.solver.dt = 0.006;
  Simulation a = make_scene_simulation(s);
  Vertices X0, V0;
  int k = 0;
  for (; k < 8 && a.implicit_halved_steps() == 0; ++k) {
    X0 = a.positions();
    V0 = a.velocities();
    a.step();
  }
  INFO("the retried step: step " << k);
  REQUIRE(a.implicit_halved_steps() == 1);  // one failure, and its halves went through
  CHECK(a.time() == Approx(k * s.solver.dt).epsilon(1e-12));
  Scene half = s;
  half.solver.dt = s.solver.dt / 2;
  Simulation b = make_scene_simulation(half);
  b.set_state(X0, V0);
  b.step();
  b.step();
  CHECK(b.implicit_halved_steps() == 0);
  const double apart = (a.positions() - b.positions()).rowwise().norm().maxCoeff();
  const double moved = (a.positions() - X0).rowwise().norm().maxCoeff();
  INFO("largest vertex distance between the routes " << apart << " m; the step moved a vertex up to " << moved << " m");
  CHECK(apart <= 1e-4 * moved);
  // and the run goes on: 0.06 s, the foil unfolding
  while (a.time() < 0.06 - 1e-9) a.step();
  CHECK(a.diagnostics().volume > 0);
}

TEST_CASE("Colliders tethers and payloads are read and bad ones are refused naming the key", "[scene][contact]") {
  const std::string ok = R"({
    "solver": {"integrator": "implicit_euler", "dt": 0.01},
    "colliders": [{"name": "floor", "plane": {"point": [0, 0, -1], "normal": [0, 0, 2]}, "friction": 0.4},
                  {"name": "crate", "box": {"min": [1, 1, -1], "max": [2, 2, 0], "open_top": true}}],
    "contact": {"distance": 0.001, "self": false, "body_friction": 0.2},
    "payloads": [{"name": "card", "mass": 0.01, "cd": 1.0, "area": 0.01, "position": [0, 0, -0.5]}],
    "tethers": [{"attach": "bottom", "to": {"payload": 0}, "length": 0.5, "mass": 0.001, "segments": 4, "stiffness": 50},
                {"attach": 3, "to": {"anchor": [0, 0, -1]}, "length": 1.2}]
  })";
  const Scene s = parse_scene(ok, "world.json");
  REQUIRE(s.colliders.planes.size() == 1);
  CHECK(s.colliders.planes[0].normal.isApprox(Eigen::Vector3d::UnitZ()));  // made unit
  CHECK(s.colliders.planes[0].friction == 0.4);
  REQUIRE(s.collider_specs.size() == 2);
  const Colliders c = scene_colliders(s);
  REQUIRE(c.meshes.size() == 1);
  CHECK(c.meshes[0].F.rows() == 10);  // a box without its top
  CHECK(s.colliders.options.distance == 0.001);
  CHECK_FALSE(s.colliders.options.self);
  REQUIRE(s.tethers.size() == 2);
  CHECK(s.tethers[0].vertex == -1);
  CHECK(s.tethers[0].tether.to == Tether::End::Payload);
  CHECK(s.tethers[1].vertex == 3);
  CHECK(s.tethers[1].tether.segments == 1);
  CHECK(s.payloads.at(0).mass == 0.01);
  // printed and read back: the same scene
  CHECK(scene_to_json(parse_scene(scene_to_json(s), "again.json")) == scene_to_json(s));

  CHECK_THAT(refusal(R"({"solver": {"integrator": "symplectic_euler"}, "colliders": [{"plane": {"normal": [0, 0, 1]}}]})"),
             Catch::Contains("'colliders' need an implicit integrator"));
  const std::string implicit = R"("solver": {"integrator": "implicit_euler"})";
  CHECK_THAT(refusal("{" + implicit + R"(, "colliders": [{"plane": {"normal": [0, 0, 0]}}]})"),
             Catch::Contains("'colliders[0].plane.normal' must be a non-zero vector"));
  CHECK_THAT(refusal("{" + implicit + R"(, "colliders": [{"name": "x"}]})"), Catch::Contains("'colliders[0]' needs its shape"));
  CHECK_THAT(refusal("{" + implicit + R"(, "colliders": [{"box": {"min": [0, 0, 0], "max": [1, 0, 1]}}]})"),
             Catch::Contains("'colliders[0].box.max' must exceed 'min'"));
  CHECK_THAT(refusal("{" + implicit + R"(, "colliders": [{"plane": {"normal": [0, 0, 1]}, "friction": -1}]})"),
             Catch::Contains("'colliders[0].friction' must be >= 0"));
  CHECK_THAT(refusal("{" + implicit + R"(, "colliders": [{"plane": {"normal": [0, 0, 1]}, "stiff": 1}]})"),
             Catch::Contains("'colliders[0].stiff' is not a known key"));
  CHECK_THAT(refusal("{" + implicit + R"(, "tethers": [{"to": {"anchor": [0, 0, 0]}}]})"),
             Catch::Contains("'tethers[0].length' is missing"));
  CHECK_THAT(refusal("{" + implicit + R"(, "tethers": [{"to": {"payload": 0}, "length": 1}]})"),
             Catch::Contains("'tethers[0].to.payload' names payload 0, but the scene has 0"));
  CHECK_THAT(refusal("{" + implicit + R"(, "tethers": [{"to": {"anchor": [0, 0, 0], "payload": 0}, "length": 1}]})"),
             Catch::Contains("must name one end"));
  CHECK_THAT(refusal("{" + implicit + R"(, "tethers": [{"attach": "side", "to": {"anchor": [0, 0, 0]}, "length": 1}]})"),
             Catch::Contains("'tethers[0].attach' must be a vertex index, \"bottom\" or \"top\""));
  CHECK_THAT(refusal("{" + implicit + R"(, "tethers": [{"body": 2, "to": {"anchor": [0, 0, 0]}, "length": 1}]})"),
             Catch::Contains("'tethers[0].body' names body 2"));
  CHECK_THAT(refusal("{" + implicit + R"(, "tethers": [{"to": {"body": 1}, "length": 1}]})"),
             Catch::Contains("'tethers[0].to.body' names body 1, but the scene has 1 body (0)"));
  {
    // strings between bodies: parsed, printed and read back; their refusals
    const std::string two = R"("bodies": [{"name": "a"}, {"name": "b", "envelope": {"position": [0, 0, -1]}}])";
    const Scene t = parse_scene("{" + implicit + ", " + two + R"(, "tethers": [{"name": "link", "body": 1, "attach": "top",
        "to": {"body": 0}, "length": 0.4, "mass": 0.001, "segments": 3, "stiffness": 80}]})", "tied.json");
    CHECK(t.tethers.empty());
    REQUIRE(t.body_tethers.size() == 1);
    CHECK(t.body_tethers[0].tether.name == "link");
    CHECK(t.body_tethers[0].tether.a == 1);
    CHECK(t.body_tethers[0].vertex_a == kAttachTop);
    CHECK(t.body_tethers[0].tether.b == 0);
    CHECK(t.body_tethers[0].vertex_b == kAttachBottom);
    CHECK(t.body_tethers[0].tether.length == 0.4);
    CHECK(t.body_tethers[0].tether.segments == 3);
    CHECK(t.body_tethers[0].tether.stiffness == 80);
    CHECK(scene_to_json(parse_scene(scene_to_json(t), "again.json")) == scene_to_json(t));
    CHECK(t.colliders.options.body_joint);
    CHECK_FALSE(parse_scene("{" + implicit + ", " + two + R"(, "contact": {"body_solve": "staggered"}})", "st.json")
                    .colliders.options.body_joint);
    CHECK_THAT(refusal("{" + implicit + ", " + two + R"(, "contact": {"body_solve": "together"}})"),
               Catch::Contains("'contact.body_solve'"));
    CHECK_THAT(refusal("{" + implicit + ", " + two + R"(, "tethers": [{"body": 1, "to": {"body": 1}, "length": 1}]})"),
               Catch::Contains("'tethers[0].to.body' is the tether's own body 1"));
    CHECK_THAT(refusal("{" + implicit + ", " + two + R"(, "tethers": [{"to": {"body": 3}, "length": 1}]})"),
               Catch::Contains("'tethers[0].to.body' names body 3, but the scene has 2 bodies"));
    CHECK_THAT(refusal("{" + implicit + ", " + two + R"(, "tethers": [{"to": {"body": 1, "attach": "left"}, "length": 1}]})"),
               Catch::Contains("'tethers[0].to.attach' must be a vertex index"));
    CHECK_THAT(refusal("{" + implicit + ", " + two + R"(, "tethers": [{"to": {"body": 1, "anchor": [0, 0, 0]}, "length": 1}]})"),
               Catch::Contains("must name one end"));
    CHECK_THAT(refusal("{" + implicit + ", " + two + R"(, "tethers": [{"to": {"body": 1, "side": 2}, "length": 1}]})"),
               Catch::Contains("'tethers[0].to.side' is not a known key"));
    CHECK_THAT(refusal("{" + implicit + ", " + two + R"(, "tethers": [{"to": {"body": 1}}]})"),
               Catch::Contains("'tethers[0].length' is missing"));
    CHECK_THAT(refusal(R"({"solver": {"integrator": "bdf2"}, )" + two + R"(, "tethers": [{"to": {"body": 1}, "length": 1}]})"),
               Catch::Contains("'tethers' need 'solver.integrator' \"implicit_euler\""));
  }
  CHECK_THAT(refusal("{" + implicit + R"(, "tethers": [{"to": {"anchor": [0, 0, 0]}, "length": 1, "mass": 0.1, "segments": 1}]})"),
             Catch::Contains("'tethers[0].segments' must be at least 2"));
  CHECK_THAT(refusal("{" + implicit + R"(, "payloads": [{"mass": 1, "position": [0, 0, 0]}]})"),
             Catch::Contains("held by no tether"));
  CHECK_THAT(refusal("{" + implicit + R"(, "payloads": [{"position": [0, 0, 0]}], "tethers": [{"to": {"payload": 0}, "length": 1}]})"),
             Catch::Contains("'payloads[0].mass' is missing"));
  CHECK_THAT(refusal(R"({"solver": {"integrator": "bdf2"}, "tethers": [{"to": {"anchor": [0, 0, 0]}, "length": 1}]})"),
             Catch::Contains("'tethers' need 'solver.integrator' \"implicit_euler\""));
  CHECK_THAT(refusal(R"({"world": {"gust": [1, 0, 0]}})"), Catch::Contains("'world.gust_period' must be > 0"));
}

TEST_CASE("A scene whose envelope starts inside a box collider or behind a plane is refused before it runs", "[scene][contact]") {
  RunOptions o;
  o.out_dir = (fs::temp_directory_path() / ("balloon_contact_refused_" + std::to_string(::getpid()))).string();
  const std::string inside = R"({"solver": {"integrator": "implicit_euler", "duration": 0.01},
    "envelope": {"mesh": "icosphere:2", "position": [0, 0, 0]},
    "colliders": [{"name": "crate", "box": {"min": [-0.1, -0.1, -0.1], "max": [0.1, 0.1, 0.1]}}]})";
  CHECK_THROWS_WITH(run_scene(parse_scene(inside, "inside.json"), o),
                    Catch::Contains("starts intersecting collider 0 ('crate')") && Catch::Contains("move the envelope's position"));
  const std::string behind = R"({"solver": {"integrator": "implicit_euler", "duration": 0.01},
    "colliders": [{"name": "floor", "plane": {"point": [0, 0, 0], "normal": [0, 0, 1]}}]})";
  CHECK_THROWS_WITH(run_scene(parse_scene(behind, "behind.json"), o), Catch::Contains("wrong side of collider 0 ('floor')"));
  Scene tol = parse_scene(R"({"solver": {"integrator": "implicit_euler", "duration": 0.01},
    "colliders": [{"plane": {"point": [0, 0, -1], "normal": [0, 0, 1]}}]})", "tolerance.json");
  tol.tolerance = 0.05;  // as --tolerance sets it
  CHECK_THROWS_WITH(run_scene(tol, o), Catch::Contains("does not choose the model of a scene with colliders"));
  CHECK_FALSE(fs::exists(fs::path(o.out_dir) / "summary.json"));  // nothing half-written
  fs::remove_all(o.out_dir);
}
