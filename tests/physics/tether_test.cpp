// Tethers and payloads (tether.hpp): a tethered balloon in a steady wind leans at
// tan θ = F_drag / F_lift_net (SPEC; forces computed here from the air density, the measured
// volume and the masses) with its centroid on the string's line about L + r from the anchor; a
// payload hangs at rest under a balloon whose lift exceeds its weight, the string's tension then
// equal to the payload's weight plus its string's; the energy of a swinging payload never grows;
// the refusals.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "balloon/errors.hpp"
#include "balloon/geometry/icosphere.hpp"
#include "balloon/geometry/measures.hpp"
#include "balloon/physics/simulation.hpp"

#include "support/contact_setup.hpp"

using namespace balloon;

namespace {
constexpr double kPi = 3.14159265358979323846;

EnvelopeModel party(int level) {
  return test::spring_sphere(level, 300.0, 0.004);
}
Gas helium(const EnvelopeModel& env, double overpressure) {
  return test::filled(env, overpressure);
}
SimulationOptions implicit(double dt, double air_damping) {
  return test::implicit_euler(dt, air_damping);
}

}  // namespace

TEST_CASE(
    "A tethered balloon in a steady wind leans at tan(theta) = F_drag / F_lift_net with its "
    "centroid on the string",
    "[physics][tether]") {
  const EnvelopeModel env = party(2);
  Environment air;
  air.wind = Eigen::Vector3d(1.5, 0, 0);
  air.drag_coefficient = 0.47;
  const double L = 1.0;
  Simulation s(env, helium(env, 400.0), air, implicit(0.01, 1.0), Eigen::Vector3d(0, 0, L + 0.15));
  Rigging rig;
  Tether t;
  t.vertex = lowest_vertex(s.positions(), -Eigen::Vector3d::UnitZ());
  t.anchor = Eigen::Vector3d::Zero();
  t.length = L;
  t.stiffness = 200.0;
  t.segments = 4;  // massless: one spring whatever the count
  rig.tethers.push_back(t);
  s.set_rigging(rig);
  for (int n = 0; n < 1500; ++n) s.step();
  const Diagnostics d = s.diagnostics();
  REQUIRE(d.velocity.norm() < 1e-4);  // at rest
  const double V = enclosed_volume(s.positions(), env.rest.F());
  const double rho = air.ambient.constant.density, g = kStandardGravity;
  const double lift = rho * V * g - (env.total_mass + s.gas().moles * s.gas().molar_mass) * g;
  const double r = std::cbrt(3.0 * V / (4.0 * kPi));
  const double drag = 0.5 * 0.47 * rho * air.wind.squaredNorm() * kPi * r * r;  // the sphere's A
  const Vertices line = s.tether_polylines().at(0);
  REQUIRE(line.rows() == 2);
  const Eigen::Vector3d string = (line.row(0) - line.row(1)).transpose();  // anchor -> balloon
  const double tan_theta = string.x() / string.z();
  INFO("tan theta " << tan_theta << " against F_drag / F_lift_net = " << drag << " / " << lift);
  CHECK(tan_theta == Approx(drag / lift).epsilon(0.01));
  CHECK(tan_theta > 0.2);  // a real lean
  // the tension carries both
  CHECK(s.tether_tensions().at(0) == Approx(std::hypot(drag, lift)).epsilon(0.01));
  // the centroid on the string's line, about L + r from the anchor
  const Eigen::Vector3d c = d.centroid;
  const double off = (c - string * (c.dot(string) / string.squaredNorm())).norm();
  CHECK(off < 0.01 * c.norm());
  CHECK(c.norm() == Approx(L + r).epsilon(0.03));
}

TEST_CASE(
    "A payload on a massive string rises under a balloon at a steady speed and the string carries "
    "its weight and drag",
    "[physics][tether]") {
  // At a steady rise the top segment holds the string's joints and the payload against gravity
  // and the payload's drag: T = (m_string + m_payload) g + ½ C_d ρ A |v|², with v the payload's
  // measured velocity; the string hangs straight down.
  const EnvelopeModel env = party(2);
  Environment air;
  air.drag_coefficient = 0.47;
  Simulation s(env, helium(env, 400.0), air, implicit(0.01, 1.0), Eigen::Vector3d(0, 0, 1.15));
  Rigging rig;
  Payload p;
  p.name = "card";
  p.mass = 0.004;
  p.drag_coefficient = 1.0;
  p.area = 0.01;
  p.position = Eigen::Vector3d(0.05, 0, 0.3);
  rig.payloads.push_back(p);
  Tether t;
  t.vertex = lowest_vertex(s.positions(), -Eigen::Vector3d::UnitZ());
  t.to = Tether::End::Payload;
  t.payload = 0;
  t.length = 0.6;
  t.mass = 0.002;
  t.segments = 6;
  t.stiffness = 100.0;
  rig.tethers.push_back(t);
  s.set_rigging(rig);
  for (int n = 0; n < 600; ++n) s.step();
  const Eigen::Vector3d v1 = s.payload_velocities().at(0);
  for (int n = 0; n < 100; ++n) s.step();
  const Eigen::Vector3d v = s.payload_velocities().at(0);
  REQUIRE(v.z() > 0.1);                        // rising
  REQUIRE((v - v1).norm() < 1e-3 * v.norm());  // steadily
  const Vertices line = s.tether_polylines().at(0);
  REQUIRE(line.rows() == 7);  // vertex, 5 joints, payload
  const Eigen::Vector3d top = line.row(0).transpose(), bottom = line.row(6).transpose();
  CHECK(std::abs(top.x() - bottom.x()) < 1e-3);
  CHECK(std::abs(top.y() - bottom.y()) < 1e-3);
  const double rho = air.ambient.constant.density;
  const double expected = (t.mass + p.mass) * kStandardGravity +
                          0.5 * p.drag_coefficient * rho * p.area * v.squaredNorm();
  INFO("tension " << s.tether_tensions().at(0) << " N at " << v.z() << " m/s");
  CHECK(s.tether_tensions().at(0) == Approx(expected).epsilon(0.01));
  CHECK((s.payload_velocities().at(0) - s.diagnostics().velocity).norm() <
        1e-3 * v.norm());  // with the balloon
}

TEST_CASE("A payload swinging on a string under an anchor loses energy and never gains it",
          "[physics][tether]") {
  // A heavy payload hung from a fixed anchor through a balloon-free string cannot be built (a
  // tether starts at an envelope vertex), so the envelope is the weight: a heavy spring ball on
  // a string from an anchor, released sideways. Backward Euler minimises the incremental
  // potential: kinetic + potential can only fall.
  Material m;
  m.kind = Material::Kind::UniformK;
  m.k = 2000.0;
  const EnvelopeModel env = make_envelope(icosphere(1, 0.1), 0.3, m);
  Environment air;
  air.buoyancy = false;
  air.drag_coefficient = 0;
  Simulation s(env, helium(env, 2000.0), air, implicit(1.0 / 60, 0.0),
               Eigen::Vector3d(0.5, 0, -0.9));
  Rigging rig;
  Tether t;
  t.vertex =
      lowest_vertex(s.positions(), Eigen::Vector3d(-0.5, 0, 0.9));  // the vertex facing the anchor
  t.anchor = Eigen::Vector3d::Zero();
  t.length = 0.9;
  t.mass = 0.05;
  t.segments = 5;
  t.stiffness = 5000.0;
  rig.tethers.push_back(t);
  s.set_rigging(rig);
  double e_prev = s.diagnostics().energy, worst = -1e300, x_min = 1e300;
  for (int n = 0; n < 120; ++n) {
    s.step();
    const double e = s.diagnostics().energy;
    worst = std::max(worst, e - e_prev);
    e_prev = e;
    x_min = std::min(x_min, s.diagnostics().centroid.x());
  }
  CHECK(x_min < 0);  // it swung through
  CHECK(worst <= 1e-7 * 0.35 * kStandardGravity);
}

TEST_CASE("Bad rigging is refused with the tether or payload named", "[physics][tether]") {
  const EnvelopeModel env = party(1);
  Simulation s(env, helium(env, 400.0), Environment{}, implicit(0.01, 0.0),
               Eigen::Vector3d::Zero());
  Rigging rig;
  Tether t;
  t.name = "string";
  t.vertex = 999;
  rig.tethers.push_back(t);
  CHECK_THROWS_WITH(s.set_rigging(rig),
                    Catch::Contains("tether 0 ('string')") && Catch::Contains("vertex 999"));
  rig.tethers[0].vertex = 0;
  rig.tethers[0].length = -1;
  CHECK_THROWS_WITH(s.set_rigging(rig), Catch::Contains("length"));
  rig.tethers[0].length = 1;
  rig.tethers[0].mass = 0.01;
  CHECK_THROWS_WITH(s.set_rigging(rig), Catch::Contains("segments >= 2"));
  rig.tethers[0].mass = 0;
  rig.tethers[0].to = Tether::End::Payload;
  rig.tethers[0].payload = 0;
  CHECK_THROWS_WITH(s.set_rigging(rig), Catch::Contains("payload 0 does not exist"));
  Payload p;
  p.mass = 0.1;
  rig.payloads.push_back(p);
  rig.payloads.push_back(p);
  CHECK_THROWS_WITH(s.set_rigging(rig),
                    Catch::Contains("payload 1") && Catch::Contains("no tether holds it"));
  rig.payloads.pop_back();
  CHECK_NOTHROW(s.set_rigging(rig));
  SimulationOptions o;
  o.integrator = Integrator::Bdf2;
  Simulation b(env, helium(env, 400.0), Environment{}, o, Eigen::Vector3d::Zero());
  CHECK_THROWS_WITH(b.set_rigging(rig), Catch::Contains("implicit_euler"));
}
