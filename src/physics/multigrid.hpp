#pragma once
/// \file multigrid.hpp
/// Internal: smoothed-aggregation algebraic multigrid (Vaněk, Mandel, Brezina 1996) for a
/// symmetric positive definite matrix of 3x3 blocks (a vertex's x, y, z), as a preconditioner
/// for CG.
///
/// setup() builds the hierarchy: on each level the strong connections between nodes
/// (|A_ij|_F > θ sqrt(|A_ii|_F |A_jj|_F)); aggregates grown from them in node order (a node and
/// its free strong neighbours; the rest joined to the first pass's aggregate they are most
/// strongly tied to, then what is left with its free strong neighbours; nodes with no strong tie
/// stay out of the coarse space, the smoother has them); the tentative prolongator from the near
/// null space, the 3 translations of each aggregate, orthonormal (1/√|a| per node); smoothed by
/// one damped-Jacobi sweep P = (I − ω D⁻¹ A_s) P_tent on the scalar matrix A_s,ij = tr(A_ij)/3
/// (a filtered matrix, so that P stays a scalar prolongator times the 3x3 identity and every
/// level keeps 3x3 blocks), ω = (4/3) / ρ(D⁻¹ A_s) (20 power iterations from a fixed start);
/// and the Galerkin products A_c = Pᵀ A P. The coarsest level (at most `coarse_size` unknowns)
/// is factored by dense Cholesky.
///
/// apply() is one V-cycle from a zero guess: forward 3x3 block Gauss–Seidel, the coarse
/// correction, backward block Gauss–Seidel. The two sweeps are each other's adjoint, so the
/// preconditioner is symmetric, and positive definite when A is (each sweep is convergent for
/// an SPD matrix and the coarsest solve exact).
/// refresh() takes new values for the finest matrix (same pattern): its blocks for the smoother
/// always, and with `products` the Galerkin products and the coarse factor again; without, the
/// coarse levels keep an older matrix's products, which leaves the cycle symmetric positive
/// definite, only a less exact coarse correction.
/// Everything runs on the caller's thread in a fixed order: results do not depend on the thread
/// count.
///
/// (Tried and dropped: the 3 rotations of each aggregate in the near null space besides the
/// translations, with a per-aggregate QR: on bear.obj 15% fewer CG iterations but 6 unknowns
/// per aggregate and denser coarse levels made each step 40% dearer; point Gauss–Seidel on
/// scalar rows: twice the iterations of block Gauss–Seidel.)

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <vector>

namespace balloon::detail {

using SparseRows = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;

struct AmgOptions {
  double strength = 0.08;  ///< θ of the strong connections
  int max_levels = 8;
  int coarse_size = 120;   ///< unknowns at which a level is solved directly
};

/// A square matrix of 3x3 blocks, by block rows (columns sorted, the diagonal block included).
struct BlockRows {
  int n = 0;                 // block rows
  std::vector<int> row, col; // n + 1; one per block
  std::vector<double> val;   // 9 per block, row-major
  std::vector<int> diag;     // n: the diagonal block's index
};

class SmoothedAggregationAmg {
 public:
  /// Builds the hierarchy for A (3n by 3n, symmetric, every 3x3 block of its pattern full).
  /// False when it could not (a block or a coarse matrix that is not positive definite).
  bool setup(const SparseRows& A, const AmgOptions& options = {});
  bool refresh(const SparseRows& A, bool products = true);
  /// z = M⁻¹ r (3n each), one symmetric V-cycle.
  void apply(const double* r, double* z) const;
  bool ready() const { return ready_; }
  int levels() const { return static_cast<int>(levels_.size()); }
  /// Unknowns on level l (0: finest).
  int size(int l) const { return 3 * levels_[static_cast<size_t>(l)].A.n; }
  /// Σ over the levels of the blocks, relative to the finest matrix's.
  double operator_complexity() const;

 private:
  struct Level {
    BlockRows A;
    std::vector<double> dinv;  // 9 per block row: the inverted diagonal blocks
    // to the next coarser level: P (rows of this level, scalar weights) and R = Pᵀ
    std::vector<int> prow, pcol, rrow, rcol;
    std::vector<double> pval, rval;
    mutable std::vector<double> x, b, res;
  };
  void galerkin(size_t l);  // level l + 1's matrix from level l's
  bool products();  // the Galerkin products below the finest level, then factor()
  bool factor();    // the inverted diagonal blocks and the coarsest level's Cholesky factor
  bool invert_diagonal(Level& L);
  void cycle(size_t l) const;
  std::vector<Level> levels_;
  Eigen::MatrixXd coarse_;  // the coarsest matrix's Cholesky factor (lower triangle)
  bool ready_ = false;
};

}  // namespace balloon::detail
