#include "deprit/model/rigid_body.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace deprit::rigid_body {

namespace {

using Eigen::AngleAxisd;
using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;

Quaterniond about_x(double angle) { return Quaterniond(AngleAxisd(angle, Vector3d::UnitX())); }
Quaterniond about_z(double angle) { return Quaterniond(AngleAxisd(angle, Vector3d::UnitZ())); }

void require_finite(double v, const char* what) {
  if (!std::isfinite(v)) throw std::domain_error(std::string(what) + " is not finite");
}

// sin Q from cos Q = P/M as √((M − P)(M + P))/M: no cancellation in 1 − cos²Q near Q = 0.
double sine_of(double P, double M) { return std::sqrt((M - P) * (M + P)) / M; }

// The angle atan2(y, x), 0 where the direction is undefined (x = y = 0): atan2(±0, −0)
// would give ±π.
double angle_or_zero(double y, double x) { return (x == 0 && y == 0) ? 0.0 : std::atan2(y, x); }

Quaterniond unit_quaternion(const Quaterniond& q) {
  for (double c : q.coeffs()) require_finite(c, "a quaternion component");
  const double norm = q.norm();
  if (!(norm > 0)) throw std::domain_error("the attitude quaternion has zero norm");
  require_finite(norm, "the quaternion's norm");
  return Quaterniond(q.coeffs() / norm);
}

Vector3d checked_momentum(const Vector3d& G) {
  for (double c : G) require_finite(c, "an angular momentum component");
  if (!(G.norm() > 0)) throw std::domain_error("the angular momentum is zero: Andoyer's M must be positive");
  require_finite(G.norm(), "the angular momentum's norm");
  return G;
}

}  // namespace

RigidBody from_parameters(const AttitudeParameters<double>& p) {
  for (double v : {p.a1, p.a3, p.n, p.kappa})
    if (!std::isfinite(v)) throw std::invalid_argument("attitude parameters must be finite");
  if (!(p.a1 > 0) || !(p.a3 > 0)) throw std::invalid_argument("a1 = 1/A and a3 = 1/C must be positive");
  const double A = 1 / p.a1, C = 1 / p.a3;
  double gm_a3 = 0;
  if (C != A)
    gm_a3 = -2 * p.kappa / (C - A);  // κ = −𝒢m₁(C − A)/(2a³), (2.9)
  else if (p.kappa != 0)
    throw std::invalid_argument("C = A with kappa != 0: kappa = -Gm1 (C - A)/(2 a^3) cannot hold");
  return {A, A, C, p.n, gm_a3};
}

Quaterniond andoyer_rotation(double ell, double I, double mu, double J, double nu) {
  return about_z(ell) * about_x(I) * about_z(mu) * about_x(J) * about_z(nu);
}

CartesianState cartesian_from_andoyer(const AndoyerVector& x) {
  static constexpr const char* names[] = {"ell", "mu", "nu", "L", "M", "N"};
  for (std::size_t i = 0; i < 6; ++i) require_finite(x[i], names[i]);
  const double ell = x[0], mu = x[1], nu = x[2], L = x[3], M = x[4], N = x[5];
  if (!(M > 0)) throw std::domain_error("M must be positive");
  if (std::abs(L) > M) throw std::domain_error("|L| > M: cos I = L/M outside [-1, 1]");
  if (std::abs(N) > M) throw std::domain_error("|N| > M: cos J = N/M outside [-1, 1]");
  const double sI = sine_of(L, M), sJ = sine_of(N, M);
  const double I = std::atan2(sI, L / M), J = std::atan2(sJ, N / M);
  // G = Rᵀ M R₃(ℓ)R₁(I) e₃ = M R₃(−ν)R₁(−J) e₃: the invariant plane's normal in body axes (2.5).
  return {andoyer_rotation(ell, I, mu, J, nu), Vector3d(M * sJ * std::sin(nu), M * sJ * std::cos(nu), N)};
}

AndoyerVector andoyer_from_cartesian(const CartesianState& s) {
  const Quaterniond q = unit_quaternion(s.attitude);
  const Vector3d G = checked_momentum(s.angular_momentum);
  const double M = G.norm(), N = G.z();
  const double Gxy = std::hypot(G.x(), G.y());
  // G = M (sin J sin ν, sin J cos ν, cos J).
  const double J = std::atan2(Gxy, N), nu = angle_or_zero(G.x(), G.y());
  // The angular momentum in the orbital frame, M m̂ with m̂ = (sin ℓ sin I, −cos ℓ sin I, cos I).
  const Vector3d m = q * G;
  const double L = m.z();
  const double I = std::atan2(std::hypot(m.x(), m.y()), L), ell = angle_or_zero(m.x(), -m.y());
  // R₃(μ) = R₁(−I) R₃(−ℓ) R R₃(−ν) R₁(−J).
  const Matrix3d P = (about_x(-I) * about_z(-ell) * q * about_z(-nu) * about_x(-J)).toRotationMatrix();
  const double mu = std::atan2(P(1, 0), P(0, 0));
  // L = (q G)_z and N = G_z may exceed M = |G| by an ulp of rounding: clamp them back.
  return {ell, mu, nu, std::clamp(L, -M, M), M, std::clamp(N, -M, M)};
}

CartesianState orbital_from_inertial(const CartesianState& inertial, double n, double t) {
  require_finite(n * t, "n t");
  return {about_z(-n * t) * inertial.attitude, inertial.angular_momentum};
}

CartesianState inertial_from_orbital(const CartesianState& orbital, double n, double t) {
  require_finite(n * t, "n t");
  return {about_z(n * t) * orbital.attitude, orbital.angular_momentum};
}

Vector3d perturber_direction(double n, double t) { return {std::cos(n * t), std::sin(n * t), 0}; }

CartesianVector to_vector(const CartesianState& s) {
  const Quaterniond& q = s.attitude;
  const Vector3d& G = s.angular_momentum;
  return {q.w(), q.x(), q.y(), q.z(), G.x(), G.y(), G.z()};
}

CartesianState from_vector(const CartesianVector& x) {
  return {Quaterniond(x[0], x[1], x[2], x[3]), Vector3d(x[4], x[5], x[6])};
}

CartesianVector cartesian_rates(const RigidBody& body, const CartesianVector& x, double t) {
  const Quaterniond q(x[0], x[1], x[2], x[3]);
  const Vector3d G(x[4], x[5], x[6]);
  for (double c : G) require_finite(c, "an angular momentum component");
  const Vector3d inertia(body.A, body.B, body.C);
  const Vector3d omega = G.cwiseQuotient(inertia);
  const Vector3d u = unit_quaternion(q).conjugate() * perturber_direction(body.n, t);
  // Euler's equations in body axes, dG/dt + ω × G = τ, with the gravity-gradient torque
  // τ = −∂V/∂θ = 3 (𝒢m₁/a³) u × (I u) of V = (3𝒢m₁/2a³) u · I u + const (2.3).
  const Vector3d dG = G.cross(omega) + 3 * body.gravity_gradient * u.cross(inertia.cwiseProduct(u));
  // dq/dt = ½ q ⊗ (0, ω): ω is in body axes and q maps body → inertial.
  const Quaterniond dq = q * Quaterniond(0, omega.x(), omega.y(), omega.z());
  return {0.5 * dq.w(), 0.5 * dq.x(), 0.5 * dq.y(), 0.5 * dq.z(), dG.x(), dG.y(), dG.z()};
}

double jacobi_integral(const RigidBody& body, const CartesianVector& x, double t) {
  const Quaterniond q = unit_quaternion(Quaterniond(x[0], x[1], x[2], x[3]));
  const Vector3d G(x[4], x[5], x[6]);
  const Vector3d inertia(body.A, body.B, body.C);
  const Vector3d u = q.conjugate() * perturber_direction(body.n, t);
  const double T = 0.5 * G.dot(G.cwiseQuotient(inertia));                                         // (2.2)
  const double V = -0.5 * body.gravity_gradient * (inertia.sum() - 3 * u.dot(inertia.cwiseProduct(u)));  // (2.3)
  const double Lambda = (q * G).z();
  return T + V - body.n * Lambda;
}

CartesianIntegration integrate_cartesian(const RigidBody& body, const CartesianState& initial,
                                         const std::vector<double>& times, const CartesianOptions& options) {
  namespace odeint = boost::numeric::odeint;
  for (double v : {body.A, body.B, body.C, body.n, body.gravity_gradient})
    if (!std::isfinite(v)) throw std::invalid_argument("rigid body parameters must be finite");
  if (!(body.A > 0 && body.B > 0 && body.C > 0)) throw std::invalid_argument("moments of inertia must be positive");
  if (!(options.absolute_tolerance >= 0 && options.relative_tolerance >= 0 &&
        options.absolute_tolerance + options.relative_tolerance > 0))
    throw std::invalid_argument("integration tolerances must be non-negative and not both zero");
  if (!(options.initial_step > 0) || !(options.max_step > 0))
    throw std::invalid_argument("integration steps must be positive");
  CartesianVector x = to_vector({unit_quaternion(initial.attitude), checked_momentum(initial.angular_momentum)});
  for (double t : times)
    if (!std::isfinite(t)) throw std::invalid_argument("integration times must be finite");

  auto system = [&](const CartesianVector& s, CartesianVector& dsdt, double t) { dsdt = cartesian_rates(body, s, t); };
  using Stepper = odeint::runge_kutta_fehlberg78<CartesianVector>;
  odeint::controlled_runge_kutta<Stepper> stepper(
      odeint::default_error_checker<double, odeint::array_algebra, odeint::default_operations>(
          options.absolute_tolerance, options.relative_tolerance));
  CartesianIntegration result;
  result.states.reserve(times.size());
  IntegrationStats& st = result.stats;
  double t = 0, dt = std::min(options.initial_step, options.max_step);
  for (double target : times) {
    if (target < t) throw std::invalid_argument("integration times must be non-decreasing from 0");
    while (t < target) {
      if (st.accepted + st.rejected > options.max_steps) throw std::runtime_error("integration: too many steps");
      const double attempted = std::min({dt, options.max_step, target - t});
      const bool last = attempted == target - t;
      double step = attempted;  // try_step advances x and t on success and proposes the next step
      if (stepper.try_step(system, x, t, step) == odeint::success) {
        for (double v : x)
          if (!std::isfinite(v)) throw std::runtime_error("integration: the state became non-finite");
        ++st.accepted;
        if (last) t = target;  // land exactly on the output time
        dt = last ? std::max(dt, step) : step;
        const double norm = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3]);
        result.max_norm_drift = std::max(result.max_norm_drift, std::abs(norm - 1));
      } else {
        ++st.rejected;
        dt = step;
      }
    }
    result.states.push_back(from_vector(x));
  }
  return result;
}

}  // namespace deprit::rigid_body
