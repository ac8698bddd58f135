// The frame formats people open (docs/formats.md): output.frame_format's values; VTU frames and
// their ParaView collection; the Point Cache 2 of every frame with its envelope.obj (Blender);
// GLB frames (glTF 2.0 binary). Each is read back by a reader of its own here (the PC2 bytes, the
// GLB's JSON chunk) or through balloon's importer, and compared with the PLY frames of the same
// run. (tests/io/vtu_meshio_test.py reads the VTU and PC2 frames with meshio and numpy.)
#include <Eigen/Geometry>
#include <atomic>
#include <catch2/catch.hpp>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <regex>
#include <sstream>
#include <unistd.h>

#include "support/files.hpp"
#include "balloon/errors.hpp"
#include "balloon/geometry/icosphere.hpp"
#include "balloon/geometry/measures.hpp"
#include "balloon/io/export.hpp"
#include "balloon/io/frame_writers.hpp"
#include "balloon/io/import.hpp"
#include "balloon/io/mesh_reader.hpp"
#include "balloon/io/runner.hpp"
#include "balloon/io/scene.hpp"
#include "support/printable_check.hpp"

using namespace balloon;
namespace fs = std::filesystem;

using balloon::test::scratch_dir;
using balloon::test::slurp;

namespace {

/// A Point Cache 2 file, parsed here from its bytes (the layout of Blender's MOD_meshcache_pc2).
struct Pc2 {
  std::string magic;
  std::int32_t version = 0, points = 0, samples = 0;
  float start = 0, rate = 0;
  std::vector<Vertices> frames;
  size_t size = 0;
};

Pc2 read_pc2(const fs::path& path) {
  const std::string b = slurp(path);
  REQUIRE(b.size() >= 32);
  Pc2 c;
  c.size = b.size();
  c.magic = std::string(b.data(), 12);
  std::memcpy(&c.version, b.data() + 12, 4);
  std::memcpy(&c.points, b.data() + 16, 4);
  std::memcpy(&c.start, b.data() + 20, 4);
  std::memcpy(&c.rate, b.data() + 24, 4);
  std::memcpy(&c.samples, b.data() + 28, 4);
  REQUIRE(b.size() == 32 + static_cast<size_t>(c.samples) * static_cast<size_t>(c.points) * 12);
  for (int s = 0; s < c.samples; ++s) {
    Vertices X(c.points, 3);
    for (int i = 0; i < c.points; ++i)
      for (int k = 0; k < 3; ++k) {
        float x;
        std::memcpy(&x, b.data() + 32 + (static_cast<size_t>(s) * c.points + i) * 12 + static_cast<size_t>(k) * 4, 4);
        X(i, k) = x;
      }
    c.frames.push_back(X);
  }
  return c;
}

Faces faces_of(const PolygonSoup& s) {
  Faces F(static_cast<Eigen::Index>(s.polygons.size()), 3);
  for (size_t f = 0; f < s.polygons.size(); ++f) {
    REQUIRE(s.polygons[f].size() == 3);
    for (int k = 0; k < 3; ++k) F(static_cast<Eigen::Index>(f), k) = s.polygons[f][static_cast<size_t>(k)];
  }
  return F;
}

/// The JSON chunk of a GLB file (its header: magic "glTF", version 2, length; then the chunk).
nlohmann::json glb_json(const std::string& bytes) {
  REQUIRE(bytes.size() > 20);
  REQUIRE(bytes.substr(0, 4) == "glTF");
  std::uint32_t version, length, chunk;
  std::memcpy(&version, bytes.data() + 4, 4);
  std::memcpy(&length, bytes.data() + 8, 4);
  std::memcpy(&chunk, bytes.data() + 12, 4);
  CHECK(version == 2);
  CHECK(length == bytes.size());
  CHECK(bytes.substr(16, 4) == "JSON");
  return nlohmann::json::parse(bytes.substr(20, chunk));
}

/// Every file name in a directory.
std::vector<std::string> listing(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& f : fs::directory_iterator(dir)) names.push_back(f.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

RunSummary run(const std::string& scene, const fs::path& out, const std::string& format, const RunOptions* extra = nullptr) {
  std::string text = scene;
  text.replace(text.find("FORMAT"), 6, format);
  RunOptions o = extra ? *extra : RunOptions();
  o.out_dir = out.string();
  return run_scene(parse_scene(text, "formats.json"), o);
}

const char* const kShort = R"({"envelope": {"mesh": "icosphere:2", "position": [0, 0, 3]},
  "solver": {"duration": 0.05}, "output": {"frame_every": 5, "frame_format": "FORMAT"}})";

/// Pops at t = 0.052 s (springs past L/L0 1.15 under a fast inflow) and falls on to 0.5 s.
const char* const kPops = R"({"envelope": {"mesh": "icosphere:2"}, "material": {"pop_stretch": 1.15},
  "gas": {"inflow": 5}, "solver": {"duration": 0.5, "after_pop": "continue"},
  "output": {"frame_every": 10, "frame_format": "FORMAT"}})";

const char* const kTwo = R"({"bodies": [
    {"name": "small", "envelope": {"mesh": "icosphere:1", "position": [-0.5, 0, 0]}, "gas": {"inflow": 0, "fill": {"overpressure": 500}}},
    {"name": "large", "envelope": {"mesh": "icosphere:2", "radius": 0.2, "position": [0.5, 0, 0]}, "gas": {"inflow": 0, "fill": {"overpressure": 900}}}],
  "solver": {"duration": 0.03}, "output": {"frame_every": 5, "frame_format": "FORMAT"}})";

}  // namespace

TEST_CASE("output.frame_format takes ply, ply_ascii, obj, vtu, pc2 and glb and prints them back", "[scene][formats]") {
  for (const std::string name : {"ply", "ply_ascii", "obj", "vtu", "pc2", "glb"}) {
    DYNAMIC_SECTION(name) {
      const Scene s = parse_scene(R"({"output": {"frame_format": ")" + name + R"("}})", "f.json");
      CHECK(frame_format_name(s.frame_format) == name);
      CHECK(parse_frame_format(name) == s.frame_format);
      const std::string printed = scene_to_json(s);
      CHECK_THAT(printed, Catch::Contains("\"frame_format\": \"" + name + "\""));
      CHECK(parse_scene(printed, "printed.json").frame_format == s.frame_format);
    }
  }
  CHECK(frame_format_names() == std::vector<std::string>{"ply", "ply_ascii", "obj", "vtu", "pc2", "glb"});
  CHECK(default_scene().frame_format == FrameFormat::Ply);
  CHECK(frame_mesh_format(FrameFormat::Pc2) == MeshFormat::Obj);
  CHECK(frame_mesh_format(FrameFormat::Vtu) == MeshFormat::Vtu);
  CHECK(frame_file_name(7, MeshFormat::Vtu) == "frame_000007.vtu");
  CHECK(frame_file_name(123, MeshFormat::Glb) == "frame_000123.glb");
  CHECK(mesh_format_for("a/b.vtu") == MeshFormat::Vtu);
  CHECK(mesh_format_for("b.glb") == MeshFormat::Glb);
}

TEST_CASE("output.frame_format refuses another value, naming the key, the value and the allowed ones", "[scene][formats]") {
  for (const char* bad : {"\"VTU\"", "\"gltf\"", "\"pc2 \"", "3"}) {
    INFO(bad);
    try {
      parse_scene(std::string(R"({"output": {"frame_format": )") + bad + "}}", "bad.json");
      FAIL("accepted");
    } catch (const InvalidInput& e) {
      const std::string m = e.what();
      CHECK_THAT(m, Catch::StartsWith("bad.json: 'output.frame_format' must be"));
      if (bad[0] == '"') CHECK_THAT(m, Catch::Contains("one of glb, obj, pc2, ply, ply_ascii, vtu, got "));
    }
  }
  CHECK_THROWS_WITH(parse_frame_format("stl"),
                    "\"stl\" is not a frame format; use one of ply, ply_ascii, obj, vtu, pc2, glb");
}

TEST_CASE("A VTU file reads back through balloon's reader: points exactly, triangles, strain, velocity and body", "[export][formats][vtu]") {
  const TriMesh m = icosphere(3, 0.15);
  Vertices X = m.V();
  for (Eigen::Index i = 0; i < X.rows(); ++i) X(i, 2) += std::sin(3.0 * X(i, 1)) / 7.0 + 1234.5678901234567;
  Eigen::VectorXd strain = Eigen::VectorXd::LinSpaced(X.rows(), 0.0, 0.731);
  Vertices vel = X.array() * 0.5 - 3.0;
  Eigen::VectorXi body = Eigen::VectorXi::Zero(X.rows());
  const fs::path dir = scratch_dir("formats_vtu");
  ExportOptions o;
  o.format = mesh_format_for("x.vtu");
  o.vertex_strain = &strain;
  o.vertex_velocity = &vel;
  o.vertex_body = &body;
  o.time = 0.125;
  o.comment = "a <comment> & more";
  write_mesh((dir / "a.vtu").string(), X, m.F(), o);
  const PolygonSoup s = read_mesh_file((dir / "a.vtu").string());
  CHECK(s.reader == "balloon");
  CHECK(s.format == "vtu");
  CHECK(s.V == X);  // Float64, bit for bit
  CHECK(faces_of(s) == m.F());
  REQUIRE(s.point_data.count("strain"));
  REQUIRE(s.point_data.count("velocity"));
  REQUIRE(s.point_data.count("body"));
  CHECK(s.point_data.at("strain").col(0) == strain);
  CHECK(Vertices(s.point_data.at("velocity")) == vel);
  CHECK(s.point_data.at("body").col(0).cast<int>() == body);
  const std::string text = slurp(dir / "a.vtu");
  CHECK_THAT(text, Catch::Contains("<DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">0.125</DataArray>"));
  CHECK_THAT(text, Catch::Contains("a &lt;comment&gt; &amp; more"));
  // it is a valid envelope as stored
  const ImportResult r = import_mesh((dir / "a.vtu").string());
  CHECK(r.report.accepted());
  CHECK(enclosed_volume(r.V, r.F) == Approx(enclosed_volume(X, m.F())).epsilon(1e-12));
  fs::remove_all(dir);
}

TEST_CASE("The VTU reader takes ASCII arrays and quads, and refuses compressed, appended, truncated and foreign files by name", "[reader][formats][vtu]") {
  const std::string ascii = R"(<?xml version="1.0"?>
<VTKFile type="UnstructuredGrid" version="0.1" byte_order="LittleEndian">
  <UnstructuredGrid><Piece NumberOfPoints="5" NumberOfCells="3">
    <PointData><DataArray type="Float32" Name="t" format="ascii">0 1 2 3 4</DataArray></PointData>
    <Points><DataArray type="Float64" NumberOfComponents="3" format="ascii">0 0 0  1 0 0  1 1 0  0 1 0  5 5 5</DataArray></Points>
    <Cells>
      <DataArray type="Int32" Name="connectivity" format="ascii">0 1 2 3  4  0 2</DataArray>
      <DataArray type="Int32" Name="offsets" format="ascii">4 5 7</DataArray>
      <DataArray type="UInt8" Name="types" format="ascii">9 1 3</DataArray>
    </Cells>
  </Piece></UnstructuredGrid>
</VTKFile>)";
  const PolygonSoup s = parse_mesh(ascii, "vtu", "q.vtu");
  CHECK(s.V.rows() == 5);
  REQUIRE(s.polygons.size() == 1);
  CHECK(s.polygons[0] == std::vector<int>{0, 1, 2, 3});
  CHECK(s.skipped_elements == 2);  // a vertex and a line
  CHECK(s.point_data.at("t")(4, 0) == 4.0);

  auto refusal = [](std::string bytes) {
    try {
      parse_mesh(bytes, "vtu", "f.vtu");
    } catch (const IoError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  auto with = [&](const std::string& from, const std::string& to) {
    std::string t = ascii;
    t.replace(t.find(from), from.size(), to);
    return t;
  };
  CHECK_THAT(refusal(with("byte_order=\"LittleEndian\"", "byte_order=\"LittleEndian\" compressor=\"vtkZLibDataCompressor\"")),
             Catch::StartsWith("f.vtu: its data is compressed (vtkZLibDataCompressor)") && Catch::Contains("Compressor Type None"));
  CHECK_THAT(refusal(with("format=\"ascii\">0 1 2 3 4", "format=\"appended\" offset=\"0\">")),
             Catch::StartsWith("f.vtu: DataArray 't' is in the file's appended data") && Catch::Contains("Data Mode Ascii or Binary"));
  CHECK_THAT(refusal(with("UnstructuredGrid\" version", "PolyData\" version")),
             Catch::StartsWith("f.vtu: is a VTK XML file of type 'PolyData'; balloon reads UnstructuredGrid"));
  CHECK_THAT(refusal(ascii.substr(0, ascii.find("</Cells>"))), Catch::StartsWith("f.vtu: ends inside <Cells>"));
  CHECK_THAT(refusal(with("0 1 2 3  4  0 2", "0 1 2 9  4  0 2")),
             Catch::StartsWith("f.vtu: cell 0 refers to point 9, but the piece has 5 points"));
  CHECK_THAT(refusal(with("1 1 0  0 1 0  5 5 5", "1 1 0  0 1 0  5 5")),
             Catch::StartsWith("f.vtu: the Points array holds 14 numbers for 5 points"));
  CHECK_THAT(refusal(with("0 0 0  1 0 0", "0 0 0  1 x 0")), Catch::StartsWith("f.vtu: DataArray 'Points': 'x' is not a number"));
  CHECK_THAT(refusal("solid x\n"), Catch::StartsWith("f.vtu: is not a VTK XML file"));
  CHECK_THAT(refusal(with("0 1 2 3 4</DataArray>", "0 1 2 3 4")),
             Catch::StartsWith("f.vtu: DataArray 't' is not closed by </DataArray>"));
  // a binary array cut short
  const TriMesh m = icosphere(0, 1.0);
  const fs::path dir = scratch_dir("formats_vtu_bad");
  ExportOptions o;
  o.format = MeshFormat::Vtu;
  write_mesh((dir / "b.vtu").string(), m.V(), m.F(), o);
  std::string b = slurp(dir / "b.vtu");
  const size_t points = b.find("<Points>");
  const size_t data = b.find("format=\"binary\">", points) + 16;
  b.erase(data + 16, 40);  // past the 8-byte header (base64 characters 0..10)
  CHECK_THAT(refusal(b), Catch::StartsWith("f.vtu: DataArray 'Points': its header announces 288 bytes, but"));
  fs::remove_all(dir);
}

TEST_CASE("A GLB file reads back through balloon's importer: vertices to float precision, faces exactly, one mesh per body, Y up", "[export][formats][glb]") {
  const TriMesh a = icosphere(2, 0.3), b = icosphere(1, 0.2);
  Vertices X(a.num_vertices() + b.num_vertices(), 3);
  X.topRows(a.num_vertices()) = a.V().rowwise() + Eigen::RowVector3d(0.1, -0.2, 1.5);
  X.bottomRows(b.num_vertices()) = b.V().rowwise() + Eigen::RowVector3d(1, 0.4, 2);
  Faces F(a.num_faces() + b.num_faces(), 3);
  F.topRows(a.num_faces()) = a.F();
  F.bottomRows(b.num_faces()) = b.F().array() + static_cast<int>(a.num_vertices());
  Eigen::VectorXi body(X.rows());
  body.head(a.num_vertices()).setZero();
  body.tail(b.num_vertices()).setOnes();
  Eigen::VectorXd strain = Eigen::VectorXd::LinSpaced(X.rows(), 0, 1);
  const fs::path dir = scratch_dir("formats_glb");
  ExportOptions o;
  o.format = MeshFormat::Glb;
  o.vertex_body = &body;
  o.vertex_strain = &strain;
  o.normals = true;
  o.body_names = {"left", "right"};
  const fs::path path = dir / "two.glb";
  write_mesh(path.string(), X, F, o);

  const PolygonSoup s = read_mesh_file(path.string());
  CHECK(s.reader == "assimp");
  REQUIRE(s.V.rows() == X.rows());
  CHECK((s.V - X).cwiseAbs().maxCoeff() < 3e-7);  // float32 of coordinates up to 2.2 m
  CHECK(faces_of(s) == F);
  ImportOptions keep;
  keep.weld = false;
  const ImportResult r = import_mesh(path.string(), keep);
  CHECK(r.F == F);
  CHECK(r.report.final.components == 2);

  // The file itself: glTF 2.0 binary, a node and mesh per body by name, positions +Y up.
  const nlohmann::json j = glb_json(slurp(path));
  CHECK(j["asset"]["version"] == "2.0");
  REQUIRE(j["meshes"].size() == 2);
  std::vector<std::string> nodes;
  for (const auto& n : j["nodes"]) nodes.push_back(n.value("name", ""));
  CHECK(std::count(nodes.begin(), nodes.end(), "left") == 1);
  CHECK(std::count(nodes.begin(), nodes.end(), "right") == 1);
  const auto& prim = j["meshes"][0]["primitives"][0];
  CHECK(prim["attributes"].contains("NORMAL"));
  CHECK(prim["attributes"].contains("COLOR_0"));
  const auto& acc = j["accessors"][prim["attributes"]["POSITION"].get<int>()];
  REQUIRE(acc.contains("max"));
  const Eigen::RowVector3d lo = X.topRows(a.num_vertices()).colwise().minCoeff();
  const Eigen::RowVector3d hi = X.topRows(a.num_vertices()).colwise().maxCoeff();
  CHECK(acc["max"][0].get<double>() == Approx(hi.x()).epsilon(1e-6));
  CHECK(acc["max"][1].get<double>() == Approx(hi.z()).epsilon(1e-6));   // glTF y = balloon z (up)
  CHECK(acc["max"][2].get<double>() == Approx(-lo.y()).epsilon(1e-6));  // glTF z = -balloon y
  fs::remove_all(dir);
}

TEST_CASE("A pc2 run holds every frame: its samples are the PLY frames of the same run, envelope.obj the first", "[runner][formats][pc2]") {
  const fs::path ply = scratch_dir("formats_pc2_ply"), pc2 = scratch_dir("formats_pc2");
  const RunSummary rp = run(kShort, ply, "ply");
  const RunSummary rc = run(kShort, pc2, "pc2");
  REQUIRE(rp.frames == 6);
  CHECK(rc.frames == rp.frames);
  CHECK(rc.frame_times == rp.frame_times);
  CHECK(listing(pc2) == std::vector<std::string>{"envelope.obj", "frames.pc2", "summary.json", "timeseries.csv"});
  const Pc2 c = read_pc2(pc2 / "frames.pc2");
  CHECK(c.magic == std::string("POINTCACHE2\0", 12));
  CHECK(c.version == 1);
  CHECK(c.points == 162);
  CHECK(c.start == 0.0f);
  CHECK(c.rate == 1.0f);
  REQUIRE(c.samples == rp.frames);
  for (long k = 0; k < rp.frames; ++k) {
    const PolygonSoup f = read_mesh_file((ply / frame_file_name(k, MeshFormat::PlyBinary)).string());
    INFO("frame " << k);
    CHECK((c.frames[static_cast<size_t>(k)] - f.V).cwiseAbs().maxCoeff() < 3e-7);  // float32 at z ~ 3 m
  }
  const PolygonSoup first = read_mesh_file((ply / "frame_000000.ply").string());
  const PolygonSoup obj = read_mesh_file((pc2 / "envelope.obj").string());
  CHECK(obj.V == first.V);  // %.17g: exact
  CHECK(faces_of(obj) == faces_of(first));
  CHECK(obj.parts == 1);  // one object: Blender's importer must not split it
  const auto summary = nlohmann::json::parse(std::ifstream(pc2 / "summary.json"));
  CHECK(summary["frame_times"].get<std::vector<double>>() == rc.frame_times);
  fs::remove_all(ply);
  fs::remove_all(pc2);
}

TEST_CASE("A run that pops mid-way keeps every pc2 sample's point count and order, its last samples the popped shape", "[runner][formats][pc2]") {
  const fs::path ply = scratch_dir("formats_pop_ply"), pc2 = scratch_dir("formats_pop_pc2");
  const RunSummary rp = run(kPops, ply, "ply");
  const RunSummary rc = run(kPops, pc2, "pc2");
  REQUIRE(rc.pop.has_value());
  CHECK(rc.status == "popped");  // after_pop "continue": the deflated envelope fell on to the end
  CHECK(rc.frames == rp.frames);
  const long after = std::count_if(rc.frame_times.begin(), rc.frame_times.end(), [&](double t) { return t > rc.pop->time; });
  CHECK(after >= 20);
  const Pc2 c = read_pc2(pc2 / "frames.pc2");  // its size is 32 + samples x points x 12 bytes
  REQUIRE(c.samples == rc.frames);
  CHECK(c.points == 162);
  for (long k = 0; k < rp.frames; ++k) {
    const PolygonSoup f = read_mesh_file((ply / frame_file_name(k, MeshFormat::PlyBinary)).string());
    REQUIRE(f.V.rows() == c.points);  // the popped envelope keeps its vertices
    CHECK(faces_of(f) == faces_of(read_mesh_file((ply / "frame_000000.ply").string())));
    INFO("frame " << k << " at t = " << rc.frame_times[static_cast<size_t>(k)]);
    CHECK((c.frames[static_cast<size_t>(k)] - f.V).cwiseAbs().maxCoeff() < 1e-6);
  }
  // The last sample is the final, popped state: fallen and slack, as the summary says.
  const Vertices& last = c.frames.back();
  CHECK(last.col(2).mean() == Approx(rc.final_state.centroid.z()).margin(1e-6));
  CHECK(last.col(2).mean() < c.frames[3].col(2).mean());
  fs::remove_all(ply);
  fs::remove_all(pc2);
}

TEST_CASE("Several bodies: vtu, pc2 and glb frames hold every body, in the PLY frames' vertex order", "[runner][formats][bodies]") {
  const fs::path ply = scratch_dir("formats_two_ply"), vtu = scratch_dir("formats_two_vtu"), pc2 = scratch_dir("formats_two_pc2"), glb = scratch_dir("formats_two_glb");
  const RunSummary rp = run(kTwo, ply, "ply");
  REQUIRE(rp.frames == 4);
  CHECK(run(kTwo, vtu, "vtu").frames == rp.frames);
  CHECK(run(kTwo, pc2, "pc2").frames == rp.frames);
  CHECK(run(kTwo, glb, "glb").frames == rp.frames);
  const Pc2 c = read_pc2(pc2 / "frames.pc2");
  CHECK(c.points == 42 + 162);
  CHECK(c.samples == rp.frames);
  for (long k = 0; k < rp.frames; ++k) {
    INFO("frame " << k);
    const PolygonSoup p = read_mesh_file((ply / frame_file_name(k, MeshFormat::PlyBinary)).string());
    const PolygonSoup v = read_mesh_file((vtu / frame_file_name(k, MeshFormat::Vtu)).string());
    CHECK(v.V == p.V);
    CHECK(faces_of(v) == faces_of(p));
    const Eigen::VectorXd body = v.point_data.at("body").col(0);
    CHECK((body.head(42).array() == 0).all());
    CHECK((body.tail(162).array() == 1).all());
    CHECK((c.frames[static_cast<size_t>(k)] - p.V).cwiseAbs().maxCoeff() < 1e-6);
    const PolygonSoup g = read_mesh_file((glb / frame_file_name(k, MeshFormat::Glb)).string());
    REQUIRE(g.V.rows() == p.V.rows());
    CHECK((g.V - p.V).cwiseAbs().maxCoeff() < 1e-6);
    CHECK(faces_of(g) == faces_of(p));
  }
  const nlohmann::json j = glb_json(slurp(glb / "frame_000003.glb"));
  CHECK(j["meshes"].size() == 2);
  CHECK_THAT(j.dump(), Catch::Contains("\"small\"") && Catch::Contains("\"large\""));
  CHECK_THAT(slurp(pc2 / "envelope.obj"), Catch::Contains("body 0 \"small\": vertices 1..42, body 1 \"large\": vertices 43..204"));
  CHECK(slurp(pc2 / "envelope.obj").find("\no ") == std::string::npos);  // one object for Blender
  for (const fs::path& d : {ply, vtu, pc2, glb}) fs::remove_all(d);
}

TEST_CASE("frames.pc2 and frames.pvd are whole when a run is interrupted or diverges", "[runner][formats][faults]") {
  const char* const kLong = R"({"envelope": {"mesh": "icosphere:2"}, "gas": {"inflow": 0.01},
    "solver": {"duration": 10}, "output": {"frame_every": 7, "frame_format": "FORMAT"}})";
  for (const std::string format : {"pc2", "vtu"}) {
    DYNAMIC_SECTION("interrupted " << format) {
      const fs::path out = scratch_dir("formats_stop_" + format);
      std::atomic<bool> stop{false};
      RunOptions o;
      o.stop = &stop;
      o.progress = [&](double fraction, const Diagnostics&) {
        if (fraction > 0.01) stop = true;
      };
      const RunSummary r = run(kLong, out, format, &o);
      CHECK(r.status == "interrupted");
      REQUIRE(r.frames > 2);
      for (const std::string& name : listing(out)) CHECK(name[0] != '.');  // no temporary file left
      if (format == "pc2") {
        const Pc2 c = read_pc2(out / "frames.pc2");
        CHECK(c.samples == r.frames);
      } else {
        // frames.pvd lists exactly the frames on disk, with their times
        const std::string pvd = slurp(out / "frames.pvd");
        const std::regex entry("<DataSet timestep=\"([^\"]+)\" group=\"\" part=\"0\" file=\"(frame_[0-9]+\\.vtu)\"/>");
        long n = 0;
        for (auto it = std::sregex_iterator(pvd.begin(), pvd.end(), entry); it != std::sregex_iterator(); ++it, ++n) {
          CHECK((*it)[2] == frame_file_name(n, MeshFormat::Vtu));
          CHECK(std::stod((*it)[1]) == r.frame_times[static_cast<size_t>(n)]);
          CHECK(fs::exists(out / (*it)[2].str()));
        }
        CHECK(n == r.frames);
        CHECK(!fs::exists(out / frame_file_name(n, MeshFormat::Vtu)));
        CHECK_THAT(pvd, Catch::EndsWith("  </Collection>\n</VTKFile>\n"));
      }
      fs::remove_all(out);
    }
  }
  SECTION("diverged pc2") {
    const char* const kExplode = R"({"envelope": {"mesh": "icosphere:2"}, "gas": {"inflow": 0, "fill": {"overpressure": 2000}},
      "solver": {"integrator": "explicit_euler", "dt": 0.002, "duration": 1.0}, "output": {"frame_every": 2, "frame_format": "FORMAT"}})";
    const fs::path out = scratch_dir("formats_diverged");
    const RunSummary r = run(kExplode, out, "pc2");
    CHECK(r.status == "diverged");
    REQUIRE(r.frames >= 2);
    const Pc2 c = read_pc2(out / "frames.pc2");
    CHECK(c.samples == r.frames);
    for (const Vertices& X : c.frames) CHECK(X.allFinite());
    for (const std::string& name : listing(out)) CHECK(name[0] != '.');
    fs::remove_all(out);
  }
}

TEST_CASE("FrameWriter refuses a frame of another vertex count and leaves the cache whole", "[formats][pc2]") {
  const TriMesh m = icosphere(0, 1.0);
  const fs::path dir = scratch_dir("formats_writer");
  {
    FrameWriter w(dir.string(), FrameFormat::Pc2, m.num_vertices(), m.F());
    Frame f;
    f.positions = &m.V();
    w.write(f);
    CHECK(fs::exists(dir / "envelope.obj"));
    CHECK(!fs::exists(dir / "frames.pc2"));  // it grows under a temporary name
    Vertices X = m.V() * 2.0;
    f.positions = &X;
    f.time = 0.5;
    w.write(f);
    const Vertices fewer = m.V().topRows(11);
    f.positions = &fewer;
    CHECK_THROWS_WITH(w.write(f), "frame 2: the positions have 11 vertices, but the frames have 12 (every frame keeps "
                                  "the envelope's vertices and their order)");
    Frame none;
    CHECK_THROWS_AS(w.write(none), InvalidInput);
    CHECK(w.frames() == 2);
    CHECK(w.times() == std::vector<double>{0.0, 0.5});
    w.finish();
    w.finish();  // once in place, again is nothing
  }
  const Pc2 c = read_pc2(dir / "frames.pc2");
  CHECK(c.samples == 2);
  CHECK((c.frames[1] - 2.0 * m.V()).cwiseAbs().maxCoeff() < 1e-6);
  CHECK(listing(dir) == std::vector<std::string>{"envelope.obj", "frames.pc2"});
  // Destroyed without finish(): the cache's temporary file goes, nothing is left half-written.
  const fs::path dir2 = scratch_dir("formats_writer_unfinished");
  {
    FrameWriter w(dir2.string(), FrameFormat::Pc2, m.num_vertices(), m.F());
    Frame f;
    f.positions = &m.V();
    w.write(f);
  }
  CHECK(listing(dir2) == std::vector<std::string>{"envelope.obj"});
  CHECK_THROWS_AS(FrameWriter(dir.string(), FrameFormat::Vtu, 5, m.F()), InvalidInput);
  fs::remove_all(dir);
  fs::remove_all(dir2);
}

TEST_CASE("Fuzz-style: mutated VTU files parse index-valid or are refused with a printable message", "[reader][formats][vtu][fuzz]") {
  // Seeds: a balloon frame (base64 binary, two pieces' worth of data in one) and an ASCII file.
  const TriMesh m = icosphere(1, 1.0);
  const fs::path dir = scratch_dir("formats_vtu_fuzz");
  Eigen::VectorXd strain = Eigen::VectorXd::Constant(m.num_vertices(), 0.25);
  ExportOptions o;
  o.format = MeshFormat::Vtu;
  o.vertex_strain = &strain;
  o.time = 1.5;
  write_mesh((dir / "s.vtu").string(), m.V(), m.F(), o);
  const std::vector<std::string> seeds = {
      slurp(dir / "s.vtu"),
      "<VTKFile type=\"UnstructuredGrid\"><UnstructuredGrid><Piece NumberOfPoints=\"3\" NumberOfCells=\"1\">"
      "<Points><DataArray type=\"Float32\" NumberOfComponents=\"3\">0 0 0 1 0 0 0 1 0</DataArray></Points>"
      "<Cells><DataArray type=\"Int32\" Name=\"connectivity\">0 1 2</DataArray>"
      "<DataArray type=\"Int32\" Name=\"offsets\">3</DataArray><DataArray type=\"UInt8\" Name=\"types\">5</DataArray>"
      "</Cells></Piece></UnstructuredGrid></VTKFile>"};
  fs::remove_all(dir);
  static const char hostile[] = {'<', '>', '/', '"', '=', '\x1b', '\r', '\0', '\xff', 'A', '0', '9', ' ', '+', '-'};
  std::mt19937 rng(16);
  long parsed = 0, refused = 0;
  for (int k = 0; k < 3000; ++k) {
    std::string bytes = seeds[static_cast<size_t>(k) % seeds.size()];
    const int edits = std::uniform_int_distribution<int>(1, 6)(rng);
    for (int e = 0; e < edits; ++e) {
      const size_t at = std::uniform_int_distribution<size_t>(0, bytes.size() - 1)(rng);
      const char c = hostile[std::uniform_int_distribution<size_t>(0, sizeof hostile - 1)(rng)];
      switch (std::uniform_int_distribution<int>(0, 2)(rng)) {
        case 0: bytes[at] = c; break;
        case 1: bytes.insert(bytes.begin() + static_cast<std::ptrdiff_t>(at), c); break;
        default: bytes.erase(at, std::uniform_int_distribution<size_t>(1, 40)(rng)); break;
      }
      if (bytes.empty()) bytes = "<";
    }
    try {
      ReadLimits limits;
      limits.max_vertices = limits.max_faces = 100000;
      const PolygonSoup soup = parse_mesh(bytes, "vtu", k % 2 ? "f.vtu" : "evil\x1b[31m.vtu", limits);
      for (const auto& poly : soup.polygons)
        for (int i : poly) REQUIRE((i >= 0 && i < soup.V.rows()));
      for (const auto& [name, data] : soup.point_data) REQUIRE(data.rows() == soup.V.rows());
      ++parsed;
    } catch (const IoError& e) {
      ++refused;
      INFO("input " << printable(bytes, 300));
      REQUIRE(test::printable_ascii(e.what()));
    }
  }
  CHECK(parsed > 20);  // some mutations (in numbers, names, whitespace) still parse
  CHECK(refused > 1000);
}
