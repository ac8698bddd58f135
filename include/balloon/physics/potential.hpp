#pragma once
/// \file potential.hpp
/// The envelope's potential energy U = Σ_e ½ k_e (L − L0)² + U_gas(V) + p_ambient V, its gradient
/// and Hessian-vector products (matrix-free). With a membrane envelope (envelope.hpp) the
/// springs' term is the membrane's Σ_f H0 A0 W instead, and its Hessian is each triangle's
/// projected (positive semi-definite) block, whether or not `psd` is asked. With an isothermal
/// gas U_gas = −p0 V0 ln V, which is SPEC's U = Σ ½ k (L − L0)² − p0 V0 ln V + p_amb V. −∇U is the
/// elastic plus gauge-pressure force.

#include <Eigen/Core>
#include <vector>

#include "balloon/physics/envelope.hpp"
#include "balloon/physics/gas.hpp"
#include "balloon/physics/newton.hpp"

namespace balloon {

class Potential {
 public:
  /// `gas` may be null (a popped envelope: springs only, no pressure at all).
  Potential(const EnvelopeModel& envelope, const Gas* gas, double ambient_pressure);

  /// U(X), J.
  double energy(const Vertices& X) const;
  /// U(X), and G = ∇U(X) (#V by 3, overwritten).
  double gradient(const Vertices& X, Vertices& G) const;

  /// Caches what Hessian products at X need (volume gradient, pressure and dp/dV).
  void linearize(const Vertices& X);
  /// out = H P at the linearization point (H the Hessian of U); `psd` drops the indefinite parts
  /// (compressed-spring lateral terms and the pressure's ∇²V term), leaving a positive
  /// semi-definite approximation.
  void hessian_times(const Vertices& P, Vertices& out, bool psd = false) const;
  /// Adds the diagonal of H (3#V, in the order of X's row-major data) to `diag`.
  void add_hessian_diagonal(Eigen::VectorXd& diag) const;

  /// Enclosed volume and absolute gas pressure at the linearization point.
  double volume() const { return volume_; }
  double pressure() const { return pressure_; }
  /// Volume gradient at the linearization point (#V by 3).
  const Vertices& volume_gradient() const { return grad_volume_; }

  const EnvelopeModel& envelope() const { return env_; }
  const Gas* gas() const { return gas_; }
  double ambient_pressure() const { return p_ambient_; }

 private:
  const EnvelopeModel& env_;
  const Gas* gas_;
  double p_ambient_;
  Vertices X_;            // linearization point
  Vertices grad_volume_;  // ∇V at X_
  double volume_ = 0, pressure_ = 0, dp_dv_ = 0;
  std::vector<TriangleHessian> membrane_hessians_;  // #F projected blocks at X_ (membranes)
};

/// U as the function Newton minimises (newton.hpp): the static solver's objective. Holds a
/// reference to `U`, which must outlive it.
class PotentialObjective final : public Objective {
 public:
  explicit PotentialObjective(Potential& u) : U_(u) {}
  double value(const Vertices& X) override { return U_.energy(X); }
  double gradient(const Vertices& X, Vertices& G) override { return U_.gradient(X, G); }
  void linearize(const Vertices& X) override { U_.linearize(X); }
  void hessian_times(const Vertices& P, Vertices& out) override { U_.hessian_times(P, out); }
  Eigen::VectorXd hessian_diagonal() override {
    Eigen::VectorXd d = Eigen::VectorXd::Zero(3 * U_.envelope().rest.num_vertices());
    U_.add_hessian_diagonal(d);
    return d;
  }

 private:
  Potential& U_;
};

}  // namespace balloon
