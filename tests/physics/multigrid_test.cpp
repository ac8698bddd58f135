// The implicit step's multigrid preconditioner (src/physics/multigrid.hpp) on an irregular mesh
// (an icosphere whose top cap is split again and again at face centroids: skinny triangles,
// small area-lumped masses, high-degree vertices): its assembled matrix against the objective's
// Hessian products, its CG solve against a dense direct solve of the Hessian built from those
// products, the symmetry and positivity of the V-cycle, the CG count against block Jacobi's, and
// the Newton step's independence from the thread count; and the automatic choice (multigrid after
// the first step here: 24 preconditioner applications per Newton iteration; block Jacobi kept on
// an icosphere: 6).
#include <Eigen/Cholesky>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "balloon/geometry/icosphere.hpp"
#include "physics/forces.hpp"
#include "physics/implicit_objective.hpp"

using namespace balloon;

namespace {

/// Icosphere level 2 (radius 0.15 m) with the faces whose centroid has z > 0.1 split at their
/// centroid (pushed onto the sphere), three rounds: 162 vertices become about 500.
TriMesh cap_split_sphere() {
  const TriMesh ico = icosphere(2, 0.15);
  std::vector<Eigen::Vector3d> V;
  for (int i = 0; i < ico.num_vertices(); ++i) V.push_back(ico.V().row(i).transpose());
  std::vector<Eigen::Vector3i> F;
  for (int f = 0; f < ico.num_faces(); ++f) F.push_back(ico.F().row(f).transpose());
  for (int round = 0; round < 3; ++round) {
    std::vector<Eigen::Vector3i> next;
    for (const Eigen::Vector3i& t : F) {
      const Eigen::Vector3d c = (V[t(0)] + V[t(1)] + V[t(2)]) / 3.0;
      if (c.z() <= 0.1) {
        next.push_back(t);
        continue;
      }
      const int m = static_cast<int>(V.size());
      V.push_back(0.15 * c.normalized());
      next.emplace_back(t(0), t(1), m);
      next.emplace_back(t(1), t(2), m);
      next.emplace_back(t(2), t(0), m);
    }
    F.swap(next);
  }
  Vertices VV(static_cast<Eigen::Index>(V.size()), 3);
  for (size_t i = 0; i < V.size(); ++i) VV.row(static_cast<Eigen::Index>(i)) = V[i].transpose();
  Faces FF(static_cast<Eigen::Index>(F.size()), 3);
  for (size_t f = 0; f < F.size(); ++f) FF.row(static_cast<Eigen::Index>(f)) = F[f].transpose();
  return TriMesh(VV, FF);
}

struct Setup {
  EnvelopeModel env;
  Gas gas;
  double p_amb = 101325.0, h = 2e-3, c_edge = 0.05;
  Eigen::VectorXd mass;
  Vertices xn, xt, X;
};

/// Stretched by 1.2 (every spring in tension, so clamping changes nothing), jiggled by 20 µm,
/// moving; X a trial state near x̃.
Setup stretched(unsigned seed) {
  Setup s;
  Material springs;  // uniform k per edge
  s.env = make_envelope(cap_split_sphere(), 0.004, springs);
  s.gas.moles = 1.5;
  s.gas.temperature = 293.15;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Eigen::Index n = s.env.rest.num_vertices();
  s.xn = 1.2 * s.env.rest.V();
  Vertices vn(n, 3);
  for (Eigen::Index i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) {
      s.xn(i, k) += 2e-5 * u(rng);
      vn(i, k) = 0.05 * u(rng);
    }
  s.mass = s.env.mass + s.gas.mass() * s.env.weight;
  s.xt = s.xn + s.h * vn;
  s.X = s.xt;
  for (Eigen::Index q = 0; q < s.X.size(); ++q) s.X.data()[q] += 1e-5 * u(rng);
  return s;
}

void begin(ImplicitObjective& f, const Setup& s, bool gas, int threads = 1) {
  f.begin_step(s.env, gas ? &s.gas : nullptr, s.p_amb, s.xn, s.xt, s.mass, s.h, s.c_edge, nullptr,
               threads);
}

Vertices random_vertices(Eigen::Index n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  Vertices D(n, 3);
  for (Eigen::Index i = 0; i < D.size(); ++i) D.data()[i] = g(rng);
  return D;
}

double dot(const Vertices& A, const Vertices& B) { return (A.array() * B.array()).sum(); }

/// Preconditioned CG on H p = b with the objective's products and preconditioner, to a relative
/// residual `tol`; returns the iterations.
int pcg(ImplicitObjective& f, const Vertices& b, Vertices& p, double tol) {
  const Eigen::Index n = b.rows();
  p.setZero(n, 3);
  Vertices r = b, z, d, Hd;
  f.precondition(r, z);
  d = z;
  double rz = dot(r, z);
  const double r0 = r.norm();
  for (int it = 1; it <= 5000; ++it) {
    f.hessian_times(d, Hd);
    const double alpha = rz / dot(d, Hd);
    p += alpha * d;
    r -= alpha * Hd;
    if (r.norm() <= tol * r0) return it;
    f.precondition(r, z);
    const double rz_new = dot(r, z);
    d = z + (rz_new / rz) * d;
    rz = rz_new;
  }
  return 5001;
}

}  // namespace

TEST_CASE("Multigrid: the assembled matrix is the Hessian of the implicit step on an irregular mesh",
          "[physics][implicit][multigrid]") {
  const Setup s = stretched(3);
  const Eigen::Index n = s.X.rows();
  REQUIRE(n > 400);
  // every spring in tension at X: the matrix's clamped lateral stiffness is the Hessian's
  const Edges& E = s.env.rest.edges();
  for (Eigen::Index e = 0; e < E.rows(); ++e)
    REQUIRE((s.X.row(E(e, 1)) - s.X.row(E(e, 0))).norm() > s.env.rest.rest_lengths()(e));
  // without gas (popped) the matrix is the Hessian: springs, edge damping and mass
  ImplicitObjective popped;
  popped.set_preconditioner(ImplicitPreconditioner::Multigrid);
  begin(popped, s, false);
  Vertices G;
  popped.gradient(s.X, G);
  popped.linearize(s.X);
  REQUIRE(popped.multigrid_active());
  REQUIRE(popped.multigrid().levels() >= 2);
  const detail::SparseRows A0 = popped.multigrid_matrix();
  REQUIRE(A0.rows() == 3 * n);
  REQUIRE((Eigen::SparseMatrix<double>(A0.transpose()) - Eigen::SparseMatrix<double>(A0)).norm() <=
          1e-14 * A0.norm());
  for (unsigned trial = 0; trial < 3; ++trial) {
    const Vertices P = random_vertices(n, 40 + trial);
    Vertices HP, AP(n, 3);
    popped.hessian_times(P, HP);
    Eigen::Map<Eigen::VectorXd>(AP.data(), 3 * n) = A0 * Eigen::Map<const Eigen::VectorXd>(P.data(), 3 * n);
    const double err = (AP - HP).norm() / HP.norm();
    INFO("relative difference of A P from H P: " << err);
    CHECK(err < 1e-12);
  }
  // with gas it adds the diagonal blocks of the gas's rank-one term −(dp/dV) ∇V ∇Vᵀ, with ∇V
  // and dp/dV computed here
  ImplicitObjective filled;
  filled.set_preconditioner(ImplicitPreconditioner::Multigrid);
  begin(filled, s, true);
  filled.gradient(s.X, G);
  filled.linearize(s.X);
  REQUIRE(filled.multigrid_active());
  Vertices g = Vertices::Zero(n, 3);
  const double V = volume_gradient_range(s.env.rest.F(), s.X, Eigen::Vector3d::Zero(), 0,
                                         s.env.rest.F().rows(), g) / 6.0;
  const double dp_dv = s.gas.dpressure_dvolume(V);
  REQUIRE(dp_dv < 0);
  Eigen::MatrixXd D = Eigen::MatrixXd(filled.multigrid_matrix()) - Eigen::MatrixXd(A0);
  for (Eigen::Index i = 0; i < n; ++i)
    D.block<3, 3>(3 * i, 3 * i) += dp_dv * g.row(i).transpose() * g.row(i);
  const double scale = -dp_dv * g.rowwise().squaredNorm().maxCoeff();
  INFO("largest entry left: " << D.cwiseAbs().maxCoeff() << " of a rank-one block of " << scale);
  CHECK(D.cwiseAbs().maxCoeff() <= 1e-10 * scale);
}

TEST_CASE("Multigrid: its CG solve agrees with a direct solve, its V-cycle is symmetric positive "
          "definite, and it needs fewer CG iterations than block Jacobi",
          "[physics][implicit][multigrid]") {
  // popped, so that the Hessian is positive definite (with gas, its geometric stiffness makes it
  // indefinite at this state, stretched and filled but not in balance)
  const Setup s = stretched(5);
  const Eigen::Index n = s.X.rows(), m = 3 * n;
  ImplicitObjective f;
  f.set_preconditioner(ImplicitPreconditioner::Multigrid);
  begin(f, s, false);
  Vertices G;
  f.gradient(s.X, G);
  f.linearize(s.X);
  REQUIRE(f.multigrid_active());
  // the Hessian, column by column from its products, and a dense direct solve
  Eigen::MatrixXd H(m, m);
  Vertices e = Vertices::Zero(n, 3), He;
  for (Eigen::Index q = 0; q < m; ++q) {
    e.data()[q] = 1.0;
    f.hessian_times(e, He);
    H.col(q) = Eigen::Map<const Eigen::VectorXd>(He.data(), m);
    e.data()[q] = 0.0;
  }
  REQUIRE((H - H.transpose()).norm() < 1e-12 * H.norm());
  const Vertices b = -G;
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(H);
  REQUIRE(ldlt.info() == Eigen::Success);
  REQUIRE(ldlt.isPositive());
  Vertices direct(n, 3);
  Eigen::Map<Eigen::VectorXd>(direct.data(), m) = ldlt.solve(Eigen::Map<const Eigen::VectorXd>(b.data(), m));
  Vertices p;
  const double tol = 1e-10;
  const int it_amg = pcg(f, b, p, tol);
  const double err = (p - direct).norm() / direct.norm();
  INFO("multigrid CG: " << it_amg << " iterations, relative error against LDLT " << err);
  // the error is at most cond(H) times the relative residual; cond(H) here is below 1e3
  CHECK(err < 1e3 * tol);
  // symmetric: uᵀ M⁻¹ v = vᵀ M⁻¹ u; positive: uᵀ M⁻¹ u > 0
  for (unsigned trial = 0; trial < 4; ++trial) {
    const Vertices u = random_vertices(n, 60 + trial), v = random_vertices(n, 70 + trial);
    Vertices Mu, Mv;
    f.precondition(u, Mu);
    f.precondition(v, Mv);
    const double uv = dot(u, Mv), vu = dot(v, Mu);
    INFO("u M^-1 v " << uv << ", v M^-1 u " << vu);
    CHECK(std::abs(uv - vu) <= 1e-11 * std::sqrt(dot(u, Mu) * dot(v, Mv)));
    CHECK(dot(u, Mu) > 0);
  }
  // block Jacobi on the same system: several times the iterations
  ImplicitObjective jacobi;
  jacobi.set_preconditioner(ImplicitPreconditioner::BlockJacobi);
  begin(jacobi, s, false);
  jacobi.gradient(s.X, G);
  jacobi.linearize(s.X);
  REQUIRE_FALSE(jacobi.multigrid_active());
  Vertices pj;
  const int it_jacobi = pcg(jacobi, b, pj, 1e-6);
  Vertices pa;
  const int it_multigrid = pcg(f, b, pa, 1e-6);
  INFO("CG iterations to 1e-6: block Jacobi " << it_jacobi << ", multigrid " << it_multigrid);
  CHECK(4 * it_multigrid < it_jacobi);
}

TEST_CASE("Multigrid: the Newton step is the same on one thread and on two",
          "[physics][implicit][multigrid]") {
  const Setup s = stretched(9);
  Vertices X[2];
  int cg[2] = {0, 0};
  for (int t = 0; t < 2; ++t) {
    ImplicitObjective f;
    f.set_preconditioner(ImplicitPreconditioner::Multigrid);
    begin(f, s, true, t + 1);
    X[t] = s.xt;
    NewtonOptions o;
    o.gradient_tolerance = 1e-9;
    const NewtonResult r = minimize_newton(f, X[t], o);
    REQUIRE(r.converged);
    REQUIRE(f.multigrid_active());
    cg[t] = r.cg_iterations;
  }
  CHECK(cg[0] == cg[1]);
  CHECK((X[0].array() == X[1].array()).all());
}

TEST_CASE("Multigrid: the automatic choice takes it after the first step on the irregular mesh, "
          "not on an icosphere",
          "[physics][implicit][multigrid]") {
  const bool irregular = GENERATE(true, false);
  INFO((irregular ? "cap-split icosphere" : "icosphere level 3"));
  Setup s = stretched(13);
  if (!irregular) {
    // the same state on a regular mesh of about as many vertices
    Material springs;
    s.env = make_envelope(icosphere(3, 0.15), 0.004, springs);
    s.xn = 1.2 * s.env.rest.V();
    s.mass = s.env.mass + s.gas.mass() * s.env.weight;
    s.xt = s.xn;
  }
  ImplicitObjective f;  // Automatic
  bool active[3] = {false, false, false};
  Vertices xn = s.xn;
  for (int step = 0; step < 3; ++step) {
    const Vertices xt = xn;  // at rest: x̃ = x_n
    f.begin_step(s.env, &s.gas, s.p_amb, xn, xt, s.mass, s.h, s.c_edge, nullptr, 1);
    Vertices X = xt;
    NewtonOptions o;
    o.gradient_tolerance = 1e-7;
    const NewtonResult r = minimize_newton(f, X, o);
    REQUIRE(r.converged);
    INFO("step " << step << ": " << r.iterations << " Newton, " << r.cg_iterations << " CG");
    active[step] = f.multigrid_active();
    xn = X;
  }
  CHECK_FALSE(active[0]);
  CHECK(active[1] == irregular);
  CHECK(active[2] == irregular);
}
