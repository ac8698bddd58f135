#include "balloon/physics/atmosphere.hpp"

#include <cmath>
#include <string>

#include "balloon/errors.hpp"

namespace balloon {

AirState standard_atmosphere(double z) {
  if (!(z >= -500.0 && z <= 51000.0))
    throw InvalidInput("the standard atmosphere is defined here from -500 m to 51 km; altitude " +
                       std::to_string(z) + " m is outside it");
  constexpr double r0 = 6356766.0;  // effective Earth radius for geopotential altitude, m
  const double h = r0 * z / (r0 + z);  // geopotential altitude, m'
  // Layer bases (geopotential m), base temperatures (K), lapse rates (K/m), base pressures (Pa).
  static const double base_h[] = {0, 11000, 20000, 32000, 47000};
  static const double lapse[] = {-0.0065, 0.0, 0.001, 0.0028, 0.0};
  constexpr double g0 = kStandardGravity, R = kAirGasConstant;
  double T = 288.15, p = 101325.0;
  int layer = 0;
  // Walk up layer by layer so base pressures come from the same formulas (continuous in h).
  auto advance = [&](int i, double dh) {
    if (lapse[i] == 0.0) {
      p *= std::exp(-g0 * dh / (R * T));
    } else {
      const double T1 = T + lapse[i] * dh;
      p *= std::pow(T / T1, g0 / (R * lapse[i]));
      T = T1;
    }
  };
  while (layer < 4 && h > base_h[layer + 1]) {
    advance(layer, base_h[layer + 1] - base_h[layer]);
    ++layer;
  }
  advance(layer, h - base_h[layer]);
  AirState a;
  a.temperature = T;
  a.pressure = p;
  a.density = p / (R * T);
  return a;
}

}  // namespace balloon
