// Barrier contact with plane colliders (contact.hpp): a balloon under a ceiling never crosses it
// and at rest presses on it with its net lift (buoyancy minus envelope and gas weight, computed
// here from the air density, the measured volume and the masses); a heavy balloon dropped on a
// floor does not tunnel at dt up to 1/30 s and its energy never grows (backward Euler's
// incremental potential is minimised, so kinetic + potential can only fall); friction: a
// spherical shell on an incline rolls at a = g sin θ / (1 + 2/3) with enough friction and slides
// at g sin θ without; the barrier's derivatives against finite differences; the refusals.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "balloon/errors.hpp"
#include "balloon/geometry/icosphere.hpp"
#include "balloon/geometry/measures.hpp"
#include "balloon/physics/simulation.hpp"
#include "balloon/physics/world.hpp"
#include "physics/barrier.hpp"

#include "support/contact_setup.hpp"

using namespace balloon;

namespace {
EnvelopeModel envelope(int level, double k, double mass) {
  return test::spring_sphere(level, k, mass);
}
Gas helium(const EnvelopeModel& env, double overpressure) {
  return test::filled(env, overpressure);
}
SimulationOptions implicit(double dt, double air_damping) {
  return test::implicit_euler(dt, air_damping);
}

Colliders plane(const Eigen::Vector3d& point, const Eigen::Vector3d& normal, double friction,
                const std::string& name) {
  Colliders c;
  PlaneCollider p;
  p.point = point;
  p.normal = normal;
  p.friction = friction;
  p.name = name;
  c.planes.push_back(p);
  return c;
}

// smallest n·(x − o) over the vertices
double gap(const Simulation& s, const PlaneCollider& p) {
  double g = 1e300;
  for (Eigen::Index i = 0; i < s.positions().rows(); ++i)
    g = std::min(g, p.normal.dot(s.positions().row(i).transpose() - p.point));
  return g;
}

}  // namespace

TEST_CASE(
    "The plane barrier's derivatives match finite differences and it vanishes smoothly at d_hat",
    "[physics][contact]") {
  const double dh = 1e-3;
  for (double d : {1e-6, 1e-5, 1e-4, 3e-4, 7e-4, 9.9e-4}) {
    const double e = 1e-7 * d;
    const double fd1 =
        (detail::plane_barrier(d + e, dh) - detail::plane_barrier(d - e, dh)) / (2 * e);
    const double fd2 =
        (detail::plane_barrier_first(d + e, dh) - detail::plane_barrier_first(d - e, dh)) / (2 * e);
    CHECK(detail::plane_barrier_first(d, dh) == Approx(fd1).epsilon(1e-6));
    CHECK(detail::plane_barrier_second(d, dh) == Approx(fd2).epsilon(1e-6));
    CHECK(detail::plane_barrier_first(d, dh) < 0);   // pushes away
    CHECK(detail::plane_barrier_second(d, dh) > 0);  // convex
  }
  CHECK(detail::plane_barrier(dh, dh) == 0);
  CHECK(std::abs(detail::plane_barrier_first(dh * (1 - 1e-9), dh)) < 1e-15);
  CHECK(std::isinf(detail::plane_barrier(0.0, dh)));
  CHECK(detail::plane_barrier(1e-12, dh) > detail::plane_barrier(1e-9, dh));
  // friction's smoothed |y|: f0' = f1, continuous at eps
  const double eps = 1e-4;
  for (double y : {1e-6, 3e-5, 9e-5}) {
    const double e = 1e-7 * eps;
    CHECK(detail::friction_f1(y, eps) ==
          Approx((detail::friction_f0(y + e, eps) - detail::friction_f0(y - e, eps)) / (2 * e))
              .epsilon(1e-6));
  }
  CHECK(detail::friction_f0(eps, eps) == Approx(eps).epsilon(1e-15));
  CHECK(detail::friction_f1(eps, eps) == Approx(1.0).epsilon(1e-15));
}

TEST_CASE("A balloon under a ceiling never crosses it and at rest presses on it with its net lift",
          "[physics][contact]") {
  for (double dt : {0.05, 0.01}) {
    const EnvelopeModel env = envelope(2, 300.0, 0.004);
    Environment air;  // constant air, gravity and buoyancy, no wind
    air.drag_coefficient = 0.47;
    Simulation s(env, helium(env, 400.0), air, implicit(dt, 2.0), Eigen::Vector3d::Zero());
    const Colliders c =
        plane(Eigen::Vector3d(0, 0, 0.3), Eigen::Vector3d(0, 0, -1), 0.3, "ceiling");
    s.set_colliders(c);
    double smallest = 1e300;
    const int steps = static_cast<int>(std::lround(4.0 / dt));
    for (int n = 0; n < steps; ++n) {
      s.step();
      smallest = std::min(smallest, gap(s, c.planes[0]));
      REQUIRE(smallest > 0);  // no vertex at or above the ceiling, ever
    }
    const ContactReport& r = s.contact_report();
    CHECK(r.min_distance == Approx(smallest).epsilon(1e-12));
    CHECK(r.active > 0);
    const Diagnostics d = s.diagnostics();
    REQUIRE(d.velocity.norm() < 1e-4);  // settled
    // net lift from independent quantities: ρ_air g V(measured) − (m_envelope + n M) g
    const double V = enclosed_volume(s.positions(), env.rest.F());
    const double g = kStandardGravity;
    const double lift = air.ambient.constant.density * V * g -
                        (env.total_mass + s.gas().moles * s.gas().molar_mass) * g;
    REQUIRE(lift > 0.05);
    INFO("dt " << dt << ": contact force " << r.force[0].transpose() << " N, net lift " << lift
               << " N");
    CHECK(-r.force[0].z() == Approx(lift).epsilon(0.01));
    CHECK(std::abs(r.force[0].x()) < 1e-3 * lift);
    CHECK(std::abs(r.force[0].y()) < 1e-3 * lift);
    CHECK(d.centroid.z() > 0.1);  // it rose to the ceiling (its top was 0.15 m below it)
  }
}

TEST_CASE(
    "A heavy balloon dropped on a floor does not tunnel at dt up to 1/30 s and its energy never "
    "grows",
    "[physics][contact]") {
  for (double dt : {1.0 / 30, 1.0 / 120}) {
    const EnvelopeModel env = envelope(2, 2000.0, 0.5);
    Environment air;
    air.buoyancy = false;
    air.drag_coefficient = 0;
    Simulation s(env, helium(env, 2000.0), air, implicit(dt, 0.0), Eigen::Vector3d(0, 0, 1.0));
    const Colliders c = plane(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), 0.5, "floor");
    s.set_colliders(c);
    double e_prev = s.diagnostics().energy;
    const double scale = 0.5 * kStandardGravity * 1.0;  // m g h of the drop, J
    double worst_growth = -1e300, lowest = 1e300;
    bool touched = false;
    const int steps = static_cast<int>(std::lround(1.5 / dt));
    for (int n = 0; n < steps; ++n) {
      s.step();
      const double g = gap(s, c.planes[0]);
      REQUIRE(g > 0);  // never through the floor
      lowest = std::min(lowest, g);
      touched = touched || s.contact_report().active > 0;
      const double e = s.diagnostics().energy;
      worst_growth = std::max(worst_growth, e - e_prev);
      e_prev = e;
    }
    INFO("dt " << dt << ": largest energy growth in a step " << worst_growth << " J of " << scale);
    CHECK(touched);
    CHECK(lowest < s.contact_report().distance);
    CHECK(worst_growth <= 1e-7 * scale);
  }
}

TEST_CASE("Contact is refused with an explicit integrator and a start behind a plane",
          "[physics][contact]") {
  const EnvelopeModel env = envelope(1, 300.0, 0.004);
  SimulationOptions o;
  o.integrator = Integrator::SymplecticEuler;
  Simulation s(env, helium(env, 400.0), Environment{}, o, Eigen::Vector3d::Zero());
  const Colliders floor = plane(Eigen::Vector3d(0, 0, -1), Eigen::Vector3d::UnitZ(), 0.0, "floor");
  CHECK_THROWS_WITH(s.set_colliders(floor), Catch::Contains("implicit_euler"));
  Simulation t(env, helium(env, 400.0), Environment{}, implicit(0.01, 0.0),
               Eigen::Vector3d::Zero());
  CHECK_THROWS_WITH(
      t.set_colliders(plane(Eigen::Vector3d(0, 0, 0.1), Eigen::Vector3d::UnitZ(), 0.0, "floor")),
      Catch::Contains("wrong side of collider 0 ('floor')"));
  CHECK_THROWS_WITH(
      t.set_colliders(plane(Eigen::Vector3d(0, 0, -1), Eigen::Vector3d::Zero(), 0.0, "floor")),
      Catch::Contains("normal"));
  CHECK_THROWS_WITH(
      t.set_colliders(plane(Eigen::Vector3d(0, 0, -1), Eigen::Vector3d::UnitZ(), -0.5, "floor")),
      Catch::Contains("friction"));
  CHECK_NOTHROW(t.set_colliders(floor));
  t.step();
  CHECK(t.contact_report().force.size() == 1);
}

TEST_CASE(
    "A stiff spherical shell on an incline rolls at g sin(theta) times 3/5 with friction and "
    "slides at g sin(theta) without",
    "[physics][contact]") {
  // The incline is the floor z = 0 with gravity tilted by theta. A thin shell rolling without
  // slipping has I = (2/3) M R^2 (exactly, for vertex masses of icosahedral symmetry on a
  // sphere), so a = g sin(theta) / (1 + 2/3); it needs mu >= 0.4 tan(theta). Without friction
  // nothing turns it: a = g sin(theta). The acceleration is taken from the centroid's velocity
  // between 0.2 and 0.5 s (after the shell has settled onto the plane). A polyhedron rolls
  // over its vertices and loses energy at each: measured 4.0% slow at level 2, 2.5% at level 3,
  // 0.75% at level 4 (the smooth sphere's law is the limit), so levels 2 and 3 are asserted to
  // approach it in order; the same shell on a box's top (a mesh collider) slides and rolls as on
  // the plane.
  const double theta = 20.0 * 3.14159265358979323846 / 180.0;
  auto acceleration = [&](int level, double mu) {
    const EnvelopeModel env = envelope(level, 20000.0, 0.5);
    Environment air;
    air.buoyancy = false;
    air.drag_coefficient = 0;
    air.gravity = kStandardGravity * Eigen::Vector3d(std::sin(theta), 0, -std::cos(theta));
    const double radius = env.rest.V().row(0).norm();
    Simulation s(env, helium(env, 20000.0), air, implicit(1e-3, 0.0),
                 Eigen::Vector3d(0, 0, radius + 2e-4));
    s.set_colliders(plane(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), mu, "incline"));
    double v1 = 0;
    for (int n = 1; n <= 500; ++n) {
      s.step();
      REQUIRE(gap(s, PlaneCollider{}) > 0);
      if (n == 200) v1 = s.diagnostics().velocity.x();
    }
    return (s.diagnostics().velocity.x() - v1) / 0.3;
  };
  const double slide = kStandardGravity * std::sin(theta), roll = 0.6 * slide;
  CHECK(acceleration(2, 0.0) == Approx(slide).epsilon(1e-3));
  // the same on a mesh: the top of a box (two triangles, z = 0), touched through point–triangle
  // pairs and their friction (closest-point weights), against the same laws
  auto on_mesh = [&](double mu) {
    const EnvelopeModel env = envelope(2, 20000.0, 0.5);
    Environment air;
    air.buoyancy = false;
    air.drag_coefficient = 0;
    air.gravity = kStandardGravity * Eigen::Vector3d(std::sin(theta), 0, -std::cos(theta));
    const double radius = env.rest.V().row(0).norm();
    Simulation s(env, helium(env, 20000.0), air, implicit(1e-3, 0.0), Eigen::Vector3d(0, 0, radius + 2e-4));
    Colliders c;
    MeshCollider top;
    top.name = "slab";
    top.V.resize(4, 3);
    top.V << -5, -5, 0, 5, -5, 0, 5, 5, 0, -5, 5, 0;
    top.F.resize(2, 3);
    top.F << 0, 1, 2, 0, 2, 3;
    top.friction = mu;
    c.meshes.push_back(top);
    c.options.self = false;
    s.set_colliders(c);
    double v1 = 0;
    for (int n = 1; n <= 500; ++n) {
      s.step();
      REQUIRE(s.contact_report().min_distance > 0);
      if (n == 200) v1 = s.diagnostics().velocity.x();
    }
    return (s.diagnostics().velocity.x() - v1) / 0.3;
  };
  CHECK(on_mesh(0.0) == Approx(slide).epsilon(1e-3));
  const double a2_mesh = on_mesh(0.8);
  const double a2 = acceleration(2, 0.8), a3 = acceleration(3, 0.8);
  INFO("rolling: level 2 " << a2 << ", level 3 " << a3 << " m/s^2, the smooth shell " << roll);
  CHECK(a2 == Approx(roll).epsilon(0.05));
  // the mesh's pairs and the plane give the same rolling (measured 0.55% apart)
  CHECK(a2_mesh == Approx(a2).epsilon(0.01));
  CHECK(a3 == Approx(roll).epsilon(0.03));
  CHECK(std::abs(a3 - roll) < std::abs(a2 - roll));
  CHECK(a3 < 0.7 * slide);  // it rolls: far from sliding
}

TEST_CASE("Bodies touch only under an implicit integrator and must start apart",
          "[physics][contact]") {
  const EnvelopeModel env = envelope(1, 300.0, 0.004);
  auto world = [&](Integrator integrator, double gap) {
    SimulationOptions o = implicit(0.01, 0.0);
    o.integrator = integrator;
    std::vector<Simulation> b;
    b.emplace_back(env, helium(env, 400.0), Environment{}, o, Eigen::Vector3d(0, 0, 0));
    b.emplace_back(env, helium(env, 400.0), Environment{}, o, Eigen::Vector3d(0.3 + gap, 0, 0));
    return World(std::move(b), {});
  };
  World explicit_world = world(Integrator::SymplecticEuler, 0.1);
  CHECK_THROWS_WITH(explicit_world.enable_body_contact(),
                    Catch::Contains("body 0") && Catch::Contains("implicit_euler"));
  World overlapping = world(Integrator::ImplicitEuler, -0.05);
  CHECK_THROWS_WITH(overlapping.enable_body_contact(),
                    Catch::Contains("starts intersecting another body"));
  World apart = world(Integrator::ImplicitEuler, 0.1);
  CHECK_NOTHROW(apart.enable_body_contact());
  CHECK(apart.body_contact());
  apart.step();
}

TEST_CASE("Two balloons colliding head-on without gravity stay apart and share their momentum", "[physics][contact]") {
  // Without gravity the barrier's default stiffness still takes the weight at standard gravity
  // (a stiffness from zero weight let the gap shrink to nothing and Newton fail in the collision).
  // Balloon A at 1 m/s into balloon B at rest, both solved as one implicit step (joint_step.hpp):
  // no step throws, no gap closes, and nothing but the barrier between them acts, so their joint
  // momentum is kept to the Newton tolerance (a conservation law, independent of the barrier's
  // form), A slows and B is pushed off along +x. The control: staggered (each body against the
  // other as it stands) A rebounds as from a wall and the momentum is not kept.
  const EnvelopeModel env = envelope(2, 300.0, 0.004);
  Environment space;
  space.gravity.setZero();
  space.buoyancy = false;
  space.drag_coefficient = 0;
  auto collide = [&](bool joint, double* drift, double* gap, Eigen::Vector3d* p0) {
    std::vector<Simulation> b;
    b.emplace_back(env, helium(env, 400.0), space, implicit(0.005, 0.0), Eigen::Vector3d(-0.2, 0, 0));
    b.emplace_back(env, helium(env, 400.0), space, implicit(0.005, 0.0), Eigen::Vector3d(0.2, 0, 0));
    Vertices v = Vertices::Zero(env.rest.num_vertices(), 3);
    v.col(0).setConstant(1.0);
    b[0].set_state(b[0].positions(), v);
    World w(std::move(b), {});
    w.enable_body_contact(joint);
    auto momentum = [&] { return Eigen::Vector3d(w.body(0).diagnostics().momentum + w.body(1).diagnostics().momentum); };
    *p0 = momentum();
    *gap = 1e300;
    *drift = 0;
    for (int n = 0; n < 120; ++n) {
      REQUIRE_NOTHROW(w.step());
      *gap = std::min({*gap, w.body(0).contact_report().min_distance, w.body(1).contact_report().min_distance});
      *drift = std::max(*drift, (momentum() - *p0).norm());
    }
    return w;
  };
  double drift = 0, gap = 0;
  Eigen::Vector3d p0;
  const World w = collide(true, &drift, &gap, &p0);
  REQUIRE(p0.x() > 0);
  INFO("momentum " << p0.transpose() << " kg m/s at the start, largest drift " << drift
                   << "; A " << w.body(0).diagnostics().velocity.x() << " m/s, B "
                   << w.body(1).diagnostics().velocity.x() << " m/s at the end");
  CHECK(gap > 0);
  CHECK(gap < w.body(0).contact_report().distance);  // they met
  CHECK(drift < 1e-6 * p0.norm());  // measured 4e-8 of it
  CHECK(w.body(0).diagnostics().velocity.x() < 0.5);  // A no longer runs on at 1 m/s
  CHECK(w.body(1).diagnostics().velocity.x() > 0.3);  // B took A's momentum
  CHECK(w.body(0).diagnostics().centroid.x() < w.body(1).diagnostics().centroid.x());
  double staggered_drift = 0, staggered_gap = 0;
  const World s = collide(false, &staggered_drift, &staggered_gap, &p0);
  INFO("staggered: largest drift " << staggered_drift << " kg m/s; A " << s.body(0).diagnostics().velocity.x()
                                   << " m/s, B " << s.body(1).diagnostics().velocity.x() << " m/s");
  CHECK(staggered_gap > 0);                      // apart all the same
  CHECK(staggered_drift > 0.5 * p0.norm());      // but the momentum is lost
  CHECK(s.body(0).diagnostics().velocity.x() < 0);  // A rebounds as from a wall
}
