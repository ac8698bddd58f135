#include "balloon/physics/potential.hpp"

#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <random>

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
