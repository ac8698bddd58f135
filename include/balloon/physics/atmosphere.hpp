#pragma once
/// \file atmosphere.hpp
/// Ambient air: constant, or the U.S. Standard Atmosphere 1976 (0 to 47 km geometric altitude... to
/// 51 km geopotential, i.e. the first five layers).

namespace balloon {

/// Air at one altitude.
struct AirState {
  double pressure = 101325.0;   ///< Pa
  double temperature = 288.15;  ///< K
  double density = 1.225;       ///< kg/m³
};

/// Specific gas constant R* / M of dry air, J/(kg K) (USSA 1976: 8.31432 / 0.0289644).
constexpr double kAirGasConstant = 8.31432 / 0.0289644;
/// Universal gas constant used for the envelope gas, J/(mol K) (CODATA).
constexpr double kGasConstant = 8.314462618;
/// Standard gravity, m/s².
constexpr double kStandardGravity = 9.80665;

/// The U.S. Standard Atmosphere 1976 at geometric altitude z (m), for -500 m <= z <= 51 km:
/// layers with lapse rates -6.5, 0, +1.0, +2.8, 0 K/km from 0, 11, 20, 32, 47 km geopotential,
/// hydrostatic pressure, ideal-gas density. Throws InvalidInput outside that range.
AirState standard_atmosphere(double z);

/// Ambient air model of a scene.
struct Ambient {
  enum class Model { Constant, StandardAtmosphere } model = Model::Constant;
  AirState constant;  ///< used by Model::Constant
  /// Air at world height z (m) above sea level.
  AirState at(double z) const {
    return model == Model::Constant ? constant : standard_atmosphere(z);
  }
};

/// Molar mass of dry air, kg/mol (USSA 1976).
constexpr double kAirMolarMass = 0.0289644;

/// Density of dry air at `pressure` (Pa) and `temperature` (K) by the ideal gas law
/// ρ = p M / (R T), M = kAirMolarMass, R = kGasConstant: 1.22498 kg/m³ at 101325 Pa and 288.15 K.
/// The constant ambient of a scene takes its density from here unless the scene gives it.
inline double ideal_gas_air_density(double pressure, double temperature) {
  return pressure * kAirMolarMass / (kGasConstant * temperature);
}

}  // namespace balloon
