// Scenes with several bodies (docs/scene.md "Several bodies"): parsing and its refusals, the
// printed scene, a short run's outputs (summary bodies, per-body series columns, frames with a
// body per vertex) and the frames' formats.
#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <unistd.h>

#include "support/files.hpp"
#include "balloon/errors.hpp"
#include "balloon/geometry/icosphere.hpp"
#include "balloon/geometry/measures.hpp"
#include "balloon/io/export.hpp"
#include "balloon/io/mesh_reader.hpp"
#include "balloon/io/runner.hpp"
#include "balloon/io/scene.hpp"
#include "support/printable_check.hpp"

using namespace balloon;
namespace fs = std::filesystem;

using balloon::test::scratch_dir;
using balloon::test::slurp;

namespace {
std::string refusal(const std::string& text, const std::string& name = "bodies.json") {
  try {
    parse_scene(text, name);
  } catch (const InvalidInput& e) {
    return std::string(e.what());
  }
  return std::string("(accepted)");
}

const char* const kTwo = R"({
  "name": "pair",
  "bodies": [
    {"name": "left", "envelope": {"mesh": "icosphere:1", "radius": 0.1, "position": [-1, 0, 0]},
     "material": {"k": 200, "air_damping": 3},
     "gas": {"inflow": 0, "fill": {"overpressure": 2000}}},
    {"envelope": {"mesh": "icosphere:2", "position": [1, 0, 0], "mass": 0.01},
     "material": {"model": "neo_hookean", "shear_modulus": 4e5, "thickness": 2e-4, "pop_stretch": 2.5},
     "gas": {"inflow": 0, "temperature": 300, "fill": {"moles": 0.7}}}
  ],
  "connections": [{"bodies": [0, 1], "conductance": 2e-5, "open_at": 0.01}],
  "world": {"gravity": [0, 0, 0], "buoyancy": false},
  "solver": {"dt": 0.005, "duration": 0.05},
  "output": {"frame_every": 5, "series_every": 1, "frame_format": "ply_ascii"}
})";
}  // namespace

TEST_CASE("A scene's bodies each take a one-body scene's body keys, and the rest stays the scene's", "[scene][bodies]") {
  const Scene s = parse_scene(kTwo, "pair.json");
  REQUIRE(s.bodies.size() == 2);
  REQUIRE(body_count(s) == 2);
  CHECK(s.name == "pair");
  CHECK(s.bodies[0].name == "left");
  CHECK(s.bodies[1].name == "body 1");  // the default name
  CHECK(s.bodies[0].mesh == "icosphere:1");
  CHECK(s.bodies[0].radius == 0.1);
  CHECK(s.bodies[0].material.kind == Material::Kind::UniformK);
  CHECK(s.bodies[0].material.k == 200);
  CHECK(s.bodies[0].air_damping == 3);
  CHECK(s.bodies[0].fill == Scene::Fill::Overpressure);
  CHECK(s.bodies[0].fill_overpressure == 2000);
  CHECK(s.bodies[1].material.kind == Material::Kind::Hyperelastic);
  CHECK(s.bodies[1].material.hyperelastic.law == MembraneLaw::NeoHookean);
  CHECK(s.bodies[1].pop_stretch == 2.5);
  CHECK(s.bodies[1].envelope_mass == 0.01);
  CHECK(s.bodies[1].gas.temperature == 300);
  CHECK(s.bodies[1].fill == Scene::Fill::Moles);
  CHECK(s.bodies[1].fill_moles == 0.7);
  CHECK(s.bodies[0].position == Eigen::Vector3d(-1, 0, 0));
  // what a body leaves out is the one-body default
  const Scene d = default_scene();
  CHECK(s.bodies[1].edge_damping == d.solver.edge_damping);
  CHECK(s.bodies[0].envelope_mass == d.envelope_mass);
  REQUIRE(s.connections.size() == 1);
  CHECK(s.connections[0].a == 0);
  CHECK(s.connections[0].b == 1);
  CHECK(s.connections[0].conductance == 2e-5);
  CHECK(s.connections[0].open_at == 0.01);
  CHECK(s.solver.dt == 0.005);
  // body_scene: a one-body scene of each, with the scene's solver and world
  const Scene one = body_scene(s, 1);
  CHECK(one.bodies.empty());
  CHECK(one.mesh == "icosphere:2");
  CHECK(one.solver.pop_stretch == 2.5);
  CHECK(one.solver.inflow == 0);
  CHECK(one.solver.dt == 0.005);
  CHECK(one.environment.gravity == Eigen::Vector3d::Zero());
  CHECK_THROWS_AS(body_scene(s, 2), InvalidInput);
  // a one-body scene has no bodies, and is its own body 0
  const Scene classic = parse_scene("{}", "empty.json");
  CHECK(classic.bodies.empty());
  CHECK(body_count(classic) == 1);
  CHECK(body_scene(classic, 0).mesh == classic.mesh);
}

TEST_CASE("A scene with bodies prints and reads back unchanged", "[scene][bodies]") {
  const Scene s = parse_scene(kTwo, "pair.json");
  const std::string text = scene_to_json(s);
  const auto j = nlohmann::json::parse(text);
  CHECK(!j.contains("envelope"));
  CHECK(!j.contains("gas"));
  CHECK(j["bodies"].size() == 2);
  const Scene again = parse_scene(text, "printed.json");
  REQUIRE(again.bodies.size() == 2);
  CHECK(scene_to_json(again) == text);
  CHECK(again.bodies[1].material.hyperelastic.shear_modulus == 4e5);
  CHECK(again.connections[0].open_at == 0.01);
}

TEST_CASE("Bad bodies and connections are refused with the file, the key path and the fix", "[scene][bodies]") {
  using Catch::Contains;
  const std::string body = R"({"gas": {"inflow": 0, "fill": {"moles": 1}}})";
  auto two = [&](const std::string& connections, const std::string& extra = "") {
    return "{\"bodies\": [" + body + ", " + body + "], \"connections\": " + connections + extra + "}";
  };
  CHECK_THAT(refusal(R"({"bodies": [{}], "envelope": {"mesh": "icosphere:1"}})"),
             Contains("bodies.json") && Contains("'envelope' cannot be given with 'bodies'") &&
                 Contains("bodies[i].envelope"));
  CHECK_THAT(refusal(R"({"bodies": [{}], "material": {}})"), Contains("'material' cannot be given with 'bodies'"));
  CHECK_THAT(refusal(R"({"bodies": [{}], "gas": {}})"), Contains("'gas' cannot be given with 'bodies'"));
  CHECK_THAT(refusal(R"({"bodies": []})"), Contains("'bodies' is empty"));
  CHECK_THAT(refusal(R"({"bodies": {}})"), Contains("'bodies' must be an array"));
  CHECK_THAT(refusal(R"({"bodies": [3]})"), Contains("'bodies[0]' must be an object"));
  CHECK_THAT(refusal(R"({"bodies": [{"solver": {}}]})"), Contains("'bodies[0].solver' is not a known key here"));
  CHECK_THAT(refusal(R"({"bodies": [{}, {"material": {"k": -1}}]})"), Contains("'bodies[1].material.k' must be > 0"));
  CHECK_THAT(refusal(R"({"bodies": [{"gas": {"fill": {"overpressure": 1, "moles": 1}}}]})"),
             Contains("'bodies[0].gas.fill'"));
  CHECK_THAT(refusal(R"({"connections": []})"), Contains("'connections' needs 'bodies'"));
  CHECK_THAT(refusal(two(R"([{"bodies": [0, 2], "conductance": 1e-4}])")),
             Contains("'connections[0].bodies' names body 2") && Contains("numbered 0..1"));
  CHECK_THAT(refusal(two(R"([{"bodies": [-1, 1], "conductance": 1e-4}])")), Contains("names body -1"));
  CHECK_THAT(refusal(two(R"([{"bodies": [1, 1], "conductance": 1e-4}])")),
             Contains("'connections[0].bodies' joins body 1 to itself"));
  CHECK_THAT(refusal(two(R"([{"bodies": [0], "conductance": 1e-4}])")), Contains("must be two whole numbers"));
  CHECK_THAT(refusal(two(R"([{"bodies": [0, 1.5], "conductance": 1e-4}])")), Contains("must be two whole numbers"));
  CHECK_THAT(refusal(two(R"([{"bodies": [0, 1], "conductance": 0}])")),
             Contains("'connections[0].conductance' must be > 0 mol/(s Pa)"));
  CHECK_THAT(refusal(two(R"([{"bodies": [0, 1], "conductance": -1e-4}])")), Contains("must be > 0"));
  CHECK_THAT(refusal(two(R"([{"bodies": [0, 1]}])")), Contains("'connections[0].conductance' is missing"));
  CHECK_THAT(refusal(two(R"([{"bodies": [0, 1], "conductance": 1e-4, "open_at": -1}])")),
             Contains("'connections[0].open_at' must be >= 0"));
  CHECK_THAT(refusal(two(R"([{"bodies": [0, 1], "conductance": 1e-4, "valve": 1}])")),
             Contains("'connections[0].valve' is not a known key"));
  CHECK_THAT(refusal(R"({"bodies": [{"gas": {"inflow": 0, "fill": {"moles": 1}}},
                                    {"name": "sealed", "gas": {"law": "adiabatic", "inflow": 0}}],
                         "connections": [{"bodies": [0, 1], "conductance": 1e-4}]})"),
             Contains("'connections[0].bodies' joins body 1 (\"sealed\"), whose gas is adiabatic") &&
                 Contains("bodies[1].gas.law"));
  CHECK_THAT(refusal(two("[]", R"(, "solver": {"tolerance": 0.01})")),
             Contains("'solver.tolerance'") && Contains("set solver.integrator and solver.dt"));
  for (const std::string& m : {refusal(two(R"([{"bodies": [0, 7], "conductance": 1e-4}])"), "b\x01.json")})
    CHECK(test::printable_ascii(m));
}

TEST_CASE("A run with several bodies writes each body's summary, a column set per body and one frame of all",
          "[scene][runner][bodies]") {
  const Scene s = parse_scene(kTwo, "pair.json");
  const fs::path out = scratch_dir("bodies_run");
  RunOptions o;
  o.out_dir = out.string();
  const RunSummary r = run_scene(s, o);
  REQUIRE(r.status == "completed");
  CHECK(r.steps == 10);
  REQUIRE(r.bodies.size() == 2);
  CHECK(r.vertices == 42 + 162);
  // summary.json: bodies with name and final volume, gauge and moles; the moles summed
  const auto j = nlohmann::json::parse(std::ifstream(out / "summary.json"));
  REQUIRE(j["bodies"].size() == 2);
  CHECK(j["bodies"][0]["name"] == "left");
  CHECK(j["bodies"][1]["name"] == "body 1");
  const double n0 = j["bodies"][0]["final"]["moles"], n1 = j["bodies"][1]["final"]["moles"];
  // the fills: left at 2000 Pa over ambient in its rest volume; body 1 at 0.7 mol
  const double v_left = enclosed_volume(icosphere(1, 0.1));
  const double fill_left = (101325.0 + 2000.0) * v_left / (kGasConstant * 293.15);
  CHECK(n0 + n1 == Approx(fill_left + 0.7).epsilon(1e-12));
  CHECK(j["final"]["moles"].get<double>() == Approx(fill_left + 0.7).epsilon(1e-12));
  CHECK(j["initial_moles"].get<double>() == Approx(fill_left + 0.7).epsilon(1e-14));
  // body 1 (0.7 mol in a 0.15 m sphere: about 4 x ambient at rest) pushes gas into the left one
  CHECK(n0 > fill_left);
  for (int i = 0; i < 2; ++i) {
    CHECK(j["bodies"][i]["final"]["volume"].get<double>() > 0);
    CHECK(j["bodies"][i]["final"].contains("gauge_pressure"));
  }
  // timeseries.csv: t, moles_total, then the one-body columns with _0 and _1
  std::ifstream csv(out / "timeseries.csv");
  std::string header, line;
  std::getline(csv, header);
  CHECK(header.rfind("t,moles_total,volume_0,area_0,pressure_0,gauge_0,moles_0,", 0) == 0);
  CHECK_THAT(header, Catch::Contains(",energy_0,volume_1,") && Catch::EndsWith(",drag_area_1,energy_1"));
  int rows = 0;
  while (std::getline(csv, line)) {
    ++rows;
    std::stringstream ls(line);
    std::vector<double> v;
    for (std::string cell; std::getline(ls, cell, ',');) v.push_back(std::stod(cell));
    REQUIRE(v.size() == 2 + 2 * 14);
    CHECK(v[1] == Approx(fill_left + 0.7).epsilon(1e-12));   // conserved
    CHECK(v[6] + v[20] == Approx(v[1]).epsilon(1e-14));      // moles_0 + moles_1 = total
  }
  CHECK(rows == 11);
  // a frame holds both bodies; its `body` column splits them into their own closed meshes
  const std::string ply = slurp(out / "frame_000002.ply");
  CHECK_THAT(ply, Catch::Contains("property int body\n"));
  const PolygonSoup frame = read_mesh_file((out / "frame_000002.ply").string());
  REQUIRE(frame.V.rows() == 42 + 162);
  std::istringstream rowsin(ply.substr(ply.find("end_header\n") + 11));
  std::vector<int> body(static_cast<size_t>(frame.V.rows()));
  for (int& b : body) {
    double skip;
    for (int k = 0; k < 7; ++k) rowsin >> skip;  // x y z nx ny nz strain
    rowsin >> b;
  }
  CHECK(std::count(body.begin(), body.end(), 0) == 42);
  CHECK(std::count(body.begin(), body.end(), 1) == 162);
  const auto summary = nlohmann::json::parse(std::ifstream(out / "summary.json"));
  CHECK(summary["frames"] == 3);
  fs::remove_all(out);
}

TEST_CASE("Frames of several bodies: PLY gets a body per vertex, OBJ one group per body", "[export][bodies]") {
  const TriMesh a = icosphere(1, 1.0), b = icosphere(2, 0.5);
  Vertices V(a.num_vertices() + b.num_vertices(), 3);
  V.topRows(a.num_vertices()) = a.V();
  V.bottomRows(b.num_vertices()) = b.V().rowwise() + Eigen::RowVector3d(3, 0, 0);
  Faces F(a.num_faces() + b.num_faces(), 3);
  F.topRows(a.num_faces()) = a.F();
  F.bottomRows(b.num_faces()) = b.F().array() + static_cast<int>(a.num_vertices());
  Eigen::VectorXi body(V.rows());
  body.head(a.num_vertices()).setZero();
  body.tail(b.num_vertices()).setOnes();
  const fs::path dir = scratch_dir("bodies_export");
  for (MeshFormat f : {MeshFormat::PlyBinary, MeshFormat::PlyAscii, MeshFormat::Obj}) {
    ExportOptions o;
    o.format = f;
    o.vertex_body = &body;
    const fs::path path = dir / (f == MeshFormat::Obj ? "m.obj" : (f == MeshFormat::PlyAscii ? "a.ply" : "b.ply"));
    write_mesh(path.string(), V, F, o);
    const PolygonSoup s = read_mesh_file(path.string());
    REQUIRE(s.V.rows() == V.rows());
    CHECK((s.V - V).cwiseAbs().maxCoeff() < 1e-12);
    REQUIRE(s.polygons.size() == static_cast<size_t>(F.rows()));
    // each body's faces enclose its own sphere's volume
    double vol[2] = {0, 0};
    for (const auto& p : s.polygons) {
      const int k = body(p[0]);
      CHECK(body(p[1]) == k);
      const Eigen::Vector3d x0 = s.V.row(p[0]), x1 = s.V.row(p[1]), x2 = s.V.row(p[2]);
      vol[k] += x0.dot(x1.cross(x2)) / 6.0;
    }
    CHECK(vol[0] == Approx(enclosed_volume(a)).epsilon(1e-10));
    // the second sphere is at x = 3: the signed-tetrahedron sum about the origin still gives its volume
    CHECK(vol[1] == Approx(enclosed_volume(b)).epsilon(1e-10));
    if (f == MeshFormat::Obj) {
      const std::string text = slurp(path);
      const size_t g0 = text.find("o body_0\n"), g1 = text.find("o body_1\n");
      REQUIRE(g0 != std::string::npos);
      REQUIRE(g1 != std::string::npos);
      // group 0 holds the first sphere's vertices and faces, group 1 the second's
      const std::string first = text.substr(g0, g1 - g0), second = text.substr(g1);
      CHECK(first.find("\nv ") != std::string::npos);
      std::istringstream in(second);
      int faces = 0, verts = 0;
      for (std::string l; std::getline(in, l);) {
        if (l.rfind("v ", 0) == 0) ++verts;
        if (l.rfind("f ", 0) == 0) {
          ++faces;
          std::istringstream fl(l.substr(2));
          int i;
          while (fl >> i) CHECK(i > a.num_vertices());  // 1-based, past the first body
        }
      }
      CHECK(verts == b.num_vertices());
      CHECK(faces == b.num_faces());
    }
  }
  Eigen::VectorXi wrong = body;
  wrong(0) = 1;
  ExportOptions o;
  o.vertex_body = &wrong;
  CHECK_THROWS_AS(write_mesh((dir / "x.ply").string(), V, F, o), InvalidInput);
  Eigen::VectorXi short_body = body.head(5);
  o.vertex_body = &short_body;
  CHECK_THROWS_AS(write_mesh((dir / "x.ply").string(), V, F, o), InvalidInput);
  fs::remove_all(dir);
}

TEST_CASE("A run with bodies names the body whose set-up fails, and refuses a tolerance", "[scene][runner][bodies]") {
  const fs::path out = scratch_dir("bodies_refused");
  RunOptions o;
  o.out_dir = out.string();
  Scene s = parse_scene(R"({"bodies": [{"gas": {"inflow": 0, "fill": {"moles": 1}}},
                                       {"name": "lost", "envelope": {"mesh": "nothere.obj"}, "gas": {"inflow": 0, "fill": {"moles": 1}}}]})",
                        "lost.json");
  CHECK_THROWS_WITH(run_scene(s, o), Catch::Contains("lost.json: bodies[1] (\"lost\"): 'envelope.mesh'") &&
                                         Catch::Contains("nothere.obj"));
  Scene t = parse_scene(kTwo, "pair.json");
  t.tolerance = 0.01;  // as --tolerance sets it
  CHECK_THROWS_WITH(run_scene(t, o), Catch::Contains("does not apply to a scene with 'bodies'"));
  CHECK(fs::is_empty(out));
  fs::remove_all(out);
}
