// Our validation against CGAL's own verdict (reference_validation.hpp) on the project's meshes
// (meshes/*.obj), as stored and as imported.

#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <string>
#include <vector>

#include "balloon/geometry/reference_validation.hpp"
#include "balloon/geometry/validation.hpp"
#include "balloon/io/import.hpp"
#include "balloon/io/mesh_reader.hpp"
#include "support/cgal_cross_check.hpp"

using namespace balloon;
namespace fs = std::filesystem;

namespace {

std::vector<fs::path> project_meshes() {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(fs::path(BALLOON_SOURCE_DIR) / "meshes"))
    if (entry.path().extension() != ".md") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace

TEST_CASE("CGAL cross-check: the project's meshes, as stored and as imported", "[validation][cgal]") {
  const std::vector<fs::path> files = project_meshes();
  REQUIRE(files.size() >= 3);  // bear, heart_foil, twisty_long at least
  for (const fs::path& file : files) {
    DYNAMIC_SECTION(file.filename().string()) {
      const PolygonSoup soup = read_mesh_file(file.string());
      test::cross_check(soup.V, soup.polygons);
      const ImportResult r = import_mesh(file.string());
      CHECK(validate(r.V, r.F).is_valid_envelope());  // the project ships envelopes
      test::cross_check(r.V, r.F);
    }
  }
}
