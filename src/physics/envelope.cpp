#include "balloon/physics/envelope.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "balloon/errors.hpp"
#include "balloon/geometry/measures.hpp"
#include "physics/forces.hpp"

namespace balloon {

EnvelopeModel make_envelope(TriMesh rest, double envelope_mass, const Material& material) {
  if (material.kind == Material::Kind::Hyperelastic)
    return make_membrane_envelope(std::move(rest), envelope_mass, material.hyperelastic);
  if (!(envelope_mass > 0) || !std::isfinite(envelope_mass))
    throw InvalidInput("envelope mass must be a positive number of kg, got " + std::to_string(envelope_mass));
  EnvelopeModel m;
  const Vertices& X = rest.V();
  const Faces& F = rest.F();
  const int nv = rest.num_vertices();
  Eigen::VectorXd face_area(F.rows());
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::RowVector3d a = X.row(F(f, 0));
    face_area(f) = 0.5 * (X.row(F(f, 1)) - a).cross(X.row(F(f, 2)) - a).norm();
    if (!(face_area(f) > 0)) throw InvalidInput("face " + std::to_string(f) + " has zero area at rest");
  }
  m.rest_area = face_area.sum();
  m.rest_volume = enclosed_volume(X, F);
  m.mass = Eigen::VectorXd::Zero(nv);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) m.mass(F(f, k)) += face_area(f) / 3.0;
  m.weight = m.mass / m.rest_area;
  m.mass = envelope_mass * m.weight;
  m.total_mass = envelope_mass;

  m.stiffness.resize(rest.num_edges());
  if (material.kind == Material::Kind::UniformK) {
    if (!(material.k > 0) || !std::isfinite(material.k))
      throw InvalidInput("spring stiffness k must be a positive number of N/m, got " + std::to_string(material.k));
    m.stiffness.setConstant(material.k);
  } else {
    if (!(material.young > 0) || !(material.thickness > 0))
      throw InvalidInput("Young's modulus and thickness must be positive");
    for (int e = 0; e < rest.num_edges(); ++e) {
      double area = 0;
      auto [first, last] = rest.edge_faces(e);
      for (auto it = first; it != last; ++it) area += face_area(*it);
      const double L0 = rest.rest_lengths()(e);
      m.stiffness(e) = material.young * material.thickness * area / (L0 * L0);
    }
  }
  m.rest = std::move(rest);
  return m;
}

EnvelopeModel make_membrane_envelope(TriMesh rest, double envelope_mass, const MembraneMaterial& membrane) {
  check_membrane_material(membrane);
  Material springs;                   // masses and rest measures as for springs
  EnvelopeModel m = make_envelope(std::move(rest), envelope_mass, springs);
  m.stiffness.setZero();
  m.membrane = membrane;
  const Vertices& X = m.rest.V();
  const Faces& F = m.rest.F();
  m.membrane_rest.reserve(F.rows());
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    m.membrane_rest.push_back(membrane_rest(X.row(F(f, 0)), X.row(F(f, 1)), X.row(F(f, 2))));
  return m;
}

Eigen::VectorXd elastic_force_sums(const EnvelopeModel& env, const Vertices& X) {
  if (env.membrane) {
    Eigen::VectorXd sum = Eigen::VectorXd::Zero(X.rows());
    membrane_energy(*env.membrane, env.membrane_rest, env.rest.F(), X, nullptr, &sum);
    return sum;
  }
  return spring_force_sums(env.rest.edges(), env.rest.rest_lengths(), env.stiffness, X);
}

double elastic_force_floor(const EnvelopeModel& env) {
  if (env.membrane) {
    const MembraneMaterial& m = *env.membrane;
    const double mu = m.law == MembraneLaw::MooneyRivlin ? 2.0 * (m.c1 + m.c2) : m.shear_modulus;
    return 3.0 * mu * m.thickness * env.rest.rest_lengths().maxCoeff();
  }
  return (env.stiffness.array() * env.rest.rest_lengths().array()).maxCoeff();
}

double max_elastic_stretch(const EnvelopeModel& env, const Vertices& X, int* where) {
  if (env.membrane) return max_principal_stretch(env.membrane_rest, env.rest.F(), X, where);
  return max_stretch(env.rest.edges(), env.rest.rest_lengths(), X, where);
}

Eigen::VectorXd vertex_strains(const EnvelopeModel& env, const Vertices& X) {
  if (!env.membrane) return vertex_max_of_edges(env.rest, edge_strains(env.rest, X));
  const Faces& F = env.rest.F();
  Eigen::VectorXd out = Eigen::VectorXd::Constant(X.rows(), -std::numeric_limits<double>::infinity());
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const double strain = principal_stretches(env.membrane_rest[f], face_corners(X, F, f))(0) - 1.0;
    for (int v = 0; v < 3; ++v) out(F(f, v)) = std::max(out(F(f, v)), strain);
  }
  return out;
}

}  // namespace balloon
