// The rigid body of Section 2 in non-singular Cartesian form — a unit quaternion for the
// attitude and the body-frame angular momentum — as an independent check of the Andoyer
// model (2.7)–(2.9): Euler's equations with the gravity-gradient torque of MacCullagh's
// potential (2.3), integrated in the inertial frame, where neither the Coriolis term −nL of
// (2.8) nor the direction cosine (2.7) is used.
//
// Frames. Inertial: z along the orbit normal, the perturber at u(t) = (cos nt, sin nt, 0)
// (circular orbit, mean motion n). Orbital: the frame rotating with the perturber, u = x;
// it coincides with the inertial frame at t = 0. The Andoyer variables (ℓ, μ, ν, L, M, N)
// of (2.9) are those of the orbital frame, ℓ = λ − nt (2.8).
//
// Andoyer's rotations (Section 2, Figure 1), body → orbital frame:
//   R = R₃(ℓ) R₁(I) R₃(μ) R₁(J) R₃(ν),   cos I = L/M, cos J = N/M,
// with Rₖ(θ) the active right-handed rotation by θ about axis k: ν about the body axis from
// the node of the body's equator on the invariant plane to the body x axis, J from the
// invariant plane to the equator, μ in the invariant plane from its node on the orbital
// plane to the equator's node, I from the orbital plane to the invariant plane, ℓ from the
// orbital x axis to the invariant plane's node. It is the sequence for which the body-frame
// angular momentum is G = M (sin J sin ν, sin J cos ν, cos J), so that the kinetic energy is
// (2.5), and for which the direction cosine of u on the body axis, u · R e₃, is (2.7).
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <limits>
#include <vector>

#include "deprit/model/attitude_integration.hpp"
#include "deprit/model/attitude_state.hpp"

namespace deprit::rigid_body {

// Principal moments of inertia about the body axes x, y, z and the perturber's orbit, in the
// internal units of docs/units.md (moments in M₀·s, so that G/A is a rate in 1/s).
struct RigidBody {
  double A, B, C;
  double n;                 // mean motion of the circular orbit (rad/s)
  double gravity_gradient;  // 𝒢m₁/a³ (1/s²) of (2.3)–(2.4); n² for an orbit about m₁
};

// The model's body: A = B = 1/a₁, C = 1/a₃, and 𝒢m₁/a³ = −2κ/(C − A) from κ = −𝒢m₁(C − A)/(2a³)
// (2.9). std::invalid_argument for non-finite parameters, a₁ ≤ 0 or a₃ ≤ 0, or C = A with
// κ ≠ 0 (κ does not fix 𝒢m₁/a³ then).
RigidBody from_parameters(const AttitudeParameters<double>& p);

struct CartesianState {
  Eigen::Quaterniond attitude;       // body → frame (orbital or inertial, as stated where used)
  Eigen::Vector3d angular_momentum;  // G in body axes (units of M₀)
};

// R₃(ℓ) R₁(I) R₃(μ) R₁(J) R₃(ν), the rotations above as a quaternion.
Eigen::Quaterniond andoyer_rotation(double ell, double I, double mu, double J, double nu);

// Andoyer (ℓ, μ, ν, L, M, N) → (attitude body → orbital frame, G). Defined on the closed
// domain M > 0, |L| ≤ M, |N| ≤ M, singular points included. std::domain_error for a
// non-finite value, M ≤ 0 or |L|, |N| > M.
CartesianState cartesian_from_andoyer(const AndoyerVector& x);

// (attitude body → orbital frame, G) → Andoyer, angles in [−π, π]; the inverse of
// cartesian_from_andoyer up to 2π in the angles wherever sin I ≠ 0 and sin J ≠ 0. Where
// Andoyer's variables are singular only sums of angles are defined: at sin J = 0, ν = 0
// and μ takes the angle of the equator's x axis; at sin I = 0, ℓ = 0. The quaternion need
// not be of unit norm (it is normalised). std::domain_error for a non-finite component, a
// zero-norm quaternion or G = 0.
AndoyerVector andoyer_from_cartesian(const CartesianState& s);

// The orbital frame is the inertial one turned by nt about z.
CartesianState orbital_from_inertial(const CartesianState& inertial, double n, double t);
CartesianState inertial_from_orbital(const CartesianState& orbital, double n, double t);

// u(t) = (cos nt, sin nt, 0): the unit vector towards the perturber, inertial frame.
Eigen::Vector3d perturber_direction(double n, double t);

// The state of the Cartesian integration: the quaternion body → inertial frame (w, x, y,
// z, integrated as four free components) and G in body axes.
using CartesianVector = std::array<double, 7>;
CartesianVector to_vector(const CartesianState& s);
CartesianState from_vector(const CartesianVector& x);

// d/dt of the state in the inertial frame, ω = (G₁/A, G₂/B, G₃/C):
//   dq/dt = ½ q ⊗ (0, ω),
//   dG/dt = G × ω + 3 (𝒢m₁/a³) u_b × (I u_b),   u_b = Rᵀ(q) u(t)  (Euler's equations with
//   the torque of MacCullagh's potential (2.3); R(q) of the normalised q).
// The exact flow keeps |q|, so the integrated drift of |q| measures the integration error.
// std::domain_error for a non-finite component or q = 0.
CartesianVector cartesian_rates(const RigidBody& body, const CartesianVector& x, double t);

// The Jacobi integral T + V − nΛ, conserved by the inertial flow: T (2.2), V = −(𝒢m₁/2a³)
// (A + B + C − 3 u_b · I u_b) (2.3) without the Keplerian term, Λ the inertial z component
// of the angular momentum. For A = B it is the Hamiltonian K of (2.9) at the corresponding
// Andoyer state.
double jacobi_integral(const RigidBody& body, const CartesianVector& x, double t);

struct CartesianOptions {
  double absolute_tolerance = 1e-12;  // the components are all of order 1 (|q| = 1, |G| ≈ M)
  double relative_tolerance = 0;
  double initial_step = 1.0;  // seconds
  double max_step = std::numeric_limits<double>::infinity();
  long max_steps = 100'000'000;
};

struct CartesianIntegration {
  std::vector<CartesianState> states;  // inertial frame, at the requested times
  double max_norm_drift = 0;           // max | |q| − 1 | over the accepted steps
  IntegrationStats stats;
};

// Boost.Odeint's controlled Runge–Kutta–Fehlberg 7(8), as integrate_andoyer. The initial
// state is in the inertial frame at t = 0; its quaternion is normalised first. Times
// non-decreasing from 0. std::invalid_argument for bad times, std::domain_error for a bad
// state (as andoyer_from_cartesian), std::runtime_error (or std::domain_error, from a
// Runge–Kutta stage) if the integration produces a non-finite state, std::runtime_error if
// it exceeds max_steps.
CartesianIntegration integrate_cartesian(const RigidBody& body, const CartesianState& initial,
                                         const std::vector<double>& times, const CartesianOptions& options = {});

}  // namespace deprit::rigid_body
