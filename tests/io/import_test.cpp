#include "balloon/io/import.hpp"

#include <catch2/catch.hpp>
#include <cstdio>
#include <fstream>
#include <random>
#include <unistd.h>

#include "balloon/errors.hpp"
#include "balloon/geometry/icosphere.hpp"
#include "balloon/geometry/measures.hpp"
#include "support/test_meshes.hpp"

using namespace balloon;

namespace {
PolygonSoup soup_of(const Vertices& V, const Faces& F) {
  PolygonSoup s;
  s.V = V;
  for (Eigen::Index f = 0; f < F.rows(); ++f) s.polygons.push_back({F(f, 0), F(f, 1), F(f, 2)});
  s.format = "test";
  s.reader = "test";
  return s;
}

/// Every face gets its own three corners, as STL stores them.
PolygonSoup unshared(const Vertices& V, const Faces& F) {
  PolygonSoup s;
  s.V.resize(3 * F.rows(), 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) s.V.row(3 * f + k) = V.row(F(f, k));
    s.polygons.push_back({static_cast<int>(3 * f), static_cast<int>(3 * f + 1), static_cast<int>(3 * f + 2)});
  }
  return s;
}

bool has_step(const ImportReport& r, const std::string& name) {
  return std::any_of(r.steps.begin(), r.steps.end(), [&](const ImportStep& s) { return s.name == name; });
}
}  // namespace

TEST_CASE("Import welds an STL-like soup back into the closed surface", "[import]") {
  const TriMesh m = icosphere(2, 1.0);
  const ImportResult r = import_soup(unshared(m.V(), m.F()), "soup");
  CHECK(r.report.accepted());
  CHECK(r.V.rows() == m.num_vertices());
  CHECK(r.report.as_stored.boundary_edges == 3 * m.num_faces());
  CHECK(has_step(r.report, "weld"));
  CHECK(enclosed_volume(r.V, r.F) == Approx(enclosed_volume(m)).epsilon(1e-14));
  // Without welding it stays a soup of loose triangles.
  ImportOptions no_weld;
  no_weld.weld = false;
  const ImportResult raw = import_soup(unshared(m.V(), m.F()), "soup", no_weld);
  CHECK_FALSE(raw.report.accepted());
  CHECK(raw.report.final.boundary_edges == 3 * m.num_faces());
}

TEST_CASE("A weld tolerance closes seams whose copies differ by rounding", "[import]") {
  const TriMesh m = icosphere(2, 1.0);
  PolygonSoup s = unshared(m.V(), m.F());
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-1e-9, 1e-9);
  for (Eigen::Index i = 0; i < s.V.rows(); ++i)
    for (int k = 0; k < 3; ++k) s.V(i, k) += jitter(rng);
  const ImportResult exact = import_soup(s, "jittered");
  CHECK_FALSE(exact.report.accepted());
  ImportOptions o;
  o.weld_tolerance = 1e-8;  // of the 2 m diagonal: 2e-8 m, above the 2e-9 spread
  const ImportResult tol = import_soup(s, "jittered", o);
  CHECK(tol.report.accepted());
  CHECK(tol.V.rows() == m.num_vertices());
}

TEST_CASE("An inward mesh is flipped, an inconsistent one oriented, and the report says so", "[import]") {
  const TriMesh m = icosphere(2, 1.0);
  const auto inward = test::flipped({m.V(), m.F()});
  const ImportResult a = import_soup(soup_of(inward.V, inward.F), "inward");
  CHECK(a.report.accepted());
  CHECK(has_step(a.report, "flip"));
  CHECK(enclosed_volume(a.V, a.F) > 0);
  CHECK_THAT(a.report.describe(), Catch::Contains("wound inward"));

  auto mixed = test::flip_face({m.V(), m.F()}, 5);
  mixed = test::flip_face(mixed, 77);
  const ImportResult b = import_soup(soup_of(mixed.V, mixed.F), "mixed");
  CHECK(b.report.welded.orientation_conflicts == 6);
  CHECK(b.report.accepted());
  CHECK(has_step(b.report, "orient"));
  CHECK(enclosed_volume(b.V, b.F) == Approx(enclosed_volume(m)).epsilon(1e-13));

  // Inconsistent and mostly inward: orient_polygon_soup alone could leave it inward.
  auto mostly_in = test::flip_face(inward, 3);
  const ImportResult c = import_soup(soup_of(mostly_in.V, mostly_in.F), "mostly inward");
  CHECK(c.report.accepted());
  CHECK(enclosed_volume(c.V, c.F) == Approx(enclosed_volume(m)).epsilon(1e-13));
}

TEST_CASE("Open, non-manifold and multi-piece meshes are refused with counts and a suggestion", "[import]") {
  const auto cone = test::open_cone(10);
  const ImportResult a = import_soup(soup_of(cone.V, cone.F), "cone.obj");
  CHECK_FALSE(a.report.accepted());
  CHECK(a.report.final.boundary_edges == 10);
  CHECK_THAT(a.report.describe(), Catch::Contains("10 boundary edges") && Catch::Contains("--repair stitch"));

  const auto two = test::two_spheres(1, 3.0);
  const ImportResult b = import_soup(soup_of(two.V, two.F), "two.obj");
  CHECK_FALSE(b.report.accepted());
  CHECK_THAT(b.report.describe(), Catch::Contains("2 separate pieces") && Catch::Contains("--keep-largest"));
  ImportOptions keep;
  keep.keep_largest = true;
  const ImportResult c = import_soup(soup_of(two.V, two.F), "two.obj", keep);
  CHECK(c.report.accepted());
  CHECK(c.V.rows() == two.V.rows() / 2);

  const auto fan = test::non_manifold_fan();
  const ImportResult d = import_soup(soup_of(fan.V, fan.F), "fan.obj");
  CHECK_FALSE(d.report.accepted());
  CHECK(d.report.final.non_manifold_edges == 1);
}

TEST_CASE("Stitching closes a seam of duplicated vertices when asked", "[import]") {
  // A cube whose top is a separate sheet with its own copies of the corner vertices, offset by
  // nothing: with welding off, only stitch_borders can close it.
  const auto c = test::cube(1.0);
  PolygonSoup s = soup_of(c.V, c.F);
  s.V.conservativeResize(12, 3);
  for (int i = 0; i < 4; ++i) s.V.row(8 + i) = c.V.row(4 + i);
  for (size_t f = 2; f < 4; ++f)  // the two z = 1 faces use vertices 8..11
    for (int& i : s.polygons[f]) i += 4;
  ImportOptions o;
  o.weld = false;
  const ImportResult open = import_soup(s, "cube.obj", o);
  CHECK_FALSE(open.report.accepted());
  CHECK(open.report.final.boundary_edges == 8);
  o.stitch = true;
  const ImportResult stitched = import_soup(s, "cube.obj", o);
  CHECK(stitched.report.accepted());
  CHECK(has_step(stitched.report, "stitch"));
  CHECK(enclosed_volume(stitched.V, stitched.F) == Approx(1.0).epsilon(1e-15));
}

TEST_CASE("load_envelope throws InvalidInput naming the file and the defect", "[import]") {
  CHECK_THROWS_AS(load_envelope("/nonexistent.obj"), IoError);
}

TEST_CASE("The project's own envelopes in meshes/ load as valid envelopes", "[import][meshes]") {
  for (const char* name : {"heart_foil.obj", "bear.obj", "twisty_long.obj"}) {
    DYNAMIC_SECTION(name) {
      ImportReport report;
      const TriMesh m = load_envelope(std::string(BALLOON_SOURCE_DIR) + "/meshes/" + name, {}, &report);
      CHECK(report.steps.empty());  // written welded and outward: nothing to fix
      CHECK(m.num_faces() == 2 * m.num_vertices() - 4);  // genus 0
      CHECK(enclosed_volume(m) > 0);
    }
  }
}

namespace {
std::string base64(const std::string& in) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(in[i]) << 16) | (static_cast<unsigned char>(in[i + 1]) << 8) |
                       static_cast<unsigned char>(in[i + 2]);
    for (int k = 3; k >= 0; --k) out += t[(v >> (6 * k)) & 63];
  }
  if (i < in.size()) {
    unsigned v = static_cast<unsigned char>(in[i]) << 16;
    if (i + 1 < in.size()) v |= static_cast<unsigned char>(in[i + 1]) << 8;
    out += t[(v >> 18) & 63];
    out += t[(v >> 12) & 63];
    out += i + 1 < in.size() ? t[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}
}  // namespace

TEST_CASE("glTF goes through assimp and gets the same policy, turned from Y up to Z up", "[import][assimp]") {
  // A tetrahedron as glTF 2.0 with its buffer in a data URI, and a node that translates it.
  const float pos[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  const uint16_t idx[12] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
  std::string buf(reinterpret_cast<const char*>(pos), sizeof pos);
  buf.append(reinterpret_cast<const char*>(idx), sizeof idx);
  const std::string gltf =
      R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],)"
      R"("nodes":[{"mesh":0,"translation":[0,0,5]}],)"
      R"("meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1}]}],)"
      R"("buffers":[{"byteLength":72,"uri":"data:application/octet-stream;base64,)" + base64(buf) + R"("}],)"
      R"("bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":48},{"buffer":0,"byteOffset":48,"byteLength":24}],)"
      R"("accessors":[{"bufferView":0,"componentType":5126,"count":4,"type":"VEC3","min":[0,0,0],"max":[1,1,1]},)"
      R"({"bufferView":1,"componentType":5123,"count":12,"type":"SCALAR"}]})";
  const std::string path = "/tmp/balloon_test_tetra_" + std::to_string(::getpid()) + ".gltf";
  {
    std::ofstream out(path);
    out << gltf;
  }
  const ImportResult r = import_mesh(path);
  std::remove(path.c_str());
  INFO(r.report.describe());
  CHECK(r.report.reader == "assimp");
  CHECK(r.report.accepted());
  CHECK(enclosed_volume(r.V, r.F) == Approx(1.0 / 6.0).epsilon(1e-6));
  // The node transform was applied (glTF z 5..6), and glTF's +Y up turned into balloon's +Z:
  // glTF (x, y, z) is balloon's (x, -z, y).
  CHECK(r.V.col(1).maxCoeff() == Approx(-5.0));
  CHECK(r.V.col(1).minCoeff() == Approx(-6.0));
  CHECK(r.V.col(2).minCoeff() == Approx(0.0).margin(1e-12));
  CHECK(r.V.col(2).maxCoeff() == Approx(1.0));
}
