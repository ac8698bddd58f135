#pragma once
/// \file implicit_objective.hpp
/// Internal: the implicit (backward) Euler step as a minimisation, on flat arrays.
///
/// The step from (x_n, v_n) over h is the minimiser over the new positions x of the incremental
/// potential
///   E(x) = 1/(2h²) |x − x̃|²_M + U(x) + (1/2h) (x − x_n)ᵀ D (x − x_n)
///          + (c_air / 2h) |x − x_n|²_M + h (k_d / 6) |u(x)|³,
/// with
///   x̃ = x_n + h v_n + h² M⁻¹ f_ext          f_ext: gravity and buoyancy at x_n (explicit),
///   U                                        springs or membrane, gas and ambient pressure
///                                            (potential.hpp),
///   D                                        edge damping along the edge directions at x_n,
///   c_air                                    air damping (1/s): dissipation ½ c_air m |v|²,
///   u(x) = Σ_i w_i (x_i − x_n,i) / h − wind  the balloon's velocity through the air, w_i = m_i/M,
///   k_d = C_d ρ_air A⊥                       drag, with A⊥ and ρ_air held at x_n for the step:
///                                            dissipation (1/6) k_d |u|³ of the mean velocity.
/// Its stationarity condition is backward Euler, M (v − v_n) = h f(x, v) with v = (x − x_n)/h:
/// springs, gas, edge damping (directions at x_n), air damping and drag (at the new velocity)
/// are implicit; gravity and buoyancy (volume and air density at x_n) are explicit.
///
/// A gradient is one pass over the edges, one over the faces and one over the vertices (two more
/// with air damping or drag); a Hessian product is one pass over the edges (springs, damping and
/// the gas's geometric stiffness, from what linearize cached) and one over the vertices (mass,
/// air damping and the gas's rank-one term; the drag's rank-three term adds two). A membrane
/// envelope adds its element kernel (membrane.hpp) to the face pass of the gradient, and the
/// projected 9 by 9 block of every triangle, cached by linearize, to the Hessian product (its
/// springs have k = 0, so the edges carry the damping only). Edges and faces
/// run in two fixed halves, on two threads when asked. The preconditioner is block Jacobi (3×3
/// per vertex) or smoothed-aggregation multigrid (multigrid.hpp) built from the assembled
/// matrix: mass/h², the springs with compressed springs' lateral stiffness clamped to 0 (as
/// block Jacobi's), edge damping and the gas's rank-one term on the diagonal blocks only (the
/// gas's geometric stiffness is left out, so the matrix stays positive definite). Its aggregates
/// and prolongators are kept for the mesh and h, its Galerkin products refreshed at every fourth
/// full linearisation (chord steps keep it all). Automatic (the default): block Jacobi for the
/// first step on a mesh, then multigrid for good on a spring envelope of at least 256 vertices
/// where that step took more than 15 preconditioner applications per Newton iteration; under
/// multigrid, the Newton iteration after one that met negative curvature (pᵀ H p ≤ 0 in a
/// Hessian product) runs block Jacobi. The choice is made from counts, so it does not depend on
/// load, and the preconditioner runs on one thread, so a step's result does not depend on the
/// thread count. (A coarse correction on the translation was tried for air damping and drag and
/// dropped: once the step starts from the centre of mass's exact step, it changed no CG count on the default
/// scene and three of 86 on a drag-dominated one, for a pass per CG iteration.)
/// implicit_objective.cpp has the objective, its gradient, linearisation and Hessian product;
/// implicit_preconditioner.cpp the preconditioners, the choice and the multigrid's matrix.

#include <Eigen/Core>
#include <vector>

#include "balloon/physics/envelope.hpp"
#include "physics/membrane_pass.hpp"
#include "physics/multigrid.hpp"
#include "balloon/physics/gas.hpp"
#include "balloon/physics/newton.hpp"

namespace balloon {

/// The velocity-dependent forces of the step, as dissipation potentials of the new velocity.
/// The preconditioner of the CG solves (see the file's note).
enum class ImplicitPreconditioner {
  Automatic,    ///< block Jacobi, switched to multigrid for good where Jacobi needs many products
  BlockJacobi,  ///< always block Jacobi
  Multigrid,    ///< always smoothed-aggregation multigrid (block Jacobi for a membrane)
};

struct ImplicitDissipation {
  double air = 0;                                  ///< c_air, 1/s
  double drag = 0;                                 ///< k_d = C_d ρ_air A⊥, kg/m (0: no drag)
  Eigen::Vector3d wind = Eigen::Vector3d::Zero();  ///< m/s
};

class ImplicitObjective final : public Objective {
 public:
  /// Sets up the step from x_n (#V by 3; it must stay in place until the step is taken), x̃
  /// (#V by 3), the vertex masses m_i (#V), h > 0 and the edge damping c_edge (N s/m).
  /// `lengths_n`, when not null, holds the #E edge lengths at x_n. `gas` may be null (popped).
  /// `threads` is 1 or 2. `env.weight` spreads the drag.
  void begin_step(const EnvelopeModel& env, const Gas* gas, double p_ambient, const Vertices& x_n,
                  const Vertices& x_tilde, const Eigen::VectorXd& mass, double h, double c_edge,
                  const double* lengths_n, int threads,
                  const ImplicitDissipation& dissipation = {});

  double value(const Vertices& X) override { return gradient(X, scratch_); }
  double gradient(const Vertices& X, Vertices& G) override;
  void linearize(const Vertices& X) override;
  /// Contact's 3x3 Hessian blocks per vertex (#V by 9, row-major blocks; contact_objective.hpp),
  /// added to the preconditioner's diagonal blocks at the next linearize(), which then takes a
  /// full linearisation (no chord step); null: none. The matrix must stay in place until then.
  void set_contact_blocks(const Eigen::Matrix<double, Eigen::Dynamic, 9, Eigen::RowMajor>* blocks) {
    contact_blocks_ = blocks;
  }
  /// Drops the kept linearisation (after a failed solve: the point it was taken at is no guide).
  void forget_linearization() { Xl_.resize(0, 3); }
  void hessian_times(const Vertices& P, Vertices& out) override;
  Eigen::VectorXd hessian_diagonal()
      override;  // not used by Newton: precondition() is block Jacobi
  bool has_preconditioner() const override { return true; }
  void precondition(const Vertices& r, Vertices& z) override;
  /// Under multigrid, negative curvature suspends it until the next full linearisation.
  void negative_curvature() override {
    if (amg_active_) amg_suspended_ = true;
  }

  /// Chooses the preconditioner (Automatic by default); takes effect at the next linearize().
  void set_preconditioner(ImplicitPreconditioner p) { mode_ = p; }
  /// True when precondition() runs the multigrid V-cycle (else block Jacobi).
  bool multigrid_active() const { return amg_active_ && amg_.ready(); }
  /// The matrix the multigrid is built from at the last linearisation (3#V by 3#V, row-major
  /// unknowns): the Hessian with compressed springs' lateral stiffness clamped to 0, without the
  /// gas's geometric stiffness, and with its rank-one term on the diagonal blocks only. Empty
  /// unless multigrid has been active.
  const detail::SparseRows& multigrid_matrix() const { return amg_matrix_; }
  const detail::SmoothedAggregationAmg& multigrid() const { return amg_; }

  /// True when the last gradient() was taken at X's storage: its edge lengths (#E) and, with
  /// gas, enclosed volume then belong to X (Newton's last evaluation is at the point it returns).
  bool evaluated_at(const Vertices& X) const { return last_x_ != nullptr && last_x_ == X.data(); }
  Eigen::VectorXd& lengths() { return lengths_; }
  bool have_volume() const { return have_volume_; }
  /// With a membrane, its survey at the last gradient()'s X.
  const MembraneSurvey& membrane_survey() const { return membrane_survey_; }
  double volume() const { return volume_; }

 private:
  template <bool kDamped>
  double edge_gradient(const Vertices& X, Vertices& G, Eigen::Index begin, Eigen::Index end);
  template <bool kDamped, bool kGas>
  void edge_hessian_times(const Vertices& P, Vertices& out, Eigen::Index begin,
                          Eigen::Index end) const;
  /// Σ_{begin ≤ i < end} w_i (x_i − x_n,i).
  Eigen::Vector3d weighted_displacement(const Vertices& X, Eigen::Index begin,
                                        Eigen::Index end) const;
  /// u(X) = Σ w_i (x_i − x_n,i) / h − wind.
  Eigen::Vector3d drag_velocity(const Vertices& X) const;

  const EnvelopeModel* env_ = nullptr;
  Vertices wv_;  // per edge, −(p − p_amb)(x_l − x_k)/6 at the linearisation
  const Gas* gas_ = nullptr;
  double p_amb_ = 0, c_h_ = 0, gauge_ = 0, dp_dv_ = 0, min_rest_ = 0, h_ = 0;
  const Vertices* xn_ = nullptr;
  const Vertices* xt_ = nullptr;
  Eigen::VectorXd mh2_, mc_, mass_diag_, lateral_, along_, lengths_,
      inv_;        // along_ = k − lateral_; inv_: scratch
  double kd_ = 0;  // drag k_d
  // mh2_ = m/h², mc_ = c_air m/h (empty without air damping), mass_diag_ = their sum
  Eigen::Vector3d wind_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d u_lin_ = Eigen::Vector3d::Zero();  // u at the linearisation
  Eigen::Vector3d ref_ = Eigen::Vector3d::Zero();
  Vertices un_, u_, Xl_, grad_lin_, scratch_;
  Eigen::Matrix<double, Eigen::Dynamic, 9, Eigen::RowMajor> blocks_, inverse_blocks_;
  const double* last_x_ = nullptr;             // storage of the last gradient()'s X
  static constexpr int kHalves = 2;            // edges, faces and vertices in two fixed halves
  int threads_ = 1;                            // 1 or 2: the halves on one thread or two
  Vertices part_[kHalves], gv_part_[kHalves];  // per half: springs (or H P), ∇V
  double volume_ = 0;
  bool have_volume_ = false;
  std::vector<TriangleHessian> face_hessians_;  // membranes: #F projected blocks at Xl_
  // multigrid: the assembled matrix (pattern fixed per mesh), where each edge's two off-diagonal
  // blocks and each vertex's diagonal block start in its rows, the edges' 3x3 blocks
  void assemble_multigrid_matrix();
  void choose_preconditioner();
  ImplicitPreconditioner mode_ = ImplicitPreconditioner::Automatic;
  detail::SparseRows amg_matrix_;
  std::vector<int> amg_edge_pos_, amg_diag_pos_;  // #E x 6 (3 rows of (i,j), 3 of (j,i)), 3#V
  Eigen::Matrix<double, Eigen::Dynamic, 9, Eigen::RowMajor> edge_blocks_;
  detail::SmoothedAggregationAmg amg_;
  bool amg_active_ = false, amg_built_ = false;
  // for the automatic choice: Newton iterations and preconditioner applications under Jacobi,
  // steps on this mesh, Newton iterations in the current step
  long linearizations_ = 0, preconditioner_calls_ = 0, steps_ = 0, step_linearizations_ = 0;
  bool amg_chosen_ = false, amg_suspended_ = false;
  const EnvelopeModel* counted_env_ = nullptr;
  Eigen::Index counted_vertices_ = -1;
  double amg_h_ = 0;
  long amg_since_products_ = 0;
  MembraneSurvey membrane_survey_;
  const Eigen::Matrix<double, Eigen::Dynamic, 9, Eigen::RowMajor>* contact_blocks_ = nullptr;
};

}  // namespace balloon
