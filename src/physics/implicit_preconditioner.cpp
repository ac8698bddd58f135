// The implicit step's preconditioners (implicit_objective.hpp): block Jacobi, and the
// smoothed-aggregation multigrid (multigrid.hpp) on the assembled 3x3-block matrix, with the
// per-mesh choice between them.
#include <Eigen/SparseCore>
#include <algorithm>
#include <vector>

#include "physics/implicit_objective.hpp"

namespace balloon {

void ImplicitObjective::choose_preconditioner() {
  bool want = false;
  if (env_->membrane) {
    want = false;  // the assembled matrix has no membrane blocks: Jacobi only
  } else if (mode_ == ImplicitPreconditioner::Multigrid) {
    want = true;
  } else if (mode_ == ImplicitPreconditioner::Automatic) {
    want = amg_chosen_;  // see begin_step
  }
  // Negative curvature met under multigrid (a slack or buckling state): block Jacobi for the
  // next Newton iteration, then multigrid again. CG stops there and Newton takes the iterate so
  // far, which with multigrid was a short step, again and again (heart_foil.obj stalled at
  // Newton's 50 iterations at step 33 so); block Jacobi's longer iterate gets past. (Jacobi for
  // the rest of the step instead: as robust on the bench's meshes at dt 1 and 2 ms, but
  // fertility.off diverged at dt 4 ms, as it does with Jacobi alone, and 2-4x the CG products
  // on fertility and heart_foil.)
  if (amg_suspended_) want = false;
  ++step_linearizations_;
  if (!amg_active_) ++linearizations_;
  if (want != amg_active_) Xl_.resize(0, 3);  // a full linearisation builds (or drops) it
  amg_active_ = want;
}

void ImplicitObjective::assemble_multigrid_matrix() {
  const Edges& E = env_->rest.edges();
  const Eigen::Index n = blocks_.rows(), m = E.rows();
  const int* ed = E.data();
  if (amg_diag_pos_.size() != static_cast<size_t>(3 * n)) {
    // the pattern: every vertex's diagonal block and every edge's two blocks
    std::vector<Eigen::Triplet<double, int>> t;
    t.reserve(static_cast<size_t>(9 * (n + 2 * m)));
    auto block = [&t](int a, int b) {
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) t.emplace_back(3 * a + r, 3 * b + c, 0.0);
    };
    for (int i = 0; i < n; ++i) block(i, i);
    for (Eigen::Index e = 0; e < m; ++e) {
      block(ed[2 * e], ed[2 * e + 1]);
      block(ed[2 * e + 1], ed[2 * e]);
    }
    amg_matrix_.resize(3 * n, 3 * n);
    amg_matrix_.setFromTriplets(t.begin(), t.end());
    amg_matrix_.makeCompressed();
    const int* outer = amg_matrix_.outerIndexPtr();
    const int* inner = amg_matrix_.innerIndexPtr();
    auto where = [&](int row, int col) {
      return static_cast<int>(std::lower_bound(inner + outer[row], inner + outer[row + 1], col) - inner);
    };
    amg_diag_pos_.resize(static_cast<size_t>(3 * n));
    for (int i = 0; i < n; ++i)
      for (int r = 0; r < 3; ++r) amg_diag_pos_[static_cast<size_t>(3 * i + r)] = where(3 * i + r, 3 * i);
    amg_edge_pos_.resize(static_cast<size_t>(6 * m));
    for (Eigen::Index e = 0; e < m; ++e) {
      const int i = ed[2 * e], j = ed[2 * e + 1];
      for (int r = 0; r < 3; ++r) {
        amg_edge_pos_[static_cast<size_t>(6 * e + r)] = where(3 * i + r, 3 * j);
        amg_edge_pos_[static_cast<size_t>(6 * e + 3 + r)] = where(3 * j + r, 3 * i);
      }
    }
  }
  double* val = amg_matrix_.valuePtr();
  for (Eigen::Index i = 0; i < n; ++i) {
    Eigen::Matrix3d B =
        Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(blocks_.row(i).data());
    B.diagonal().array() += mass_diag_(i);
    if (gas_) B -= dp_dv_ * (grad_lin_.row(i).transpose() * grad_lin_.row(i));
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) val[amg_diag_pos_[static_cast<size_t>(3 * i + r)] + c] = B(r, c);
  }
  // (the gas's geometric stiffness −(p − p_amb) ∇²V is left out: without the rank-one term's
  // off-diagonal part, which the assembled matrix cannot hold sparsely, it made the matrix
  // indefinite along the inflation mode at a high fill, and keeping it changed no CG count on
  // bear, quadknot, spot or torus)
  for (Eigen::Index e = 0; e < m; ++e) {
    const double* B = edge_blocks_.row(e).data();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) {
        val[amg_edge_pos_[static_cast<size_t>(6 * e + r)] + c] = -B[3 * r + c];
        val[amg_edge_pos_[static_cast<size_t>(6 * e + 3 + r)] + c] = -B[3 * r + c];
      }
  }
}

Eigen::VectorXd ImplicitObjective::hessian_diagonal() {
  Eigen::VectorXd d(3 * inverse_blocks_.rows());
  for (Eigen::Index i = 0; i < inverse_blocks_.rows(); ++i)
    for (int k = 0; k < 3; ++k) d(3 * i + k) = blocks_(i, 4 * k) + mass_diag_(i);
  return d;
}

void ImplicitObjective::precondition(const Vertices& r, Vertices& z) {
  const Eigen::Index n = r.rows();
  z.resize(n, 3);
  if (amg_active_ && amg_.ready()) {
    amg_.apply(r.data(), z.data());
    return;
  }
  ++preconditioner_calls_;
  const double* rr = r.data();
  const double* b = inverse_blocks_.data();
  double* zz = z.data();
  for (Eigen::Index i = 0; i < n; ++i) {
    const double* B = b + 9 * i;
    const double r0 = rr[3 * i], r1 = rr[3 * i + 1], r2 = rr[3 * i + 2];
    zz[3 * i] = B[0] * r0 + B[1] * r1 + B[2] * r2;
    zz[3 * i + 1] = B[3] * r0 + B[4] * r1 + B[5] * r2;
    zz[3 * i + 2] = B[6] * r0 + B[7] * r1 + B[8] * r2;
  }
}

}  // namespace balloon
