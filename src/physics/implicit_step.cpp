// Backward Euler and BDF2: one minimisation of the incremental potential (implicit_objective.hpp)
// per step.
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
#include "physics/forces.hpp"
#include "balloon/physics/newton.hpp"
#include "balloon/physics/potential.hpp"
#include "physics/simulation_internal.hpp"

namespace balloon {

using detail::chunk_range;
using detail::num;

bool Simulation::Impl::implicit_step(double h, std::string* failure) {
  implicit_prepare(h);
  detail::ImplicitWorkspace& w = *implicit_;
  Vertices& unknowns = implicit_unknowns();
  Objective& objective = implicit_objective();
  NewtonResult r = minimize_newton(objective, unknowns, w.prep.newton, &w.newton);
  // A Gent membrane's energy is infinite past its limit: a start predicted beyond it (a fast
  // envelope heading into the wall) leaves Newton nowhere to go (it stops at once with a
  // gradient that is not finite), so the step is solved again from x_n, which is inside.
  // (Only on that failure: a normal step pays nothing for it.)
  if (!r.converged && r.iterations == 0 && !std::isfinite(r.gradient_norm) && env_.membrane) {
    unknowns = implicit_start();
    r = minimize_newton(objective, unknowns, w.prep.newton, &w.newton);
  }
  newton_iterations_ += r.iterations;
  cg_iterations_ += r.cg_iterations;
  if (!r.converged) {
    // X_, Vel_ and the history are as they were: the caller may take the step in halves
    implicit_abandon();
    *failure = "the Newton solve of the implicit step did not converge (|grad| " + num(r.gradient_norm) +
               " N after " + std::to_string(r.iterations) + " iterations)";
    return false;
  }
  implicit_finish();
  return true;
}

Vertices& Simulation::Impl::implicit_unknowns() {
  detail::ImplicitWorkspace& w = *implicit_;
  return w.prep.rigged ? w.X_ext : w.X;
}

const Vertices& Simulation::Impl::implicit_start() const {
  const detail::ImplicitWorkspace& w = *implicit_;
  return w.prep.rigged ? w.xn_ext : X_;
}

Objective& Simulation::Impl::implicit_objective() {
  detail::ImplicitWorkspace& w = *implicit_;
  return w.prep.world ? static_cast<Objective&>(w.world) : w.objective;
}

void Simulation::Impl::implicit_abandon() { implicit_->objective.forget_linearization(); }

void Simulation::Impl::implicit_prepare(double h) {
  if (!implicit_) implicit_ = std::make_unique<detail::ImplicitWorkspace>();
  detail::ImplicitWorkspace& w = *implicit_;
  const Eigen::Index n = X_.rows();
  const Eigen::VectorXd& mass = vertex_mass_;
  // BDF2 is backward Euler's minimisation with h -> hh = 2h/3 and x_n, v_n -> x_b, v_b =
  // (4 x_n - x_{n-1})/3, (4 v_n - v_{n-1})/3 (x_b is the point the step's velocities are measured
  // from: v_{n+1} = (x_{n+1} - x_b)/hh), once the last step left a history that still holds:
  // no set_state, pop or failed substep since, and the same h. Otherwise one backward Euler step.
  const bool keep_history = opt_.integrator == Integrator::Bdf2;
  const bool bdf2 = keep_history && w.history_state == steps_state_ && w.history_h == h &&
                    w.history_popped == popped() && w.x_prev.rows() == n;
  const double hh = bdf2 ? 2.0 * h / 3.0 : h;
  if (bdf2) {
    w.x_b.resize(n, 3);
    w.v_b.resize(n, 3);
    const double* x = X_.data();
    const double* v = Vel_.data();
    const double* xp = w.x_prev.data();
    const double* vp = w.v_prev.data();
    double* xb = w.x_b.data();
    double* vb = w.v_b.data();
    for (Eigen::Index q = 0; q < 3 * n; ++q) {
      xb[q] = (4.0 * x[q] - xp[q]) / 3.0;
      vb[q] = (4.0 * v[q] - vp[q]) / 3.0;
    }
  }
  const Vertices& X_from = bdf2 ? w.x_b : X_;   // x_n (backward Euler) or x_b
  const Vertices& V_from = bdf2 ? w.v_b : Vel_;  // v_n or v_b
  // Gravity and buoyancy at x_n, spread over the vertices by mass (the volume at X_ is the last
  // check's, unless X_ has moved since): explicit. Air damping and drag enter the objective as
  // dissipation potentials of the new velocity (implicit_objective.hpp), with the drag's
  // k_d = C_d ρ_air A⊥ held at x_n: A⊥ along the velocity through the air at x_n, or along the
  // predicted one when the balloon starts the step at rest in still air.
  const double V0 = w.volume_state == steps_state_ ? w.volume : enclosed_volume(X_, env_.rest.F());
  const Eigen::Vector3d centroid = mass_centroid(X_);
  const AirState air_n = envr_.ambient.at(centroid.z());  // the air at x_n, for the whole step
  const Eigen::Vector3d f_ext_n = gravity_buoyancy(air_n.density, V0);
  // BDF2 needs the force at t_{n+1}: the explicit parts (gravity and buoyancy, the drag's k_d,
  // the ambient pressure) are extrapolated from x_{n-1} and x_n, 2 f_n - f_{n-1}, as in SBDF2;
  // held at x_n they would leave an O(h) error in the force and make the method first order.
  const Eigen::Vector3d f_ext = bdf2 ? Eigen::Vector3d(2.0 * f_ext_n - w.f_prev) : f_ext_n;
  const double p_ambient = bdf2 ? 2.0 * air_n.pressure - w.p_prev : air_n.pressure;
  const Eigen::Vector3d v_mean = Vel_.transpose() * env_.weight;
  const Eigen::Vector3d v_mean_from = bdf2 ? Eigen::Vector3d(V_from.transpose() * env_.weight) : v_mean;
  ImplicitDissipation dissipation;
  dissipation.air = opt_.air_damping;
  const Eigen::Vector3d wind = envr_.wind_at(time_ + h);  // the air at the step's end (backward)
  dissipation.wind = wind;
  Eigen::Vector3d drag_n = Eigen::Vector3d::Zero();  // the drag at v_n (for the tolerance's scale)
  double kd_n = 0;                                   // k_d at x_n
  if (envr_.drag_coefficient > 0 && drag_) {
    const Eigen::Vector3d u_n = v_mean - wind;
    const double m_total = env_.total_mass + (popped() ? 0.0 : gas_.mass());
    const Eigen::Vector3d u_pred = u_n + (h / m_total) * f_ext;
    const Eigen::Vector3d dir = u_n.squaredNorm() > 0 ? u_n : u_pred;
    if (dir.squaredNorm() > 0) {
      last_drag_area_ = drag_->area(X_, env_.rest.F(), dir.normalized(), V0);
      const double rho = air_n.density;
      kd_n = envr_.drag_coefficient * rho * last_drag_area_;
      dissipation.drag = bdf2 ? std::max(0.0, 2.0 * kd_n - w.kd_prev) : kd_n;
      drag_n = drag_force(envr_.drag_coefficient, rho, u_n, last_drag_area_);
    }
  }
  // x̃ = x_n + h v_n + h² M⁻¹ f_ext (BDF2: x_b + hh v_b + hh² M⁻¹ f_ext), and the largest |f|² or
  // |m v / h|² on a vertex, with f the external, air damping and drag forces at v_n (v_b)
  w.x_tilde.resize(n, 3);
  const double* x = X_from.data();
  const double* v = V_from.data();
  const double* wt = env_.weight.data();
  double* xt = w.x_tilde.data();
  const double air = opt_.air_damping;
  double largest2 = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    double f2 = 0, p2 = 0;
    for (int c = 0; c < 3; ++c) {
      const Eigen::Index q = 3 * i + c;
      const double fe = wt[i] * f_ext(c);
      xt[q] = x[q] + hh * v[q] + (hh * hh) * fe * inv_mass_(i);
      const double f = fe + wt[i] * drag_n(c) - air * mass(i) * v[q];
      f2 += f * f;
      p2 += v[q] * v[q];
    }
    largest2 = std::max({largest2, f2, mass(i) * mass(i) * p2 / (hh * hh)});
  }
  // x_n is X_ itself, which stays as it is until the swap below; its edge lengths are the last
  // check's while X_ has not moved since (BDF2's x_b is w.x_b, whose lengths are measured there)
  const bool lengths_current =
      !bdf2 && w.volume_state == steps_state_ && lengths_.size() == env_.rest.num_edges();
  w.objective.begin_step(env_, popped() ? nullptr : &gas_, p_ambient,
                         X_from, w.x_tilde, mass, hh, opt_.edge_damping,
                         lengths_current ? lengths_.data() : nullptr, threads_, dissipation);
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
    // Floor for an unloaded envelope at rest: the force of a 100% strain on the stiffest
    // element, so the tolerance is a strain of implicit_tolerance.
    w.floor = elastic_force_floor(env_);
  }
  const double scale = std::max({w.scale, w.floor, std::sqrt(largest2)});
  NewtonOptions no;
  no.gradient_tolerance = opt_.implicit_tolerance * std::max(scale, 1e-300);
  no.max_iterations = 50;
  // The start: x̃ with the whole balloon's translation solved for exactly. Springs, edge damping
  // and the gas do not move the centre of mass, so its backward Euler step is the 3-vector
  // equation M (V − V̂)/h + c_air M V + ½ k_d |V − wind| (V − wind) = 0, V̂ = v̄_n + h f_ext / M
  // (x̃'s own mean velocity), solved here by Newton in three unknowns; the motion relative to
  // the centre of mass keeps x̃'s, with air damping's factor 1 / (1 + h c_air). (BDF2: the same
  // with h, v_n -> hh, v_b.)
  {
    const double m_total = vertex_mass_.sum();
    const Eigen::Vector3d v_hat = v_mean_from + (hh / m_total) * f_ext;
    Eigen::Vector3d V = v_hat;
    if (air > 0 || dissipation.drag > 0) {
      for (int it = 0; it < 30; ++it) {
        const Eigen::Vector3d u = V - wind;
        const double speed = u.norm();
        const Eigen::Vector3d R =
            (m_total / hh) * (V - v_hat) + air * m_total * V + 0.5 * dissipation.drag * speed * u;
        Eigen::Matrix3d J = (m_total / hh + air * m_total) * Eigen::Matrix3d::Identity();
        if (speed > 0)
          J += 0.5 * dissipation.drag *
               (speed * Eigen::Matrix3d::Identity() + u * u.transpose() / speed);
        const Eigen::Vector3d dV = J.inverse() * R;
        V -= dV;
        if (dV.norm() <= 1e-14 * std::max(V.norm(), 1e-300)) break;
      }
    }
    const Eigen::Vector3d shift = hh * (V - v_hat);
    const double relative = 1.0 / (1.0 + hh * air) - 1.0;
    w.X.resize(n, 3);
    double* xs = w.X.data();
    for (Eigen::Index i = 0; i < n; ++i)
      for (int c = 0; c < 3; ++c) {
        const Eigen::Index q = 3 * i + c;
        xs[q] = xt[q] + shift(c) + (air > 0 ? hh * relative * (v[q] - v_mean_from(c)) : 0.0);
      }
  }
  // With colliders or a rig, the world's terms wrap the objective (world_objective.hpp): the
  // unknowns are the envelope's, then the rig's particles. The start must be reachable from x_n
  // without crossing a surface: it is pulled back along x_n -> start to where the collision
  // check allows.
  const bool contact = contact_on();
  if (contact) prepare_mesh_contact(w.world.mesh_contact());
  const bool rigged = !rig_.empty();
  // (in a world that solves its bodies together, the world's joint objective sums the bodies'
  // wrapped objectives and pulls the joint start back itself: joint_step.hpp)
  const bool world = contact || rigged || joint_;
  w.prep.bdf2 = bdf2;
  w.prep.keep_history = keep_history;
  w.prep.contact = contact;
  w.prep.rigged = rigged;
  w.prep.world = world;
  w.prep.h = h;
  w.prep.hh = hh;
  w.prep.f_ext_n = f_ext_n;
  w.prep.kd_n = kd_n;
  w.prep.p_n = air_n.pressure;
  w.prep.x_from = rigged ? &w.xn_ext : &X_from;
  Vertices& unknowns = implicit_unknowns();
  const Vertices& x_start = implicit_start();
  if (rigged) {
    // x̃ = x + h v + h² g for every particle (payload drag implicit, as a dissipation potential)
    const Eigen::Index np = P_.rows();
    rig_.x_tilde.resize(np, 3);
    for (Eigen::Index p = 0; p < np; ++p)
      rig_.x_tilde.row(p) = P_.row(p) + hh * PV_.row(p) + (hh * hh) * envr_.gravity.transpose();
    for (std::size_t p = 0; p < payload_row_.size(); ++p) {
      const Payload& y = rigging_.payloads[p];
      const double rho = envr_.ambient.at(P_(payload_row_[p], 2)).density;
      rig_.drag(payload_row_[p]) = y.drag_coefficient * rho * y.area;
    }
    rig_.wind = wind;
    w.xn_ext.resize(n + np, 3);
    w.xn_ext.topRows(n) = X_;
    w.xn_ext.bottomRows(np) = P_;
    w.X_ext.resize(n + np, 3);
    w.X_ext.topRows(n) = w.X;
    w.X_ext.bottomRows(np) = rig_.x_tilde;
  }
  if (world) {
    w.world.begin_step(n, &colliders_, contact_report_.distance, contact_report_.stiffness,
                       rigged ? &rig_ : nullptr, x_start, rigged ? w.xn_ext : X_from, hh);
    if (!joint_) {
      w.start_shift = unknowns - x_start;
      const double t = w.world.max_step(x_start, w.start_shift);
      if (t < 1.0) unknowns = x_start + t * w.start_shift;
    }
  }
  w.prep.newton = no;
}

void Simulation::Impl::implicit_finish() {
  detail::ImplicitWorkspace& w = *implicit_;
  const Eigen::Index n = X_.rows();
  const Eigen::VectorXd& mass = vertex_mass_;
  const detail::ImplicitPrep& pr = w.prep;
  const bool bdf2 = pr.bdf2, keep_history = pr.keep_history, contact = pr.contact,
             rigged = pr.rigged;
  const double hh = pr.hh;
  const Vertices& X_from = bdf2 ? w.x_b : X_;
  const Vertices& unknowns = implicit_unknowns();
  if (contact) {
    double gap = 0;
    w.world.report(unknowns, contact_report_.force, gap, contact_report_.active);
    contact_report_.min_distance = std::min(contact_report_.min_distance, gap);
  }
  if (rigged) {
    // the particles' new state; the envelope's rows go to w.X as without a rig
    const Eigen::Index np = P_.rows();
    PV_ = (w.X_ext.bottomRows(np) - P_) / hh;
    P_ = w.X_ext.bottomRows(np);
    w.X = w.X_ext.topRows(n);
  }
  if (keep_history) {
    // the history for the next step: x_n, v_n and what the step took at x_n
    w.v_prev = Vel_;
    w.f_prev = pr.f_ext_n;
    w.kd_prev = pr.kd_n;
    w.p_prev = pr.p_n;
    w.history_h = pr.h;
    w.history_popped = popped();
  }
  // v = (x − x_n) / h (BDF2: (x − x_b) / hh), with the sums for the kinetic energy relative to
  // the centroid
  const double* xn = X_from.data();
  const double* xs = w.X.data();
  double* vel = Vel_.data();
  double mv2 = 0, m_total = 0;
  Eigen::Vector3d mv = Eigen::Vector3d::Zero();
  for (Eigen::Index i = 0; i < n; ++i) {
    double v2 = 0;
    for (int c = 0; c < 3; ++c) {
      const Eigen::Index q = 3 * i + c;
      vel[q] = (xs[q] - xn[q]) / hh;
      v2 += vel[q] * vel[q];
      mv(c) += mass(i) * vel[q];
    }
    mv2 += mass(i) * v2;
    m_total += mass(i);
  }
  X_.swap(w.X);
  if (keep_history) w.x_prev.swap(w.X);  // x_n; w.X is Newton's start buffer, rewritten each step
  // The check's survey and volume come from Newton's last evaluation, which is at the new state
  // when it converged (recomputed only if it was not).
  if (w.objective.evaluated_at(X_)) {
    Eigen::VectorXd& L = w.objective.lengths();
    const bool have_before = lengths_.size() == L.size();
    survey_ = survey_lengths(env_.rest.rest_lengths(), env_.stiffness, L.data(),
                             have_before ? lengths_.data() : nullptr);
    membrane_survey_ = w.objective.membrane_survey();
    lengths_.swap(L);
    w.volume =
        w.objective.have_volume() ? w.objective.volume() : enclosed_volume(X_, env_.rest.F());
  } else {
    survey_ =
        survey_edges(env_.rest.edges(), env_.rest.rest_lengths(), env_.stiffness, X_, lengths_);
    if (env_.membrane) {
      Vertices unused = Vertices::Zero(n, 3);
      membrane_survey_ = membrane_pass(*env_.membrane, env_.membrane_rest, env_.rest.F(), X_, 0,
                                       env_.rest.F().rows(), 0.0, unused);
    }
    w.volume = enclosed_volume(X_, env_.rest.F());
  }
  w.finite = std::isfinite(mv2);  // v, and so x, are finite
  w.internal = std::max(0.0, 0.5 * (mv2 - mv.squaredNorm() / m_total));
  if (!bdf2) ++w.backward_euler;
}

}  // namespace balloon
