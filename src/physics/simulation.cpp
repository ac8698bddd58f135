#include "balloon/physics/simulation.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "balloon/errors.hpp"
#include "balloon/geometry/measures.hpp"
#include "balloon/physics/forces.hpp"
#include "balloon/physics/newton.hpp"
#include "balloon/physics/potential.hpp"

namespace balloon {
namespace {

std::string num(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", x);
  return b;
}

/// The c-th of `chunks` equal ranges of [0, n).
std::pair<Eigen::Index, Eigen::Index> chunk_range(Eigen::Index n, int c, int chunks) {
  return {n * c / chunks, n * (c + 1) / chunks};
}

/// The implicit Euler step as a minimisation over the new positions x:
///   E(x) = 1/(2h²) (x − x̃)ᵀ M (x − x̃) + U(x) + 1/(2h) (x − x_n)ᵀ D (x − x_n),
/// with x̃ = x_n + h v_n + h² M⁻¹ f_ext (gravity, buoyancy, drag, air damping, explicit) and D the
/// edge damping at x_n. Its stationarity condition is backward Euler: M (v − v_n) = h f(x, v).
/// Kept by the Simulation between steps, so its buffers are allocated once. A gradient is one
/// pass over the edges, one over the faces and one over the vertices; a Hessian product is one
/// over the edges (springs, damping and the gas's geometric stiffness, from what linearize cached)
/// and one over the vertices (mass and the gas's rank-one term). Edges and faces run in two fixed
/// halves, on two threads when asked. The preconditioner is block Jacobi (3×3 per vertex).
class ImplicitObjective final : public Objective {
 public:
  /// Sets up the step from x_n (#V by 3; it must stay in place until the step is taken), x̃, the
  /// vertex masses m_i and h. `lengths_n`, when not null, holds the #E edge lengths at x_n.
  void begin_step(const EnvelopeModel& env, const Gas* gas, double p_ambient, const Vertices& x_n, const Vertices& x_tilde,
                  const Eigen::VectorXd& mass, double h, double c_edge, const double* lengths_n, int threads) {
    env_ = &env;
    threads_ = threads;
    gas_ = gas;
    p_amb_ = p_ambient;
    xn_ = &x_n;
    xt_ = &x_tilde;
    c_h_ = c_edge / h;
    mh2_ = (1.0 / (h * h)) * mass;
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
        if (!lengths_n) inv[e] = std::sqrt(u[3 * e] * u[3 * e] + u[3 * e + 1] * u[3 * e + 1] + u[3 * e + 2] * u[3 * e + 2]);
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

  double value(const Vertices& X) override { return gradient(X, scratch_); }

  double gradient(const Vertices& X, Vertices& G) override {
    const Faces& F = env_->rest.F();
    const Eigen::Index n = X.rows(), m = env_->rest.edges().rows(), nf = F.rows();
    lengths_.resize(m);
    const bool gas = gas_ != nullptr;
    // edges and faces in two fixed halves, each into its own buffers (on two threads when
    // threads_ = 2; the same sums either way)
    double energy_half[kHalves] = {}, six_half[kHalves] = {};
#pragma omp parallel for num_threads(threads_) schedule(static) if (threads_ > 1)
    for (int c = 0; c < kHalves; ++c) {
      Vertices& springs = c == 0 ? G : part_[c];  // the first half goes straight into G
      springs.setZero(n, 3);
      const auto [e0, e1] = chunk_range(m, c, kHalves);
      energy_half[c] = c_h_ > 0 ? edge_gradient<true>(X, springs, e0, e1) : edge_gradient<false>(X, springs, e0, e1);
      if (gas) {
        gv_part_[c].setZero(n, 3);
        const auto [f0, f1] = chunk_range(nf, c, kHalves);
        six_half[c] = volume_gradient_range(F, X, ref_, f0, f1, gv_part_[c]);
      }
    }
    double energy = energy_half[0] + energy_half[1];
    double gauge = 0;
    have_volume_ = gas;
    if (gas) {
      volume_ = (six_half[0] + six_half[1]) / 6.0;
      energy += gas_->energy(volume_) + p_amb_ * volume_;
      gauge = gas_->pressure(volume_) - p_amb_;  // ∂U/∂x = −(p − p_amb) ∇V
    }
    const double* x = X.data();
    const double* xt = xt_->data();
    const double* s1 = part_[1].data();
    const double* gv0 = gas ? gv_part_[0].data() : nullptr;
    const double* gv1 = gas ? gv_part_[1].data() : nullptr;
    const double* mh2 = mh2_.data();
    double* g = G.data();
    double inertia = 0;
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
    last_x_ = X.data();
    return energy + 0.5 * inertia;
  }

  void linearize(const Vertices& X) override {
    const Edges& E = env_->rest.edges();
    const Eigen::VectorXd& rest = env_->rest.rest_lengths();
    const Eigen::Index n = X.rows(), m = E.rows();
    // Chord step: keep the last linearisation (directions, lateral stiffness, preconditioner)
    // while no coordinate has moved more than 1e-3 of the shortest rest edge since it was taken,
    // apart from a common translation (which changes none of it: it all depends on differences
    // of positions), so a balloon that rises or drifts keeps it too. Newton's convergence test is
    // on the true gradient, so only the iteration count can change (level 5 at dt 1/240: 12% less
    // time per step for 8% more Newton iterations).
    if (Xl_.rows() == n && n > 0) {
      const double limit = 1e-3 * min_rest_;
      const double* x = X.data();
      const double* xl = Xl_.data();
      double shift[3] = {0, 0, 0};
      for (Eigen::Index i = 0; i < n; ++i)
        for (int c = 0; c < 3; ++c) shift[c] += x[3 * i + c] - xl[3 * i + c];
      for (double& t : shift) t /= static_cast<double>(n);
      bool close = true;
      for (Eigen::Index q = 0; q < 3 * n && close; ++q) close = std::abs(x[q] - xl[q] - shift[q % 3]) <= limit;
      if (close) return;
    }
    min_rest_ = rest.minCoeff();
    Xl_ = X;
    u_.resize(m, 3);
    lateral_.resize(m);
    along_.resize(m);
    blocks_.setZero(n, 9);
    const int* ed = E.data();
    const double* x = X.data();
    const double* kk = env_->stiffness.data();
    const double* r = rest.data();
    const double* un = un_.data();
    double* u = u_.data();
    double* blk = blocks_.data();
    for (Eigen::Index e = 0; e < m; ++e) {
      const int i = ed[2 * e], j = ed[2 * e + 1];
      const double dx = x[3 * j] - x[3 * i], dy = x[3 * j + 1] - x[3 * i + 1], dz = x[3 * j + 2] - x[3 * i + 2];
      const double L = std::sqrt(dx * dx + dy * dy + dz * dz);
      const double ue[3] = {dx / L, dy / L, dz / L};
      for (int c = 0; c < 3; ++c) u[3 * e + c] = ue[c];
      lateral_(e) = kk[e] * (1.0 - r[e] / L);
      along_(e) = kk[e] - lateral_(e);
      // preconditioner block: k ê êᵀ + max(k (1 − L0/L), 0) (I − ê êᵀ) + (c/h) ê_n ê_nᵀ
      const double lat = std::max(lateral_(e), 0.0), a = kk[e] - lat;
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
    }
    if (gas_) {
      grad_lin_.setZero(n, 3);
      const double V = volume_gradient_range(env_->rest.F(), X, ref_, 0, env_->rest.F().rows(), grad_lin_) / 6.0;
      gauge_ = gas_->pressure(V) - p_amb_;
      dp_dv_ = gas_->dpressure_dvolume(V);
      // −(p − p_amb) ∇²V in edge blocks: wv_e × p_j on i and −wv_e × p_i on j.
      volume_hessian_edge_vectors(env_->rest, X, -gauge_, wv_);
    }
    inverse_blocks_.resize(n, 9);
    for (Eigen::Index i = 0; i < n; ++i) {
      Eigen::Matrix3d B = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(blocks_.row(i).data());
      B.diagonal().array() += mh2_(i);
      if (gas_) B -= dp_dv_ * (grad_lin_.row(i).transpose() * grad_lin_.row(i));  // dp/dV < 0: adds
      Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(inverse_blocks_.row(i).data()) = B.inverse();
    }
  }

  void hessian_times(const Vertices& P, Vertices& out) override {
    const Eigen::Index n = P.rows(), m = env_->rest.edges().rows();
    const double* p = P.data();
    const double* gl = gas_ ? grad_lin_.data() : nullptr;
    // ∇U_gas+amb = −(p − p_amb) ∇V  ⇒  H = −(dp/dV) ∇V ∇Vᵀ − (p − p_amb) ∇²V: the second term in
    // the edge pass, the first (rank one) from ∇Vᵀ P, taken over the vertices on the way.
    double gp_half[kHalves] = {};
#pragma omp parallel for num_threads(threads_) schedule(static) if (threads_ > 1)
    for (int c = 0; c < kHalves; ++c) {
      Vertices& sum = c == 0 ? out : part_[c];  // the first half goes straight into out
      sum.setZero(n, 3);
      const auto [e0, e1] = chunk_range(m, c, kHalves);
      if (c_h_ > 0) gas_ ? edge_hessian_times<true, true>(P, sum, e0, e1) : edge_hessian_times<true, false>(P, sum, e0, e1);
      else gas_ ? edge_hessian_times<false, true>(P, sum, e0, e1) : edge_hessian_times<false, false>(P, sum, e0, e1);
      if (gl) {
        const auto [v0, v1] = chunk_range(3 * n, c, kHalves);
        double gp = 0;
        for (Eigen::Index q = v0; q < v1; ++q) gp += gl[q] * p[q];
        gp_half[c] = gp;
      }
    }
    const double s = gl ? dp_dv_ * (gp_half[0] + gp_half[1]) : 0.0;
    const double* mh2 = mh2_.data();
    const double* s1 = part_[1].data();
    double* o = out.data();
    for (Eigen::Index i = 0; i < n; ++i)
      for (int c = 0; c < 3; ++c) {
        const Eigen::Index q = 3 * i + c;
        o[q] = mh2[i] * p[q] + o[q] + s1[q] - (gl ? s * gl[q] : 0.0);
      }
  }

  Eigen::VectorXd hessian_diagonal() override {  // not used: precondition() is block Jacobi
    Eigen::VectorXd d(3 * inverse_blocks_.rows());
    for (Eigen::Index i = 0; i < inverse_blocks_.rows(); ++i)
      for (int k = 0; k < 3; ++k) d(3 * i + k) = blocks_(i, 4 * k) + mh2_(i);
    return d;
  }
  bool has_preconditioner() const override { return true; }
  void precondition(const Vertices& r, Vertices& z) override {
    const Eigen::Index n = r.rows();
    z.resize(n, 3);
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

  /// True when the last gradient() was taken at X's storage: its edge lengths (#E) and, with
  /// gas, enclosed volume then belong to X (Newton's last evaluation is at the point it returns).
  bool evaluated_at(const Vertices& X) const { return last_x_ != nullptr && last_x_ == X.data(); }
  Eigen::VectorXd& lengths() { return lengths_; }
  bool have_volume() const { return have_volume_; }
  double volume() const { return volume_; }

 private:
  /// Springs and edge damping: adds their gradient to G, writes L_e to lengths_, returns
  /// their energy ½ k (L − L0)² + (c / 2h) (ê_n·(Δx_j − Δx_i))², Δx = x − x_n.
  template <bool kDamped>
  double edge_gradient(const Vertices& X, Vertices& G, Eigen::Index begin, Eigen::Index end) {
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
      const double dx = x[3 * j] - x[3 * i], dy = x[3 * j + 1] - x[3 * i + 1], dz = x[3 * j + 2] - x[3 * i + 2];
      const double L = std::sqrt(dx * dx + dy * dy + dz * dz);
      len[e] = L;
      const double s = L - r[e];
      energy += 0.5 * kk[e] * s * s;
      const double t = kk[e] * s / L;  // ∂U/∂x_j = k (L − L0) ê
      double gx = t * dx, gy = t * dy, gz = t * dz;
      if constexpr (kDamped) {
        const double q = un[3 * e] * ((x[3 * j] - xn[3 * j]) - (x[3 * i] - xn[3 * i])) +
                         un[3 * e + 1] * ((x[3 * j + 1] - xn[3 * j + 1]) - (x[3 * i + 1] - xn[3 * i + 1])) +
                         un[3 * e + 2] * ((x[3 * j + 2] - xn[3 * j + 2]) - (x[3 * i + 2] - xn[3 * i + 2]));
        energy += 0.5 * ch * q * q;
        gx += ch * q * un[3 * e];
        gy += ch * q * un[3 * e + 1];
        gz += ch * q * un[3 * e + 2];
      }
      g[3 * j] += gx; g[3 * j + 1] += gy; g[3 * j + 2] += gz;
      g[3 * i] -= gx; g[3 * i + 1] -= gy; g[3 * i + 2] -= gz;
    }
    return energy;
  }

  /// H_e dp = k (ê·dp) ê + k (1 − L0/L)(dp − (ê·dp) ê) + (c/h)(ê_n·dp) ê_n, added to out, and
  /// with gas the edge's share of −(p − p_amb) ∇²V P.
  template <bool kDamped, bool kGas>
  void edge_hessian_times(const Vertices& P, Vertices& out, Eigen::Index begin, Eigen::Index end) const {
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
      const double px = p[3 * j] - p[3 * i], py = p[3 * j + 1] - p[3 * i + 1], pz = p[3 * j + 2] - p[3 * i + 2];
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
      o[3 * j] += hx; o[3 * j + 1] += hy; o[3 * j + 2] += hz;
      o[3 * i] += ix; o[3 * i + 1] += iy; o[3 * i + 2] += iz;
    }
  }

  const EnvelopeModel* env_ = nullptr;
  Vertices wv_;  // per edge, −(p − p_amb)(x_l − x_k)/6 at the linearisation
  const Gas* gas_ = nullptr;
  double p_amb_ = 0, c_h_ = 0, gauge_ = 0, dp_dv_ = 0, min_rest_ = 0;
  const Vertices* xn_ = nullptr;
  const Vertices* xt_ = nullptr;
  Eigen::VectorXd mh2_, lateral_, along_, lengths_, inv_;  // along_ = k − lateral_; inv_: scratch
  Eigen::Vector3d ref_ = Eigen::Vector3d::Zero();
  Vertices un_, u_, Xl_, grad_lin_, scratch_;
  Eigen::Matrix<double, Eigen::Dynamic, 9, Eigen::RowMajor> blocks_, inverse_blocks_;
  const double* last_x_ = nullptr;  // storage of the last gradient()'s X
  static constexpr int kHalves = 2;  // edges, faces and vertices in two fixed halves
  int threads_ = 1;                  // 1 or 2: the halves on one thread or two
  Vertices part_[kHalves], gv_part_[kHalves];  // per half: springs (or H P), ∇V
  double volume_ = 0;
  bool have_volume_ = false;
};

}  // namespace

/// What the implicit step keeps between steps: the objective's caches and Newton's buffers.
struct Simulation::ImplicitWorkspace {
  ImplicitObjective objective;
  NewtonWorkspace newton;
  Vertices x_tilde, X;
  // the last step's check: volume at X_ (valid while steps_state_ == volume_state), finiteness,
  // kinetic energy relative to the centroid
  double volume = 0, internal = 0;
  long volume_state = -1;
  bool finite = true;
  double scale = 0;      // force_scale() at the last refresh
  long substeps = 0;     // implicit substeps taken
  long scale_step = -1;  // the substep it was computed at (-1: refresh at the next one)
  bool scale_popped = false;
  double floor = -1;     // k L0 of the stiffest spring
};

namespace {
}  // namespace

Simulation::Simulation(EnvelopeModel envelope, Gas gas, Environment environment,
                       SimulationOptions options, const Eigen::Vector3d& position)
    : env_(std::move(envelope)), gas_(gas), envr_(std::move(environment)), opt_(options) {
  if (!(opt_.dt > 0) || !std::isfinite(opt_.dt))
    throw InvalidInput("dt must be a positive number of seconds, got " + num(opt_.dt));
  if (opt_.substeps < 1) throw InvalidInput("substeps must be at least 1, got " + std::to_string(opt_.substeps));
  if (!(opt_.pop_stretch > 1.0))
    throw InvalidInput("pop_stretch must exceed 1 (it is the L/L0 at which the rubber tears), got " + num(opt_.pop_stretch));
  if (opt_.edge_damping < 0 || opt_.air_damping < 0) throw InvalidInput("damping must not be negative");
  if (opt_.inflow < 0) throw InvalidInput("inflow must not be negative, got " + num(opt_.inflow));
  if (opt_.inflow > 0 && gas_.law == Gas::Law::Adiabatic)
    throw InvalidInput("an inflow needs an isothermal gas (the adiabatic law holds for a fixed amount)");
  if (!(gas_.moles > 0)) throw InvalidInput("the envelope holds no gas (moles must be positive)");
  if (opt_.threads < 0) throw InvalidInput("threads must be 0 (automatic) or a positive count, got " + std::to_string(opt_.threads));
  const int hardware = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads_ = opt_.threads > 0 ? opt_.threads : (env_.rest.num_edges() >= 20000 ? hardware : 1);
  threads_ = std::min(threads_, kChunks);
  X_ = env_.rest.V();
  X_.rowwise() += (position - vertex_centroid(X_)).transpose();
  Vel_ = Vertices::Zero(X_.rows(), 3);
  for (int c = 0; c < kChunks; ++c) {
    chunk_force_[c].setZero(X_.rows(), 3);
    chunk_grad_[c].setZero(X_.rows(), 3);
  }
  chunks_dirty_ = false;
  drag_ = make_sphere_area();
}

Simulation::~Simulation() = default;
Simulation::Simulation(Simulation&&) noexcept = default;

void Simulation::set_drag_area(std::unique_ptr<DragAreaMethod> method) { drag_ = std::move(method); }
std::string Simulation::drag_method() const { return drag_ ? drag_->name() : "none"; }

void Simulation::set_state(const Vertices& X, const Vertices& Vel) {
  if (X.rows() != X_.rows() || Vel.rows() != X_.rows())
    throw InvalidInput("set_state: expected " + std::to_string(X_.rows()) + " vertices");
  X_ = X;
  Vel_ = Vel;
  have_acceleration_ = false;
  ++steps_state_;
  if (implicit_) implicit_->scale_step = -1;
}

bool Simulation::threads_available() {
#if defined(_OPENMP)
  return true;
#else
  return false;
#endif
}

Eigen::Vector3d Simulation::mass_centroid(const Vertices& X) const {
  return (X.transpose() * env_.weight);
}

double Simulation::force_scale(const Vertices& X) const {
  const TriMesh& m = env_.rest;
  Eigen::VectorXd sum = spring_force_sums(m.edges(), m.rest_lengths(), env_.stiffness, X);
  if (!popped()) {
    Vertices GV;
    volume_gradient(m.F(), X, GV);
    const double gauge = std::abs(gas_.pressure(enclosed_volume(X, m.F())) - ambient_pressure());
    sum += gauge * GV.rowwise().norm();
  }
  return sum.maxCoeff();
}

double Simulation::ambient_pressure() const {
  return envr_.ambient.at(mass_centroid(X_).z()).pressure;
}

Eigen::Vector3d Simulation::whole_force(const Vertices& X, const Eigen::Vector3d& centroid,
                                        const Eigen::Vector3d& velocity, double V) {
  // F = (M + m_gas) g − ρ_air V g + ½ ρ_air C_d A⊥ |u| (−u), u = v − wind: on the whole balloon.
  const AirState air = envr_.ambient.at(centroid.z());
  const double gas_mass = popped() ? 0.0 : gas_.mass();
  Eigen::Vector3d whole = (env_.total_mass + gas_mass) * envr_.gravity;
  if (envr_.buoyancy && !popped()) whole -= air.density * V * envr_.gravity;  // Archimedes
  const Eigen::Vector3d u = velocity - envr_.wind;
  if (envr_.drag_coefficient > 0 && u.squaredNorm() > 0 && drag_) {
    last_drag_area_ = drag_->area(X, env_.rest.F(), u.normalized(), V);
    whole += drag_force(envr_.drag_coefficient, air.density, u, last_drag_area_);
  }
  return whole;
}


void Simulation::fused_evaluate(const double* before, double* lengths) {
  // One pass over the edges (springs, damping, survey) and one over the faces (volume, ∇V) at
  // (X_, Vel_), each half into its own buffer, the halves on separate threads when threads_ = 2.
  const Edges& E = env_.rest.edges();
  const Faces& F = env_.rest.F();
  const Eigen::Index ne = E.rows(), nf = F.rows();
  const bool zero = chunks_dirty_;
  EdgeSurvey surveys[kChunks];
  double six[kChunks];
#pragma omp parallel for num_threads(threads_) schedule(static) if (threads_ > 1)
  for (int c = 0; c < kChunks; ++c) {
    if (zero) {
      chunk_force_[c].setZero();
      chunk_grad_[c].setZero();
    }
    const auto [e0, e1] = chunk_range(ne, c, kChunks);
    surveys[c] = spring_damping_survey(E, env_.rest.rest_lengths(), env_.stiffness, opt_.edge_damping, X_, Vel_, e0, e1,
                                       before, lengths, chunk_force_[c]);
    const auto [f0, f1] = chunk_range(nf, c, kChunks);
    six[c] = volume_gradient_range(F, X_, fused_ref_, f0, f1, chunk_grad_[c]);
  }
  survey_ = surveys[0];
  double total = six[0];
  for (int c = 1; c < kChunks; ++c) {
    merge_survey(survey_, surveys[c]);
    total += six[c];
  }
  fused_volume_ = total / 6.0;
  chunks_dirty_ = true;
  fused_state_ = steps_state_;
}

void Simulation::fused_prime() {
  fused_ref_ = X_.colwise().mean().transpose();
  fused_centroid_ = mass_centroid(X_);
  fused_velocity_ = Vel_.transpose() * env_.weight;
  lengths_prev_.resize(env_.rest.num_edges());
  fused_evaluate(nullptr, lengths_prev_.data());  // the lengths before this substep are these
}

namespace {
/// Per-chunk sums of a vertex pass: a finiteness probe, kinetic energy, momentum, mass,
/// mass-weighted position and velocity, and the plain position sum (the vertex centroid).
struct VertexSums {
  double probe = 0, mv2 = 0, mass = 0;
  Eigen::Vector3d mv = Eigen::Vector3d::Zero(), wx = Eigen::Vector3d::Zero(), wv = Eigen::Vector3d::Zero(),
                  x = Eigen::Vector3d::Zero();
  void add(const VertexSums& o) {
    probe += o.probe;
    mv2 += o.mv2;
    mass += o.mass;
    mv += o.mv;
    wx += o.wx;
    wv += o.wv;
    x += o.x;
  }
};
}  // namespace

void Simulation::fused_substep(double h) {
  static_assert(kChunks == 2, "the vertex passes read two chunk buffers");
  const Integrator method = opt_.integrator;
  const bool verlet = method == Integrator::VelocityVerlet;
  if (verlet ? !have_acceleration_ : fused_state_ != steps_state_) fused_prime();
  const Eigen::Index n = X_.rows();
  X_prev_.resize(n, 3);
  V_prev_.resize(n, 3);
  const double* w = env_.weight.data();
  const double* im = inv_mass_.data();
  const double* m = vertex_mass_.data();
  const double c_air = opt_.air_damping;
  double* f0 = chunk_force_[0].data();
  double* f1 = chunk_force_[1].data();
  double* g0 = chunk_grad_[0].data();
  double* g1 = chunk_grad_[1].data();
  VertexSums sums[kChunks];
  // The new state is written into the spare buffers, which are then swapped with X_ and Vel_:
  // the old state stays in X_prev_, V_prev_ for the rollback, and nothing is copied.
  const double* x = X_.data();
  const double* v = Vel_.data();
  double* xn = X_prev_.data();
  double* vn = V_prev_.data();

  // The forces of the fused evaluation (chunk buffers, zeroed as they are read) on vertex i:
  // F_i = F_springs + gauge ∇V_i + w_i F_whole; its acceleration F_i / m_i − c_air v_i.
  Eigen::Vector3d whole = Eigen::Vector3d::Zero();
  double gauge = 0;
  auto load = [&] {
    whole = whole_force(X_, fused_centroid_, fused_velocity_, fused_volume_);
    gauge = popped() ? 0.0 : gas_.pressure(fused_volume_) - envr_.ambient.at(fused_centroid_.z()).pressure;
    chunks_dirty_ = false;
  };
  auto acceleration = [&](Eigen::Index i, int k, const double* vel) {
    const Eigen::Index q = 3 * i + k;
    const double f = f0[q] + f1[q] + gauge * (g0[q] + g1[q]) + w[i] * whole(k);
    f0[q] = f1[q] = g0[q] = g1[q] = 0.0;
    return im[i] * f - c_air * vel[q];
  };

  if (!verlet) {
    // Explicit Euler: x += h v, v += h a.  Symplectic Euler: v += h a, x += h v (the new v).
    load();
    const bool symplectic = method == Integrator::SymplecticEuler;
#pragma omp parallel for num_threads(threads_) schedule(static) if (threads_ > 1)
    for (int c = 0; c < kChunks; ++c) {
      const auto [i0, i1] = chunk_range(n, c, kChunks);
      VertexSums s;
      for (Eigen::Index i = i0; i < i1; ++i) {
        double v2 = 0;
        for (int k = 0; k < 3; ++k) {
          const Eigen::Index q = 3 * i + k;
          const double a = acceleration(i, k, v);
          double vq, xq;
          if (symplectic) {
            vq = v[q] + h * a;
            xq = x[q] + h * vq;
          } else {
            xq = x[q] + h * v[q];
            vq = v[q] + h * a;
          }
          xn[q] = xq;
          vn[q] = vq;
          s.probe += xq + vq;
          v2 += vq * vq;
          s.mv(k) += m[i] * vq;
          s.wx(k) += w[i] * xq;
          s.wv(k) += w[i] * vq;
          s.x(k) += xq;
        }
        s.mv2 += m[i] * v2;
        s.mass += m[i];
      }
      sums[c] = s;
    }
  } else {
    // Velocity Verlet: v += h/2 a; x += h v; a = a(x, v); v += h/2 a.
    if (!have_acceleration_) {
      load();
      A_.resize(n, 3);
      for (Eigen::Index i = 0; i < n; ++i)
        for (int k = 0; k < 3; ++k) A_(i, k) = acceleration(i, k, v);
    }
    const double* a = A_.data();
#pragma omp parallel for num_threads(threads_) schedule(static) if (threads_ > 1)
    for (int c = 0; c < kChunks; ++c) {
      const auto [i0, i1] = chunk_range(n, c, kChunks);
      VertexSums s;
      for (Eigen::Index i = i0; i < i1; ++i)
        for (int k = 0; k < 3; ++k) {
          const Eigen::Index q = 3 * i + k;
          vn[q] = v[q] + 0.5 * h * a[q];
          xn[q] = x[q] + h * vn[q];
          s.wx(k) += w[i] * xn[q];
          s.wv(k) += w[i] * vn[q];
          s.x(k) += xn[q];
        }
      sums[c] = s;
    }
  }
  X_.swap(X_prev_);
  Vel_.swap(V_prev_);
  VertexSums total = sums[0];
  for (int c = 1; c < kChunks; ++c) total.add(sums[c]);
  ++steps_state_;  // X_ moved
  fused_ref_ = total.x / static_cast<double>(n);
  fused_centroid_ = total.wx;
  fused_velocity_ = total.wv;
  lengths_.resize(env_.rest.num_edges());
  fused_evaluate(lengths_prev_.size() == lengths_.size() ? lengths_prev_.data() : nullptr, lengths_.data());
  if (verlet) {
    load();  // at the new positions and the half-step velocity
    double* acc = A_.data();
    double* vel = Vel_.data();
#pragma omp parallel for num_threads(threads_) schedule(static) if (threads_ > 1)
    for (int c = 0; c < kChunks; ++c) {
      const auto [i0, i1] = chunk_range(n, c, kChunks);
      const double* xx = X_.data();
      VertexSums s;
      for (Eigen::Index i = i0; i < i1; ++i) {
        double v2 = 0;
        for (int k = 0; k < 3; ++k) {
          const Eigen::Index q = 3 * i + k;
          acc[q] = acceleration(i, k, vel);
          vel[q] += 0.5 * h * acc[q];
          s.probe += xx[q] + vel[q];
          v2 += vel[q] * vel[q];
          s.mv(k) += m[i] * vel[q];
          s.wv(k) += w[i] * vel[q];
        }
        s.mv2 += m[i] * v2;
        s.mass += m[i];
      }
      sums[c] = s;
    }
    have_acceleration_ = true;
    VertexSums after = sums[0];
    for (int c = 1; c < kChunks; ++c) after.add(sums[c]);
    total.probe = after.probe;
    total.mv2 = after.mv2;
    total.mv = after.mv;
    total.mass = after.mass;
    fused_velocity_ = after.wv;
    fused_state_ = -1;  // the chunk forces were consumed; the next prime recomputes them
  }
  fused_finite_ = std::isfinite(total.probe);
  fused_internal_ = std::max(0.0, 0.5 * (total.mv2 - total.mv.squaredNorm() / total.mass));
}

void Simulation::substep(double h) {
  const Eigen::Index n = X_.rows();
  const bool fused = opt_.integrator != Integrator::ImplicitEuler;
  // Backward Euler takes the gas at the end of the step (pressure and mass): the inflow goes in
  // first. The explicit integrators take it at the start, and add the inflow after the move.
  if (!fused && opt_.inflow > 0 && !popped()) gas_.moles += opt_.inflow * h;
  const double gas_mass = popped() ? 0.0 : gas_.mass();
  if (gas_mass != inv_mass_gas_ || inv_mass_.size() != n) {
    inv_mass_.resize(n);
    vertex_mass_.resize(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      vertex_mass_(i) = env_.mass(i) + gas_mass * env_.weight(i);
      inv_mass_(i) = 1.0 / vertex_mass_(i);
    }
    inv_mass_gas_ = gas_mass;
  }
  if (fused) {
    fused_substep(h);
    if (opt_.inflow > 0 && !popped()) gas_.moles += opt_.inflow * h;
  } else {
    implicit_step(h);
    ++steps_state_;  // X_ moved
    implicit_->volume_state = steps_state_;
  }
  time_ += h;
  if (fused) check_state(h, fused_finite_, fused_volume_, fused_internal_);
  else check_state(h, implicit_->finite, implicit_->volume, implicit_->internal);
}

void Simulation::implicit_step(double h) {
  if (!implicit_) implicit_ = std::make_unique<ImplicitWorkspace>();
  ImplicitWorkspace& w = *implicit_;
  const Eigen::Index n = X_.rows();
  const Eigen::VectorXd& mass = vertex_mass_;
  // Gravity, buoyancy, drag and air damping at x_n, spread over the vertices by mass (the volume
  // at X_ is the last check's, unless X_ has moved since).
  const double V0 = w.volume_state == steps_state_ ? w.volume : enclosed_volume(X_, env_.rest.F());
  const Eigen::Vector3d centroid = mass_centroid(X_);
  const Eigen::Vector3d whole = whole_force(X_, centroid, Vel_.transpose() * env_.weight, V0);
  // x̃ = x_n + h v_n + h² M⁻¹ f_ext, and the largest |f_ext|² or |m v / h|² on a vertex
  w.x_tilde.resize(n, 3);
  const double* x = X_.data();
  const double* v = Vel_.data();
  const double* wt = env_.weight.data();
  double* xt = w.x_tilde.data();
  const double air = opt_.air_damping;
  double largest2 = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    double f2 = 0, p2 = 0;
    for (int c = 0; c < 3; ++c) {
      const Eigen::Index q = 3 * i + c;
      const double f = wt[i] * whole(c) - air * mass(i) * v[q];
      xt[q] = x[q] + h * v[q] + (h * h) * f * inv_mass_(i);
      f2 += f * f;
      p2 += v[q] * v[q];
    }
    largest2 = std::max({largest2, f2, mass(i) * mass(i) * p2 / (h * h)});
  }
  // x_n is X_ itself, which stays as it is until the swap below; its edge lengths are the last
  // check's while X_ has not moved since
  const bool lengths_current = w.volume_state == steps_state_ && lengths_.size() == env_.rest.num_edges();
  w.objective.begin_step(env_, popped() ? nullptr : &gas_, envr_.ambient.at(centroid.z()).pressure, X_, w.x_tilde,
                         mass, h, opt_.edge_damping, lengths_current ? lengths_.data() : nullptr, threads_);
  // Tolerance relative to the forces acting on a vertex (their magnitudes, not their net sum,
  // which vanishes at equilibrium): springs, pressure, external forces and momentum change.
  // The springs' and pressure's share changes slowly: it is refreshed every 16 steps.
  ++w.substeps;
  if (w.scale_step < 0 || w.substeps - w.scale_step >= 16 || w.scale_popped != popped()) {
    w.scale = force_scale(X_);
    w.scale_step = w.substeps;
    w.scale_popped = popped();
  }
  if (w.floor < 0) {
    // Floor for an unloaded envelope at rest: k L0 of the stiffest spring (the force of a 100%
    // strain), so the tolerance is a strain of implicit_tolerance.
    w.floor = (env_.stiffness.array() * env_.rest.rest_lengths().array()).maxCoeff();
  }
  const double scale = std::max({w.scale, w.floor, std::sqrt(largest2)});
  NewtonOptions no;
  no.gradient_tolerance = opt_.implicit_tolerance * std::max(scale, 1e-300);
  no.max_iterations = 50;
  w.X = w.x_tilde;  // the explicit prediction is a good start
  const NewtonResult r = minimize_newton(w.objective, w.X, no, &w.newton);
  newton_iterations_ += r.iterations;
  cg_iterations_ += r.cg_iterations;
  if (!r.converged) diverge(h, "the Newton solve of the implicit step did not converge (|grad| " + num(r.gradient_norm) + " N after " + std::to_string(r.iterations) + " iterations)");
  // v = (x − x_n) / h, with the sums for the kinetic energy relative to the centroid
  const double* xn = X_.data();
  const double* xs = w.X.data();
  double* vel = Vel_.data();
  double mv2 = 0, m_total = 0;
  Eigen::Vector3d mv = Eigen::Vector3d::Zero();
  for (Eigen::Index i = 0; i < n; ++i) {
    double v2 = 0;
    for (int c = 0; c < 3; ++c) {
      const Eigen::Index q = 3 * i + c;
      vel[q] = (xs[q] - xn[q]) / h;
      v2 += vel[q] * vel[q];
      mv(c) += mass(i) * vel[q];
    }
    mv2 += mass(i) * v2;
    m_total += mass(i);
  }
  X_.swap(w.X);
  // The check's survey and volume come from Newton's last evaluation, which is at the new state
  // when it converged (recomputed only if it was not).
  if (w.objective.evaluated_at(X_)) {
    Eigen::VectorXd& L = w.objective.lengths();
    const bool have_before = lengths_.size() == L.size();
    survey_ = survey_lengths(env_.rest.rest_lengths(), env_.stiffness, L.data(), have_before ? lengths_.data() : nullptr);
    lengths_.swap(L);
    w.volume = w.objective.have_volume() ? w.objective.volume() : enclosed_volume(X_, env_.rest.F());
  } else {
    survey_ = survey_edges(env_.rest.edges(), env_.rest.rest_lengths(), env_.stiffness, X_, lengths_);
    w.volume = enclosed_volume(X_, env_.rest.F());
  }
  w.finite = std::isfinite(mv2);  // v, and so x, are finite
  w.internal = std::max(0.0, 0.5 * (mv2 - mv.squaredNorm() / m_total));
}

void Simulation::step() {
  const double h = opt_.dt / opt_.substeps;
  const bool fused = opt_.integrator != Integrator::ImplicitEuler;
  for (int s = 0; s < opt_.substeps; ++s) {
    if (fused) {
      std::swap(lengths_, lengths_prev_);  // the fused pass saves X and V itself
    } else {
      X_prev_ = X_;
      V_prev_ = Vel_;
      lengths_prev_ = lengths_;
    }
    const double t0 = time_, n0 = gas_.moles;
    const long state0 = steps_state_;
    try {
      substep(h);
      // The air must be defined where the step ended (OutOfModelRange otherwise), so that the
      // state left behind, after a return or a throw, always has its diagnostics.
      if (envr_.ambient.model != Ambient::Model::Constant) (void)ambient_pressure();
    } catch (...) {
      // SolverDiverged, or any other error mid-substep (the air model's range, the drag area):
      // leave the last good state in place, so no NaN and no half-updated state reaches an output.
      // (The fused pass writes its new state into X_prev_, V_prev_ and swaps; before the swap,
      // X_ and Vel_ are still the good state.)
      if (!fused || steps_state_ != state0) {
        X_ = X_prev_;
        Vel_ = V_prev_;
      }
      ++steps_state_;
      have_acceleration_ = false;
      if (implicit_) implicit_->scale_step = -1;
      time_ = t0;
      gas_.moles = n0;
      lengths_ = lengths_prev_;
      throw;
    }
    // Popping: the most stretched edge past pop_stretch (from check's pass over the edges).
    if (!popped()) {
      const int edge = survey_.max_stretch_edge;
      const double stretch = survey_.max_stretch;
      if (stretch > opt_.pop_stretch) {
        PopEvent ev;
        ev.time = time_;
        ev.edge = edge;
        ev.position = 0.5 * (X_.row(env_.rest.edges()(edge, 0)) + X_.row(env_.rest.edges()(edge, 1))).transpose();
        ev.stretch = stretch;
        ev.strain = stretch - 1.0;
        pop_ = ev;
        have_acceleration_ = false;
        ++steps_;
        return;
      }
    }
  }
  ++steps_;
}

void Simulation::check_state(double h, bool finite, double V, double internal) {
  // `internal` is the kinetic energy of the motion relative to the centroid. Numerical
  // instability shows as this energy multiplying step after step (by (hω)² per step beyond the
  // limit), or growing past any physical budget: the most the gas ever held (max p V = n R T for
  // an isothermal gas) plus the springs' initial energy.
  if (!finite) diverge(h, "a coordinate or velocity became non-finite");
  // An explicit step beyond the stability limit in which an edge's length jumps by a tenth of
  // its rest length is unstable: that is how a blow-up looks long before it overflows, and it must
  // not be mistaken for a pop. (Fast physical motion, such as the recoil after a pop, is left
  // alone below the limit and with the unconditionally stable implicit Euler.)
  if (opt_.integrator != Integrator::ImplicitEuler && survey_.max_jump > 0.1 && h > stability_limit())
    diverge(h, "edge " + std::to_string(survey_.max_jump_edge) + " changed length by " + num(survey_.max_jump) +
                   " of its rest length in one substep (more than 0.1), with the step beyond "
                   "the stability limit");
  if (!(V > 0)) diverge(h, "the enclosed volume inverted (" + num(V) + " m^3)");
  if (!popped()) budget_ = std::max(budget_, gas_.pressure(V) * V);
  if (budget_ == 0.0) budget_ = survey_.spring_energy + 1e-9;
  const bool multiplying = internal > 2.0 * last_internal_ && internal > 1e-6 * budget_;
  growth_run_ = multiplying ? growth_run_ + 1 : 0;
  last_internal_ = internal;
  if (growth_run_ >= 4)
    diverge(h, "the kinetic energy of the envelope's internal motion more than doubled in each of 4 substeps (now " +
                   num(internal) + " J)");
  if (internal > 10.0 * budget_)
    diverge(h, "the kinetic energy of the envelope's internal motion grew to " + num(internal) +
                   " J, ten times more than the gas ever stored (" + num(budget_) + " J)");
}

void Simulation::diverge(double h, const std::string& why) {
  double limit = 0;
  try {
    limit = stability_limit();
  } catch (...) {
  }
  std::string msg = integrator_name(opt_.integrator) + " diverged at t = " + num(time_) + " s (step " +
                    std::to_string(steps_) + "): " + why + ". Step h = " + num(h) + " s (dt " +
                    num(opt_.dt) + " s / " + std::to_string(opt_.substeps) + " substeps)";
  if (limit > 0) msg += "; the stability limit 2/omega_max of the stiffest mode is " + num(limit) + " s";
  if (opt_.integrator == Integrator::ImplicitEuler)
    msg += ". Use a smaller dt, more substeps, or more damping";
  else if (limit > 0 && h > limit)
    msg += ". Use h below the limit (dt " + num(0.8 * limit * opt_.substeps) + " s or substeps " +
           std::to_string(static_cast<int>(std::ceil(opt_.dt / (0.8 * limit)))) +
           "), or integrator implicit_euler";
  else if (opt_.integrator == Integrator::ExplicitEuler)
    msg += ". Explicit Euler gains energy at every dt: add damping, or use symplectic_euler or implicit_euler";
  else
    msg += ". Use a smaller dt, more damping, or integrator implicit_euler";
  throw SolverDiverged(msg);
}

double Simulation::stability_limit() const {
  // Power iteration for the largest eigenvalue of M^-1/2 K M^-1/2 (K: PSD stiffness of springs
  // and gas at the current state).
  Potential U(env_, popped() ? nullptr : &gas_, ambient_pressure());
  U.linearize(X_);
  const Eigen::Index n = X_.rows();
  const double gas_mass = popped() ? 0.0 : gas_.mass();
  Eigen::VectorXd s(n);
  for (Eigen::Index i = 0; i < n; ++i) s(i) = 1.0 / std::sqrt(env_.mass(i) + gas_mass * env_.weight(i));
  std::mt19937 rng(12345);
  std::normal_distribution<double> n01;
  Vertices q(n, 3), Kq(n, 3);
  for (Eigen::Index i = 0; i < q.size(); ++i) q.data()[i] = n01(rng);
  double lambda = 0;
  for (int it = 0; it < 100; ++it) {
    q /= std::sqrt((q.array() * q.array()).sum());
    Vertices p = s.asDiagonal() * q;
    U.hessian_times(p, Kq, /*psd=*/true);
    Vertices y = s.asDiagonal() * Kq;
    const double next = (y.array() * q.array()).sum();
    q = y;
    if (it > 10 && std::abs(next - lambda) <= 1e-4 * next) {
      lambda = next;
      break;
    }
    lambda = next;
  }
  return lambda > 0 ? 2.0 / std::sqrt(lambda) : 0.0;
}

Diagnostics Simulation::diagnostics() const {
  Diagnostics d;
  d.time = time_;
  const MeshMeasures m = measure(X_, env_.rest.F());
  d.volume = m.volume;
  d.area = m.area;
  const double p_amb = ambient_pressure();
  d.pressure = popped() ? p_amb : gas_.pressure(m.volume);
  d.gauge = d.pressure - p_amb;
  d.moles = popped() ? 0.0 : gas_.moles;
  d.max_strain = max_stretch(env_.rest.edges(), env_.rest.rest_lengths(), X_, &d.max_strain_edge) - 1.0;
  d.centroid = mass_centroid(X_);
  d.velocity = Vel_.transpose() * env_.weight;
  d.drag_area = last_drag_area_;
  const double gas_mass = popped() ? 0.0 : gas_.mass();
  for (Eigen::Index i = 0; i < X_.rows(); ++i) {
    const double mi = env_.mass(i) + gas_mass * env_.weight(i);
    d.kinetic += 0.5 * mi * Vel_.row(i).squaredNorm();
    d.momentum += mi * Vel_.row(i).transpose();
    d.gravity_energy -= mi * envr_.gravity.dot(X_.row(i).transpose());
  }
  Potential U(env_, popped() ? nullptr : &gas_, p_amb);
  d.potential = U.energy(X_);
  d.energy = d.kinetic + d.potential + d.gravity_energy;
  return d;
}

}  // namespace balloon
