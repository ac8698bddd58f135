#include "balloon/io/equilibrium_report.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "balloon/errors.hpp"
#include "balloon/geometry/icosphere.hpp"
#include "balloon/io/export.hpp"
#include "balloon/io/frame_writers.hpp"
#include "balloon/io/runner.hpp"
#include "balloon/physics/membrane.hpp"

namespace balloon {
namespace {

using nlohmann::json;
constexpr double kPi = 3.14159265358979323846;

std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

json material_json(const Material& m) {
  switch (m.kind) {
    case Material::Kind::UniformK:
      return {{"model", "springs"}, {"k", m.k}};
    case Material::Kind::Modulus:
      return {{"model", "springs"}, {"young_modulus", m.young}, {"thickness", m.thickness}, {"k", lattice_k(m)}};
    case Material::Kind::Hyperelastic: {
      const MembraneMaterial& h = m.hyperelastic;
      json j = {{"model", membrane_law_name(h.law)}, {"thickness", h.thickness}};
      if (h.law == MembraneLaw::MooneyRivlin) {
        j["c1"] = h.c1;
        j["c2"] = h.c2;
      } else {
        j["shear_modulus"] = h.shear_modulus;
      }
      if (h.law == MembraneLaw::Gent) j["jm"] = h.jm;
      return j;
    }
  }
  return {};
}

const char* rest_radius_from(const EquilibriumSetup& s) {
  return s.rest_radius_exact ? "icosphere" : "equal_volume (approximate)";
}

json state_json(const EquilibriumSetup& s, double moles, const EquilibriumResult& r) {
  json j;
  j["volume"] = r.volume;
  j["rest_volume"] = s.env.rest_volume;
  j["stretch"] = r.stretch;
  j["gauge"] = r.gauge;
  j["pressure"] = r.pressure;
  j["max_stretch"] = r.max_stretch;
  j["converged"] = r.converged;
  j["iterations"] = r.iterations;
  j["moles"] = moles;
  j["ambient_pressure"] = s.ambient;
  j["analytic_gauge"] = thin_sphere_gauge(s.scene.material, s.rest_radius, r.stretch);  // NaN: null
  j["rest_radius"] = s.rest_radius;
  j["rest_radius_from"] = rest_radius_from(s);
  j["gradient_norm"] = r.gradient_norm;
  j["force_scale"] = r.force_scale;
  return j;
}

}  // namespace

double lattice_k(const Material& m) {
  return m.kind == Material::Kind::UniformK ? m.k : std::sqrt(3.0) / 2.0 * m.young * m.thickness;
}

double thin_sphere_gauge(const Material& m, double R0, double stretch) {
  switch (m.kind) {
    case Material::Kind::UniformK:
    case Material::Kind::Modulus:
      return 2.0 * std::sqrt(3.0) * lattice_k(m) * (stretch - 1.0) / (R0 * stretch * stretch);
    case Material::Kind::Hyperelastic: {
      if (stretch >= gent_limit_stretch(m.hyperelastic)) return std::nan("");
      return sphere_gauge(m.hyperelastic, R0, stretch);
    }
  }
  return std::nan("");
}

EquilibriumSetup equilibrium_setup(const Scene& scene, const std::string& source) {
  EquilibriumSetup s;
  s.scene = scene;
  if (!s.scene.bodies.empty())
    throw InvalidInput(printable(source) + ": 'bodies': balloon equilibrium solves one envelope and its gas; give a "
                       "one-body scene (top-level envelope, material and gas)");
  s.env = scene_envelope(s.scene, scene_mesh(s.scene));
  (void)scene_gas(s.scene, s.env);  // validates the fill and the start altitude (exit 2 before anything is written)
  s.ambient = s.scene.environment.ambient.at(s.scene.position.z()).pressure;
  s.rest_radius_exact = icosphere_spec_level(s.scene.mesh) >= 0 && s.scene.subdivide == 0;
  s.rest_radius = s.rest_radius_exact ? s.scene.radius : std::cbrt(3.0 * s.env.rest_volume / (4.0 * kPi));
  if (s.scene.fill == Scene::Fill::Moles) {
    s.fill_unit = "mol";
    s.fill_key = "gas.fill.moles";
  }
  return s;
}

SceneEquilibrium solve_scene_equilibrium(const Scene& scene, const std::string& source) {
  SceneEquilibrium st;
  st.setup = equilibrium_setup(scene, source);
  st.gas = scene_gas(st.setup.scene, st.setup.env);
  st.result = solve_equilibrium(st.setup.env, st.gas, st.setup.ambient);
  return st;
}

void write_equilibrium_mesh(SceneEquilibrium& st, const std::string& out_dir) {
  namespace fs = std::filesystem;
  const EquilibriumSetup& s = st.setup;
  const EquilibriumResult& r = st.result;
  // One state: the mesh format of the scene's frames (pc2, a sequence, gives its mesh: OBJ).
  const MeshFormat format = frame_mesh_format(s.scene.frame_format);
  const fs::path mesh_path = fs::path(out_dir) / (std::string("equilibrium.") + mesh_format_extension(format));
  const Eigen::VectorXd strain = vertex_strains(s.env, r.X);
  ExportOptions eo;
  eo.format = format;
  eo.vertex_strain = &strain;
  eo.normals = true;
  eo.comment = "balloon equilibrium: stretch " + num(r.stretch) + ", gauge " + num(r.gauge) + " Pa";
  write_mesh(mesh_path.string(), r.X, s.env.rest.F(), eo);
  st.output = mesh_path.string();
}

std::string equilibrium_json(const SceneEquilibrium& st) {
  const EquilibriumSetup& s = st.setup;
  json j = state_json(s, st.gas.moles, st.result);
  j["scene"] = s.scene.name;
  j["mesh"] = s.scene.mesh;
  j["vertices"] = s.env.rest.num_vertices();
  j["material"] = material_json(s.scene.material);
  if (!st.output.empty()) j["output"] = st.output;
  return j.dump(2, ' ', true);
}

std::string equilibrium_sweep_json(const EquilibriumSetup& s, const std::vector<EquilibriumPoint>& points) {
  json rows = json::array();
  for (const EquilibriumPoint& p : points) {
    if (p.converged) {
      json j = state_json(s, p.moles, p.result);
      j["fill"] = p.fill;
      rows.push_back(j);
    } else {
      rows.push_back({{"fill", p.fill}, {"moles", p.moles}, {"converged", false}, {"message", p.message}});
    }
  }
  const json j = {{"scene", s.scene.name},
                  {"mesh", s.scene.mesh},
                  {"material", material_json(s.scene.material)},
                  {"fill_unit", s.fill_unit},
                  {"fill_key", s.fill_key},
                  {"rest_volume", s.env.rest_volume},
                  {"rest_radius", s.rest_radius},
                  {"rest_radius_from", rest_radius_from(s)},
                  {"points", rows}};
  return j.dump(2, ' ', true);
}

}  // namespace balloon
