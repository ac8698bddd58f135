// The envelope mesh of a scene (kept apart from scene.cpp so the scene parser builds without
// CGAL, e.g. for the fuzzer).
#include <cmath>
#include <filesystem>

#include "balloon/errors.hpp"
#include "balloon/geometry/icosphere.hpp"
#include "balloon/geometry/subdivide.hpp"
#include "balloon/geometry/measures.hpp"
#include "balloon/io/scene.hpp"

namespace balloon {

TriMesh scene_mesh(const Scene& s, ImportReport* report) {
  int level = -1;
  try {
    level = icosphere_spec_level(s.mesh);
  } catch (const InvalidInput& e) {
    throw InvalidInput(printable(s.name, 80) + ": 'envelope.mesh': " + e.what());
  }
  TriMesh m;
  if (level >= 0) {
    m = icosphere(level, s.radius);
  } else {
    namespace fs = std::filesystem;
    fs::path p(s.mesh);
    if (p.is_relative() && !s.base_dir.empty()) p = fs::path(s.base_dir) / p;
    m = load_envelope(p.string(), s.import, report);
    if (s.scale != 1.0) m = TriMesh(s.scale * m.V(), m.F());
  }
  const double faces = static_cast<double>(m.num_faces()) * std::pow(4.0, s.subdivide);
  if (faces > static_cast<double>(s.import.limits.max_faces))
    throw InvalidInput(printable(s.name, 80) + ": 'envelope.subdivide' " + std::to_string(s.subdivide) + " would make " +
                       std::to_string(static_cast<long long>(faces)) + " faces, over the limit of " +
                       std::to_string(s.import.limits.max_faces) + ": subdivide less, or raise envelope.import.max_faces");
  for (int k = 0; k < s.subdivide; ++k) m = subdivide_midpoint(m);
  return m;
}

double scene_envelope_mass(const Scene& s, double rest_area) {
  if (!(s.material_density > 0)) return s.envelope_mass;
  const double h = s.material.kind == Material::Kind::Hyperelastic ? s.material.hyperelastic.thickness
                                                                    : s.material.thickness;
  return s.material_density * h * rest_area;
}

EnvelopeModel scene_envelope(const Scene& s, TriMesh mesh) {
  const double mass = scene_envelope_mass(s, surface_area(mesh.V(), mesh.F()));
  return make_envelope(std::move(mesh), mass, s.material);
}

MeshCollider box_collider(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, bool open_top) {
  MeshCollider m;
  m.V.resize(8, 3);
  for (int k = 0; k < 8; ++k)
    m.V.row(k) << ((k & 1) ? hi.x() : lo.x()), ((k & 2) ? hi.y() : lo.y()), ((k & 4) ? hi.z() : lo.z());
  // two triangles a side: bottom (z lo), top (z hi), and the four walls
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  m.F.resize(open_top ? 10 : 12, 3);
  int f = 0;
  for (int q = 0; q < 6; ++q) {
    if (open_top && q == 1) continue;
    m.F.row(f++) << quads[q][0], quads[q][1], quads[q][2];
    m.F.row(f++) << quads[q][0], quads[q][2], quads[q][3];
  }
  return m;
}

Colliders scene_colliders(const Scene& s) {
  Colliders c;
  c.planes = s.colliders.planes;
  c.options = s.colliders.options;
  namespace fs = std::filesystem;
  for (const Scene::ColliderSpec& spec : s.collider_specs) {
    if (spec.kind == Scene::ColliderSpec::Kind::Plane) continue;
    MeshCollider m;
    if (spec.kind == Scene::ColliderSpec::Kind::Box) {
      m = box_collider(spec.min, spec.max, spec.open_top);
    } else {
      fs::path p(spec.file);
      if (p.is_relative() && !s.base_dir.empty()) p = fs::path(s.base_dir) / p;
      ImportOptions o;
      o.self_intersections = false;  // an obstacle may be any soup of triangles
      ImportResult r = import_mesh(p.string(), o);
      if (r.F.rows() == 0)
        throw InvalidInput(printable(s.name, 80) + ": collider '" + printable(spec.name, 40) + "': " + printable(p.string()) +
                           " has no triangles");
      m.V = spec.scale * r.V;
      m.V.rowwise() += spec.position.transpose();
      m.F = r.F;
    }
    m.name = spec.name;
    m.friction = spec.friction;
    c.meshes.push_back(std::move(m));
  }
  return c;
}

}  // namespace balloon
