#include <algorithm>
#include "balloon/physics/equilibrium.hpp"

#include <cmath>
#include <string>

#include "balloon/errors.hpp"
#include "balloon/geometry/measures.hpp"
#include "physics/forces.hpp"
#include "balloon/physics/newton.hpp"
#include "balloon/physics/potential.hpp"

namespace balloon {
namespace {


/// d/ds U(c + s (X0 − c)): the derivative of the energy along uniform scaling about the centroid.
double scaling_slope(const Potential& U, const Vertices& X0, const Eigen::RowVector3d& c, double s) {
  Vertices X = (X0.rowwise() - c) * s;
  X.rowwise() += c;
  Vertices G;
  U.gradient(X, G);
  return ((X0.rowwise() - c).array() * G.array()).sum();
}

// 1.01^603 = 404: the bracket looks from 1/400 to 400 times the rest size.
constexpr int kBracketSteps = 603;

/// The largest sum of elastic force magnitudes on one vertex.
double elastic_force_scale(const EnvelopeModel& env, const Vertices& X) {
  return elastic_force_sums(env, X).maxCoeff();
}

}  // namespace

EquilibriumResult solve_equilibrium(const EnvelopeModel& envelope, const Gas& gas,
                                    double ambient_pressure, const EquilibriumOptions& options) {
  Potential U(envelope, &gas, ambient_pressure);
  const Vertices& X0 = envelope.rest.V();
  const Eigen::RowVector3d c = X0.colwise().mean();

  // 1. Uniform scaling: march s up from 1 until dU/ds changes sign, then bisect.
  double lo = 1.0, hi = 1.0;
  double slope_lo = scaling_slope(U, X0, c, lo);
  // (std::isless: a quiet comparison, since past a Gent membrane's energy wall the slope is not a
  // number and an ordered < on a NaN raises FE_INVALID; a NaN counts as "not < 0": beyond the
  // minimum)
  if (std::isless(slope_lo, 0.0)) {
    bool bracketed = false;
    for (int step = 0; step < kBracketSteps && !bracketed; ++step) {
      hi = lo * 1.01;
      const double slope_hi = scaling_slope(U, X0, c, hi);
      // (a slope that is not a number is past a Gent membrane's energy wall: beyond the minimum)
      if (!std::isless(slope_hi, 0.0)) bracketed = true;
      else lo = hi;
    }
    if (!bracketed)
      throw SolverDiverged("no static equilibrium: the gas (" + std::to_string(gas.moles) +
                           " mol) keeps expanding the envelope past 400x its rest size; use less gas "
                           "or stiffer rubber");
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      (std::isless(scaling_slope(U, X0, c, mid), 0.0) ? lo : hi) = mid;
    }
  } else {
    // Under-filled: shrink instead. With gas the slope −3 p0 V0 / s + … falls without bound as
    // s → 0, so this brackets; a failure is reported all the same.
    bool bracketed = false;
    for (int step = 0; step < kBracketSteps && !bracketed; ++step) {
      lo = hi / 1.01;
      if (std::islessequal(scaling_slope(U, X0, c, lo), 0.0)) bracketed = true;
      else hi = lo;
    }
    if (!bracketed)
      throw SolverDiverged("no static equilibrium: the envelope keeps shrinking below 1/400 of its rest size "
                           "(the gas, " + std::to_string(gas.moles) + " mol, cannot hold it open); use more gas");
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      (std::isless(scaling_slope(U, X0, c, mid), 0.0) ? lo : hi) = mid;
    }
  }
  const double s = 0.5 * (lo + hi);
  Vertices X = (X0.rowwise() - c) * s;
  X.rowwise() += c;

  // 2. Newton–CG in all coordinates. The tolerance is relative to the force scale at the
  // solution; the uniform-scaling guess is close to it.
  EquilibriumResult r;
  PotentialObjective f(U);
  NewtonOptions no;
  no.remove_rigid_motion = true;
  no.max_iterations = options.max_iterations;
  // An envelope at rest (a fill of zero overpressure) has no elastic force at all: the scale
  // is then floored at a thousandth of the force of a 100% strain, so the tolerance stays a
  // force the arithmetic can resolve instead of zero.
  const double floor = 1e-3 * elastic_force_floor(envelope);
  double scale = std::max(elastic_force_scale(envelope, X), floor);
  for (int round = 0; round < 3; ++round) {
    no.gradient_tolerance = options.tolerance * scale;
    const NewtonResult nr = minimize_newton(f, X, no);
    r.iterations += nr.iterations;
    r.cg_iterations += nr.cg_iterations;
    r.gradient_norm = nr.gradient_norm;
    const double new_scale = std::max(elastic_force_scale(envelope, X), floor);
    const bool same_scale = std::abs(new_scale - scale) <= 0.01 * scale;
    scale = new_scale;
    r.converged = nr.gradient_norm <= options.tolerance * scale;
    if (r.converged && same_scale) break;
  }
  r.force_scale = scale;
  r.X = X;
  r.volume = enclosed_volume(X, envelope.rest.F());
  r.pressure = gas.pressure(r.volume);
  r.gauge = r.pressure - ambient_pressure;
  r.stretch = std::cbrt(r.volume / envelope.rest_volume);
  r.max_stretch = max_elastic_stretch(envelope, X);
  if (!r.converged)
    throw SolverDiverged("the static solver stopped after " + std::to_string(r.iterations) +
                         " Newton iterations with |grad U| = " + std::to_string(r.gradient_norm) +
                         " N (force scale " + std::to_string(scale) +
                         " N): the equilibrium may be unstable (past the pressure peak); reduce the fill");
  return r;
}

}  // namespace balloon
