#include "physics/world_objective.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "physics/barrier.hpp"

namespace balloon::detail {

namespace {

using Block = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

double plane_distance(const PlaneCollider& p, const double* x) {
  return p.normal(0) * (x[0] - p.point(0)) + p.normal(1) * (x[1] - p.point(1)) +
         p.normal(2) * (x[2] - p.point(2));
}

// u_T = (I − n nᵀ)(x − x_from) for vertex i
Eigen::Vector3d slip(const PlaneCollider& p, const double* x, const double* xf) {
  const Eigen::Vector3d u(x[0] - xf[0], x[1] - xf[1], x[2] - xf[2]);
  return u - p.normal * p.normal.dot(u);
}

}  // namespace

double first_segment_tension(const Vertices& line, double length, double stiffness) {
  const double pieces = static_cast<double>(line.rows() - 1);
  const double rest = length / pieces, k = stiffness * pieces;
  const double l = (line.row(1) - line.row(0)).norm();
  return l > rest ? k * (l - rest) : 0.0;
}

Eigen::Matrix<double, 3, 3, Eigen::RowMajor> string_block(const Eigen::Vector3d& d, double rest,
                                                          double k) {
  const double l = d.norm();
  if (!(l > rest)) return Block::Zero();
  const Eigen::Vector3d e = d / l;
  const double lateral = k * (1.0 - rest / l);
  return (k - lateral) * e * e.transpose() + lateral * Block::Identity();
}

void WorldObjective::begin_step(Eigen::Index nv, const Colliders* colliders, double d_hat,
                                double kappa, const StepRig* rig, const Vertices& x_n,
                                const Vertices& x_from, double h) {
  nv_ = nv;
  all_colliders_ = colliders ? colliders->size() : 0;
  colliders_ = colliders && !colliders->planes.empty() ? colliders : nullptr;
  meshes_ = mesh_.active();
  if (meshes_)
    mesh_.begin_step(x_n, x_from, d_hat, kappa,
                     (colliders ? colliders->options.friction_velocity : 1e-3) * h);
  rig_ = rig && !rig->empty() ? rig : nullptr;
  d_hat_ = d_hat;
  kappa_ = kappa;
  h_ = h;
  eps_ = colliders ? colliders->options.friction_velocity * h : 0.0;
  x_from_ = &x_from;
  friction_.clear();
  if (!colliders_) return;
  const double* x = x_n.data();
  for (std::size_t c = 0; c < colliders_->planes.size(); ++c) {
    const PlaneCollider& p = colliders_->planes[c];
    if (!(p.friction > 0)) continue;
    for (Eigen::Index i = 0; i < nv_; ++i) {
      const double d = plane_distance(p, x + 3 * i);
      if (d < d_hat) {
        const double lambda = -kappa * plane_barrier_first(d, d_hat);  // |κ b′|: b′ < 0 below d̂
        if (lambda > 0)
          friction_.push_back({static_cast<int>(i), static_cast<int>(c), p.friction * lambda});
      }
    }
  }
}

double WorldObjective::contact_terms(const Vertices& X, Vertices* G, bool friction) const {
  const double* x = X.data();
  double energy = 0;
  for (const PlaneCollider& p : colliders_->planes) {
    for (Eigen::Index i = 0; i < nv_; ++i) {
      const double d = plane_distance(p, x + 3 * i);
      if (d >= d_hat_) continue;
      if (!(d > 0)) return std::numeric_limits<double>::infinity();
      energy += kappa_ * plane_barrier(d, d_hat_);
      if (G) G->row(i) += (kappa_ * plane_barrier_first(d, d_hat_)) * p.normal.transpose();
    }
  }
  if (!friction) return energy;
  const double* xf = x_from_->data();
  for (const Friction& f : friction_) {
    const PlaneCollider& p = colliders_->planes[f.plane];
    const Eigen::Vector3d u = slip(p, x + 3 * f.vertex, xf + 3 * f.vertex);
    const double y = u.norm();
    energy += f.mu_lambda * friction_f0(y, eps_);
    if (G && y > 0) G->row(f.vertex) += (f.mu_lambda * friction_factor(y, eps_)) * u.transpose();
  }
  return energy;
}

Eigen::Vector3d WorldObjective::end_position(const Vertices& X, int end) const {
  return end >= 0 ? Eigen::Vector3d(X.row(end).transpose())
                  : Eigen::Vector3d(rig_->anchors.row(-1 - end).transpose());
}

double WorldObjective::rig_terms(const Vertices& X, Vertices& G) const {
  double energy = 0;
  const double inv_h2 = 1.0 / (h_ * h_);
  for (Eigen::Index p = 0; p < rig_->mass.size(); ++p) {
    const Eigen::Index row = nv_ + p;
    const Eigen::Vector3d d = (X.row(row) - rig_->x_tilde.row(p)).transpose();
    energy += 0.5 * rig_->mass(p) * inv_h2 * d.squaredNorm();
    G.row(row) += (rig_->mass(p) * inv_h2) * d.transpose();
    if (rig_->drag(p) > 0) {
      // h (k/6) |u|³ with u = (x − x_from)/h − wind: gradient ½ k |u| u
      const Eigen::Vector3d u = (X.row(row) - x_from_->row(row)).transpose() / h_ - rig_->wind;
      const double s = u.norm();
      energy += h_ * rig_->drag(p) / 6.0 * s * s * s;
      G.row(row) += (0.5 * rig_->drag(p) * s) * u.transpose();
    }
  }
  for (const StringSegment& sg : rig_->segments) {
    const Eigen::Vector3d d = end_position(X, sg.b) - end_position(X, sg.a);
    const double l = d.norm();
    if (!(l > sg.rest)) continue;
    energy += 0.5 * sg.stiffness * (l - sg.rest) * (l - sg.rest);
    const Eigen::Vector3d f = (sg.stiffness * (l - sg.rest) / l) * d;  // ∂/∂x_b; −f on x_a
    if (sg.b >= 0) G.row(sg.b) += f.transpose();
    if (sg.a >= 0) G.row(sg.a) -= f.transpose();
  }
  return energy;
}

double WorldObjective::gradient(const Vertices& X, Vertices& G) {
  double f = 0;
  if (X.rows() == nv_) {
    f = inner_.gradient(X, G);
  } else {
    xin_ = X.topRows(nv_);
    f = inner_.gradient(xin_, gin_);
    G.resize(X.rows(), 3);
    G.topRows(nv_) = gin_;
    G.bottomRows(X.rows() - nv_).setZero();
  }
  if (!std::isfinite(f)) return f;
  if (colliders_) f += contact_terms(X, &G, true);
  if (meshes_ && std::isfinite(f)) f += mesh_.terms(X, &G, true);
  if (rig_) f += rig_terms(X, G);
  return f;
}

double WorldObjective::barrier_energy(const Vertices& X) const {
  return (colliders_ ? contact_terms(X, nullptr, false) : 0.0) +
         (meshes_ ? mesh_.terms(X, nullptr, false) : 0.0);
}

void WorldObjective::add_preconditioner_blocks(
    const Eigen::Matrix<double, Eigen::Dynamic, 9, Eigen::RowMajor>& blocks, Eigen::Index first,
    const std::vector<char>& touched) {
  for (Eigen::Index i = 0; i < nv_; ++i)
    if (touched[static_cast<std::size_t>(first + i)])
      precond_add_.push_back({static_cast<int>(i), Eigen::Map<const Block>(blocks.row(first + i).data())});
}

void WorldObjective::linearize(const Vertices& X) {
  blocks_.setZero(nv_, 9);
  active_.clear();
  std::vector<char> seen(static_cast<std::size_t>(nv_), 0);
  auto add = [&](int i, const Block& H) {
    Eigen::Map<Block>(blocks_.row(i).data()) += H;
    if (!seen[static_cast<std::size_t>(i)]) {
      seen[static_cast<std::size_t>(i)] = 1;
      active_.push_back(i);
    }
  };
  const double* x = X.data();
  if (colliders_) {
    for (const PlaneCollider& p : colliders_->planes)
      for (Eigen::Index i = 0; i < nv_; ++i) {
        const double d = plane_distance(p, x + 3 * i);
        if (d >= d_hat_ || !(d > 0)) continue;
        add(static_cast<int>(i),
            (kappa_ * plane_barrier_second(d, d_hat_)) * p.normal * p.normal.transpose());
      }
    const double* xf = x_from_->data();
    for (const Friction& f : friction_) {
      const PlaneCollider& p = colliders_->planes[f.plane];
      const Eigen::Vector3d u = slip(p, x + 3 * f.vertex, xf + 3 * f.vertex);
      const Block T = Block::Identity() - p.normal * p.normal.transpose();
      const Block H = friction_hessian(T, u, f.mu_lambda, eps_);
      add(f.vertex, H);
    }
  }
  const Eigen::Index np = rig_ ? rig_->mass.size() : 0;
  if (rig_) {
    // the strings' blocks, their diagonal share (envelope vertices: into the inner
    // preconditioner's blocks; particles: into their own), the particles' inverse blocks
    segment_blocks_.resize(static_cast<Eigen::Index>(rig_->segments.size()), 9);
    Eigen::Matrix<double, Eigen::Dynamic, 9, Eigen::RowMajor> particle(np, 9);
    particle.setZero();
    const double inv_h2 = 1.0 / (h_ * h_);
    for (std::size_t s = 0; s < rig_->segments.size(); ++s) {
      const StringSegment& sg = rig_->segments[s];
      const Block K =
          string_block(end_position(X, sg.b) - end_position(X, sg.a), sg.rest, sg.stiffness);
      Eigen::Map<Block>(segment_blocks_.row(static_cast<Eigen::Index>(s)).data()) = K;
      for (int end : {sg.a, sg.b}) {
        if (end < 0) continue;
        if (end < nv_)
          precond_add_.push_back({end, K});
        else
          Eigen::Map<Block>(particle.row(end - nv_).data()) += K;
      }
    }
    particle_inverse_.resize(np, 9);
    drag_u_.setZero(np, 3);
    for (Eigen::Index p = 0; p < np; ++p) {
      Block B = Eigen::Map<Block>(particle.row(p).data());
      B.diagonal().array() += rig_->mass(p) * inv_h2;
      if (rig_->drag(p) > 0) {
        const Eigen::Vector3d u =
            (X.row(nv_ + p) - x_from_->row(nv_ + p)).transpose() / h_ - rig_->wind;
        const double sp = u.norm();
        drag_u_.row(p) = u.transpose();
        if (sp > 0)
          B += (0.5 * rig_->drag(p) / h_) * (sp * Block::Identity() + u * u.transpose() / sp);
      }
      Eigen::Map<Block>(particle_inverse_.row(p).data()) = B.inverse();
    }
  }
  // the inner preconditioner takes the planes' blocks, the strings' diagonal shares and the
  // mesh pairs' diagonal blocks
  // (none at all: the inner objective linearises as without contact, chord steps included)
  std::vector<char> touched(static_cast<std::size_t>(nv_), 0);
  if (meshes_ || !precond_add_.empty()) {
    precond_ = blocks_;
    bool any = !active_.empty();
    for (const auto& [i, K] : precond_add_) {
      Eigen::Map<Block>(precond_.row(i).data()) += K;
      any = any || !K.isZero(0.0);
    }
    precond_add_.clear();
    if (meshes_) mesh_.linearize(X, precond_, touched);
    for (char t : touched) any = any || t;
    inner_.set_contact_blocks(any ? &precond_ : nullptr);
  } else {
    inner_.set_contact_blocks(active_.empty() ? nullptr : &blocks_);
  }
  if (X.rows() == nv_) {
    inner_.linearize(X);
  } else {
    xin_ = X.topRows(nv_);
    inner_.linearize(xin_);
  }
}

void WorldObjective::hessian_times(const Vertices& P, Vertices& out) {
  if (P.rows() == nv_) {
    inner_.hessian_times(P, out);
  } else {
    pin_ = P.topRows(nv_);
    inner_.hessian_times(pin_, oin_);
    out.resize(P.rows(), 3);
    out.topRows(nv_) = oin_;
    out.bottomRows(P.rows() - nv_).setZero();
  }
  for (int i : active_)
    out.row(i) +=
        (Eigen::Map<const Block>(blocks_.row(i).data()) * P.row(i).transpose()).transpose();
  if (meshes_) mesh_.hessian_times(P, out);
  if (!rig_) return;
  const double inv_h2 = 1.0 / (h_ * h_);
  for (Eigen::Index p = 0; p < rig_->mass.size(); ++p) {
    const Eigen::Index row = nv_ + p;
    out.row(row) += (rig_->mass(p) * inv_h2) * P.row(row);
  }
  for (std::size_t s = 0; s < rig_->segments.size(); ++s) {
    const StringSegment& sg = rig_->segments[s];
    const Eigen::Map<const Block> K(segment_blocks_.row(static_cast<Eigen::Index>(s)).data());
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    if (sg.b >= 0) d += P.row(sg.b).transpose();
    if (sg.a >= 0) d -= P.row(sg.a).transpose();
    const Eigen::Vector3d t = K * d;
    if (sg.b >= 0) out.row(sg.b) += t.transpose();
    if (sg.a >= 0) out.row(sg.a) -= t.transpose();
  }
  // the payloads' drag, linearised where the particle block was
  for (Eigen::Index p = 0; p < rig_->mass.size(); ++p) {
    if (!(rig_->drag(p) > 0)) continue;
    const Eigen::Index row = nv_ + p;
    const Eigen::Vector3d u = drag_u_.row(p).transpose();
    const double sp = u.norm();
    if (sp > 0)
      out.row(row) += ((0.5 * rig_->drag(p) / h_) *
                       (sp * P.row(row).transpose() + u * (u.dot(P.row(row).transpose())) / sp))
                          .transpose();
  }
}

void WorldObjective::precondition(const Vertices& r, Vertices& z) {
  if (r.rows() == nv_) {
    inner_.precondition(r, z);
    return;
  }
  pin_ = r.topRows(nv_);
  inner_.precondition(pin_, oin_);
  z.resize(r.rows(), 3);
  z.topRows(nv_) = oin_;
  for (Eigen::Index p = 0; p < rig_->mass.size(); ++p)
    z.row(nv_ + p) =
        (Eigen::Map<const Block>(particle_inverse_.row(p).data()) * r.row(nv_ + p).transpose())
            .transpose();
}

double WorldObjective::max_step(const Vertices& X, const Vertices& P) {
  double alpha = meshes_ ? mesh_.max_step(X, P) : 1.0;
  if (!colliders_) return alpha;
  const double* x = X.data();
  const double* p = P.data();
  for (const PlaneCollider& pl : colliders_->planes)
    for (Eigen::Index i = 0; i < nv_; ++i) {
      const double d = plane_distance(pl, x + 3 * i);
      if (!(d > 0)) return 0.0;
      const double s =
          pl.normal(0) * p[3 * i] + pl.normal(1) * p[3 * i + 1] + pl.normal(2) * p[3 * i + 2];
      // d + t s ≥ d/10 for t ≤ 0.9 d / (−s)
      if (s < 0) alpha = std::min(alpha, 0.9 * d / -s);
    }
  return alpha;
}

void WorldObjective::report(const Vertices& X, std::vector<Eigen::Vector3d>& force,
                            double& min_distance, int& active) const {
  const std::size_t np = colliders_ ? colliders_->planes.size() : 0;
  force.assign(all_colliders_, Eigen::Vector3d::Zero());
  min_distance = std::numeric_limits<double>::infinity();
  active = 0;
  if (meshes_) mesh_.report(X, force, min_distance);
  if (!colliders_) return;
  const double* x = X.data();
  std::vector<char> near(static_cast<std::size_t>(nv_), 0);
  for (std::size_t c = 0; c < np; ++c) {
    const PlaneCollider& p = colliders_->planes[c];
    for (Eigen::Index i = 0; i < nv_; ++i) {
      const double d = plane_distance(p, x + 3 * i);
      min_distance = std::min(min_distance, d);
      if (d >= d_hat_ || !(d > 0)) continue;
      near[static_cast<std::size_t>(i)] = 1;
      force[c] -= (kappa_ * plane_barrier_first(d, d_hat_)) * p.normal;  // −∇: along +n
    }
  }
  const double* xf = x_from_->data();
  for (const Friction& f : friction_) {
    const PlaneCollider& p = colliders_->planes[f.plane];
    const Eigen::Vector3d u = slip(p, x + 3 * f.vertex, xf + 3 * f.vertex);
    const double y = u.norm();
    if (y > 0)
      force[static_cast<std::size_t>(f.plane)] -= (f.mu_lambda * friction_factor(y, eps_)) * u;
  }
  for (char c : near) active += c;
}

}  // namespace balloon::detail
