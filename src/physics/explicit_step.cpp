// The fused explicit integrators (explicit Euler, symplectic Euler, velocity Verlet).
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

void Simulation::Impl::fused_evaluate(const double* before, double* lengths) {
  // One pass over the edges (springs, damping, survey) and one over the faces (volume, ∇V, and
  // a membrane's forces and survey) at (X_, Vel_), each half into its own buffer, the halves on
  // separate threads when threads_ = 2. (A membrane envelope's springs have k = 0: its edges
  // carry the damping and the length survey only.)
  const Edges& E = env_.rest.edges();
  const Faces& F = env_.rest.F();
  const Eigen::Index ne = E.rows(), nf = F.rows();
  const bool zero = chunks_dirty_;
  const MembraneMaterial* membrane = env_.membrane ? &*env_.membrane : nullptr;
  EdgeSurvey surveys[kChunks];
  MembraneSurvey membrane_surveys[kChunks];
  double six[kChunks];
#pragma omp parallel for num_threads(threads_) schedule(static) if (threads_ > 1)
  for (int c = 0; c < kChunks; ++c) {
    if (zero) {
      chunk_force_[c].setZero();
      chunk_grad_[c].setZero();
    }
    const auto [e0, e1] = chunk_range(ne, c, kChunks);
    surveys[c] =
        spring_damping_survey(E, env_.rest.rest_lengths(), env_.stiffness, opt_.edge_damping, X_,
                              Vel_, e0, e1, before, lengths, chunk_force_[c]);
    const auto [f0, f1] = chunk_range(nf, c, kChunks);
    six[c] = volume_gradient_range(F, X_, fused_ref_, f0, f1, chunk_grad_[c]);
    if (membrane)
      membrane_surveys[c] = membrane_pass(*membrane, env_.membrane_rest, F, X_, f0, f1, -1.0, chunk_force_[c]);
  }
  survey_ = surveys[0];
  membrane_survey_ = membrane_surveys[0];
  double total = six[0];
  for (int c = 1; c < kChunks; ++c) {
    merge_survey(survey_, surveys[c]);
    merge_survey(membrane_survey_, membrane_surveys[c]);
    total += six[c];
  }
  fused_volume_ = total / 6.0;
  chunks_dirty_ = true;
  fused_state_ = steps_state_;
}

void Simulation::Impl::fused_prime() {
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
  Eigen::Vector3d mv = Eigen::Vector3d::Zero(), wx = Eigen::Vector3d::Zero(),
                  wv = Eigen::Vector3d::Zero(), x = Eigen::Vector3d::Zero();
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

void Simulation::Impl::fused_substep(double h) {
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
    gauge = popped()
                ? 0.0
                : gas_.pressure(fused_volume_) - envr_.ambient.at(fused_centroid_.z()).pressure;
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
  fused_evaluate(lengths_prev_.size() == lengths_.size() ? lengths_prev_.data() : nullptr,
                 lengths_.data());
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

}  // namespace balloon
