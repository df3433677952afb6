// The paper's Section 4 test cases and their unit system (docs/units.md).
//
// Body: A = B = 400 kg km², C = 600 kg km², "rotating at a rate of 1 rotation per minute";
// circular orbit of a = 13 000 km about the Earth.
// Internal units: time in seconds, angular momentum in units of the initial M (so the
// initial M = 1); then a₁ = M₀/A and a₃ = M₀/C are in 1/s, n = √(GM/a³) in rad/s and
// κ = −GM (C − A)/(2a³) / M₀ in 1/s.
// test1: μ = ν = 0, ℓ = 1 rad, I = 70°, J = 10⁻³ rad.
// test2: the same with cos I = cos J = √(1/3).
//
// The set-up the printed double-averaged states imply (docs/units.md, where the evidence
// is): M₀ = C·2π/60 s⁻¹ for both cases and GM = 398 600.4415 km³/s², with the paper's
// generator gauge and the order-4 theory inverted by Newton's method.
#pragma once

#include <string>

#include "deprit/model/attitude_state.hpp"

namespace deprit::attitude {

// What "1 rotation per minute" fixes.
enum class SpinRate {
  axial,  // M₀ = C·2π/60: the angular momentum of a spin of 1 rpm about the figure axis (the paper's)
  total,  // |ω| = 2π/60: M₀ = |ω| / √(cos²J/C² + sin²J/A²)
};

// "axial" or "total"; std::invalid_argument otherwise.
SpinRate parse_spin_rate(const std::string& name);
std::string to_string(SpinRate rate);

struct PaperCase {
  std::string name;
  AttitudeParameters<double> parameters;
  AndoyerState<double> osculating;  // at t = 0
  double angular_momentum;           // M₀ in kg km²/s
  double orbital_period;             // 2π/n in s
};

// The Earth's GM (km³/s²): the value the paper's printed states imply (docs/units.md), and
// the IERS 2010 / WGS 84 value.
inline constexpr double kPaperGM = 398600.4415;
inline constexpr double kEarthGM = 398600.4418;

// "test1" or "test2"; std::invalid_argument for another name or a non-positive GM.
PaperCase paper_case(const std::string& name, double gm = kPaperGM, SpinRate rate = SpinRate::axial);

}  // namespace deprit::attitude
