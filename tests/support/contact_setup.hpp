#pragma once
// Set-ups shared by the contact and tether tests: a spring icosphere of radius 0.15 m, its gas
// filled to an overpressure at the rest shape (293.15 K, ambient 101325 Pa), and implicit Euler
// options with edge damping 0.02 N s/m.
#include "balloon/geometry/icosphere.hpp"
#include "balloon/physics/simulation.hpp"

namespace balloon::test {

inline EnvelopeModel spring_sphere(int level, double k, double mass) {
  Material m;
  m.kind = Material::Kind::UniformK;
  m.k = k;
  return make_envelope(icosphere(level, 0.15), mass, m);
}

inline Gas filled(const EnvelopeModel& env, double overpressure) {
  Gas g;
  g.temperature = 293.15;
  g.moles = (101325.0 + overpressure) * env.rest_volume / (kGasConstant * g.temperature);
  return g;
}

inline SimulationOptions implicit_euler(double dt, double air_damping) {
  SimulationOptions o;
  o.integrator = Integrator::ImplicitEuler;
  o.dt = dt;
  o.edge_damping = 0.02;
  o.air_damping = air_damping;
  return o;
}

}  // namespace balloon::test
