#include "balloon/physics/atmosphere.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <memory>

#include "balloon/errors.hpp"
#include "balloon/geometry/icosphere.hpp"
#include "balloon/physics/drag.hpp"
#include "balloon/physics/gas.hpp"
#include "balloon/physics/simulation.hpp"

using namespace balloon;

TEST_CASE("Standard atmosphere matches the published USSA-1976 layer table", "[physics][atmosphere]") {
  // Layer bases of the U.S. Standard Atmosphere 1976 (NOAA/NASA/USAF), at geopotential altitude
  // H: temperature (K), pressure (Pa), density (kg/m³); plus the 5 km geometric table entry.
  struct Row {
    double H, T, p, rho;
  };
  const Row rows[] = {{0, 288.15, 101325.0, 1.224999},   {11000, 216.65, 22632.1, 0.363918},
                      {20000, 216.65, 5474.89, 0.088035}, {32000, 228.65, 868.019, 0.013225},
                      {47000, 270.65, 110.906, 0.001428}};
  constexpr double r0 = 6356766.0;
  for (const Row& r : rows) {
    const double z = r0 * r.H / (r0 - r.H);  // geometric altitude of that geopotential altitude
    const AirState a = standard_atmosphere(z);
    INFO("H = " << r.H << " m' (z = " << z << " m)");
    CHECK(a.temperature == Approx(r.T).epsilon(1e-6));
    CHECK(a.pressure == Approx(r.p).epsilon(5e-6));  // six significant digits in the table
    CHECK(a.density == Approx(r.rho).epsilon(5e-4));  // the table rounds density to 6 places
  }
  const AirState five = standard_atmosphere(5000.0);
  CHECK(five.temperature == Approx(255.676).epsilon(2e-6));
  CHECK(five.pressure == Approx(54048.3).epsilon(2e-6));
  CHECK(five.density == Approx(0.736429).epsilon(2e-6));
}

TEST_CASE("Standard atmosphere above 51 km matches the USSA-1976 geometric-altitude table", "[physics][atmosphere]") {
  // U.S. Standard Atmosphere, 1976 (NOAA-S/T 76-1562, NASA-TM-X-74335): Table 4 (the layers) for
  // the bases of the two mesospheric layers at geopotential H = 51 and 71 km' (z = 51.413 and
  // 71.802 km geometric), and Table I (geometric altitude, SI units) for the rows at z. The table
  // prints T to 0.001 K (to 0.01 K at 86 km) and p and rho to 5 significant digits (rho to 4 at
  // 86 km). Tolerances: half a unit of T's last digit; one unit of the fifth digit for p and rho
  // (1e-4 relative), because the printed table itself differs from the layer formulas by up to
  // that: at 60 km it prints 21.958 Pa where the formulas give 21.9587.
  struct Row {
    double z, T, p, rho, t_eps;
  };
  constexpr double r0 = 6356766.0;
  const Row rows[] = {
      {r0 * 51000 / (r0 - 51000), 270.65, 66.9389, 0, 2e-6},  // base of layer 6 (Table 4: no density)
      {r0 * 71000 / (r0 - 71000), 214.65, 3.95642, 0, 2e-6},  // base of layer 7
      {50000, 270.650, 79.779, 1.0269e-3, 2e-6},
      {60000, 247.021, 21.958, 3.0968e-4, 2e-6},
      {70000, 219.585, 5.2209, 8.2829e-5, 2.3e-6},
      {75000, 208.399, 2.3881, 3.9921e-5, 2.4e-6},
      {80000, 198.639, 1.0524, 1.8458e-5, 2.6e-6},
      // At 86 km the kinetic temperature is T_M M/M0 = 186.946 K x 0.999579 (Table 8): without the
      // molecular-weight ratio it would be 186.95, four units of the last printed digit off.
      {86000, 186.87, 0.37338, 6.958e-6, 2.7e-5},
  };
  for (const Row& r : rows) {
    const AirState a = standard_atmosphere(r.z);
    INFO("z = " << r.z << " m");
    CHECK(a.temperature == Approx(r.T).epsilon(r.t_eps));
    CHECK(a.pressure == Approx(r.p).epsilon(1e-4));
    if (r.rho > 0) CHECK(a.density == Approx(r.rho).epsilon(1e-4));
  }
  // 85 km, between the rows of Table 8 (M/M0 0.999694 there): the pressure and density rows.
  const AirState a85 = standard_atmosphere(85000);
  CHECK(a85.pressure == Approx(0.44568).epsilon(1e-4));
  CHECK(a85.density == Approx(8.2196e-6).epsilon(1e-4));
  // The first row of Table I, 5 km below sea level (the first layer's lapse rate continues down).
  CHECK(standard_atmosphere(-5000).temperature == Approx(320.676).epsilon(2e-6));
}

TEST_CASE("Standard atmosphere is continuous across its layer bases", "[physics][atmosphere]") {
  constexpr double r0 = 6356766.0;
  for (double H : {11000.0, 20000.0, 32000.0, 47000.0, 51000.0, 71000.0}) {
    const double z = r0 * H / (r0 - H);
    const AirState below = standard_atmosphere(z - 1e-3), above = standard_atmosphere(z + 1e-3);
    INFO("H = " << H << " m'");
    // Across 2 mm the pressure changes by rho g 2 mm, and T by at most 2.8 K/km x 2 mm.
    CHECK(std::abs(above.pressure - below.pressure) <= 1.1 * below.density * kStandardGravity * 2e-3);
    CHECK(std::abs(above.temperature - below.temperature) <= 1e-5);
  }
}

TEST_CASE("Standard atmosphere refuses altitudes outside -5 km to 86 km with a clear message", "[physics][atmosphere]") {
  CHECK_NOTHROW(standard_atmosphere(kStandardAtmosphereBottom));
  CHECK_NOTHROW(standard_atmosphere(kStandardAtmosphereTop));
  CHECK(kStandardAtmosphereBottom == -5000.0);
  CHECK(kStandardAtmosphereTop == 86000.0);
  CHECK_THROWS_AS(standard_atmosphere(86000.5), OutOfModelRange);
  CHECK_THROWS_AS(standard_atmosphere(-5000.5), InvalidInput);  // an OutOfModelRange is bad input to the function
  CHECK_THROWS_WITH(standard_atmosphere(-5012.5),
                    "altitude -5012.5 m is below the range of the standard atmosphere (U.S. 1976, -5 km to 86 km "
                    "geometric altitude), where the air is defined");
  CHECK_THROWS_WITH(standard_atmosphere(90000), Catch::Contains("90000 m is above the range"));
  CHECK_THROWS_AS(standard_atmosphere(std::numeric_limits<double>::quiet_NaN()), OutOfModelRange);
  CHECK_THROWS_WITH(standard_atmosphere(std::numeric_limits<double>::quiet_NaN()), Catch::Contains("not a number"));
}

TEST_CASE("A simulation falling out of the standard atmosphere stops with its last good state", "[physics][atmosphere][simulation]") {
  // An envelope 2 cm above the bottom of the standard atmosphere, moving down at 20 m/s: within a
  // few steps a step would end below -5 km. That step throws OutOfModelRange, and the simulation
  // is left exactly as it was before it (positions, velocities, time), with diagnostics.
  Material m;
  m.k = 300;
  const EnvelopeModel env = make_envelope(icosphere(1, 0.15), 0.004, m);
  Environment e;
  e.ambient.model = Ambient::Model::StandardAtmosphere;
  e.drag_coefficient = 0;
  const AirState air = standard_atmosphere(-4999.98);
  Gas gas;
  gas.moles = air.pressure * env.rest_volume / (kGasConstant * gas.temperature);
  for (Integrator method : {Integrator::SymplecticEuler, Integrator::VelocityVerlet, Integrator::ExplicitEuler,
                            Integrator::ImplicitEuler}) {
    INFO(integrator_name(method));
    SimulationOptions o;
    o.integrator = method;
    o.dt = 1e-4;
    o.edge_damping = 0.01;
    Simulation sim(env, gas, e, o, Eigen::Vector3d(0, 0, -4999.98));
    Vertices down = Vertices::Zero(sim.positions().rows(), 3);
    down.col(2).setConstant(-20.0);
    sim.set_state(sim.positions(), down);
    bool thrown = false;
    for (int n = 0; n < 100 && !thrown; ++n) {
      const Vertices X = sim.positions(), V = sim.velocities();
      const double t = sim.time();
      const long steps = sim.steps();
      try {
        sim.step();
      } catch (const OutOfModelRange& err) {
        thrown = true;
        CHECK_THAT(err.what(), Catch::Contains("below the range of the standard atmosphere"));
        CHECK(sim.positions() == X);
        CHECK(sim.velocities() == V);
        CHECK(sim.time() == t);
        CHECK(sim.steps() == steps);
        Diagnostics d;
        REQUIRE_NOTHROW(d = sim.diagnostics());
        CHECK(d.centroid.z() >= kStandardAtmosphereBottom);
        CHECK(std::isfinite(d.energy));
        CHECK(d.time == t);
      }
    }
    CHECK(thrown);
    CHECK(sim.time() > 5e-4);  // it did fall the 2 cm (at 20 m/s: 1 ms) before failing
  }
}

TEST_CASE("Gas laws: isothermal pV = nRT, adiabatic pV^gamma constant", "[physics][gas]") {
  Gas g;
  g.moles = 0.5;
  g.temperature = 300;
  CHECK(g.pressure(0.01) * 0.01 == Approx(0.5 * kGasConstant * 300).epsilon(1e-15));
  // −dU/dV = p, by differences.
  const double h = 1e-8;
  CHECK(-(g.energy(0.01 + h) - g.energy(0.01 - h)) / (2 * h) == Approx(g.pressure(0.01)).epsilon(1e-6));
  Gas a = g;
  a.law = Gas::Law::Adiabatic;
  a.gamma = 1.4;
  a.anchor_adiabatic(2e5, 0.01);
  CHECK(a.pressure(0.01) == Approx(2e5).epsilon(1e-14));
  CHECK(a.pressure(0.02) * std::pow(0.02, 1.4) == Approx(2e5 * std::pow(0.01, 1.4)).epsilon(1e-13));
  CHECK(-(a.energy(0.015 + h) - a.energy(0.015 - h)) / (2 * h) == Approx(a.pressure(0.015)).epsilon(1e-6));
  CHECK(a.dpressure_dvolume(0.015) == Approx((a.pressure(0.015 + h) - a.pressure(0.015 - h)) / (2 * h)).epsilon(1e-6));
}

namespace {
/// The equal-volume sphere's area, until the n-th request, which throws (as a drag-area method
/// that cannot compute, e.g. one whose ray caster fails).
class FailingArea : public DragAreaMethod {
 public:
  explicit FailingArea(long fail_at) : fail_at_(fail_at) {}
  std::string name() const override { return "failing"; }
  double area(const Vertices&, const Faces&, const Eigen::Vector3d&, double volume) override {
    if (++requests_ == fail_at_) throw Error("the drag area could not be computed");
    return equal_volume_sphere_area(volume);
  }

 private:
  long fail_at_;
};
}  // namespace

TEST_CASE("Any error in a step leaves the simulation at its last good state", "[physics][simulation]") {
  // Not only SolverDiverged: an error raised inside a substep (here by the drag area, before the
  // explicit integrators move anything, and between the two halves of a Verlet step) leaves
  // positions, velocities, time and gas as they were before the step.
  Material m;
  m.k = 300;
  const EnvelopeModel env = make_envelope(icosphere(1, 0.15), 0.004, m);
  Gas gas;
  gas.moles = 1.5 * 101325.0 * env.rest_volume / (kGasConstant * gas.temperature);
  Environment e;
  e.wind = Eigen::Vector3d(3, 0, 0);  // so the drag area is asked for at every substep
  for (Integrator method : {Integrator::SymplecticEuler, Integrator::VelocityVerlet, Integrator::ExplicitEuler,
                            Integrator::ImplicitEuler}) {
    for (long fail_at : {6L, 7L}) {
      INFO(integrator_name(method) << ", failing at request " << fail_at);
      SimulationOptions o;
      o.integrator = method;
      o.dt = 5e-5;
      o.inflow = 0.5;
      o.edge_damping = 0.01;
      Simulation sim(env, gas, e, o);
      sim.set_drag_area(std::make_unique<FailingArea>(fail_at));
      bool thrown = false;
      for (int n = 0; n < 20 && !thrown; ++n) {
        const Vertices X = sim.positions(), V = sim.velocities();
        const double t = sim.time(), moles = sim.gas().moles;
        try {
          sim.step();
        } catch (const Error& err) {
          thrown = true;
          CHECK_THAT(err.what(), Catch::Contains("drag area could not be computed"));
          CHECK(sim.positions() == X);
          CHECK(sim.velocities() == V);
          CHECK(sim.time() == t);
          CHECK(sim.gas().moles == moles);
          CHECK(sim.diagnostics().time == t);
        }
      }
      CHECK(thrown);
    }
  }
}
