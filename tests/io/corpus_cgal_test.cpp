// Our validation against CGAL's own verdict (reference_validation.hpp) on every mesh of the real
// corpus, in the three states a user meets: the file as stored (polygons, no weld), welded by
// position, and as the import policy leaves it. Part of corpus_tests: each case exits 77
// (skipped) where the corpus is absent.

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "balloon/geometry/reference_validation.hpp"
#include "balloon/geometry/validation.hpp"
#include "balloon/geometry/weld.hpp"
#include "balloon/io/import.hpp"
#include "balloon/io/mesh_reader.hpp"
#include "support/cgal_cross_check.hpp"
#include "support/corpus.hpp"

using namespace balloon;
using nlohmann::json;

namespace {

/// The soup with every vertex replaced by the first one at its position.
PolygonSoup welded(PolygonSoup soup) {
  const WeldResult w = weld_vertices(soup.V);
  for (auto& poly : soup.polygons)
    for (int& i : poly) i = w.map[static_cast<size_t>(i)];
  soup.V = w.V;
  return soup;
}

}  // namespace

TEST_CASE("Real corpus CGAL cross-check: every file as stored", "[corpus][cgal]") {
  for (const json& e : test::corpus_expected()) {
    DYNAMIC_SECTION(e["id"].get<std::string>() << " " << e["file"].get<std::string>()) {
      const PolygonSoup soup = read_mesh_file(test::corpus_path(e));
      test::cross_check(soup.V, soup.polygons);
    }
  }
}

TEST_CASE("Real corpus CGAL cross-check: every file welded by position", "[corpus][cgal]") {
  for (const json& e : test::corpus_expected()) {
    DYNAMIC_SECTION(e["id"].get<std::string>() << " " << e["file"].get<std::string>()) {
      const PolygonSoup soup = welded(read_mesh_file(test::corpus_path(e)));
      test::cross_check(soup.V, soup.polygons);
    }
  }
}

TEST_CASE("Real corpus CGAL cross-check: every file as imported", "[corpus][cgal]") {
  for (const json& e : test::corpus_expected()) {
    DYNAMIC_SECTION(e["id"].get<std::string>() << " " << e["file"].get<std::string>()) {
      const ImportResult r = import_mesh(test::corpus_path(e));
      CHECK(validate(r.V, r.F).is_valid_envelope() == r.report.accepted());
      test::cross_check(r.V, r.F);
    }
  }
}
