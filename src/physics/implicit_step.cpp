// Backward Euler: one minimisation of the incremental potential (implicit_objective.hpp) per step.
#include "balloon/physics/simulation.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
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
#include "physics/simulation_internal.hpp"

namespace balloon {

using detail::chunk_range;
using detail::num;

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

}  // namespace balloon
