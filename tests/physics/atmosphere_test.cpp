#include "balloon/physics/atmosphere.hpp"

#include <catch2/catch.hpp>

#include "balloon/errors.hpp"
#include "balloon/physics/gas.hpp"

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
  CHECK_THROWS_AS(standard_atmosphere(60000), InvalidInput);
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
