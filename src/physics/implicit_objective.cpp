#include "physics/implicit_objective.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "physics/forces.hpp"
#include "physics/simulation_internal.hpp"
#include "physics/spring_kernel.hpp"

namespace balloon {

using detail::chunk_range;
using detail::spring_energy_term;
using detail::spring_lateral;
using detail::spring_tension;

void ImplicitObjective::begin_step(const EnvelopeModel& env, const Gas* gas, double p_ambient,
                                   const Vertices& x_n, const Vertices& x_tilde,
                                   const Eigen::VectorXd& mass, double h, double c_edge,
                                   const double* lengths_n, int threads,
                                   const ImplicitDissipation& dissipation) {
  // a linearisation kept from an earlier step (the chord step) belongs to this mesh, gas and h
  // only (its blocks hold the damping's c/h)
  if (env_ != &env || (gas_ == nullptr) != (gas == nullptr) || Xl_.rows() != x_n.rows() ||
      lateral_.size() != env.rest.edges().rows() || h != h_)
    Xl_.resize(0, 3);
  if (counted_env_ != &env || counted_vertices_ != x_n.rows()) {
    // a new mesh: the automatic choice is made afresh, the multigrid's pattern built again
    counted_env_ = &env;
    counted_vertices_ = x_n.rows();
    linearizations_ = preconditioner_calls_ = steps_ = step_linearizations_ = 0;
    amg_active_ = amg_built_ = amg_chosen_ = false;
    amg_edge_pos_.clear();
    amg_diag_pos_.clear();
  }
  if (amg_built_ && amg_h_ != h) amg_built_ = false;  // new masses over h²: new aggregates
  // The automatic rule, from counts (not times, so that it does not depend on the machine's
  // load): block Jacobi for the first kSteps steps on a mesh; then multigrid for good where
  // it took more than kProducts preconditioner applications per Newton iteration (the
  // icosphere and a UV sphere take 7-9 on the first step, the irregular meshes 35-95), on a mesh
  // of at least kVertices vertices (below, the hierarchy is one dense factor and Jacobi is
  // cheaper).
  constexpr long kSteps = 1, kProducts = 15;
  constexpr Eigen::Index kVertices = 256;
  if (mode_ == ImplicitPreconditioner::Automatic && !amg_chosen_ && steps_ == kSteps && !env.membrane)
    amg_chosen_ = x_n.rows() >= kVertices && preconditioner_calls_ > kProducts * linearizations_;
  ++steps_;
  step_linearizations_ = 0;
  amg_suspended_ = false;
  env_ = &env;
  threads_ = threads;
  gas_ = gas;
  p_amb_ = p_ambient;
  xn_ = &x_n;
  xt_ = &x_tilde;
  h_ = h;
  c_h_ = c_edge / h;
  mh2_ = (1.0 / (h * h)) * mass;
  if (dissipation.air > 0) {
    mc_ = (dissipation.air / h) * mass;  // (c_air / h) m_i
    mass_diag_ = mh2_ + mc_;
  } else {
    mc_.resize(0);
    mass_diag_ = mh2_;
  }
  kd_ = dissipation.drag;
  wind_ = dissipation.wind;
  const Edges& E = env.rest.edges();
  un_.resize(E.rows(), 3);
  if (c_edge > 0) {
    // ê_n = (x_j − x_i) / L_n, with L_n the last check's lengths when they are at x_n (else
    // measured here); the divisions in a loop of their own, without gathers in the way
    const int* ed = E.data();
    const double* x = x_n.data();
    double* u = un_.data();
    inv_.resize(E.rows());
    double* inv = inv_.data();
    for (Eigen::Index e = 0; e < E.rows(); ++e) {
      const int i = ed[2 * e], j = ed[2 * e + 1];
      for (int c = 0; c < 3; ++c) u[3 * e + c] = x[3 * j + c] - x[3 * i + c];
      if (!lengths_n)
        inv[e] = std::sqrt(u[3 * e] * u[3 * e] + u[3 * e + 1] * u[3 * e + 1] +
                           u[3 * e + 2] * u[3 * e + 2]);
    }
    const double* L = lengths_n ? lengths_n : inv;
    for (Eigen::Index e = 0; e < E.rows(); ++e) inv[e] = 1.0 / L[e];
    for (Eigen::Index e = 0; e < E.rows(); ++e)
      for (int c = 0; c < 3; ++c) u[3 * e + c] *= inv[e];
  }
  // the vertex centroid, summed in a fixed order (an Eigen reduction into a member may take a
  // vectorised path or not by the member's address, and round differently)
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (Eigen::Index i = 0; i < x_n.rows(); ++i)
    for (int c = 0; c < 3; ++c) sum(c) += x_n.data()[3 * i + c];
  ref_ = sum / static_cast<double>(x_n.rows());
  last_x_ = nullptr;
}

Eigen::Vector3d ImplicitObjective::weighted_displacement(const Vertices& X, Eigen::Index begin,
                                                         Eigen::Index end) const {
  const double* x = X.data();
  const double* xn = xn_->data();
  const double* w = env_->weight.data();
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  for (Eigen::Index i = begin; i < end; ++i)
    for (int c = 0; c < 3; ++c) s(c) += w[i] * (x[3 * i + c] - xn[3 * i + c]);
  return s;
}

Eigen::Vector3d ImplicitObjective::drag_velocity(const Vertices& X) const {
  // in the same two halves as the gradient's sum, so both give the same u to the last bit
  const Eigen::Index n = X.rows();
  const auto [a0, a1] = chunk_range(n, 0, kHalves);
  const auto [b0, b1] = chunk_range(n, 1, kHalves);
  return (weighted_displacement(X, a0, a1) + weighted_displacement(X, b0, b1)) / h_ - wind_;
}

double ImplicitObjective::gradient(const Vertices& X, Vertices& G) {
  const Faces& F = env_->rest.F();
  const Eigen::Index n = X.rows(), m = env_->rest.edges().rows(), nf = F.rows();
  lengths_.resize(m);
  const bool gas = gas_ != nullptr;
  // edges and faces in two fixed halves, each into its own buffers (on two threads when
  // threads_ = 2; the same sums either way)
  const MembraneMaterial* membrane = env_->membrane ? &*env_->membrane : nullptr;
  double energy_half[kHalves] = {}, six_half[kHalves] = {};
  MembraneSurvey membrane_half[kHalves];
  Eigen::Vector3d wd_half[kHalves] = {Eigen::Vector3d::Zero(),
                                      Eigen::Vector3d::Zero()};  // Σ w (x − x_n)
#pragma omp parallel for num_threads(threads_) schedule(static) if (threads_ > 1)
  for (int c = 0; c < kHalves; ++c) {
    Vertices& springs = c == 0 ? G : part_[c];  // the first half goes straight into G
    springs.setZero(n, 3);
    const auto [e0, e1] = chunk_range(m, c, kHalves);
    energy_half[c] = c_h_ > 0 ? edge_gradient<true>(X, springs, e0, e1)
                              : edge_gradient<false>(X, springs, e0, e1);
    const auto [f0, f1] = chunk_range(nf, c, kHalves);
    if (membrane)
      membrane_half[c] = membrane_pass(*membrane, env_->membrane_rest, F, X, f0, f1, 1.0, springs);
    if (gas) {
      gv_part_[c].setZero(n, 3);
      six_half[c] = volume_gradient_range(F, X, ref_, f0, f1, gv_part_[c]);
    }
    if (kd_ > 0) {
      const auto [v0, v1] = chunk_range(n, c, kHalves);
      wd_half[c] = weighted_displacement(X, v0, v1);
    }
  }
  double energy = energy_half[0] + energy_half[1];
  if (membrane) {
    membrane_survey_ = membrane_half[0];
    merge_survey(membrane_survey_, membrane_half[1]);
    energy += membrane_survey_.energy;
  }
  double gauge = 0;
  have_volume_ = gas;
  if (gas) {
    volume_ = (six_half[0] + six_half[1]) / 6.0;
    // An inverted or collapsed envelope (a line-search trial on a slack one) has no gas energy:
    // it is +∞ (−nRT ln V as V → 0+), and the line search backs off; the gradient stays finite.
    if (volume_ > 0) {
      energy += gas_->energy(volume_) + p_amb_ * volume_;
      gauge = gas_->pressure(volume_) - p_amb_;  // ∂U/∂x = −(p − p_amb) ∇V
    } else {
      energy = std::numeric_limits<double>::infinity();
    }
  }
  const double* x = X.data();
  const double* xt = xt_->data();
  const double* s1 = part_[1].data();
  const double* gv0 = gas ? gv_part_[0].data() : nullptr;
  const double* gv1 = gas ? gv_part_[1].data() : nullptr;
  const double* mh2 = mh2_.data();
  double* g = G.data();
  double inertia = 0;
  if (mc_.size() == 0 && !(kd_ > 0)) {
    for (Eigen::Index i = 0; i < n; ++i) {
      double d2 = 0;
      for (int c = 0; c < 3; ++c) {
        const Eigen::Index q = 3 * i + c;
        const double d = x[q] - xt[q];
        d2 += d * d;
        g[q] = g[q] + s1[q] + mh2[i] * d - (gas ? gauge * (gv0[q] + gv1[q]) : 0.0);
      }
      inertia += mh2[i] * d2;
    }
  } else {
    // air damping: (c_air / 2h) Σ m_i |x_i − x_n,i|², gradient (c_air / h) m_i (x_i − x_n,i) =
    // c_air m_i v_i; drag: h (k_d / 6) |u|³, gradient w_i ½ k_d |u| u (the drag force on the
    // balloon, spread by mass), u = Σ w (x − x_n) / h − wind
    Eigen::Vector3d f = Eigen::Vector3d::Zero();
    if (kd_ > 0) {
      const Eigen::Vector3d u = (wd_half[0] + wd_half[1]) / h_ - wind_;
      const double speed = u.norm();
      energy += h_ * kd_ / 6.0 * speed * speed * speed;
      f = 0.5 * kd_ * speed * u;
    }
    const double* xn = xn_->data();
    const double* w = env_->weight.data();
    const double* mc = mc_.size() > 0 ? mc_.data() : nullptr;
    double air = 0;
    for (Eigen::Index i = 0; i < n; ++i) {
      double d2 = 0, a2 = 0;
      for (int c = 0; c < 3; ++c) {
        const Eigen::Index q = 3 * i + c;
        const double d = x[q] - xt[q];
        d2 += d * d;
        double gq =
            g[q] + s1[q] + mh2[i] * d - (gas ? gauge * (gv0[q] + gv1[q]) : 0.0) + w[i] * f(c);
        if (mc) {
          const double dn = x[q] - xn[q];
          a2 += dn * dn;
          gq += mc[i] * dn;
        }
        g[q] = gq;
      }
      inertia += mh2[i] * d2;
      if (mc) air += mc[i] * a2;
    }
    energy += 0.5 * air;
  }
  last_x_ = X.data();
  return energy + 0.5 * inertia;
}

void ImplicitObjective::linearize(const Vertices& X) {
  const Edges& E = env_->rest.edges();
  const Eigen::VectorXd& rest = env_->rest.rest_lengths();
  const Eigen::Index n = X.rows(), m = E.rows();
  // The drag's rank-three term depends on the mean velocity, which a common translation
  // changes: it is linearised afresh every time (one pass over the vertices).
  if (kd_ > 0) u_lin_ = drag_velocity(X);
  choose_preconditioner();
  // Chord step: keep the last linearisation (directions, lateral stiffness, preconditioner)
  // while no coordinate has moved more than 1e-3 of the shortest rest edge since it was taken,
  // apart from a common translation (which changes none of it: it all depends on differences
  // of positions), so a balloon that rises or drifts keeps it too. Newton's convergence test is
  // on the true gradient, so only the iteration count can change (level 5 at dt 1/240: 12% less
  // time per step for 8% more Newton iterations).
  if (Xl_.rows() == n && n > 0 && contact_blocks_ == nullptr) {
    const double limit = 1e-3 * min_rest_;
    const double* x = X.data();
    const double* xl = Xl_.data();
    double shift[3] = {0, 0, 0};
    for (Eigen::Index i = 0; i < n; ++i)
      for (int c = 0; c < 3; ++c) shift[c] += x[3 * i + c] - xl[3 * i + c];
    for (double& t : shift) t /= static_cast<double>(n);
    bool close = true;
    for (Eigen::Index q = 0; q < 3 * n && close; ++q)
      close = std::abs(x[q] - xl[q] - shift[q % 3]) <= limit;
    if (close && (!amg_active_ || amg_.ready())) return;
  }
  amg_suspended_ = false;  // (a full linearisation under Jacobi: multigrid from the next)
  min_rest_ = rest.minCoeff();
  Xl_ = X;
  u_.resize(m, 3);
  lateral_.resize(m);
  along_.resize(m);
  blocks_.setZero(n, 9);
  const bool assemble = amg_active_;
  if (assemble) edge_blocks_.resize(m, 9);
  const int* ed = E.data();
  const double* x = X.data();
  const double* kk = env_->stiffness.data();
  const double* r = rest.data();
  const double* un = un_.data();
  double* u = u_.data();
  double* blk = blocks_.data();
  for (Eigen::Index e = 0; e < m; ++e) {
    const int i = ed[2 * e], j = ed[2 * e + 1];
    const double dx = x[3 * j] - x[3 * i], dy = x[3 * j + 1] - x[3 * i + 1],
                 dz = x[3 * j + 2] - x[3 * i + 2];
    const double L = std::sqrt(dx * dx + dy * dy + dz * dz);
    const double ue[3] = {dx / L, dy / L, dz / L};
    for (int c = 0; c < 3; ++c) u[3 * e + c] = ue[c];
    lateral_(e) = spring_lateral(kk[e], r[e], L, false);
    along_(e) = kk[e] - lateral_(e);
    // preconditioner block: k ê êᵀ + max(k (1 − L0/L), 0) (I − ê êᵀ) + (c/h) ê_n ê_nᵀ
    const double lat = spring_lateral(kk[e], r[e], L, true), a = kk[e] - lat;
    double B[9];
    for (int rr = 0; rr < 3; ++rr)
      for (int c = 0; c < 3; ++c) B[3 * rr + c] = a * ue[rr] * ue[c] + (rr == c ? lat : 0.0);
    if (c_h_ > 0)
      for (int rr = 0; rr < 3; ++rr)
        for (int c = 0; c < 3; ++c) B[3 * rr + c] += c_h_ * un[3 * e + rr] * un[3 * e + c];
    for (int q = 0; q < 9; ++q) {
      blk[9 * i + q] += B[q];
      blk[9 * j + q] += B[q];
    }
    if (assemble)
      for (int q = 0; q < 9; ++q) edge_blocks_(e, q) = B[q];
  }
  if (env_->membrane) {
    // each triangle's projected block (computed in parallel), and its corners' diagonal blocks
    // for the preconditioner
    const Faces& F = env_->rest.F();
    const Eigen::Index nf = F.rows();
    face_hessians_.resize(static_cast<size_t>(nf));
    const MembraneMaterial& mat = *env_->membrane;
#pragma omp parallel for num_threads(threads_) schedule(static) if (threads_ > 1)
    for (Eigen::Index f = 0; f < nf; ++f)
      membrane_element(mat, env_->membrane_rest[f], face_corners(X, F, f), nullptr, &face_hessians_[f]);
    for (Eigen::Index f = 0; f < nf; ++f)
      for (int v = 0; v < 3; ++v) {
        double* b = blk + 9 * F(f, v);
        for (int r2 = 0; r2 < 3; ++r2)
          for (int c = 0; c < 3; ++c) b[3 * r2 + c] += face_hessians_[f](3 * v + r2, 3 * v + c);
      }
  }
  if (contact_blocks_ != nullptr) blocks_ += *contact_blocks_;
  if (gas_) {
    grad_lin_.setZero(n, 3);
    const double V =
        volume_gradient_range(env_->rest.F(), X, ref_, 0, env_->rest.F().rows(), grad_lin_) / 6.0;
    gauge_ = gas_->pressure(V) - p_amb_;
    dp_dv_ = gas_->dpressure_dvolume(V);
    // −(p − p_amb) ∇²V in edge blocks: wv_e × p_j on i and −wv_e × p_i on j.
    volume_hessian_edge_vectors(env_->rest, X, -gauge_, wv_);
  }
  inverse_blocks_.resize(n, 9);
  for (Eigen::Index i = 0; i < n; ++i) {
    Eigen::Matrix3d B =
        Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(blocks_.row(i).data());
    B.diagonal().array() += mass_diag_(i);
    if (gas_) B -= dp_dv_ * (grad_lin_.row(i).transpose() * grad_lin_.row(i));  // dp/dV < 0: adds
    Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(inverse_blocks_.row(i).data()) =
        B.inverse();
  }
  if (assemble) {
    assemble_multigrid_matrix();
    // The Galerkin products (most of a refresh's cost) every kProductsEvery-th linearisation;
    // in between the coarse levels keep the older ones and only the smoother takes the new
    // matrix (bear.obj: 9.3 against 10.8 ms a step over 50 steps, the same CG count).
    constexpr long kProductsEvery = 4;
    const bool products = ++amg_since_products_ >= kProductsEvery;
    if (products || !amg_built_) amg_since_products_ = 0;
    const bool ok = amg_built_ ? amg_.refresh(amg_matrix_, products) : amg_.setup(amg_matrix_);
    amg_built_ = ok;
    amg_h_ = h_;
  }
}

void ImplicitObjective::hessian_times(const Vertices& P, Vertices& out) {
  const Eigen::Index n = P.rows(), m = env_->rest.edges().rows();
  const double* p = P.data();
  const double* gl = gas_ ? grad_lin_.data() : nullptr;
  // ∇U_gas+amb = −(p − p_amb) ∇V  ⇒  H = −(dp/dV) ∇V ∇Vᵀ − (p − p_amb) ∇²V: the second term in
  // the edge pass, the first (rank one) from ∇Vᵀ P, taken over the vertices on the way.
  // The drag: H_ij = (k_d |u| / 2h) w_i w_j (I + û ûᵀ), so (H P)_i = w_i t with
  // t = (k_d |u| / 2h)(s + û (û·s)), s = Σ_j w_j p_j (zero at u = 0, where |u|³ is flat to
  // second order); s is summed over the vertices in the same halves as ∇Vᵀ P.
  const double speed = kd_ > 0 ? u_lin_.norm() : 0.0;
  const bool drag = speed > 0;
  const double* w = env_->weight.data();
  double gp_half[kHalves] = {};
  Eigen::Vector3d sw_half[kHalves] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
#pragma omp parallel for num_threads(threads_) schedule(static) if (threads_ > 1)
  for (int c = 0; c < kHalves; ++c) {
    Vertices& sum = c == 0 ? out : part_[c];  // the first half goes straight into out
    sum.setZero(n, 3);
    const auto [e0, e1] = chunk_range(m, c, kHalves);
    if (c_h_ > 0)
      gas_ ? edge_hessian_times<true, true>(P, sum, e0, e1)
           : edge_hessian_times<true, false>(P, sum, e0, e1);
    else
      gas_ ? edge_hessian_times<false, true>(P, sum, e0, e1)
           : edge_hessian_times<false, false>(P, sum, e0, e1);
    if (env_->membrane) {
      // Σ_f H_f p_f over this half's faces
      const Faces& F = env_->rest.F();
      const auto [f0, f1] = chunk_range(F.rows(), c, kHalves);
      const int* fi = F.data();
      double* o = sum.data();
      for (Eigen::Index f = f0; f < f1; ++f) {
        TriangleGradient pf;
        for (int v = 0; v < 3; ++v)
          for (int k = 0; k < 3; ++k) pf(3 * v + k) = p[3 * fi[3 * f + v] + k];
        const TriangleGradient hp = face_hessians_[f] * pf;
        for (int v = 0; v < 3; ++v)
          for (int k = 0; k < 3; ++k) o[3 * fi[3 * f + v] + k] += hp(3 * v + k);
      }
    }
    if (gl) {
      const auto [v0, v1] = chunk_range(3 * n, c, kHalves);
      double gp = 0;
      for (Eigen::Index q = v0; q < v1; ++q) gp += gl[q] * p[q];
      gp_half[c] = gp;
    }
    if (drag) {
      const auto [v0, v1] = chunk_range(n, c, kHalves);
      Eigen::Vector3d sw = Eigen::Vector3d::Zero();
      for (Eigen::Index i = v0; i < v1; ++i)
        for (int k = 0; k < 3; ++k) sw(k) += w[i] * p[3 * i + k];
      sw_half[c] = sw;
    }
  }
  const double s = gl ? dp_dv_ * (gp_half[0] + gp_half[1]) : 0.0;
  const double* mh2 = mass_diag_.data();  // m/h² (+ c_air m / h)
  const double* s1 = part_[1].data();
  double* o = out.data();
  if (!drag) {
    for (Eigen::Index i = 0; i < n; ++i)
      for (int c = 0; c < 3; ++c) {
        const Eigen::Index q = 3 * i + c;
        o[q] = mh2[i] * p[q] + o[q] + s1[q] - (gl ? s * gl[q] : 0.0);
      }
  } else {
    const Eigen::Vector3d sw = sw_half[0] + sw_half[1];
    const Eigen::Vector3d uh = u_lin_ / speed;
    const Eigen::Vector3d t = (0.5 * kd_ * speed / h_) * (sw + uh * uh.dot(sw));
    for (Eigen::Index i = 0; i < n; ++i)
      for (int c = 0; c < 3; ++c) {
        const Eigen::Index q = 3 * i + c;
        o[q] = mh2[i] * p[q] + o[q] + s1[q] - (gl ? s * gl[q] : 0.0) + w[i] * t(c);
      }
  }
}

/// Springs and edge damping: adds their gradient to G, writes L_e to lengths_, returns
/// their energy ½ k (L − L0)² + (c / 2h) (ê_n·(Δx_j − Δx_i))², Δx = x − x_n.
template <bool kDamped>
double ImplicitObjective::edge_gradient(const Vertices& X, Vertices& G, Eigen::Index begin,
                                        Eigen::Index end) {
  const Edges& E = env_->rest.edges();
  const int* ed = E.data();
  const double* x = X.data();
  const double* xn = xn_->data();
  const double* r = env_->rest.rest_lengths().data();
  const double* kk = env_->stiffness.data();
  const double* un = un_.data();
  double* g = G.data();
  double* len = lengths_.data();
  const double ch = c_h_;
  double energy = 0;
  for (Eigen::Index e = begin; e < end; ++e) {
    const int i = ed[2 * e], j = ed[2 * e + 1];
    const double dx = x[3 * j] - x[3 * i], dy = x[3 * j + 1] - x[3 * i + 1],
                 dz = x[3 * j + 2] - x[3 * i + 2];
    const double L = std::sqrt(dx * dx + dy * dy + dz * dz);
    len[e] = L;
    energy += spring_energy_term(kk[e], r[e], L);
    const double t = spring_tension(kk[e], r[e], L) / L;  // ∂U/∂x_j = k (L − L0) ê
    double gx = t * dx, gy = t * dy, gz = t * dz;
    if constexpr (kDamped) {
      const double q =
          un[3 * e] * ((x[3 * j] - xn[3 * j]) - (x[3 * i] - xn[3 * i])) +
          un[3 * e + 1] * ((x[3 * j + 1] - xn[3 * j + 1]) - (x[3 * i + 1] - xn[3 * i + 1])) +
          un[3 * e + 2] * ((x[3 * j + 2] - xn[3 * j + 2]) - (x[3 * i + 2] - xn[3 * i + 2]));
      energy += 0.5 * ch * q * q;
      gx += ch * q * un[3 * e];
      gy += ch * q * un[3 * e + 1];
      gz += ch * q * un[3 * e + 2];
    }
    g[3 * j] += gx;
    g[3 * j + 1] += gy;
    g[3 * j + 2] += gz;
    g[3 * i] -= gx;
    g[3 * i + 1] -= gy;
    g[3 * i + 2] -= gz;
  }
  return energy;
}

/// H_e dp = k (ê·dp) ê + k (1 − L0/L)(dp − (ê·dp) ê) + (c/h)(ê_n·dp) ê_n, added to out, and
/// with gas the edge's share of −(p − p_amb) ∇²V P.
template <bool kDamped, bool kGas>
void ImplicitObjective::edge_hessian_times(const Vertices& P, Vertices& out, Eigen::Index begin,
                                           Eigen::Index end) const {
  const Edges& E = env_->rest.edges();
  const int* ed = E.data();
  const double* p = P.data();
  const double* u = u_.data();
  const double* un = un_.data();
  const double* lat = lateral_.data();
  const double* al = along_.data();
  const double* wv = wv_.data();
  const double ch = c_h_;
  double* o = out.data();
  for (Eigen::Index e = begin; e < end; ++e) {
    const int i = ed[2 * e], j = ed[2 * e + 1];
    const double px = p[3 * j] - p[3 * i], py = p[3 * j + 1] - p[3 * i + 1],
                 pz = p[3 * j + 2] - p[3 * i + 2];
    const double ux = u[3 * e], uy = u[3 * e + 1], uz = u[3 * e + 2];
    const double a = al[e] * (ux * px + uy * py + uz * pz);
    double hx = a * ux + lat[e] * px, hy = a * uy + lat[e] * py, hz = a * uz + lat[e] * pz;
    if constexpr (kDamped) {
      const double b = ch * (un[3 * e] * px + un[3 * e + 1] * py + un[3 * e + 2] * pz);
      hx += b * un[3 * e];
      hy += b * un[3 * e + 1];
      hz += b * un[3 * e + 2];
    }
    double ix = -hx, iy = -hy, iz = -hz;
    if constexpr (kGas) {
      const double wx = wv[3 * e], wy = wv[3 * e + 1], wz = wv[3 * e + 2];
      const double* pi = p + 3 * i;
      const double* pj = p + 3 * j;
      ix += wy * pj[2] - wz * pj[1];
      iy += wz * pj[0] - wx * pj[2];
      iz += wx * pj[1] - wy * pj[0];
      hx -= wy * pi[2] - wz * pi[1];
      hy -= wz * pi[0] - wx * pi[2];
      hz -= wx * pi[1] - wy * pi[0];
    }
    o[3 * j] += hx;
    o[3 * j + 1] += hy;
    o[3 * j + 2] += hz;
    o[3 * i] += ix;
    o[3 * i + 1] += iy;
    o[3 * i + 2] += iz;
  }
}

}  // namespace balloon
