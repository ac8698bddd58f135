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
#include "balloon/physics/tether.hpp"
#include "balloon/physics/world.hpp"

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

namespace {
// A helium balloon (a) above a heavier air-filled one (b), without drag, a string from a's
// lowest vertex to b's highest just taut at the start; both stiff (k 3000 N/m) so that their
// volumes hardly change.
struct TiedPair {
  World world;
  double lift = 0, mass = 0;  // Σ (ρ V g − m g) at the start, N, and Σ m, kg
};
TiedPair tied_pair(double string_mass, int segments) {
  const EnvelopeModel a = test::spring_sphere(2, 3000.0, 0.004);
  const EnvelopeModel b = test::spring_sphere(2, 3000.0, 0.002);
  Environment air;
  air.drag_coefficient = 0;
  Gas air_gas = helium(b, 400.0);
  air_gas.molar_mass = 0.028965;
  const double gap = 0.3;  // between a's bottom and b's top
  std::vector<Simulation> bodies;
  bodies.emplace_back(a, helium(a, 400.0), air, implicit(0.005, 0.0), Eigen::Vector3d(0, 0, 0));
  bodies.emplace_back(b, air_gas, air, implicit(0.005, 0.0), Eigen::Vector3d(0, 0, -0.3 - gap));
  TiedPair p{World(std::move(bodies), {})};
  BodyTether t;
  t.name = "between";
  t.a = 0;
  t.b = 1;
  t.vertex_a = lowest_vertex(p.world.body(0).positions(), -Eigen::Vector3d::UnitZ());
  t.vertex_b = lowest_vertex(p.world.body(1).positions(), Eigen::Vector3d::UnitZ());
  t.length = (p.world.body(0).positions().row(t.vertex_a) - p.world.body(1).positions().row(t.vertex_b)).norm();
  t.mass = string_mass;
  t.segments = segments;
  p.world.set_body_tethers({t});
  const double g = kStandardGravity, rho = air.ambient.constant.density;
  for (std::size_t i = 0; i < 2; ++i) {
    const Simulation& s = p.world.body(i);
    const double m = s.envelope().total_mass + s.gas().moles * s.gas().molar_mass;
    p.lift += rho * enclosed_volume(s.positions(), s.envelope().rest.F()) * g - m * g;
    p.mass += m;
  }
  return p;
}
}  // namespace

TEST_CASE("Two balloons on a string between them accelerate as one body", "[physics][tether]") {
  // Newton's second law for the pair: the string is internal, so the pair's momentum changes
  // by Σ (ρ V g − m g) dt (buoyancy and weight, from each step's measured volumes), whatever
  // the string does; and it holds them together, so each moves at the pair's acceleration
  // a = Σ F / Σ m (the heavier one is lifted). (Solved one body after the other, each against
  // the other as it stood, the pair crept up at 1.3 mm/s where it should reach 2.5 m/s^2.)
  TiedPair p = tied_pair(0.0, 1);
  REQUIRE(p.lift > 0);
  const Simulation& a = p.world.body(0);
  const Simulation& b = p.world.body(1);
  REQUIRE(b.envelope().total_mass + b.gas().moles * b.gas().molar_mass >
          Environment{}.ambient.constant.density * enclosed_volume(b.positions(), b.envelope().rest.F()));  // b alone sinks
  const double accel = p.lift / p.mass;
  const double rho = Environment{}.ambient.constant.density, g = kStandardGravity, dt = 0.005;
  Eigen::Vector3d impulse = Eigen::Vector3d::Zero();
  const Eigen::Vector3d p0 = a.diagnostics().momentum + b.diagnostics().momentum;
  double stretch = 0;
  const double length = p.world.body_tethers()[0].length;
  for (int n = 0; n < 80; ++n) {
    p.world.step();
    for (std::size_t i = 0; i < 2; ++i) {
      const Simulation& s = p.world.body(i);
      const double m = s.envelope().total_mass + s.gas().moles * s.gas().molar_mass;
      impulse.z() += dt * (rho * enclosed_volume(s.positions(), s.envelope().rest.F()) * g - m * g);
    }
    const Vertices line = p.world.body_tether_polylines().at(0);
    stretch = std::max(stretch, (line.row(1) - line.row(0)).norm() - length);
  }
  const Eigen::Vector3d dp = a.diagnostics().momentum + b.diagnostics().momentum - p0;
  const double t = 80 * dt;
  INFO("momentum change " << dp.transpose() << " kg m/s against the impulse " << impulse.transpose()
                          << "; a " << a.diagnostics().velocity.z() << " and b " << b.diagnostics().velocity.z()
                          << " m/s against a t = " << accel * t << " m/s; the string's largest stretch " << stretch
                          << " m, its tension " << p.world.body_tether_tensions().at(0) << " N");
  CHECK((dp - impulse).norm() < 1e-3 * impulse.norm());
  CHECK(a.diagnostics().velocity.z() == Approx(accel * t).epsilon(0.02));
  CHECK(b.diagnostics().velocity.z() == Approx(accel * t).epsilon(0.02));
  CHECK(stretch > 0);       // the string pulled
  CHECK(stretch < 0.01);    // and held (k 1000 N/m)
}

TEST_CASE("A string with mass between two balloons carries its weight in the pair's acceleration",
          "[physics][tether]") {
  // The pair and its string's 8 g (on 5 joints) move together, so their common velocity is
  // (∫ Σ F dt − m_s g t) / (Σ m + m_s), Σ F the balloons' buoyancy less weight from each step's
  // measured volumes (the lift grows 1.3% as they rise, which the start's lift would miss). The
  // string's weight takes most of the lift: without it they would go 15 times faster.
  const double ms = 0.008, dt = 0.005, g = kStandardGravity;
  TiedPair p = tied_pair(ms, 6);
  REQUIRE(p.lift > ms * g);
  const double rho = Environment{}.ambient.constant.density;
  double impulse = 0;
  for (int n = 0; n < 80; ++n) {
    p.world.step();
    for (std::size_t i = 0; i < 2; ++i) {
      const Simulation& s = p.world.body(i);
      const double m = s.envelope().total_mass + s.gas().moles * s.gas().molar_mass;
      impulse += dt * (rho * enclosed_volume(s.positions(), s.envelope().rest.F()) * g - m * g);
    }
  }
  const double t = 80 * dt;
  const double v = (impulse - ms * g * t) / (p.mass + ms);
  const Vertices line = p.world.body_tether_polylines().at(0);
  REQUIRE(line.rows() == 7);
  double along = 0;
  for (Eigen::Index k = 1; k < line.rows(); ++k) along += (line.row(k) - line.row(k - 1)).norm();
  INFO("a " << p.world.body(0).diagnostics().velocity.z() << " and b " << p.world.body(1).diagnostics().velocity.z()
            << " m/s against " << v << " m/s (without the string " << impulse / p.mass << "); the string " << along
            << " m along its joints against " << p.world.body_tethers()[0].length << " m");
  CHECK(p.world.body(0).diagnostics().velocity.z() == Approx(v).epsilon(0.01));
  CHECK(p.world.body(1).diagnostics().velocity.z() == Approx(v).epsilon(0.01));
  CHECK(along < 1.01 * p.world.body_tethers()[0].length);
}

TEST_CASE("Bad strings between bodies are refused with the string named", "[physics][tether]") {
  const EnvelopeModel env = party(1);
  std::vector<Simulation> bodies;
  bodies.emplace_back(env, helium(env, 400.0), Environment{}, implicit(0.01, 0.0), Eigen::Vector3d::Zero());
  bodies.emplace_back(env, helium(env, 400.0), Environment{}, implicit(0.01, 0.0), Eigen::Vector3d(1, 0, 0));
  World w(std::move(bodies), {});
  BodyTether t;
  t.name = "link";
  t.b = 2;
  CHECK_THROWS_WITH(w.set_body_tethers({t}), Catch::Contains("('link')") && Catch::Contains("body 2 does not exist"));
  t.b = 0;
  CHECK_THROWS_WITH(w.set_body_tethers({t}), Catch::Contains("to itself"));
  t.b = 1;
  t.vertex_b = 999;
  CHECK_THROWS_WITH(w.set_body_tethers({t}), Catch::Contains("vertex 999"));
  t.vertex_b = 0;
  t.length = 0;
  CHECK_THROWS_WITH(w.set_body_tethers({t}), Catch::Contains("length"));
  t.length = 1;
  t.mass = 0.01;
  CHECK_THROWS_WITH(w.set_body_tethers({t}), Catch::Contains("segments >= 2"));
  t.mass = 0;
  CHECK_NOTHROW(w.set_body_tethers({t}));
  CHECK(w.body_tether_polylines().size() == 1);
  SimulationOptions o;
  o.integrator = Integrator::Bdf2;
  std::vector<Simulation> b2;
  b2.emplace_back(env, helium(env, 400.0), Environment{}, o, Eigen::Vector3d::Zero());
  b2.emplace_back(env, helium(env, 400.0), Environment{}, o, Eigen::Vector3d(1, 0, 0));
  World w2(std::move(b2), {});
  CHECK_THROWS_WITH(w2.set_body_tethers({t}), Catch::Contains("implicit_euler") && Catch::Contains("body 0"));
  // an untied body is in the one solve too
  SimulationOptions sym = implicit(0.01, 0.0);
  sym.integrator = Integrator::SymplecticEuler;
  std::vector<Simulation> b4;
  b4.emplace_back(env, helium(env, 400.0), Environment{}, implicit(0.01, 0.0), Eigen::Vector3d::Zero());
  b4.emplace_back(env, helium(env, 400.0), Environment{}, implicit(0.01, 0.0), Eigen::Vector3d(1, 0, 0));
  b4.emplace_back(env, helium(env, 400.0), Environment{}, sym, Eigen::Vector3d(3, 0, 0));
  World w4(std::move(b4), {});
  CHECK_THROWS_WITH(w4.set_body_tethers({t}), Catch::Contains("body 2 takes symplectic_euler"));
  // staggered body contact cannot take strings between bodies, either way round
  w.enable_body_contact(true);
  CHECK_THROWS_WITH(w.enable_body_contact(false), Catch::Contains("staggered"));
  std::vector<Simulation> b3;
  b3.emplace_back(env, helium(env, 400.0), Environment{}, implicit(0.01, 0.0), Eigen::Vector3d::Zero());
  b3.emplace_back(env, helium(env, 400.0), Environment{}, implicit(0.01, 0.0), Eigen::Vector3d(1, 0, 0));
  World w3(std::move(b3), {});
  w3.enable_body_contact(false);
  CHECK_THROWS_WITH(w3.set_body_tethers({t}), Catch::Contains("staggered") && Catch::Contains("\"joint\""));
}

TEST_CASE("Two balloons lifting one payload rise at its terminal speed", "[physics][tether]") {
  // Two helium balloons (no drag of their own) on strings to one payload with drag C_d A: at
  // the terminal speed the drag takes what the lift leaves, ½ C_d ρ A v² = Σ (ρ V g − m g) −
  // m_p g (from the measured volumes at the end), so v = sqrt(2 (Σ F − m_p g) / (C_d ρ A)).
  // The strings pull the balloons together: they touch (body contact) and stay apart.
  const EnvelopeModel env = test::spring_sphere(2, 3000.0, 0.004);
  Environment air;
  air.drag_coefficient = 0;
  std::vector<Simulation> bodies;
  bodies.emplace_back(env, helium(env, 400.0), air, implicit(0.01, 0.0), Eigen::Vector3d(-0.2, 0, 0));
  bodies.emplace_back(env, helium(env, 400.0), air, implicit(0.01, 0.0), Eigen::Vector3d(0.2, 0, 0));
  World w(std::move(bodies), {});
  w.enable_body_contact();
  Payload card;
  card.name = "card";
  card.mass = 0.01;
  card.drag_coefficient = 1.0;
  card.area = 0.5;
  card.position = Eigen::Vector3d(0, 0, -0.8);
  std::vector<BodyTether> strings;
  for (int b = 0; b < 2; ++b) {
    BodyTether t;
    t.a = b;
    t.vertex_a = lowest_vertex(w.body(static_cast<std::size_t>(b)).positions(), -Eigen::Vector3d::UnitZ());
    t.payload = 0;
    t.length = (w.body(static_cast<std::size_t>(b)).positions().row(t.vertex_a).transpose() - card.position).norm();
    t.stiffness = 500;
    strings.push_back(t);
  }
  w.set_body_tethers(strings, {card});
  double gap = 1e300;
  for (int n = 0; n < 250; ++n) {
    w.step();
    gap = std::min({gap, w.body(0).contact_report().min_distance, w.body(1).contact_report().min_distance});
  }
  const double g = kStandardGravity, rho = air.ambient.constant.density;
  double lift = 0;
  for (std::size_t i = 0; i < 2; ++i) {
    const Simulation& s = w.body(i);
    lift += rho * enclosed_volume(s.positions(), s.envelope().rest.F()) * g -
            (s.envelope().total_mass + s.gas().moles * s.gas().molar_mass) * g;
  }
  const double terminal = std::sqrt(2.0 * (lift - card.mass * g) / (card.drag_coefficient * rho * card.area));
  const Eigen::Vector3d v = w.payload_velocities().at(0);
  INFO("payload at " << v.z() << " m/s against " << terminal << " m/s; balloons at " << w.body(0).diagnostics().velocity.z()
                     << " and " << w.body(1).diagnostics().velocity.z() << " m/s; smallest gap " << gap << " m");
  CHECK(v.z() == Approx(terminal).epsilon(0.01));
  CHECK(w.body(0).diagnostics().velocity.z() == Approx(terminal).epsilon(0.01));
  CHECK(std::abs(v.x()) < 0.01 * v.z());  // straight up (the meshes are not mirror images: 1.5 mm/s sideways)
  CHECK(gap > 0);
  CHECK(gap < w.body(0).contact_report().distance);  // the strings pulled them together
  CHECK(w.body_tether_polylines().size() == 2);
  CHECK(w.payload_positions().at(0).z() > -0.8);  // lifted
  // a payload no string holds, or a string to a payload that is not there
  strings[1].payload = 1;
  CHECK_THROWS_WITH(w.set_body_tethers(strings, {card}), Catch::Contains("payload 1 does not exist"));
  CHECK_THROWS_WITH(w.set_body_tethers({}, {card}), Catch::Contains("payload 0 ('card')") && Catch::Contains("no string holds it"));
}
