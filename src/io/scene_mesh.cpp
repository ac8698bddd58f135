// The envelope mesh of a scene (kept apart from scene.cpp so the scene parser builds without
// CGAL, e.g. for the fuzzer).
#include <filesystem>

#include "balloon/errors.hpp"
#include "balloon/geometry/icosphere.hpp"
#include "balloon/io/scene.hpp"

namespace balloon {

TriMesh scene_mesh(const Scene& s, ImportReport* report) {
  int level = -1;
  try {
    level = icosphere_spec_level(s.mesh);
  } catch (const InvalidInput& e) {
    throw InvalidInput(s.name + ": 'envelope.mesh': " + e.what());
  }
  if (level >= 0) return icosphere(level, s.radius);
  namespace fs = std::filesystem;
  fs::path p(s.mesh);
  if (p.is_relative() && !s.base_dir.empty()) p = fs::path(s.base_dir) / p;
  TriMesh m = load_envelope(p.string(), s.import, report);
  if (s.scale != 1.0) return TriMesh(s.scale * m.V(), m.F());
  return m;
}

}  // namespace balloon
