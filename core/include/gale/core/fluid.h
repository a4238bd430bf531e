#pragma once
/// \file
/// The fluid bodies move through.

#include <string>

namespace gale {

/// A Newtonian fluid at rest (wind is separate).
struct Fluid {
  double density = 1.225;      ///< rho, kg/m^3.
  double viscosity = 1.789e-5; ///< Dynamic viscosity mu, N s/m^2 (Pa s).

  /// Sea-level air as in Rhodes (2005): 1.225 kg/m^3, 1.789e-5 N s/m^2.
  static constexpr Fluid air() { return {1.225, 1.789e-5}; }
  /// Fresh water as in Rhodes (2005): 1000 kg/m^3, 1.0e-3 N s/m^2.
  static constexpr Fluid water() { return {1000.0, 1.0e-3}; }

  /// Air of the ICAO/ISO International Standard Atmosphere at geometric altitude `altitude`
  /// (m, -500..20000): density from the troposphere lapse-rate law and the isothermal layer above
  /// 11 km, viscosity from Sutherland's law. Throws std::invalid_argument outside that range.
  static Fluid standardAtmosphere(double altitude);

  /// Reynolds number Re = rho V l / mu for speed V (m/s) and reference length l (m).
  constexpr double reynolds(double speed, double length) const {
    return density * speed * length / viscosity;
  }
  friend constexpr bool operator==(const Fluid&, const Fluid&) = default;
};

}  // namespace gale
