#include "balloon/physics/equilibrium.hpp"

#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <cmath>
#include <iostream>
#include <limits>

#include "balloon/geometry/icosphere.hpp"
#include "balloon/physics/atmosphere.hpp"
#include "balloon/physics/newton.hpp"
#include "balloon/physics/potential.hpp"

using namespace balloon;

namespace {
constexpr double kAmbient = 101325.0;
constexpr double kR0 = 0.15;
constexpr double kK = 350.0;

/// Isothermal gas whose absolute pressure at the rest volume is `fill` × ambient.
Gas filled(const EnvelopeModel& env, double fill) {
  Gas g;
  g.temperature = 293.15;
  g.moles = fill * kAmbient * env.rest_volume / (kGasConstant * g.temperature);
  return g;
}

/// The ideal triangular lattice law: Δp = 2√3 k (λ − 1) / (R0 λ²).
double lattice_gauge(double lambda) { return 2.0 * std::sqrt(3.0) * kK * (lambda - 1.0) / (kR0 * lambda * lambda); }

EnvelopeModel party_balloon(int level) {
  Material m;
  m.k = kK;
  return make_envelope(icosphere(level, kR0), 0.003, m);
}
}  // namespace

TEST_CASE("Static equilibrium matches SPEC's independent fixtures on level 2", "[physics][equilibrium]") {
  const EnvelopeModel env = party_balloon(2);
  SECTION("fill 2x ambient") {
    const EquilibriumResult r = solve_equilibrium(env, filled(env, 2.0), kAmbient);
    CHECK(r.converged);
    CHECK(r.gradient_norm <= 1e-9 * r.force_scale);
    CHECK(r.stretch == Approx(1.2545).margin(5e-4));
    CHECK(r.gauge == Approx(1328.8).margin(0.5));
  }
  SECTION("fill 8x ambient") {
    const EquilibriumResult r = solve_equilibrium(env, filled(env, 8.0), kAmbient);
    CHECK(r.converged);
    CHECK(r.stretch == Approx(1.9866).margin(5e-4));
    CHECK(r.gauge == Approx(2057.8).margin(0.5));
  }
}

// Measured (see docs/model.md, "Static equilibrium"): the icosphere is close to, not equal to, the ideal
// lattice. Level 2 stays within 2%; levels 3..5 within 0.5% from λ ≈ 1.25 up, but at λ ≈ 1.10 the
// finer icospheres sit 0.66% (level 4) and 0.79% (level 5) below the law — with |∇U| ≤ 1e-9 of the
// force scale and SPEC's level-2 fixtures matched to four digits, that gap is the mesh, not the
// solver; it is asserted at 1% there.
TEST_CASE("Equilibrium follows the lattice law: 2% on level 2, 0.5% on levels 3..5 from lambda 1.25", "[physics][equilibrium]") {
  for (int level = 2; level <= 5; ++level) {
    const EnvelopeModel env = party_balloon(level);
    for (double fill : {1.35, 2.0, 4.0, 7.5}) {
      const EquilibriumResult r = solve_equilibrium(env, filled(env, fill), kAmbient);
      REQUIRE(r.converged);
      CHECK(r.gradient_norm <= 1e-9 * r.force_scale);
      const double deviation = r.gauge / lattice_gauge(r.stretch) - 1.0;
      CHECK(r.stretch > 1.1);
      CHECK(r.stretch < 1.96);
      const double tolerance = level == 2 ? 0.02 : (r.stretch < 1.2 ? 0.01 : 0.005);
      CHECK(std::abs(deviation) < tolerance);
      std::cout << "lattice-law deviation: level " << level << " fill " << fill << " lambda " << r.stretch
                << " gauge " << r.gauge << " Pa  deviation " << deviation << " (Newton " << r.iterations
                << ", CG " << r.cg_iterations << ")\n";
    }
  }
}

TEST_CASE("Under a growing fill the gauge pressure peaks near lambda = 2", "[physics][equilibrium]") {
  const EnvelopeModel env = party_balloon(3);
  double best_gauge = 0, best_lambda = 0, last_lambda = 1;
  for (double fill = 1.5; fill <= 9.0; fill += 0.5) {
    const EquilibriumResult r = solve_equilibrium(env, filled(env, fill), kAmbient);
    CHECK(r.stretch > last_lambda);  // more gas, bigger balloon
    last_lambda = r.stretch;
    if (r.gauge > best_gauge) {
      best_gauge = r.gauge;
      best_lambda = r.stretch;
    }
  }
  INFO("peak gauge " << best_gauge << " Pa at lambda " << best_lambda);
  CHECK(best_lambda > 1.85);
  CHECK(best_lambda < 2.15);
  CHECK(last_lambda > best_lambda);  // past the peak the gauge falls while the balloon grows
}

TEST_CASE("An adiabatic fill expands less than an isothermal one, to the volume an isothermal gas at its pressure holds", "[physics][equilibrium]") {
  const EnvelopeModel env = party_balloon(2);
  const Gas iso = filled(env, 2.0);
  Gas adi = iso;
  adi.law = Gas::Law::Adiabatic;
  adi.gamma = 1.4;
  adi.anchor_adiabatic(iso.pressure(env.rest_volume), env.rest_volume);
  const EquilibriumResult a = solve_equilibrium(env, adi, kAmbient);
  const EquilibriumResult i = solve_equilibrium(env, iso, kAmbient);
  CHECK(a.converged);
  CHECK(a.gradient_norm <= 1e-9 * a.force_scale);
  CHECK(a.stretch > 1.0);
  CHECK(a.stretch < i.stretch);  // expanding cools the gas: less pressure, less stretch
  // A second method: the springs feel only the pressure at their shape, not the gas law, so an
  // isothermal gas holding the adiabatic law's pressure p0 (V0 / V)^1.4 (written out here) at
  // the adiabatic equilibrium volume V must balance at that same volume.
  const double p0 = iso.pressure(env.rest_volume);
  const double p_adiabatic = p0 * std::pow(env.rest_volume / a.volume, 1.4);
  Gas same = iso;
  same.moles = p_adiabatic * a.volume / (kGasConstant * same.temperature);
  const EquilibriumResult b = solve_equilibrium(env, same, kAmbient);
  INFO("adiabatic V " << a.volume << ", isothermal at the same pressure V " << b.volume);
  CHECK(b.volume == Approx(a.volume).epsilon(1e-7));
  // And it still balances the springs: the lattice law holds as well as it does isothermally.
  CHECK(a.gauge / lattice_gauge(a.stretch) == Approx(i.gauge / lattice_gauge(i.stretch)).epsilon(0.01));
}

namespace {
/// A quadratic bowl ½|x|² whose gradient turns NaN on vertex 1: Newton must not call that converged.
struct NanGradient final : Objective {
  double value(const Vertices& X) override { return 0.5 * X.squaredNorm(); }
  double gradient(const Vertices& X, Vertices& G) override {
    G = X;
    G(1, 2) = std::numeric_limits<double>::quiet_NaN();
    return 0.5 * X.squaredNorm();
  }
  void linearize(const Vertices&) override {}
  void hessian_times(const Vertices& P, Vertices& out) override { out = P; }
  Eigen::VectorXd hessian_diagonal() override { return Eigen::VectorXd::Ones(9); }
};
}  // namespace

TEST_CASE("Newton reports a gradient that is not finite as not converged", "[physics][newton]") {
  NanGradient f;
  Vertices X = Vertices::Zero(3, 3);  // at the bowl's minimum: every finite row is zero
  NewtonOptions o;
  o.gradient_tolerance = 1e-9;
  const NewtonResult r = minimize_newton(f, X, o);
  CHECK_FALSE(r.converged);
  CHECK(std::isnan(r.gradient_norm));
}

namespace {
/// An icosphere stretched into an ellipsoid and sheared: no symmetry cancels a rotation.
EnvelopeModel sheared_envelope() {
  TriMesh ico = icosphere(2, kR0);
  Vertices V = ico.V();
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    V(i, 0) = 1.6 * V(i, 0) + 0.4 * V(i, 1);
    V(i, 2) = 0.7 * V(i, 2) + 0.2 * V(i, 0);
  }
  Material m;
  m.k = kK;
  return make_envelope(TriMesh(V, ico.F()), 0.003, m);
}
}  // namespace

TEST_CASE("Newton with rigid motions removed takes steps that neither translate nor turn", "[physics][equilibrium][newton]") {
  // An icosphere stretched into an ellipsoid and sheared, so no symmetry cancels a rotation,
  // then inflated: U is flat along the three translations and three rotations. Each step p
  // must have Σ p_i = 0 and Σ (x_i − c) × p_i = 0 (orthogonal to ω × (x − c) for every ω).
  const EnvelopeModel env = sheared_envelope();
  const Vertices& V = env.rest.V();
  const Gas gas = filled(env, 2.0);
  Potential U(env, &gas, kAmbient);
  PotentialObjective f(U);
  for (bool remove : {false, true}) {
    Vertices X = 1.1 * V;
    const Vertices X0 = X;
    NewtonOptions o;
    o.max_iterations = 1;  // one step
    o.remove_rigid_motion = remove;
    minimize_newton(f, X, o);
    const Vertices p = X - X0;
    const Eigen::RowVector3d c = X0.colwise().mean();
    Eigen::Vector3d turn = Eigen::Vector3d::Zero();
    for (Eigen::Index i = 0; i < X.rows(); ++i)
      turn += (X0.row(i) - c).transpose().cross(p.row(i).transpose());
    const Eigen::Vector3d shift = p.colwise().sum().transpose();
    const double scale = p.norm() * (X0.rowwise() - c).norm();
    INFO((remove ? "removed" : "kept") << ": |sum p| " << shift.norm() << ", |sum r x p| " << turn.norm() << " against "
                                       << scale);
    REQUIRE(p.norm() > 0);
    if (remove) {
      CHECK(shift.norm() < 1e-12 * p.norm() * std::sqrt(double(X.rows())));
      CHECK(turn.norm() < 1e-12 * scale);
    } else {
      CHECK(turn.norm() > 1e-6 * scale);  // the check can tell: without the projection it turns
    }
  }
}

TEST_CASE("The static solver converges on an asymmetric envelope with its centroid in place", "[physics][equilibrium]") {
  const EnvelopeModel env = sheared_envelope();
  const Vertices& V = env.rest.V();
  const EquilibriumResult r = solve_equilibrium(env, filled(env, 2.0), kAmbient);
  REQUIRE(r.converged);
  CHECK(r.gradient_norm <= 1e-9 * r.force_scale);
  const Eigen::RowVector3d c0 = V.colwise().mean(), c = r.X.colwise().mean();
  CHECK((c - c0).norm() < 1e-12);
}

TEST_CASE("A fill of zero overpressure is at equilibrium at its rest shape", "[physics][equilibrium]") {
  // The gas at ambient pressure in the rest shape: nothing pushes, so the rest shape itself is
  // the minimum (its elastic force scale is zero; the solver must still call it converged).
  for (const int level : {2, 3}) {
    Material m;
    m.k = 300;
    const EnvelopeModel env = make_envelope(icosphere(level, 0.15), 0.004, m);
    Gas gas;
    gas.temperature = 293.15;
    gas.moles = 101325.0 * env.rest_volume / (kGasConstant * gas.temperature);
    const EquilibriumResult r = solve_equilibrium(env, gas, 101325.0);
    INFO("level " << level << ": volume " << r.volume << " against " << env.rest_volume << ", "
                  << r.iterations << " Newton iterations");
    CHECK(r.converged);
    CHECK(r.volume == Approx(env.rest_volume).epsilon(1e-9));
    CHECK(std::abs(r.gauge) < 1e-6);
  }
}
