// Replays the fuzzers' seeds and every input they ever broke (tests/fuzz/regressions) through the
// same code paths as the fuzz targets, in the normal (and the sanitizer) build: each must parse or
// be refused with balloon's own error, never crash.
#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "support/files.hpp"
#include "balloon/errors.hpp"
#include "balloon/geometry/weld.hpp"
#include "balloon/io/mesh_reader.hpp"
#include "balloon/io/scene.hpp"
#include "support/printable_check.hpp"

using namespace balloon;
namespace fs = std::filesystem;

using balloon::test::scratch_dir;
using balloon::test::slurp;

namespace {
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


/// ASCII without control characters but the line feed (and DEL, which a terminal ignores): what
/// scene_to_json prints (JSON escapes the C0 controls, ensure_ascii everything from 0x80).
bool ascii_lines(const std::string& s) {
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c != '\n' && (c < 0x20 || c > 0x7f)) return false;
  }
  return true;
}

/// `seed` with a few bytes overwritten or inserted, biased to the bytes a hostile file would use.
std::string mutate(std::string seed, std::mt19937& rng) {
  static const char hostile[] = {'\x1b', '[', '\r', '\n', '\0', '\x07', '\x7f', '\x9b', '\xff', '\xc2', ' ', '\'', '"', '\\'};
  std::uniform_int_distribution<int> edits(1, 8), byte(0, 255), kind(0, 3);
  const int n = edits(rng);
  for (int k = 0; k < n; ++k) {
    const size_t at = seed.empty() ? 0 : std::uniform_int_distribution<size_t>(0, seed.size() - 1)(rng);
    const char c = kind(rng) == 0 ? static_cast<char>(byte(rng))
                                  : hostile[std::uniform_int_distribution<size_t>(0, sizeof hostile - 1)(rng)];
    if (kind(rng) < 2 && !seed.empty()) seed[at] = c;
    else seed.insert(seed.begin() + static_cast<std::ptrdiff_t>(at), c);
  }
  return seed;
}
}  // namespace

TEST_CASE("Fuzz seeds and regressions: mesh bytes parse or are refused", "[fuzz]") {
  const auto files = inputs("mesh");
  REQUIRE(files.size() >= 9);
  static const char* formats[] = {"obj", "off", "ply", "stl", "vtu"};
  int parsed = 0;
  for (const fs::path& p : files) {
    const std::string data = slurp(p);
    if (data.empty()) continue;
    const std::string format = formats[static_cast<unsigned char>(data[0]) % 5];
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
  CHECK(parsed >= 9);  // every seed is a valid mesh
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

// A property test in the fuzzers' manner (and cheap): whatever bytes a mesh or scene holds, and
// whatever its name, the message of every refusal is printable ASCII, so a crafted file cannot
// put control sequences on the terminal that shows it.
TEST_CASE("Fuzz-style: every refusal of random or mutated mesh bytes is printable ASCII", "[fuzz][printable]") {
  static const char* formats[] = {"obj", "off", "ply", "stl", "vtu"};
  const auto seeds = inputs("mesh");
  REQUIRE(seeds.size() >= 8);
  std::vector<std::pair<std::string, std::string>> bodies;  // format, bytes
  for (const fs::path& p : seeds) {
    const std::string data = slurp(p);  // the first byte picks the format, as for the fuzzer
    if (data.size() > 1) bodies.emplace_back(formats[static_cast<unsigned char>(data[0]) % (sizeof formats / sizeof formats[0])], data.substr(1));
  }
  // Token-shaped hostile text for every reader's quoting paths.
  using namespace std::string_literals;  // the literals keep their NUL bytes
  for (const auto& [format, t] : std::vector<std::pair<std::string, std::string>>{
           {"stl", "solid x\n\x1b[31m\r\0\xff\n"s}, {"ply", "ply\nformat \x1b]0;t\x07 1.0\nend_header\n"s},
           {"ply", "ply\nformat ascii 1.0\nelement \x1b[2J 1\nend_header\n"s}, {"off", "\x1b[31mOF\n"s},
           {"off", "OFF\n1 1 0\n0 0 0\n1 \x9b\n"s}, {"obj", "v 0 0 0\nf 1 \x1b 2\n"s}, {"obj", "v 0 0 \0\n"s}})
    bodies.emplace_back(format, t);
  static const char* names[] = {"mesh.obj", "evil\x1b[31m\r.obj", "\xff\xfe.ply"};
  std::mt19937 rng(1234);
  constexpr int kFormats = sizeof formats / sizeof formats[0];
  std::uniform_int_distribution<int> pick(0, kFormats - 1);
  std::vector<long> refused(kFormats, 0);  // per format
  for (int k = 0; k < 8000; ++k) {
    std::string format, bytes;
    if (k % 4 == 0) {
      format = formats[pick(rng)];
      bytes.resize(std::uniform_int_distribution<size_t>(1, 300)(rng));
      for (char& c : bytes) c = static_cast<char>(std::uniform_int_distribution<int>(0, 255)(rng));
    } else {
      const auto& body = bodies[std::uniform_int_distribution<size_t>(0, bodies.size() - 1)(rng)];
      format = pick(rng) == 0 ? formats[pick(rng)] : body.first;  // mostly the body's own reader
      bytes = mutate(body.second, rng);
    }
    const std::string name = names[static_cast<size_t>(k) % 3];
    try {
      ReadLimits limits;
      limits.max_vertices = limits.max_faces = 100000;
      parse_mesh(bytes, format, name, limits);
    } catch (const Error& e) {
      ++refused[static_cast<size_t>(std::find(formats, formats + kFormats, format) - formats)];
      INFO(format << " input " << printable(bytes, 200));
      REQUIRE(test::printable_ascii(e.what()));
    }
  }
  for (const long n : refused) CHECK(n > 500);  // every reader's error paths are reached
}

TEST_CASE("Fuzz-style: every refusal of random or mutated scene text is printable ASCII", "[fuzz][printable]") {
  std::vector<std::string> bodies;
  for (const fs::path& p : inputs("scene")) bodies.push_back(slurp(p));
  REQUIRE(bodies.size() >= 6);
  for (const char* t : {R"({"\u001b[31m": 1})", R"({"name": "\u001b]0;x\u0007", "solver": {"dtt": 1}})",
                        R"({"drag": {"area": "\u001b[2J\u009b"}})", R"({"world": {"wind": ["\u001b", 0, 0]}})",
                        "{\"a\": \x1b[31m}", "{\"a\": \"\xff\"}", "{\"envelope\": {\"mesh\": \"icosphere:\x1b\"}}"})
    bodies.emplace_back(t);
  std::mt19937 rng(99);
  long refused = 0;
  for (int k = 0; k < 4000; ++k) {
    const std::string text = mutate(bodies[std::uniform_int_distribution<size_t>(0, bodies.size() - 1)(rng)], rng);
    try {
      const Scene s = parse_scene(text, k % 2 ? "scene.json" : "evil\x1b[31m\n.json");
      const std::string printed = scene_to_json(s);
      REQUIRE(ascii_lines(printed));  // --print-scene: ASCII, \u escapes for the rest
    } catch (const Error& e) {
      ++refused;
      INFO("scene " << printable(text, 300));
      REQUIRE(test::printable_ascii(e.what()));
    }
  }
  CHECK(refused > 1000);
}
