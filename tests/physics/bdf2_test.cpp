// BDF2 (second order, on backward Euler's minimiser): its order against an analytic answer and
// by halving dt, its restarts with backward Euler, the static solver's volume at rest, and one or
// two threads.
#include <catch2/catch.hpp>
#include <cmath>
#include <iomanip>
#include <vector>

#include "balloon/geometry/icosphere.hpp"
#include "balloon/physics/equilibrium.hpp"
#include "balloon/physics/simulation.hpp"
#include "support/isolated.hpp"

using namespace balloon;

namespace {
constexpr double kAmbient = 101325.0;

EnvelopeModel party(int level, double k = 300) {
  Material m;
  m.k = k;
  return make_envelope(icosphere(level, 0.15), 0.004, m);
}

Gas fill(const EnvelopeModel& env, double times_ambient) {
  Gas g;
  g.moles = times_ambient * kAmbient * env.rest_volume / (kGasConstant * g.temperature);
  return g;
}

/// A simulation whose envelope starts at its static equilibrium shape (vertex centroid at the
/// origin), at rest.
Simulation at_equilibrium(const EnvelopeModel& env, const Gas& gas, const Environment& e,
                          const SimulationOptions& o) {
  Simulation sim(env, gas, e, o);
  Vertices X = solve_equilibrium(env, gas, kAmbient).X;
  X.rowwise() -= X.colwise().mean();
  sim.set_state(X, Vertices::Zero(X.rows(), 3));
  return sim;
}

/// Ratios of successive errors for dt halved, each checked in [lo, hi].
void check_ratios(const std::vector<double>& err, double lo, double hi, const char* what) {
  for (size_t i = 1; i < err.size(); ++i) {
    const double ratio = err[i - 1] / err[i];
    INFO(what << ": error " << err[i - 1] << " then " << err[i] << " for dt halved: ratio " << ratio);
    CHECK(ratio > lo);
    CHECK(ratio < hi);
  }
}
}  // namespace

TEST_CASE("BDF2 is second order against the analytic rise with drag, backward Euler first", "[physics][dynamics][implicit][bdf2][order]") {
  // A balloon at its static shape in constant air, released: gravity, buoyancy and drag act on
  // every vertex in proportion to its mass, so it keeps its shape and its centre rises as one
  // body, M dv/dt = F − ½ k v², F = (ρ V − M) g, k = C_d ρ π r² (r of the equal-volume sphere):
  // v = v_t tanh(t/τ), z = v_t τ ln cosh(t/τ), v_t = √(2F/k), τ = M v_t / F. The error of z at
  // 0.4 s (about 3τ) must fall 4x per halving of dt for a second-order method and 2x for a
  // first-order one.
  const EnvelopeModel env = party(2, 3000);
  const Gas gas = fill(env, 1.05);
  const double V = solve_equilibrium(env, gas, kAmbient).volume;
  const double rho = 1.225, g = 9.80665, cd = 0.47, pi = 3.14159265358979323846;
  const double r = std::cbrt(3.0 * V / (4.0 * pi));
  const double M = env.total_mass + gas.mass();
  const double F = (rho * V - M) * g;
  REQUIRE(F > 0);
  const double k = cd * rho * pi * r * r;
  const double vt = std::sqrt(2.0 * F / k), tau = M * vt / F;
  const double T = 0.4;
  const double z_exact = vt * tau * std::log(std::cosh(T / tau));
  Environment e;
  e.ambient.constant = AirState{kAmbient, 288.15, rho};
  e.drag_coefficient = cd;
  auto error = [&](Integrator in, double dt) {
    SimulationOptions o;
    o.integrator = in;
    o.dt = dt;
    o.edge_damping = 0.01;
    o.implicit_tolerance = 1e-12;
    Simulation sim = at_equilibrium(env, gas, e, o);
    const double z0 = sim.diagnostics().centroid.z();
    const long steps = std::lround(T / dt);
    for (long s = 0; s < steps; ++s) sim.step();
    return std::abs(sim.diagnostics().centroid.z() - z0 - z_exact);
  };
  INFO(std::setprecision(6) << "v_t " << vt << " m/s, tau " << tau << " s, z(T) " << z_exact << " m");
  const double dts[] = {0.4 / 25, 0.4 / 50, 0.4 / 100, 0.4 / 200};  // 16 ms to 2 ms
  for (Integrator in : {Integrator::Bdf2, Integrator::ImplicitEuler}) {
    std::vector<double> err;
    for (double dt : dts) err.push_back(error(in, dt));
    if (in == Integrator::ImplicitEuler) check_ratios(err, 1.6, 2.4, "implicit_euler");
    else check_ratios(err, 3.2, 4.8, integrator_name(in).c_str());
  }
}

TEST_CASE("BDF2 is second order on the rising, drifting, elastic balloon: x(dt) - x(dt/2) falls 4x per halving", "[physics][dynamics][implicit][bdf2][order]") {
  // The study's rising balloon (k = 300 N/m, 4 g, fill 1.02 x, wind 2 m/s, drag, edge damping)
  // on level 2, started at its static shape, through the standard atmosphere: the air thins
  // as it rises, the envelope swells, buoyancy and drag change with it (the explicit terms that
  // BDF2 extrapolates). No reference needed: for order p, x(dt) − x(dt/2) shrinks by 2^p per
  // halving. Backward Euler in the same test halves.
  const EnvelopeModel env = party(2);
  const Gas gas = fill(env, 1.02);
  Environment e;
  e.ambient.model = Ambient::Model::StandardAtmosphere;
  e.wind = Eigen::Vector3d(2.0, 0.0, 0.0);
  auto centroid_after = [&](Integrator in, double dt) {
    SimulationOptions o;
    o.integrator = in;
    o.dt = dt;
    o.edge_damping = 0.0005;
    o.implicit_tolerance = 1e-12;
    Simulation sim = at_equilibrium(env, gas, e, o);
    const long steps = std::lround(0.5 / dt);
    for (long s = 0; s < steps; ++s) sim.step();
    REQUIRE_FALSE(sim.popped());
    return Eigen::Vector3d(sim.diagnostics().centroid);
  };
  const double dts[] = {0.5 / 50, 0.5 / 100, 0.5 / 200, 0.5 / 400, 0.5 / 800};  // 10 ms to 0.63 ms
  for (Integrator in : {Integrator::Bdf2, Integrator::ImplicitEuler}) {
    std::vector<Eigen::Vector3d> x;
    for (double dt : dts) x.push_back(centroid_after(in, dt));
    std::vector<double> d;
    for (size_t i = 0; i + 1 < x.size(); ++i) d.push_back((x[i] - x[i + 1]).norm());
    if (in == Integrator::ImplicitEuler) check_ratios(d, 1.6, 2.4, "implicit_euler");
    else check_ratios(d, 3.2, 4.8, integrator_name(in).c_str());
  }
}

TEST_CASE("BDF2 starts with one backward Euler step and restarts with one after a pop and after set_state", "[physics][dynamics][implicit][bdf2][pop]") {
  const EnvelopeModel env = party(2, 350);
  SimulationOptions o;
  o.integrator = Integrator::Bdf2;
  o.dt = 2e-3;
  o.edge_damping = 0.05;
  o.inflow = 2.0;  // mol/s
  o.pop_stretch = 1.8;
  Simulation sim(env, fill(env, 1.0), test::isolated(kAmbient), o);
  sim.step();
  CHECK(sim.backward_euler_steps() == 1);
  while (!sim.popped() && sim.steps() < 5000) sim.step();
  REQUIRE(sim.popped());
  CHECK(sim.backward_euler_steps() == 1);  // an inflow changes the gas, not the trajectory
  sim.step();
  CHECK(sim.backward_euler_steps() == 2);  // the first step without gas
  sim.step();
  sim.step();
  CHECK(sim.backward_euler_steps() == 2);

  SECTION("after set_state the step is backward Euler's from that state") {
    // a second envelope, not popped: its BDF2 step after set_state must be the step a fresh
    // backward Euler simulation takes from the same state
    const Gas gas = fill(env, 1.5);
    SimulationOptions b = o;
    b.inflow = 0;
    Simulation bdf2 = at_equilibrium(env, gas, test::isolated(kAmbient), b);
    for (int s = 0; s < 5; ++s) bdf2.step();
    const Vertices X = 1.01 * bdf2.positions(), Vel = bdf2.velocities();
    bdf2.set_state(X, Vel);
    bdf2.step();
    CHECK(bdf2.backward_euler_steps() == 2);
    SimulationOptions be = b;
    be.integrator = Integrator::ImplicitEuler;
    Simulation euler(env, gas, test::isolated(kAmbient), be);
    euler.set_state(X, Vel);
    euler.step();
    const double apart = (bdf2.positions() - euler.positions()).cwiseAbs().maxCoeff();
    // and a BDF2 step that kept its history would not be: the same state, stepped by a BDF2 run
    // whose last step came from 0.99 x it
    INFO("largest coordinate difference to backward Euler's step: " << apart << " m");
    CHECK(apart < 1e-10);
    Simulation kept = at_equilibrium(env, gas, test::isolated(kAmbient), b);
    kept.set_state(0.99 * X, Vel);
    kept.step();  // backward Euler from 0.99 X; now one history step
    kept.step();  // BDF2
    CHECK(kept.backward_euler_steps() == 1);
  }
}

TEST_CASE("BDF2 settles to the static solver's volume, and one or two threads give the same run", "[physics][dynamics][implicit][bdf2][threads]") {
  const EnvelopeModel env = party(2, 350);
  const Gas gas = fill(env, 2.0);
  const EquilibriumResult eq = solve_equilibrium(env, gas, kAmbient);
  {
    const Integrator in = Integrator::Bdf2;
    SimulationOptions o;
    o.integrator = in;
    o.dt = 2e-3;
    o.edge_damping = 0.02;
    auto run = [&](int threads) {
      SimulationOptions so = o;
      so.threads = threads;
      Simulation sim(env, gas, test::isolated(kAmbient), so);
      Vertices X = eq.X;
      const Eigen::RowVector3d c = X.colwise().mean();
      X.rowwise() -= c;
      X *= 1.02;  // breathing
      X.rowwise() += c;
      sim.set_state(X, Vertices::Zero(X.rows(), 3));
      for (int s = 0; s < 400; ++s) sim.step();
      return sim;
    };
    const Simulation one = run(1);
    const double V = one.diagnostics().volume;
    INFO(integrator_name(in) << ": V " << V << ", static " << eq.volume);
    CHECK(std::abs(V / eq.volume - 1.0) < 1e-6);
    if (Simulation::threads_available()) {
      const Simulation two = run(2);
      CHECK((one.positions().array() == two.positions().array()).all());
      CHECK((one.velocities().array() == two.velocities().array()).all());
    }
  }
}
