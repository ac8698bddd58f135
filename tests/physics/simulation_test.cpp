#include "balloon/physics/simulation.hpp"

#include <catch2/catch.hpp>
#include <iomanip>
#include <cmath>
#include <iostream>
#include <vector>

#include "balloon/errors.hpp"
#include "balloon/geometry/icosphere.hpp"
#include "balloon/geometry/measures.hpp"
#include "balloon/physics/equilibrium.hpp"
#include "physics/forces.hpp"
#include "balloon/physics/potential.hpp"

#include "support/isolated.hpp"

using namespace balloon;

namespace {
constexpr double kAmbient = 101325.0;

EnvelopeModel balloon_model(int level, double k, double mass = 0.003) {
  Material m;
  m.k = k;
  return make_envelope(icosphere(level, 0.15), mass, m);
}

Gas fill(const EnvelopeModel& env, double times_ambient) {
  Gas g;
  g.temperature = 293.15;
  g.moles = times_ambient * kAmbient * env.rest_volume / (kGasConstant * g.temperature);
  return g;
}

Environment isolated() { return test::isolated(kAmbient); }

/// A simulation started at the static equilibrium, breathing: every vertex pushed out by 2%.
Simulation breathing(const EnvelopeModel& env, const Gas& gas, const SimulationOptions& o,
                     double* equilibrium_energy = nullptr, double* limit = nullptr) {
  const EquilibriumResult eq = solve_equilibrium(env, gas, kAmbient);
  Simulation sim(env, gas, isolated(), o);
  const Eigen::RowVector3d c = eq.X.colwise().mean();
  Vertices X = eq.X;
  X.rowwise() -= c;
  X *= 1.02;
  X.rowwise() += c;
  sim.set_state(X, Vertices::Zero(X.rows(), 3));
  if (equilibrium_energy) *equilibrium_energy = Potential(env, &gas, kAmbient).energy(eq.X);
  if (limit) *limit = sim.stability_limit();
  return sim;
}
}  // namespace

// Symplectic Euler conserves a shadow energy; the true energy oscillates around it by about
// h ω / 2 of the oscillation energy (ω of the excited mode; here the gas-stiffened breathing mode
// is the stiffest). So 1% needs h ω below 0.02, i.e. dt below 0.01 × (2/ω_max); at 0.5 × the limit the
// same run is stable but swings by ~50%. Measured: 1.03% at 0.01 × the limit, so the test runs at
// 0.005 ×. What must not happen is drift: the error stays bounded.
TEST_CASE("Undamped symplectic Euler below the stability limit conserves energy to 1% over 1e4 steps", "[physics][dynamics]") {
  const EnvelopeModel env = balloon_model(2, 350);
  const Gas gas = fill(env, 2.0);
  double U_eq = 0, limit = 0;
  SimulationOptions o;
  o.integrator = Integrator::SymplecticEuler;
  breathing(env, gas, o, &U_eq, &limit);
  o.dt = 0.005 * limit;
  Simulation sim = breathing(env, gas, o);
  const double E0 = sim.diagnostics().energy;
  const double available = E0 - U_eq;  // the energy that sloshes between springs, gas and motion
  REQUIRE(available > 0);
  double worst = 0, worst_first = 0, worst_last = 0, max_kinetic = 0;
  for (int s = 0; s < 10000; ++s) {
    sim.step();
    const Diagnostics d = sim.diagnostics();
    const double err = std::abs(d.energy - E0);
    worst = std::max(worst, err);
    if (s < 2000) worst_first = std::max(worst_first, err);
    if (s >= 8000) worst_last = std::max(worst_last, err);
    max_kinetic = std::max(max_kinetic, d.kinetic);
  }
  INFO("limit " << limit << " s, dt " << o.dt << " s, worst |E - E0| " << worst << " J of " << available
                << " J; first fifth " << worst_first << ", last fifth " << worst_last);
  CHECK(max_kinetic > 0.5 * available);  // it really oscillated
  CHECK(worst < 0.01 * available);
  CHECK(worst_last < 1.5 * worst_first);  // bounded, no drift
}

TEST_CASE("Undamped explicit Euler gains energy at every dt", "[physics][dynamics]") {
  const EnvelopeModel env = balloon_model(2, 350);
  const Gas gas = fill(env, 2.0);
  double U_eq = 0, limit = 0;
  SimulationOptions o;
  o.integrator = Integrator::ExplicitEuler;
  breathing(env, gas, o, &U_eq, &limit);
  for (double fraction : {0.5, 0.2, 0.1, 0.05, 0.02}) {
    o.dt = fraction * limit;
    Simulation sim = breathing(env, gas, o);
    const double E0 = sim.diagnostics().energy;
    // Sample every few steps over a short, equal simulated time (explicit Euler's growth
    // eventually becomes a divergence; before that it is a steady gain).
    const int steps = static_cast<int>(std::ceil(2.0 * limit / o.dt));
    double last = E0;
    int rises = 0;
    for (int s = 0; s < steps; ++s) {
      sim.step();
      const double E = sim.diagnostics().energy;
      rises += E > last;
      last = E;
    }
    INFO("dt = " << fraction << " x limit: E0 " << E0 << ", after " << steps << " steps " << last);
    CHECK(last > E0);
    CHECK(rises == steps);  // it gains at every single step
  }
}

// (The pressure is computed as n R T / V, so a check of p V = n R T would hold by construction:
// the gas law is checked where it acts, in the static solver's fixtures and energy conservation.)
TEST_CASE("With no external force, momentum stays zero", "[physics][dynamics]") {
  const EnvelopeModel env = balloon_model(2, 350);
  const Gas gas = fill(env, 3.0);
  SimulationOptions o;
  o.integrator = Integrator::SymplecticEuler;
  double limit = 0;
  breathing(env, gas, o, nullptr, &limit);
  o.dt = 0.1 * limit;
  o.edge_damping = 0.002;
  Simulation sim = breathing(env, gas, o);
  double worst_p = 0, scale_p = 0;
  for (int s = 0; s < 3000; ++s) {
    sim.step();
    const Diagnostics d = sim.diagnostics();
    double mv = 0;  // Σ m |v|, the scale of momentum rounding
    for (Eigen::Index i = 0; i < sim.velocities().rows(); ++i)
      mv += (env.mass(i) + gas.mass() * env.weight(i)) * sim.velocities().row(i).norm();
    worst_p = std::max(worst_p, d.momentum.norm());
    scale_p = std::max(scale_p, mv);
  }
  INFO("worst |momentum| " << worst_p << " against sum m|v| " << scale_p);
  CHECK(scale_p > 0);
  CHECK(worst_p < 1e-12 * scale_p);
}

TEST_CASE("A damped dynamic run settles to the static equilibrium volume within 1e-6", "[physics][dynamics]") {
  const EnvelopeModel env = balloon_model(2, 350);
  const Gas gas = fill(env, 2.0);
  const EquilibriumResult eq = solve_equilibrium(env, gas, kAmbient);
  SECTION("implicit Euler") {
    SimulationOptions o;
    o.integrator = Integrator::ImplicitEuler;
    o.dt = 2e-3;
    o.edge_damping = 0.02;
    Simulation sim = breathing(env, gas, o);
    for (int s = 0; s < 400; ++s) sim.step();
    const double V = sim.diagnostics().volume;
    INFO("implicit: V " << V << ", static " << eq.volume);
    CHECK(std::abs(V / eq.volume - 1.0) < 1e-6);
  }
  SECTION("symplectic Euler with damping") {
    SimulationOptions o;
    o.integrator = Integrator::SymplecticEuler;
    double limit = 0;
    breathing(env, gas, o, nullptr, &limit);
    o.dt = 0.5 * limit;
    o.edge_damping = 0.002;  // explicit damping must stay well below m / h
    o.air_damping = 30;
    Simulation sim = breathing(env, gas, o);
    const int steps = static_cast<int>(2.0 / o.dt);
    for (int s = 0; s < steps; ++s) sim.step();
    const double V = sim.diagnostics().volume;
    INFO("symplectic: V " << V << ", static " << eq.volume << " after " << steps << " steps");
    CHECK(std::abs(V / eq.volume - 1.0) < 1e-6);
  }
}

TEST_CASE("A stiff balloon released in still air reaches the analytic terminal velocity", "[physics][dynamics]") {
  // Helium in a stiff envelope: lift (ρ V − m) g balances drag ½ C_d ρ v² π r². Gravity, buoyancy
  // and drag act on every vertex in proportion to its mass, so the rising balloon keeps its static
  // shape: V and r come from the static solver, the rest from the formula written out here.
  const EnvelopeModel env = balloon_model(2, 20000, 0.004);
  Gas gas = fill(env, 1.05);
  gas.molar_mass = 0.0040026;
  const double V = solve_equilibrium(env, gas, kAmbient).volume;
  const double rho = 1.225, g = 9.80665, cd = 0.47, pi = 3.14159265358979323846;
  const double r = std::cbrt(3.0 * V / (4.0 * pi));
  const double lift = (rho * V - env.total_mass - gas.moles * 0.0040026) * g;
  REQUIRE(lift > 0);
  const double v_terminal = std::sqrt(2.0 * lift / (cd * rho * pi * r * r));
  Environment e;
  e.ambient.constant = AirState{kAmbient, 288.15, rho};
  e.drag_coefficient = cd;
  SimulationOptions o;
  o.integrator = Integrator::ImplicitEuler;
  o.dt = 2e-3;
  o.edge_damping = 0.1;
  Simulation sim(env, gas, e, o);
  for (int s = 0; s < 3000; ++s) sim.step();  // 6 s: many time constants (τ = v_t / g ≈ 0.2 s)
  const Diagnostics d = sim.diagnostics();
  INFO(std::setprecision(9) << "terminal velocity: simulated " << d.velocity.z() << " m/s, analytic "
                            << v_terminal << " m/s; volume " << d.volume << ", static " << V);
  // measured: agreement to 2e-8 (the run's volume matches the static one to 1e-8)
  CHECK(d.velocity.z() == Approx(v_terminal).epsilon(1e-6));
  CHECK(std::abs(d.velocity.x()) < 1e-6);
}

namespace {
/// The largest L/L0 over the edges, and its edge, computed here from positions.
double largest_stretch(const EnvelopeModel& env, const Vertices& X, int* edge = nullptr) {
  const Edges& E = env.rest.edges();
  double best = 0;
  for (int e = 0; e < E.rows(); ++e) {
    const double s = (X.row(E(e, 1)) - X.row(E(e, 0))).norm() / env.rest.rest_lengths()(e);
    if (s > best) {
      best = s;
      if (edge) *edge = e;
    }
  }
  return best;
}

/// Implicit Euler at dt 2 ms, filled at 2 mol/s until some edge passes L/L0 = 1.8.
SimulationOptions inflow_until_pop(double air_damping) {
  SimulationOptions o;
  o.integrator = Integrator::ImplicitEuler;
  o.dt = 2e-3;
  o.edge_damping = 0.05;
  o.air_damping = air_damping;
  o.inflow = 2.0;  // mol/s
  o.pop_stretch = 1.8;
  return o;
}
}  // namespace

TEST_CASE("An inflow run pops at the most stretched edge, the first step past pop_stretch", "[physics][dynamics][pop]") {
  const EnvelopeModel env = balloon_model(2, 350);
  const SimulationOptions o = inflow_until_pop(0.0);
  Simulation sim(env, fill(env, 1.0), isolated(), o);
  int steps = 0;
  double stretch_before = 0;  // the largest stretch after the step before the pop
  while (!sim.popped() && steps < 5000) {
    stretch_before = largest_stretch(env, sim.positions());
    sim.step();
    ++steps;
  }
  REQUIRE(sim.popped());
  const PopEvent& ev = *sim.pop_event();
  int best = -1;
  const double best_stretch = largest_stretch(env, sim.positions(), &best);
  const Edges& E = env.rest.edges();
  // The pop edge is the most stretched one, up to rounding: on this symmetric icosphere several
  // edges tie to the last digits, and L > best·L0 (the survey's test) and L/L0 > best (this one)
  // may round a tie either way.
  const double pop_edge_stretch =
      (sim.positions().row(E(ev.edge, 1)) - sim.positions().row(E(ev.edge, 0))).norm() / env.rest.rest_lengths()(ev.edge);
  INFO(std::setprecision(17) << "pop edge " << ev.edge << " at " << pop_edge_stretch << "; the largest: edge " << best
                             << " at " << best_stretch << "; before the pop step " << stretch_before);
  CHECK(pop_edge_stretch >= best_stretch * (1.0 - 1e-12));
  CHECK(ev.stretch == Approx(best_stretch).epsilon(1e-12));
  CHECK(ev.strain == Approx(best_stretch - 1.0).epsilon(1e-12));
  // it popped on the first step that passed 1.8: before it, no edge had
  CHECK(best_stretch > 1.8);
  CHECK(stretch_before <= 1.8);
  CHECK(ev.time == Approx(steps * o.dt).epsilon(1e-12));
  const Eigen::Vector3d mid = 0.5 * (sim.positions().row(E(ev.edge, 0)) + sim.positions().row(E(ev.edge, 1))).transpose();
  CHECK((ev.position - mid).norm() < 1e-12);
}

TEST_CASE("After a pop the gas pushes no more: a damped envelope relaxes to its rest shape", "[physics][dynamics][pop]") {
  // With the gas force gone only the springs act, so the damped envelope comes back to its rest
  // lengths, stretched nowhere, and encloses at most its rest volume (it may crumple: a spring
  // net without gas has slack shapes too); had the gas kept pushing, it would stay inflated.
  const EnvelopeModel env = balloon_model(2, 350);
  Simulation sim(env, fill(env, 1.0), isolated(), inflow_until_pop(20.0));
  for (int s = 0; s < 5000 && !sim.popped(); ++s) sim.step();
  REQUIRE(sim.popped());
  const double V_pop = enclosed_volume(sim.positions(), env.rest.F());
  for (int s = 0; s < 2000; ++s) sim.step();  // 4 s: many damping times (1 / c_air = 0.05 s)
  const double V = enclosed_volume(sim.positions(), env.rest.F());
  const double stretch = largest_stretch(env, sim.positions());
  INFO("volume at the pop " << V_pop << ", 4 s later " << V << ", rest " << env.rest_volume << "; largest stretch "
                            << stretch);
  CHECK(V_pop > 4.0 * env.rest_volume);
  CHECK(V < 1.001 * env.rest_volume);
  CHECK(stretch < 1.001);
}

TEST_CASE("Explicit Euler at 10x its stability limit stops with the divergence message", "[physics][dynamics]") {
  const EnvelopeModel env = balloon_model(2, 350);
  const Gas gas = fill(env, 2.0);
  double limit = 0;
  SimulationOptions o;
  o.integrator = Integrator::ExplicitEuler;
  breathing(env, gas, o, nullptr, &limit);
  o.dt = 10 * limit;
  Simulation sim = breathing(env, gas, o);
  std::string message;
  try {
    for (int s = 0; s < 100000; ++s) sim.step();
  } catch (const SolverDiverged& e) {
    message = e.what();
  }
  INFO(message);
  CHECK_THAT(message, Catch::Contains("explicit_euler diverged") && Catch::Contains("stability limit") &&
                          Catch::Contains("implicit_euler"));
  CHECK(all_finite(sim.positions()));
  CHECK(all_finite(sim.velocities()));
  CHECK_FALSE(sim.popped());  // an explosion is not a pop
}

TEST_CASE("Simulation rejects non-physical options", "[physics][dynamics]") {
  const EnvelopeModel env = balloon_model(1, 350);
  const Gas gas = fill(env, 2.0);
  SimulationOptions o;
  o.dt = 0;
  CHECK_THROWS_AS(Simulation(env, gas, isolated(), o), InvalidInput);
  o = {};
  o.pop_stretch = 1.0;
  CHECK_THROWS_WITH(Simulation(env, gas, isolated(), o), Catch::Contains("pop_stretch"));
  o = {};
  o.substeps = 0;
  CHECK_THROWS_AS(Simulation(env, gas, isolated(), o), InvalidInput);
  Gas adiabatic = gas;
  adiabatic.law = Gas::Law::Adiabatic;
  o = {};
  o.inflow = 1;
  CHECK_THROWS_WITH(Simulation(env, adiabatic, isolated(), o), Catch::Contains("isothermal"));
}

namespace {
/// Resident set size now, bytes (/proc/self/statm: pages).
long resident_bytes() {
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  long size = 0, resident = 0;
  if (f) {
    if (std::fscanf(f, "%ld %ld", &size, &resident) != 2) resident = 0;
    std::fclose(f);
  }
  return resident * 4096;
}
}  // namespace

TEST_CASE("Memory stays bounded over a long run: no growth per step", "[physics][dynamics][memory]") {
  const EnvelopeModel env = balloon_model(4, 300);
  Gas gas = fill(env, 1.0);
  SimulationOptions o;
  o.integrator = Integrator::SymplecticEuler;
  o.dt = 2e-6;
  o.inflow = 0.05;
  o.edge_damping = 0.0005;
  Simulation sim(env, gas, isolated(), o);
  for (int s = 0; s < 500; ++s) sim.step();  // warm up: every buffer at its size
  const long before = resident_bytes();
  for (int s = 0; s < 5000; ++s) sim.step();
  const long after = resident_bytes();
  INFO("resident before " << before / 1024 << " KiB, after 5000 more steps " << after / 1024 << " KiB");
  CHECK(before > 0);
  CHECK(after - before < 512 * 1024);  // a leak of even 100 bytes per step would show
}

TEST_CASE("The explicit integrators' fused passes apply -grad U, and one or two threads give the same run", "[physics][dynamics][threads]") {
  const EnvelopeModel env = balloon_model(3, 300.0);
  const Gas gas = fill(env, 2.0);
  const EquilibriumResult eq = solve_equilibrium(env, gas, kAmbient);
  Vertices X0 = 1.02 * eq.X;  // off equilibrium, so every vertex feels a net force
  SECTION("first step from rest: m (v1 - v0) / h = -grad U from the potential's own gradient") {
    Vertices G = Vertices::Zero(X0.rows(), 3);
    Potential(env, &gas, kAmbient).gradient(X0, G);
    for (Integrator method : {Integrator::ExplicitEuler, Integrator::SymplecticEuler}) {
      SimulationOptions o;
      o.integrator = method;
      o.dt = 1e-7;
      o.edge_damping = 0.01;  // no effect from rest
      Simulation sim(env, gas, isolated(), o);
      sim.set_state(X0, Vertices::Zero(X0.rows(), 3));
      sim.step();
      const double gas_mass = gas.mass();
      double worst = 0;
      for (Eigen::Index i = 0; i < X0.rows(); ++i) {
        const double m = env.mass(i) + gas_mass * env.weight(i);
        const Eigen::RowVector3d f = m * sim.velocities().row(i) / o.dt;
        worst = std::max(worst, (f + G.row(i)).norm() / G.row(i).norm());
      }
      INFO(integrator_name(method) << ": worst relative force difference " << worst);
      CHECK(worst < 1e-9);
    }
  }
  // One run of `steps` steps from X0 with wind, edge and air damping, on 1 and on 2 threads:
  // the final positions and Newton iteration counts.
  struct Runs {
    Vertices out[2];
    int newton[2] = {0, 0};
  };
  auto on_one_and_two_threads = [&](Integrator method, double dt, int steps) {
    Environment e;
    e.wind = Eigen::Vector3d(2.0, 0.5, 0.0);
    Runs r;
    for (int threads : {1, 2}) {
      SimulationOptions o;
      o.integrator = method;
      o.dt = dt;
      o.edge_damping = 0.0005;
      o.air_damping = 0.1;
      o.threads = threads;
      Simulation sim(env, gas, e, o);
      sim.set_state(X0, Vertices::Zero(X0.rows(), 3));
      for (int s = 0; s < steps; ++s) sim.step();
      r.out[threads - 1] = sim.positions();
      r.newton[threads - 1] = sim.implicit_newton_iterations();
    }
    return r;
  };
  SECTION("two threads reproduce one thread bit for bit, with gravity, drag, wind and damping") {
    if (!Simulation::threads_available())
      WARN("built without OpenMP: both runs below are serial, so this section only checks the fixed halves");
    for (Integrator method : {Integrator::ExplicitEuler, Integrator::SymplecticEuler, Integrator::VelocityVerlet}) {
      const Runs r = on_one_and_two_threads(method, 2e-6, 300);
      INFO(integrator_name(method));
      CHECK((r.out[0] - r.out[1]).cwiseAbs().maxCoeff() == 0.0);
      CHECK((r.out[0] - X0).cwiseAbs().maxCoeff() > 0.0);  // it moved
    }
  }
  SECTION("implicit Euler: two threads reproduce one thread bit for bit (Newton's passes in fixed halves)") {
    const Runs r = on_one_and_two_threads(Integrator::ImplicitEuler, 2e-3, 25);
    CHECK(r.newton[0] == r.newton[1]);
    CHECK(r.newton[0] > 25);  // Newton did work on every step
    CHECK((r.out[0] - r.out[1]).cwiseAbs().maxCoeff() == 0.0);
    CHECK((r.out[0] - X0).cwiseAbs().maxCoeff() > 0.0);
  }
}

// Air damping and drag are implicit in the backward Euler step: with damping times far below dt
// the step stays stable and follows backward Euler's own recurrence for the centre of mass
// (springs, edge damping and the gas move no mass centre, so it is exact up to the solver's
// tolerance): v⁺ = v / (1 + h c_air) for air damping, and for drag in still air on a balloon of
// mass M moving sideways, u⁺ + h a |u⁺| u⁺ = u with a = C_d ρ A / (2 M), i.e.
// u⁺ = (√(1 + 4 h a u) − 1) / (2 h a). An explicit treatment at these dt would multiply the
// velocity by 1 − h c_air = −99 per step, or by 1 − h a u ≈ −23 at the first drag step.
TEST_CASE("Air damping far stiffer than dt: implicit Euler follows v / (1 + h c) and stays stable", "[physics][dynamics][implicit]") {
  const EnvelopeModel env = balloon_model(2, 350);
  const Gas gas = fill(env, 1.3);
  SimulationOptions o;
  o.integrator = Integrator::ImplicitEuler;
  o.dt = 0.01;
  o.air_damping = 1e4;  // 1/s: a damping time of 1e-4 s, 100x below dt
  o.edge_damping = 0.01;
  // from the equilibrium shape blown up by 3% (so the springs and gas have work to do in every
  // Newton solve), moving as a whole
  const EquilibriumResult eq = solve_equilibrium(env, gas, kAmbient);
  const Eigen::RowVector3d c = eq.X.colwise().mean();
  const Vertices X0 = ((eq.X.rowwise() - c) * 1.03).rowwise() + c;
  Simulation sim(env, gas, isolated(), o);
  sim.set_state(X0, Vertices::Constant(eq.X.rows(), 3, 0.0).rowwise() + Eigen::RowVector3d(3.0, -1.0, 2.0));
  Eigen::Vector3d v = Eigen::Vector3d(3.0, -1.0, 2.0);
  const double v0 = v.norm();
  for (int s = 0; s < 5; ++s) {
    sim.step();
    v /= 1.0 + o.dt * o.air_damping;
    const Eigen::Vector3d got = sim.diagnostics().velocity;
    INFO("step " << s + 1 << ": centre-of-mass velocity " << got.transpose() << ", backward Euler " << v.transpose());
    CHECK((got - v).norm() <= 1e-6 * v.norm() + 1e-9 * v0);
    CHECK(std::isfinite(sim.diagnostics().energy));
  }
  CHECK(sim.implicit_newton_iterations() >= 5);  // the solves did work: every step moved the shape
}

TEST_CASE("Drag far stiffer than dt: implicit Euler follows backward Euler's drag recurrence and stays stable", "[physics][dynamics][implicit]") {
  // A 1 g envelope of radius 0.15 m (3.7 g with its helium) thrown sideways at 40 m/s in still
  // air, no gravity: the drag time 2 M / (C_d ρ A |u|) is 4 ms at the start, dt is 100 ms.
  const EnvelopeModel env = balloon_model(2, 3000, 0.001);
  Gas gas = fill(env, 1.2);
  gas.molar_mass = 0.0040026;
  const EquilibriumResult eq = solve_equilibrium(env, gas, kAmbient);
  Environment e = isolated();
  e.drag_coefficient = 0.47;
  e.ambient.constant = AirState{kAmbient, 288.15, 1.225};
  SimulationOptions o;
  o.integrator = Integrator::ImplicitEuler;
  o.dt = 0.1;
  o.edge_damping = 0.02;
  Simulation sim(env, gas, e, o);
  const Eigen::RowVector3d c = eq.X.colwise().mean();
  const Vertices X0 = ((eq.X.rowwise() - c) * 1.03).rowwise() + c;  // breathing, so Newton works
  sim.set_state(X0, Vertices::Constant(eq.X.rows(), 3, 0.0).rowwise() + Eigen::RowVector3d(40.0, 0.0, 0.0));
  const double M = env.total_mass + gas.moles * 0.0040026, pi = 3.14159265358979323846;
  double u = 40.0;
  for (int s = 0; s < 6; ++s) {
    // A⊥ of the equal-volume sphere at the start of the step, from the mesh's volume
    const double r = std::cbrt(3.0 * enclosed_volume(sim.positions(), env.rest.F()) / (4.0 * pi));
    const double a = 0.47 * 1.225 * pi * r * r / (2.0 * M);
    if (s == 0) CHECK(o.dt * a * u > 20.0);  // far past explicit Euler's limit h a u < 2
    sim.step();
    u = (std::sqrt(1.0 + 4.0 * o.dt * a * u) - 1.0) / (2.0 * o.dt * a);
    const Eigen::Vector3d got = sim.diagnostics().velocity;
    INFO("step " << s + 1 << ": velocity " << got.transpose() << ", backward Euler " << u);
    CHECK(got.x() == Approx(u).epsilon(1e-6));
    CHECK(std::abs(got.y()) + std::abs(got.z()) < 1e-9 * 40.0);
  }
  CHECK(sim.implicit_newton_iterations() >= 6);
}

TEST_CASE("Implicit Euler is first order on the rising, drifting balloon: the error halves with dt", "[physics][dynamics][implicit][order]") {
  // The study's rising scene (balloon bench integrators, docs/study.md) on level 2: party balloon
  // k = 300 N/m, 4 g, fill 1.02 x ambient, gravity, buoyancy, drag, wind 2 m/s, 0.5 s. The order
  // needs no reference: for a method of order p, x(dt) − x(dt/2) shrinks by 2^p per halving,
  // and for p = 1 the error of x(dt) is about C dt with C = 2 |x(dt) − x(dt/2)| / dt.
  // (With drag and air damping explicit, the study measured C = 2.7 m/s; implicit, the lag of
  // the drag is gone and C is about ten times smaller.)
  Material m;
  m.k = 300;
  const EnvelopeModel env = make_envelope(icosphere(2, 0.15), 0.004, m);
  Gas gas;
  gas.moles = 1.02 * kAmbient * env.rest_volume / (kGasConstant * gas.temperature);
  Environment e;
  e.wind = Eigen::Vector3d(2.0, 0.0, 0.0);
  SimulationOptions o;
  o.edge_damping = 0.0005;
  o.integrator = Integrator::ImplicitEuler;
  auto centroid_after = [&](double dt) {
    SimulationOptions so = o;
    so.dt = dt;
    Simulation sim(env, gas, e, so);
    const long steps = std::lround(0.5 / dt);
    for (long s = 0; s < steps; ++s) sim.step();
    REQUIRE_FALSE(sim.popped());
    return Eigen::Vector3d(sim.diagnostics().centroid);
  };
  const double dts[] = {0.5 / 64, 0.5 / 128, 0.5 / 256, 0.5 / 512, 0.5 / 1024};  // 7.8 ms to 0.49 ms
  std::vector<Eigen::Vector3d> x;
  for (double dt : dts) x.push_back(centroid_after(dt));
  std::vector<double> d;  // |x(dt) − x(dt/2)|
  for (size_t i = 0; i + 1 < x.size(); ++i) {
    d.push_back((x[i] - x[i + 1]).norm());
    const double C = 2.0 * d.back() / dts[i];
    INFO("dt " << dts[i] << ": |x(dt) - x(dt/2)| " << d.back() << " m, so C = " << C << " m/s");
    CHECK(C > 0.2);  // measured 0.248 to 0.251 m/s (docs/model.md)
    CHECK(C < 0.3);
  }
  for (size_t i = 1; i < d.size(); ++i) {
    const double ratio = d[i - 1] / d[i];
    INFO("ratio of successive differences for dt halved: " << ratio);
    // first order: 2; a second-order method would give 4, a lagged force no convergence at all
    CHECK(ratio > 1.9);  // measured 2.013, 2.007, 2.003
    CHECK(ratio < 2.1);
  }
}

TEST_CASE("An implicit step whose Newton solve fails even at h/16 throws and leaves the last good state", "[physics][dynamics][implicit]") {
  // A Newton tolerance no solve can reach (1e-30 of the force scale, below rounding): the step
  // fails at h, is retried in halves down to h/16, and then stops with the divergence message;
  // the state, the time and the gas stay those before the step.
  const EnvelopeModel env = balloon_model(2, 350);
  const Gas gas = fill(env, 1.5);
  SimulationOptions o;
  o.integrator = Integrator::ImplicitEuler;
  o.dt = 0.004;
  o.inflow = 1e-3;  // mol/s: the inflow of the failed step must be undone too
  o.implicit_tolerance = 1e-30;
  Simulation sim = breathing(env, gas, o);
  const Vertices X0 = sim.positions(), V0 = sim.velocities();
  const double n0 = sim.gas().moles;
  std::string message;
  try {
    sim.step();
  } catch (const SolverDiverged& e) {
    message = e.what();
  }
  INFO(message);
  CHECK_THAT(message, Catch::Contains("did not converge") && Catch::Contains("halved 4 times") &&
                          Catch::Contains("Step h = 0.00025 s"));
  CHECK(sim.implicit_halved_steps() == 4);  // h, h/2, h/4 and h/8 each failed once, then h/16
  CHECK(sim.time() == 0.0);
  CHECK(sim.steps() == 0);
  CHECK(sim.gas().moles == n0);
  CHECK((sim.positions() - X0).cwiseAbs().maxCoeff() == 0.0);
  CHECK((sim.velocities() - V0).cwiseAbs().maxCoeff() == 0.0);
}
