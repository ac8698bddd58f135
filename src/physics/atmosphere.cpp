#include "balloon/physics/atmosphere.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>

#include "balloon/errors.hpp"

namespace balloon {

namespace {

/// One layer of the U.S. Standard Atmosphere 1976 (its Table 4): base geopotential altitude (m'),
/// lapse rate of the molecular-scale temperature (K/m'), and the base temperature (K) and
/// pressure (Pa), chained up from sea level with the same formulas as inside a layer.
struct UssaLayer {
  double base_h, lapse, base_t, base_p;
};
constexpr int kUssaLayers = 7;

double ussa_pressure(const UssaLayer& l, double dh) {
  constexpr double g0 = kStandardGravity, R = kAirGasConstant;
  if (l.lapse == 0.0) return l.base_p * std::exp(-g0 * dh / (R * l.base_t));
  return l.base_p * std::pow(l.base_t / (l.base_t + l.lapse * dh), g0 / (R * l.lapse));
}

const std::array<UssaLayer, kUssaLayers>& ussa_layers() {
  static const std::array<UssaLayer, kUssaLayers> layers = [] {
    const double base_h[kUssaLayers] = {0, 11000, 20000, 32000, 47000, 51000, 71000};
    const double lapse[kUssaLayers] = {-0.0065, 0.0, 0.001, 0.0028, 0.0, -0.0028, -0.002};
    std::array<UssaLayer, kUssaLayers> out{};
    double t = 288.15, p = 101325.0;
    for (int i = 0; i < kUssaLayers; ++i) {
      out[i] = {base_h[i], lapse[i], t, p};
      if (i + 1 < kUssaLayers) {
        const double dh = base_h[i + 1] - base_h[i];
        p = ussa_pressure(out[i], dh);
        t += lapse[i] * dh;
      }
    }
    return out;
  }();
  return layers;
}

/// M/M0 of the standard's Table 8 at geometric altitudes 80 to 86 km, every 500 m.
constexpr double kMolecularWeightRatio[] = {1.0,      0.999996, 0.999989, 0.999971, 0.999941,
                                            0.999909, 0.999870, 0.999829, 0.999786, 0.999741,
                                            0.999694, 0.999641, 0.999579};

double molecular_weight_ratio(double z) {
  if (z <= 80000.0) return 1.0;
  const double x = (z - 80000.0) / 500.0;
  const int i = std::min(static_cast<int>(x), 11);
  return kMolecularWeightRatio[i] + (x - i) * (kMolecularWeightRatio[i + 1] - kMolecularWeightRatio[i]);
}

}  // namespace

AirState standard_atmosphere(double z) {
  // (std::isnan first: an ordered comparison with NaN would raise the invalid-operation flag.)
  if (std::isnan(z) || z < kStandardAtmosphereBottom || z > kStandardAtmosphereTop) {
    char msg[256];
    if (std::isnan(z))
      std::snprintf(msg, sizeof msg, "the standard atmosphere (U.S. 1976) was asked for the air at an altitude that is not a number");
    else
      std::snprintf(msg, sizeof msg,
                    "altitude %.9g m is %s the range of the standard atmosphere (U.S. 1976, %g km to %g km geometric "
                    "altitude), where the air is defined",
                    z, z < kStandardAtmosphereBottom ? "below" : "above", kStandardAtmosphereBottom / 1000,
                    kStandardAtmosphereTop / 1000);
    throw OutOfModelRange(msg);
  }
  constexpr double r0 = 6356766.0;  // effective Earth radius for geopotential altitude, m
  const double h = r0 * z / (r0 + z);  // geopotential altitude, m'
  const auto& layers = ussa_layers();
  int i = 0;
  while (i + 1 < kUssaLayers && h >= layers[i + 1].base_h) ++i;  // layer 0 also serves h < 0
  const UssaLayer& l = layers[i];
  const double dh = h - l.base_h;
  const double t_m = l.base_t + l.lapse * dh;  // molecular-scale temperature
  AirState a;
  a.pressure = ussa_pressure(l, dh);
  a.density = a.pressure / (kAirGasConstant * t_m);  // p M0 / (R* T_M)
  a.temperature = t_m * molecular_weight_ratio(z);   // kinetic temperature
  return a;
}

}  // namespace balloon
