#pragma once
/// \file newton.hpp
/// Truncated Newton minimisation (Newton–CG with a line search), matrix-free. Used by the static
/// equilibrium solver and by the implicit Euler step, which minimise different energies.

#include <Eigen/Core>
#include <functional>

#include "balloon/geometry/tri_mesh.hpp"

namespace balloon {

/// The function to minimise over positions X (#V by 3).
struct Objective {
  virtual ~Objective() = default;
  /// f(X).
  virtual double value(const Vertices& X) = 0;
  /// f(X) and its gradient G (overwritten).
  virtual double gradient(const Vertices& X, Vertices& G) = 0;
  /// Linearises at X (caches what hessian_times needs).
  virtual void linearize(const Vertices& X) = 0;
  /// out = H P at the linearisation point.
  virtual void hessian_times(const Vertices& P, Vertices& out) = 0;
  /// Diagonal of H (3#V, row-major order of X) for the Jacobi preconditioner.
  virtual Eigen::VectorXd hessian_diagonal() = 0;
  /// True when precondition() applies a preconditioner of its own (then hessian_diagonal() is
  /// not called).
  virtual bool has_preconditioner() const { return false; }
  /// z = P⁻¹ r with P symmetric positive definite, an approximation of H at the linearisation
  /// point (#V by 3 each).
  virtual void precondition(const Vertices& r, Vertices& z) { z = r; }
  /// Told when CG meets a direction d with dᵀ H d ≤ 0 (and stops there), so an objective can
  /// change how it preconditions the next Newton iteration. Does nothing by default.
  virtual void negative_curvature() {}
  /// The largest α in (0, 1] such that the straight path X + t P, 0 ≤ t ≤ α, is admissible (for
  /// contact: crosses no surface, by a continuous collision check). The line search starts
  /// from it. 1 by default.
  virtual double max_step(const Vertices& /*X*/, const Vertices& /*P*/) { return 1.0; }
};

/// Buffers of minimize_newton, kept between calls so that repeated solves (one per implicit
/// step) do not allocate.
struct NewtonWorkspace {
  Vertices G, Gt, Xt, p, r, z, d, Hd;
  Eigen::VectorXd inv_diag;
};

struct NewtonOptions {
  double gradient_tolerance = 1e-9;  ///< stop when max_i |G_i| ≤ this (absolute)
  int max_iterations = 200;
  int max_cg_iterations = 2000;
  /// Remove the rigid motions (three translations, and three infinitesimal rotations about the
  /// current vertex centroid) from every step: for energies invariant under rigid motion, whose
  /// Hessian is singular along them. The CG residuals, preconditioned residuals, Hessian products
  /// and the step are projected onto their orthogonal complement.
  bool remove_rigid_motion = false;
};

struct NewtonResult {
  bool converged = false;
  int iterations = 0;
  int cg_iterations = 0;
  double gradient_norm = 0;  ///< max_i |G_i| at the end
  double value = 0;
};

/// Minimises `f` starting from X (changed in place). Each Newton step solves H p = −G by
/// Jacobi-preconditioned CG to a relative residual min(0.5, sqrt(|G|/|G0|)) (stopping early at
/// negative curvature), then backtracks from α = f.max_step(X, p) ≤ 1 (Armijo, or a smaller gradient where the
/// change in f is below rounding). Never throws for lack of convergence: the result says.
/// `workspace`, when given, holds the buffers between calls.
NewtonResult minimize_newton(Objective& f, Vertices& X, const NewtonOptions& options,
                             NewtonWorkspace* workspace = nullptr);

}  // namespace balloon
