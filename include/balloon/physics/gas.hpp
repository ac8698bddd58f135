#pragma once
/// \file gas.hpp
/// The lifting gas: an ideal gas of n moles at temperature T in the envelope's volume V.

namespace balloon {

/// Ideal gas in a closed envelope.
///  - Isothermal: p = n R T / V.
///  - Adiabatic:  p V^γ = const for fixed n; the constant is set where the gas law is anchored
///    (at the fill: p_fill V_fill^γ), and scales as n^γ if gas is added (each added mole enters
///    at the anchor's state). Inflow is only physical for the isothermal law; see Scene.
struct Gas {
  enum class Law { Isothermal, Adiabatic } law = Law::Isothermal;
  double moles = 0.0;          ///< n, mol
  double temperature = 293.15; ///< T of an isothermal gas, K
  double gamma = 1.66;         ///< heat capacity ratio (helium 5/3, air 1.4)
  double molar_mass = 0.0040026;  ///< kg/mol (helium)
  double adiabatic_constant = 0.0;  ///< K = p V^γ / n^γ, set by anchor_adiabatic()

  /// Sets the adiabatic constant so that the gas has absolute pressure p at volume V.
  void anchor_adiabatic(double p, double V);

  /// Absolute pressure at volume V (> 0), Pa.
  double pressure(double V) const;
  /// dp/dV at volume V, Pa/m³ (negative).
  double dpressure_dvolume(double V) const;
  /// Potential energy U_gas(V) with −dU_gas/dV = p, J (up to a constant); +∞ for V ≤ 0 (an
  /// inverted or collapsed envelope), without a floating-point exception.
  double energy(double V) const;
  /// Mass of the gas, kg.
  double mass() const { return moles * molar_mass; }
};

}  // namespace balloon
