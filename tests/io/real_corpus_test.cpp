// The real-mesh corpus (../shared/meshes/real, or $BALLOON_REAL_MESHES): 13 meshes nobody here
// made, with CGAL's verdicts and measures in expected.json. Part of corpus_tests: where the corpus
// is absent each test case exits with status 77, which CTest reports as skipped (never as passed).

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "balloon/geometry/measures.hpp"
#include "balloon/io/import.hpp"
#include "balloon/io/mesh_reader.hpp"
#include "support/corpus.hpp"

using namespace balloon;
using nlohmann::json;

namespace {

/// c[key], or null when the key is absent (operator[] on a const json must not miss).
json at(const json& c, const char* key) { return c.contains(key) ? c.at(key) : json(); }

const json& expected() { return test::corpus_expected(); }
const json& entry(const std::string& id) { return test::corpus_entry(id); }
std::string path_of(const json& e) { return test::corpus_path(e); }

double rel(double a, double b) { return std::abs(a - b) / std::max(std::abs(a), std::abs(b)); }

// What a user should get from the default import, per MANIFEST.md's description of each file:
// clean (S1–S5), clean quads (S6), duplicated seam vertices that welding closes (S12) are accepted;
// the open (S7, S8), non-manifold (S9), two-body (S10), degenerate (S11) and self-intersecting
// (S13) meshes are refused.
const char* const kAccepted[] = {"S1", "S2", "S3", "S4", "S5", "S6", "S12"};
const char* const kRefused[] = {"S7", "S8", "S9", "S10", "S11", "S13"};

}  // namespace

TEST_CASE("Real corpus: accepted meshes match CGAL's volume, area and genus", "[corpus]") {
  for (const char* id : kAccepted) {
    const json& e = entry(id);
    const json& c = e["cgal"];
    DYNAMIC_SECTION(id << " " << e["file"].get<std::string>()) {
      const ImportResult r = import_mesh(path_of(e));
      INFO(r.report.describe());
      REQUIRE(r.report.accepted());
      // Quads are split along a diagonal whose choice moves the knot's volume by ~6e-7.
      const double tol = e["id"] == "S6" ? 1e-6 : 1e-9;
      CHECK(rel(enclosed_volume(r.V, r.F), at(c, "welded.volume_outward").get<double>()) < tol);
      CHECK(rel(surface_area(r.V, r.F), at(c, "welded.area").get<double>()) < tol);
      if (!at(c, "mesh.total_genus").is_null())  // null where the file as stored is open (S12)
        CHECK(r.report.final.genus == at(c, "mesh.total_genus").get<int>());
      CHECK(r.report.final.self_intersecting_pairs == 0);
      CHECK(r.V.rows() == e["assimp"]["assimp.unique_positions"].get<long>());
    }
  }
}

TEST_CASE("Real corpus: refused meshes are refused, with CGAL's counts after welding", "[corpus]") {
  for (const char* id : kRefused) {
    const json& e = entry(id);
    const json& c = e["cgal"];
    DYNAMIC_SECTION(id << " " << e["file"].get<std::string>()) {
      const ImportResult r = import_mesh(path_of(e));
      INFO(r.report.describe());
      CHECK_FALSE(r.report.accepted());
      CHECK(r.report.welded.non_manifold_edges == at(c, "soup.merged.nonmanifold_edges").get<long>());
      CHECK(r.report.welded.orientation_conflicts == at(c, "soup.merged.orientation_conflict_edges").get<long>());
      CHECK(r.report.welded.non_manifold_vertices == at(c, "soup.merged.nonmanifold_vertices").get<long>());
      CHECK((r.report.final.self_intersecting_pairs > 0) == at(c, "welded.does_self_intersect").get<bool>());
      if (at(c, "mesh.mode") == "direct") {
        // Degenerate faces of the file as stored, and its area.
        CHECK(r.report.as_stored.degenerate_faces == at(c, "mesh.degenerate_faces").get<long>());
        CHECK(rel(surface_area(r.V, r.F), at(c, "mesh.area").get<double>()) < 1e-9);
      }
      CHECK_FALSE(r.report.describe().empty());
    }
  }
}

TEST_CASE("Real corpus: the file as stored, counted like CGAL's polygon-soup reader", "[corpus]") {
  for (const json& e : expected()) {
    const std::string file = e["file"];
    if (file.size() > 4 && file.substr(file.size() - 4) == ".stl") continue;  // CGAL merges STL corners
    const json& c = e["cgal"];
    DYNAMIC_SECTION(e["id"].get<std::string>() << " " << file) {
      ImportOptions o;
      o.weld = false;
      const ImportResult r = import_mesh(path_of(e), o);
      CHECK(r.report.file_vertices == at(c, "soup.points").get<long>());
      CHECK(r.report.file_polygons == at(c, "soup.polygons").get<long>());
      CHECK(r.report.as_stored.duplicate_vertices == at(c, "soup.duplicate_points").get<long>());
      if (at(c, "mesh.mode") == "direct" && at(c, "soup.duplicate_points").get<long>() == 0 && at(c, "mesh.is_triangle_mesh").get<bool>()) {
        // expected.json omits the count where does_self_intersect is false.
        const json pairs = at(c, "mesh.self_intersecting_face_pairs");
        CHECK(r.report.final.self_intersecting_pairs == (pairs.is_null() ? 0L : pairs.get<long>()));
        CHECK(r.report.final.closed == at(c, "mesh.is_closed").get<bool>());
      }
    }
  }
}

TEST_CASE("Real corpus: the repairs a user can ask for make S10 and S11 envelopes", "[corpus]") {
  {
    const json& e = entry("S11");  // capsule: 200 zero-area pole triangles
    ImportOptions o;
    o.remove_degenerate = true;
    const ImportResult r = import_mesh(path_of(e), o);
    INFO(r.report.describe());
    CHECK(r.report.accepted());
    CHECK(rel(enclosed_volume(r.V, r.F), at(e["cgal"], "welded.volume_outward").get<double>()) < 1e-9);
    CHECK(rel(surface_area(r.V, r.F), at(e["cgal"], "welded.area").get<double>()) < 1e-9);
  }
  {
    const json& e = entry("S10");  // two bodies, wound inconsistently
    ImportOptions o;
    o.keep_largest = true;
    const ImportResult r = import_mesh(path_of(e), o);
    INFO(r.report.describe());
    CHECK(r.report.accepted());
    const double v = enclosed_volume(r.V, r.F);
    CHECK(v > 0);
    CHECK(v < at(e["cgal"], "welded.volume_outward").get<double>());
    // Without keep_largest: oriented outward, and the total matches CGAL's outward-fixed volume.
    const ImportResult all = import_mesh(path_of(e));
    CHECK(rel(enclosed_volume(all.V, all.F), at(e["cgal"], "welded.volume_outward").get<double>()) < 1e-9);
  }
}

TEST_CASE("Real corpus: assimp reads every file to the same surface and verdict (a second reader, in single precision)", "[corpus]") {
  for (const json& e : expected()) {
    const std::string id = e["id"];
    DYNAMIC_SECTION(id << " " << e["file"].get<std::string>()) {
      ImportOptions o;
      o.reader = MeshReader::Assimp;
      const ImportResult a = import_mesh(path_of(e), o);
      const ImportResult n = import_mesh(path_of(e));
      INFO(a.report.describe());
      INFO(n.report.describe());
      CHECK(a.report.reader == "assimp");
      CHECK(n.report.reader == "balloon");
      CHECK(a.report.accepted() == n.report.accepted());
      CHECK(a.F.rows() == n.F.rows());
      CHECK(a.V.rows() == n.V.rows());
      const ValidationReport& fa = a.report.final;
      const ValidationReport& fn = n.report.final;
      CHECK(fa.boundary_edges == fn.boundary_edges);
      CHECK(fa.non_manifold_edges == fn.non_manifold_edges);
      CHECK(fa.non_manifold_vertices == fn.non_manifold_vertices);
      CHECK(fa.orientation_conflicts == fn.orientation_conflicts);
      CHECK(fa.degenerate_faces == fn.degenerate_faces);
      CHECK(fa.components == fn.components);
      CHECK((fa.self_intersecting_pairs > 0) == (fn.self_intersecting_pairs > 0));
      CHECK(rel(surface_area(a.V, a.F), surface_area(n.V, n.F)) < 1e-6);
      if (n.report.accepted()) CHECK(rel(enclosed_volume(a.V, a.F), enclosed_volume(n.V, n.F)) < 1e-6);
    }
  }
}
