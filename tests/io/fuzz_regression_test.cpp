// Replays the fuzzers' seeds and every input they ever broke (tests/fuzz/regressions) through the
// same code paths as the fuzz targets, in the normal (and the sanitizer) build: each must parse or
// be refused with balloon's own error, never crash.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "balloon/errors.hpp"
#include "balloon/geometry/weld.hpp"
#include "balloon/io/mesh_reader.hpp"
#include "balloon/io/scene.hpp"

using namespace balloon;
namespace fs = std::filesystem;

namespace {
std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<fs::path> inputs(const std::string& kind) {
  std::vector<fs::path> out;
  for (const char* dir : {"seeds", "regressions"}) {
    const fs::path d = fs::path(BALLOON_SOURCE_DIR) / "tests" / "fuzz" / dir / kind;
    if (fs::is_directory(d))
      for (const auto& e : fs::directory_iterator(d))
        if (e.is_regular_file()) out.push_back(e.path());
  }
  return out;
}
}  // namespace

TEST_CASE("Fuzz seeds and regressions: mesh bytes parse or are refused", "[fuzz]") {
  const auto files = inputs("mesh");
  REQUIRE(files.size() >= 8);
  static const char* formats[] = {"obj", "off", "ply", "stl"};
  int parsed = 0;
  for (const fs::path& p : files) {
    const std::string data = slurp(p);
    if (data.empty()) continue;
    const std::string format = formats[static_cast<unsigned char>(data[0]) % 4];
    INFO(p.filename().string());
    try {
      ReadLimits limits;
      limits.max_vertices = limits.max_faces = 100000;
      const PolygonSoup soup = parse_mesh(data.substr(1), format, p.filename().string(), limits);
      const Faces F = triangulate(soup.V, soup.polygons);
      CHECK((F.rows() == 0 || (F.minCoeff() >= 0 && F.maxCoeff() < soup.V.rows())));
      ++parsed;
    } catch (const IoError&) {
    }
  }
  CHECK(parsed >= 8);  // every seed is a valid mesh
}

TEST_CASE("Fuzz seeds and regressions: scenes parse or are refused, and round-trip", "[fuzz]") {
  const auto files = inputs("scene");
  REQUIRE(files.size() >= 6);
  for (const fs::path& p : files) {
    INFO(p.filename().string());
    try {
      const Scene s = parse_scene(slurp(p), p.filename().string());
      const std::string printed = scene_to_json(s);
      CHECK(scene_to_json(parse_scene(printed, "printed")) == printed);
    } catch (const InvalidInput&) {
    }
  }
}
