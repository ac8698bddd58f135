#pragma once
// The real-mesh corpus (../shared/meshes/real next to the source tree, or $BALLOON_REAL_MESHES):
// 13 meshes nobody here made, with CGAL's verdicts and measures in expected.json. Only the
// corpus_tests binary uses it. A test that needs the corpus calls corpus_expected() (or
// corpus_entry()) first: where the corpus is absent that prints "SKIPPED: ..." and exits with
// status 77, which CTest (SKIP_REGULAR_EXPRESSION) reports as skipped, never as passed.

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

namespace balloon::test {

inline std::filesystem::path corpus_dir() {
  if (const char* env = std::getenv("BALLOON_REAL_MESHES")) return env;
  return std::filesystem::path(BALLOON_SOURCE_DIR) / ".." / "shared" / "meshes" / "real";
}

/// expected.json of the corpus; exits 77 (skipped) when the corpus is absent.
inline const nlohmann::json& corpus_expected() {
  static nlohmann::json j;
  static bool loaded = false;
  if (!loaded) {
    const std::filesystem::path file = corpus_dir() / "expected.json";
    if (!std::filesystem::exists(file)) {
      std::cout << "SKIPPED: the real-mesh corpus is not at " << corpus_dir()
                << " (set BALLOON_REAL_MESHES)\n";
      std::exit(77);
    }
    std::ifstream in(file);
    in >> j;
    loaded = true;
  }
  return j;
}

/// The expected.json entry with this id ("S1" ... "S13").
inline const nlohmann::json& corpus_entry(const std::string& id) {
  for (const nlohmann::json& e : corpus_expected())
    if (e["id"] == id) return e;
  FAIL("no entry " << id << " in expected.json");
  static nlohmann::json none;
  return none;
}

/// The path of an entry's file.
inline std::string corpus_path(const nlohmann::json& e) {
  return (corpus_dir() / e["file"].get<std::string>()).string();
}

}  // namespace balloon::test
