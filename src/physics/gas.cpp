#include "balloon/physics/gas.hpp"

#include <cmath>
#include <limits>

#include "balloon/physics/atmosphere.hpp"

namespace balloon {

void Gas::anchor_adiabatic(double p, double V) {
  adiabatic_constant = p * std::pow(V, gamma) / std::pow(moles, gamma);
}

double Gas::pressure(double V) const {
  if (law == Law::Isothermal) return moles * kGasConstant * temperature / V;
  return adiabatic_constant * std::pow(moles / V, gamma);
}

double Gas::dpressure_dvolume(double V) const {
  if (law == Law::Isothermal) return -moles * kGasConstant * temperature / (V * V);
  return -gamma * pressure(V) / V;
}

double Gas::energy(double V) const {
  // Isothermal: U = −nRT ln V. Adiabatic: U = p V / (γ − 1) (internal energy of the gas). Both
  // grow without bound as V → 0+: an inverted or collapsed envelope has +∞.
  if (!(V > 0)) return std::numeric_limits<double>::infinity();
  if (law == Law::Isothermal) return -moles * kGasConstant * temperature * std::log(V);
  return pressure(V) * V / (gamma - 1.0);
}

}  // namespace balloon
