#pragma once
/// \file multigrid.hpp
/// Internal: smoothed-aggregation algebraic multigrid (Vaněk, Mandel, Brezina 1996) for a
/// symmetric positive definite matrix whose unknowns come in nodes of 3 (a vertex's x, y, z),
/// used as a preconditioner for CG.
///
/// setup() builds the hierarchy from the matrix A and the node positions: on each level the
/// strong connections between nodes (|A_ij|_F > θ sqrt(|A_ii|_F |A_jj|_F)), aggregates grown
/// from them in node order (a node and its free strong neighbours; the rest joined to the
/// aggregate they are most strongly tied to; nodes with no strong tie stay out of the coarse
/// space, the smoother has them), the tentative prolongator from the near-null space restricted
/// to each aggregate and orthonormalised (the 3 translations, and with `rotations` the 3
/// rotations about the aggregate's centre: the modes of a shell that bends without stretching),
/// smoothed by one damped-Jacobi sweep P = (I − ω D⁻¹ A) P_tent with ω = (4/3) / ρ̂, ρ̂ the
/// Gershgorin bound on ρ(D⁻¹ A), and the Galerkin products A_c = Pᵀ A P. The coarsest level is
/// factored by Cholesky. refresh() keeps the aggregates and prolongators and recomputes only the
/// Galerkin products and the factor for a new matrix of the same pattern.
///
/// apply() is one V-cycle from a zero guess: a forward Gauss–Seidel sweep (3x3 block Gauss–Seidel
/// on the finest level, point Gauss–Seidel below), the coarse
/// correction, a backward Gauss–Seidel sweep, so the preconditioner is symmetric, and positive
/// definite whenever A is (the two sweeps are each other's adjoint, and each is convergent for an
/// SPD A). Everything runs on one thread in a fixed order: the result does not depend on the
/// thread count.

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <vector>

namespace balloon::detail {

using SparseRows = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;

struct AmgOptions {
  double strength = 0.08;   ///< θ of the strong connections
  bool rotations = true;    ///< rotations in the near-null space besides translations
  int max_levels = 8;
  int coarse_size = 120;    ///< unknowns at which a level is solved directly
  bool smooth_prolongator = true;
};

class SmoothedAggregationAmg {
 public:
  /// Builds the hierarchy for A (3n by 3n, symmetric, full pattern) and positions (n by 3,
  /// row-major). False when it could not (a coarse matrix that is not positive definite).
  bool setup(const SparseRows& A, const double* positions, const AmgOptions& options = {});
  /// New values for the finest matrix (same pattern as setup's), for the smoother; with
  /// `products` the Galerkin products and the coarse factor again (else the coarse levels keep
  /// the older matrix's: the cycle stays symmetric positive definite, only less exact).
  bool refresh(const SparseRows& A, bool products = true);
  /// z = M⁻¹ r (3n each), one symmetric V-cycle.
  void apply(const double* r, double* z) const;
  bool ready() const { return ready_; }
  int levels() const { return static_cast<int>(levels_.size()); }
  /// Unknowns on level l (0: finest).
  Eigen::Index size(int l) const { return levels_[static_cast<size_t>(l)].A.rows(); }
  /// Σ over the levels of the non-zeros, relative to the finest matrix's.
  double operator_complexity() const;

 private:
  struct Level {
    SparseRows A;        // this level's matrix
    SparseRows P, R;     // to the next coarser level and back (R = Pᵀ); empty on the coarsest
    Eigen::VectorXd inv_diag;
    // the finest level in 3x3 blocks: block rows' off-diagonal blocks (columns, 9 values each,
    // row-major) and inverted diagonal blocks
    std::vector<int> brow, bcol;
    std::vector<double> bval, dinv;
    mutable Eigen::VectorXd x, b, res;
  };
  bool galerkin();  // A_{l+1} = R_l A_l P_l for all l, inverse diagonals and the coarse factor
  void fine_blocks();  // the finest level's 3x3 block form and inverse diagonal
  void cycle(size_t l) const;
  std::vector<Level> levels_;
  Eigen::MatrixXd coarse_;  // the coarsest matrix's Cholesky factor (lower triangle)
  bool ready_ = false;
};

}  // namespace balloon::detail
