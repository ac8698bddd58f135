#include "balloon/physics/potential.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdlib>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "balloon/geometry/icosphere.hpp"
#include "balloon/geometry/measures.hpp"
#include "physics/forces.hpp"
#include "support/test_meshes.hpp"

using namespace balloon;

namespace {
/// A deformed icosphere: each vertex moved by a few percent, so no symmetry hides an error.
Vertices jiggled(const TriMesh& m, double amount, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amount, amount);
  Vertices X = 1.2 * m.V();
  for (Eigen::Index i = 0; i < X.rows(); ++i)
    for (int k = 0; k < 3; ++k) X(i, k) += u(rng);
  return X;
}

Gas helium(double moles) {
  Gas g;
  g.moles = moles;
  g.temperature = 293.15;
  return g;
}
}  // namespace

TEST_CASE("Pressure force equals -dU/dx by central differences", "[physics][forces]") {
  const EnvelopeModel env = make_envelope(icosphere(2, 0.15), 0.003, Material{});
  const Gas gas = helium(1.2);
  const double p_amb = 101325.0;
  const Vertices X = jiggled(env.rest, 0.005, 1);
  // The gas + ambient part alone: U_g(X) = U_gas(V) + p_amb V; the pressure force is
  // (p − p_amb) ∇V = (p − p_amb) Σ A_f n_f / 3 (SPEC's per-face rule).
  const double V = enclosed_volume(X, env.rest.F());
  Vertices GV;
  volume_gradient(env.rest.F(), X, GV);
  const Vertices force = (gas.pressure(V) - p_amb) * GV;
  auto Ug = [&](const Vertices& Y) {
    const double v = enclosed_volume(Y, env.rest.F());
    return gas.energy(v) + p_amb * v;
  };
  const double h = 1e-7;
  double worst = 0;
  for (int i = 0; i < X.rows(); i += 7)
    for (int k = 0; k < 3; ++k) {
      Vertices Xp = X, Xm = X;
      Xp(i, k) += h;
      Xm(i, k) -= h;
      const double fd = -(Ug(Xp) - Ug(Xm)) / (2 * h);
      worst = std::max(worst, std::abs(fd - force(i, k)));
    }
  const double scale = force.cwiseAbs().maxCoeff();
  INFO("worst difference " << worst << " N, force scale " << scale << " N");
  CHECK(worst < 1e-5 * scale);
}

TEST_CASE("Spring force equals -dU/dx, and the full gradient and Hessian products agree with differences", "[physics][forces]") {
  const EnvelopeModel env = make_envelope(icosphere(2, 0.15), 0.003, Material{});
  const Gas gas = helium(1.2);
  Potential U(env, &gas, 101325.0);
  const Vertices X = jiggled(env.rest, 0.005, 2);
  Vertices G;
  U.gradient(X, G);
  const double h = 1e-7;
  double worst_g = 0;
  for (int i = 0; i < X.rows(); i += 5)
    for (int k = 0; k < 3; ++k) {
      Vertices Xp = X, Xm = X;
      Xp(i, k) += h;
      Xm(i, k) -= h;
      worst_g = std::max(worst_g, std::abs((U.energy(Xp) - U.energy(Xm)) / (2 * h) - G(i, k)));
    }
  CHECK(worst_g < 1e-5 * G.cwiseAbs().maxCoeff());

  // Springs alone: force on i is k (L − L0) ê_ij, summed over its edges.
  Potential springs(env, nullptr, 0.0);
  Vertices Gs;
  springs.gradient(X, Gs);
  const Edges& E = env.rest.edges();
  Vertices expect = Vertices::Zero(X.rows(), 3);
  for (int e = 0; e < E.rows(); ++e) {
    const Eigen::RowVector3d d = X.row(E(e, 1)) - X.row(E(e, 0));
    const Eigen::RowVector3d f = env.stiffness(e) * (d.norm() - env.rest.rest_lengths()(e)) * d.normalized();
    expect.row(E(e, 0)) += f;
    expect.row(E(e, 1)) -= f;
  }
  CHECK((-Gs - expect).cwiseAbs().maxCoeff() < 1e-12 * expect.cwiseAbs().maxCoeff());

  // H P against (G(X + hP) − G(X − hP)) / 2h.
  std::mt19937 rng(3);
  std::normal_distribution<double> n01;
  Vertices P(X.rows(), 3);
  for (Eigen::Index i = 0; i < P.size(); ++i) P.data()[i] = n01(rng);
  U.linearize(X);
  Vertices HP;
  U.hessian_times(P, HP);
  Vertices Gp, Gm;
  const double t = 1e-6;
  U.gradient(X + t * P, Gp);
  U.gradient(X - t * P, Gm);
  const Vertices fd = (Gp - Gm) / (2 * t);
  CHECK((HP - fd).cwiseAbs().maxCoeff() < 1e-5 * fd.cwiseAbs().maxCoeff());
  // The diagonal used for preconditioning is the PSD part's diagonal: positive.
  Eigen::VectorXd diag = Eigen::VectorXd::Zero(X.size());
  U.add_hessian_diagonal(diag);
  CHECK(diag.minCoeff() > 0);
}

TEST_CASE("Membrane stiffness does not change when the icosphere is refined", "[physics][envelope]") {
  Material mat;
  mat.kind = Material::Kind::Modulus;
  mat.young = 1.0e6;
  mat.thickness = 2.0e-4;
  // An equilateral lattice gets k = sqrt(3)/2 E h; the icosphere is nearly equilateral.
  const double lattice = std::sqrt(3.0) / 2.0 * mat.young * mat.thickness;
  for (int level = 2; level <= 5; ++level) {
    const EnvelopeModel env = make_envelope(icosphere(level, 0.15), 0.003, mat);
    const double mean = env.stiffness.mean();
    INFO("level " << level << ": mean k " << mean << ", lattice " << lattice);
    CHECK(mean == Approx(lattice).epsilon(0.02));
  }
  // Masses: lumped from areas, summing to the envelope mass.
  const EnvelopeModel env = make_envelope(icosphere(3, 0.15), 0.003, Material{});
  CHECK(env.mass.sum() == Approx(0.003).epsilon(1e-14));
  CHECK(env.mass.minCoeff() > 0.5 * env.mass.maxCoeff());
}

namespace {
/// (∇²V P) from the edge vectors of volume_hessian_edge_vectors: w_e × P_j on i, −w_e × P_i on j.
Vertices edge_block_product(const TriMesh& m, const Vertices& X, const Vertices& P) {
  Vertices W;
  volume_hessian_edge_vectors(m, X, 1.0, W);
  Vertices out = Vertices::Zero(X.rows(), 3);
  for (Eigen::Index e = 0; e < m.edges().rows(); ++e) {
    const int i = m.edges()(e, 0), j = m.edges()(e, 1);
    const Eigen::RowVector3d w = W.row(e);
    out.row(i) += w.cross(P.row(j));
    out.row(j) -= w.cross(P.row(i));
  }
  return out;
}
}  // namespace

TEST_CASE("The volume Hessian in edge blocks equals differences of the volume gradient", "[physics][forces]") {
  std::mt19937 rng(11);
  std::normal_distribution<double> n01;
  auto check = [&](const Vertices& V, const Faces& F) {
    const TriMesh m(V, F);
    Vertices P(V.rows(), 3);
    for (Eigen::Index i = 0; i < P.size(); ++i) P.data()[i] = n01(rng);
    const Vertices HP = edge_block_product(m, V, P);
    // independent truth: central differences of ∇V (exact here: ∇V is quadratic in X)
    Vertices Gp, Gm;
    const double t = 1e-3;
    volume_gradient(F, V + t * P, Gp);
    volume_gradient(F, V - t * P, Gm);
    const Vertices fd = (Gp - Gm) / (2 * t);
    CHECK((HP - fd).cwiseAbs().maxCoeff() <= 1e-9 * fd.cwiseAbs().maxCoeff());
    // and the face-by-face product
    Vertices faces = Vertices::Zero(V.rows(), 3);
    volume_hessian_times(F, V, P, 1.0, faces);
    CHECK((HP - faces).cwiseAbs().maxCoeff() <= 1e-12 * faces.cwiseAbs().maxCoeff());
  };
  SECTION("jiggled closed icosphere") {
    const TriMesh m = icosphere(2, 1.0);
    check(jiggled(m, 0.05, 5), m.F());
  }
  SECTION("tetrahedron, far from the origin") {
    const test::Soup s = test::translated(test::tetrahedron(), Eigen::Vector3d(3, -2, 5));
    check(s.V, s.F);
  }
  SECTION("cube") {
    const test::Soup s = test::cube(2.0);
    check(s.V, s.F);
  }
}

TEST_CASE("An inverted envelope has infinite gas energy and no floating-point exception", "[physics][forces]") {
  // A line-search trial on a slack envelope can turn it inside out; the energy must be +inf there
  // (the test main traps invalid operations, so a log of a negative volume would fail here).
  const TriMesh ico = icosphere(2, 0.15);
  Material m;
  m.k = 100;
  const EnvelopeModel env = make_envelope(ico, 0.003, m);
  for (Gas::Law law : {Gas::Law::Isothermal, Gas::Law::Adiabatic}) {
    Gas g;
    g.law = law;
    g.moles = 0.1;
    g.temperature = 293.15;
    if (law == Gas::Law::Adiabatic) g.anchor_adiabatic(101325.0, env.rest_volume);
    CHECK(g.energy(-1e-3) == std::numeric_limits<double>::infinity());
    CHECK(g.energy(0.0) == std::numeric_limits<double>::infinity());
    CHECK(std::isfinite(g.energy(env.rest_volume)));
    const Potential U(env, &g, 101325.0);
    const Vertices inverted = -ico.V();  // every point through the centre: V < 0
    REQUIRE(enclosed_volume(inverted, ico.F()) < 0);
    CHECK(U.energy(inverted) == std::numeric_limits<double>::infinity());
    Vertices G;
    CHECK(U.gradient(inverted, G) == std::numeric_limits<double>::infinity());
  }
}
namespace {
/// The inputs of one explicit edge pass on an irregular mesh: a level-3 icosphere jiggled by a
/// third of its edge length (so some springs are compressed below rest and some stretched well
/// past it), stiffness varying per edge, random velocities and lengths "before" that jump.
struct EdgePassCase {
  Edges E;
  Eigen::VectorXd rest, k;
  Vertices X, V;
  std::vector<double> before;
  Eigen::Index first_top = -1;  // shuffled: the first of the copies of the most stretched edge
};

EdgePassCase edge_pass_case(unsigned seed, bool shuffle) {
  const TriMesh m = icosphere(3, 0.15);
  EdgePassCase c;
  c.E = m.edges();
  c.rest = m.rest_lengths();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double h = c.rest.mean();
  c.X = 1.1 * m.V();
  for (Eigen::Index q = 0; q < c.X.size(); ++q) c.X.data()[q] += 0.35 * h * u(rng);
  c.V.resize(c.X.rows(), 3);
  for (Eigen::Index q = 0; q < c.V.size(); ++q) c.V.data()[q] = 0.3 * u(rng);
  if (shuffle) {
    // edges in a random order with their ends swapped at random (not TriMesh's sorted list), and
    // two slots more, for copies of edges: equal L / L0 at several places (the survey keeps the earlier)
    std::vector<Eigen::Index> order(static_cast<size_t>(c.E.rows()));
    for (size_t q = 0; q < order.size(); ++q) order[q] = static_cast<Eigen::Index>(q);
    std::shuffle(order.begin(), order.end(), rng);
    Edges E(c.E.rows() + 2, 2);
    Eigen::VectorXd rest(E.rows());
    for (Eigen::Index e = 0; e < c.E.rows(); ++e) {
      const Eigen::Index from = order[static_cast<size_t>(e)];
      const bool swap = u(rng) > 0;
      E(e, 0) = c.E(from, swap ? 1 : 0);
      E(e, 1) = c.E(from, swap ? 0 : 1);
      rest(e) = c.rest(from);
    }
    for (const Eigen::Index e : {c.E.rows(), c.E.rows() + 1}) {  // the two extra slots, overwritten below
      E.row(e) = E.row(e - c.E.rows());
      rest(e) = rest(e - c.E.rows());
    }
    c.E = E;
    c.rest = rest;
  }
  const Eigen::Index ne = c.E.rows();
  c.k.resize(ne);
  for (Eigen::Index e = 0; e < ne; ++e) c.k(e) = 300.0 * (1.5 + u(rng));
  if (shuffle) {
    // the most stretched edge, copied (with its stiffness) to another lane of its 4-edge group,
    // to a lane of a later group and to the last slot: its stretch is the maximum four times
    Eigen::Index top = 0;
    for (Eigen::Index e = 1; e < ne - 2; ++e)
      if ((c.X.row(c.E(e, 1)) - c.X.row(c.E(e, 0))).norm() / c.rest(e) >
          (c.X.row(c.E(top, 1)) - c.X.row(c.E(top, 0))).norm() / c.rest(top))
        top = e;
    const Eigen::Index mate = top - top % 4 + (top % 4 + 1) % 4, later = std::min(top + 5, ne - 2);
    for (const Eigen::Index to : {mate, later, ne - 1}) {
      c.E.row(to) = c.E.row(top);
      c.rest(to) = c.rest(top);
      c.k(to) = c.k(top);
    }
    c.first_top = std::min(top, mate);
  }
  c.before.resize(static_cast<size_t>(ne));
  for (Eigen::Index e = 0; e < ne; ++e)
    c.before[static_cast<size_t>(e)] =
        (c.X.row(c.E(e, 1)) - c.X.row(c.E(e, 0))).norm() + 0.05 * c.rest(e) * u(rng);
  return c;
}
}  // namespace

TEST_CASE("The AVX2 edge kernel gives the scalar kernel's forces, lengths and survey bit for bit", "[physics][forces][simd]") {
  if (!detail::avx2_kernels_available()) {
    WARN("this CPU (or build) has no AVX2 edge kernel: nothing to compare");
    return;
  }
  const double c = 0.02;
  for (const bool shuffle : {false, true}) {
    const EdgePassCase p = edge_pass_case(shuffle ? 7u : 3u, shuffle);
    const Eigen::Index ne = p.E.rows(), nv = p.X.rows();
    // some springs compressed, some stretched past 1.3 L0: both signs of the tension are here
    Eigen::Index compressed = 0, stretched = 0;
    for (Eigen::Index e = 0; e < ne; ++e) {
      const double ratio = (p.X.row(p.E(e, 1)) - p.X.row(p.E(e, 0))).norm() / p.rest(e);
      compressed += ratio < 0.9;
      stretched += ratio > 1.3;
    }
    CHECK(compressed > 50);
    CHECK(stretched > 50);
    // the solver's two chunks, the whole range, and ranges that start and end off the 4-edge
    // groups (scalar heads and tails), with and without the lengths before
    const Eigen::Index half = ne / 2;
    const std::vector<std::pair<Eigen::Index, Eigen::Index>> ranges = {
        {0, half}, {half, ne}, {0, ne}, {3, ne - 5}, {1, 3}, {ne - 7, ne}};
    for (const auto& [b, e] : ranges)
      for (const bool with_before : {true, false}) {
        INFO("shuffled " << shuffle << ", edges [" << b << ", " << e << "), before " << with_before);
        // accumulating into forces already there, as a chunk buffer
        Vertices f_scalar(nv, 3);
        for (Eigen::Index q = 0; q < f_scalar.size(); ++q) f_scalar.data()[q] = 0.1 * std::cos(1.3 * static_cast<double>(q));
        Vertices f_avx2 = f_scalar;
        const Vertices f_start = f_scalar;
        std::vector<double> L_scalar(static_cast<size_t>(ne), -1.0), L_avx2 = L_scalar;
        const double* before = with_before ? p.before.data() : nullptr;
        const EdgeSurvey s = detail::spring_damping_survey_scalar(p.E, p.rest, p.k, c, p.X, p.V, b, e, before,
                                                                  L_scalar.data(), f_scalar);
        const EdgeSurvey a = detail::spring_damping_survey_avx2(p.E, p.rest, p.k, c, p.X, p.V, b, e, before,
                                                                L_avx2.data(), f_avx2);
        CHECK(f_avx2 == f_scalar);
        CHECK(L_avx2 == L_scalar);
        CHECK(a.spring_energy == s.spring_energy);
        CHECK(a.max_stretch == s.max_stretch);
        CHECK(a.max_stretch_edge == s.max_stretch_edge);
        CHECK(a.max_jump == s.max_jump);
        CHECK(a.max_jump_edge == s.max_jump_edge);
        // and both against the law itself, written out here with Eigen: forces to 1e-13 of
        // their scale, the survey to rounding, the maxima where the definition puts them
        Vertices f_law = f_start;
        double energy = 0, stretch = 0, jump = 0;
        for (Eigen::Index q = b; q < e; ++q) {
          const int i = p.E(q, 0), j = p.E(q, 1);
          const Eigen::RowVector3d d = p.X.row(j) - p.X.row(i);
          const double L = d.norm();
          const Eigen::RowVector3d u = d / L;
          const double t = p.k(q) * (L - p.rest(q)) + c * (p.V.row(j) - p.V.row(i)).dot(u);
          f_law.row(i) += t * u;
          f_law.row(j) -= t * u;
          energy += 0.5 * p.k(q) * (L - p.rest(q)) * (L - p.rest(q));
          stretch = std::max(stretch, L / p.rest(q));
          if (before) jump = std::max(jump, std::abs(L - before[q]) / p.rest(q));
          CHECK(std::abs(L_avx2[static_cast<size_t>(q)] - L) <= 1e-15 * L);
        }
        const double scale = (f_law - f_start).cwiseAbs().maxCoeff();
        CHECK((f_avx2 - f_law).cwiseAbs().maxCoeff() <= 1e-13 * scale);
        CHECK(a.spring_energy == Approx(energy).epsilon(1e-13));
        CHECK(a.max_stretch == Approx(stretch).epsilon(1e-15));
        CHECK(a.max_jump == Approx(jump).epsilon(1e-15));
        // the maximum's edge: no earlier edge of the range reaches it (up to rounding of L / L0)
        REQUIRE(a.max_stretch_edge >= b);
        REQUIRE(a.max_stretch_edge < e);
        for (Eigen::Index q = b; q < a.max_stretch_edge; ++q)
          CHECK(L_scalar[static_cast<size_t>(q)] / p.rest(q) < a.max_stretch * (1 - 1e-15));
        if (shuffle && b == 0 && e == ne) CHECK(a.max_stretch_edge == p.first_top);  // the first of the copies
        // outside the range nothing is written
        for (Eigen::Index q = 0; q < ne; ++q)
          if (q < b || q >= e) CHECK(L_avx2[static_cast<size_t>(q)] == -1.0);
      }
  }
}

TEST_CASE("The edge kernel the solver runs is the AVX2 one where the CPU has AVX2, unless BALLOON_SCALAR_KERNELS is set", "[physics][forces][simd]") {
  const char* scalar = std::getenv("BALLOON_SCALAR_KERNELS");
  const bool asked_scalar = scalar && *scalar && std::string(scalar) != "0";
  CHECK(detail::avx2_kernels_enabled() == (detail::avx2_kernels_available() && !asked_scalar));
#if defined(__x86_64__) && defined(__GNUC__)
  CHECK(detail::avx2_kernels_available() == static_cast<bool>(__builtin_cpu_supports("avx2")));
#endif
}

TEST_CASE("The AVX2 face pass gives the scalar pass's volume and volume gradient bit for bit", "[physics][forces][simd]") {
  if (!detail::avx2_kernels_available()) {
    WARN("this CPU (or build) has no AVX2 face pass: nothing to compare");
    return;
  }
  const TriMesh m = icosphere(3, 0.15);
  const Vertices X = jiggled(m, 0.01, 11);
  const Eigen::Vector3d ref = X.colwise().mean().transpose() + Eigen::Vector3d(0.003, -0.002, 0.001);
  const Eigen::Index nf = m.num_faces(), nv = X.rows();
  const double V = enclosed_volume(X, m.F());
  // the faces in TriMesh's order and shuffled (the last vertex then falls in several 4-face groups)
  Faces shuffled = m.F();
  std::mt19937 rng(5);
  for (Eigen::Index t = nf - 1; t > 0; --t) {
    const Eigen::Index o = std::uniform_int_distribution<Eigen::Index>(0, t)(rng);
    const Eigen::RowVector3i a = shuffled.row(t);
    shuffled.row(t) = shuffled.row(o);
    shuffled.row(o) = a;
  }
  const Faces* both[] = {&m.F(), &shuffled};
  for (const Faces* F : both) {
    const std::vector<std::pair<Eigen::Index, Eigen::Index>> ranges = {
        {0, nf / 2}, {nf / 2, nf}, {0, nf}, {1, nf - 2}, {2, 5}};
    for (const auto& [b, e] : ranges) {
      INFO("faces [" << b << ", " << e << ")" << (F == &shuffled ? ", shuffled" : ""));
      Vertices g_scalar(nv, 3);
      for (Eigen::Index q = 0; q < g_scalar.size(); ++q) g_scalar.data()[q] = 1e-3 * std::sin(0.7 * static_cast<double>(q));
      Vertices g_avx2 = g_scalar;
      const double six_scalar = detail::volume_gradient_range_scalar(*F, X, ref, b, e, g_scalar);
      const double six_avx2 = detail::volume_gradient_range_avx2(*F, X, ref, b, e, g_avx2);
      CHECK(six_avx2 == six_scalar);
      CHECK(g_avx2 == g_scalar);
      if (b == 0 && e == nf) CHECK(six_avx2 / 6.0 == Approx(V).epsilon(1e-13));
    }
  }
  // and the whole gradient against volume differences (the dispatched pass)
  Vertices GV;
  volume_gradient(m.F(), X, GV);
  Vertices Y = X;
  const double step = 1e-6;
  for (const int i : {0, 17, static_cast<int>(nv) - 1})
    for (int k = 0; k < 3; ++k) {
      Y(i, k) = X(i, k) + step;
      const double up = enclosed_volume(Y, m.F());
      Y(i, k) = X(i, k) - step;
      const double down = enclosed_volume(Y, m.F());
      Y(i, k) = X(i, k);
      CHECK(GV(i, k) == Approx((up - down) / (2 * step)).epsilon(1e-6));
    }
}
