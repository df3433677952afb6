#include "deprit/model/cases.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace deprit::attitude {

SpinRate parse_spin_rate(const std::string& name) {
  if (name == "axial") return SpinRate::axial;
  if (name == "total") return SpinRate::total;
  throw std::invalid_argument("unknown spin rate '" + name + "' (expected axial or total)");
}

std::string to_string(SpinRate rate) { return rate == SpinRate::axial ? "axial" : "total"; }

PaperCase paper_case(const std::string& name, double gm, SpinRate rate) {
  if (!(gm > 0) || !std::isfinite(gm)) throw std::invalid_argument("GM must be a positive finite number");
  const double A = 400, C = 600, a = 13000;          // kg km², kg km², km
  const double omega = 2 * std::numbers::pi / 60;   // 1 rotation per minute, rad/s
  double cI, cJ;
  if (name == "test1") {
    cI = std::cos(70 * std::numbers::pi / 180);
    cJ = std::cos(1e-3);
  } else if (name == "test2") {
    cI = cJ = std::sqrt(1.0 / 3.0);
  } else {
    throw std::invalid_argument("unknown case '" + name + "' (expected test1 or test2)");
  }
  // total: |ω|² = (ω₁² + ω₂²) + ω₃² with A ω⊥ = M sin J and C ω₃ = M cos J.
  const double sJ = std::sqrt(1 - cJ * cJ);
  const double M0 = rate == SpinRate::axial ? C * omega : omega / std::sqrt(cJ * cJ / (C * C) + sJ * sJ / (A * A));
  const double n = std::sqrt(gm / (a * a * a));
  PaperCase c;
  c.name = name;
  c.angular_momentum = M0;
  c.orbital_period = 2 * std::numbers::pi / n;
  c.parameters = {M0 / A, M0 / C, n, -gm * (C - A) / (2 * a * a * a) / M0};
  c.osculating = {1.0, 0.0, 0.0, cI, 1.0, cJ};
  return c;
}

}  // namespace deprit::attitude
