#pragma once
/// \file barrier.hpp
/// Internal: the scalar kernels of barrier contact and lagged friction (contact.hpp).

#include <Eigen/Core>

namespace balloon::detail {

/// b(d) = −(d − d̂)² ln(d/d̂) for 0 < d < d̂, 0 for d ≥ d̂ (+∞ for d ≤ 0), and its first two
/// derivatives (κ left out): b′ = −2(d − d̂) ln(d/d̂) − (d − d̂)²/d,
/// b″ = −2 ln(d/d̂) − 4(d − d̂)/d + (d − d̂)²/d² (> 0 below d̂: convex). b′ and b″ are 0 at and
/// beyond d̂ and at d ≤ 0.
double plane_barrier(double d, double d_hat);
double plane_barrier_first(double d, double d_hat);
double plane_barrier_second(double d, double d_hat);

/// IPC's smoothed |y| for friction, with ε > 0: f₀(y) = y²/ε − y³/(3ε²) + ε/3 below ε, y above;
/// f₁ = f₀′ = 2y/ε − y²/ε² below ε, 1 above.
double friction_f0(double y, double eps);
double friction_f1(double y, double eps);
/// f₁(y)/y, the factor of the slip u in friction's gradient μλ f₁(|u|) u/|u|: 1/y above ε,
/// 2/ε − y/ε² below (finite at y = 0).
double friction_factor(double y, double eps);
/// The Hessian of μλ f₀(|u|) over the slip u = T Δx in the tangent plane T = I − n nᵀ (u already
/// in it): μλ/y (T − û ûᵀ) above ε; μλ [(2/ε − y/ε²) T − u uᵀ/(ε² y)] below (eigenvalue
/// 2/ε − 2y/ε² ≥ 0 along u). Positive semi-definite.
Eigen::Matrix3d friction_hessian(const Eigen::Matrix3d& T, const Eigen::Vector3d& u,
                                 double mu_lambda, double eps);

}  // namespace balloon::detail
