#include "physics/joint_step.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "balloon/physics/newton.hpp"
#include "physics/world_objective.hpp"

namespace balloon::detail {

JointStep::JointStep(std::vector<Simulation::Impl*> bodies, bool touch,
                     const std::vector<BodyTether>& ties, const std::vector<Payload>& payloads)
    : bodies_(std::move(bodies)), ties_(ties), payloads_(payloads) {
  // the envelopes as one mesh: faces and edges renumbered into the stacked rows
  Eigen::Index nv = 0, nf = 0, ne = 0;
  for (const Simulation::Impl* b : bodies_) {
    nv += b->env_.rest.V().rows();
    nf += b->env_.rest.F().rows();
    ne += b->env_.rest.edges().rows();
  }
  F_.resize(nf, 3);
  E_.resize(ne, 2);
  rest_.resize(nv, 3);
  std::vector<int> body_of(static_cast<std::size_t>(nv));
  std::vector<char> self(bodies_.size());
  double friction = 0;
  d_hat_ = std::numeric_limits<double>::infinity();
  Eigen::Index v = 0, f = 0, e = 0;
  for (std::size_t k = 0; k < bodies_.size(); ++k) {
    const Simulation::Impl& b = *bodies_[k];
    const TriMesh& m = b.env_.rest;
    rest_.middleRows(v, m.V().rows()) = m.V();
    F_.middleRows(f, m.F().rows()) = m.F().array() + static_cast<int>(v);
    E_.middleRows(e, m.edges().rows()) = m.edges().array() + static_cast<int>(v);
    for (Eigen::Index i = 0; i < m.V().rows(); ++i) body_of[static_cast<std::size_t>(v + i)] = static_cast<int>(k);
    self[k] = b.colliders_.options.self ? 1 : 0;
    friction = std::max(friction, b.colliders_.options.body_friction);
    d_hat_ = std::min(d_hat_, b.contact_report_.distance);
    kappa_ = std::max(kappa_, b.contact_report_.stiffness);
    velocity_ = b.colliders_.options.friction_velocity;
    v += m.V().rows();
    f += m.F().rows();
    e += m.edges().rows();
  }
  env_rows_ = nv;
  contact_on_ = touch || std::any_of(self.begin(), self.end(), [](char c) { return c != 0; });
  contact_.set_envelope(F_, E_, rest_, contact_on_, friction);
  contact_.set_bodies(std::move(body_of), std::move(self), touch);
  contact_.set_surfaces({});
  // the strings between bodies: their nodes (body a's vertex, the joints, body b's vertex) and
  // segments, the joints at rest on the straight line between the ends
  gravity_ = bodies_.front()->envr_.gravity;
  const Eigen::Index np = static_cast<Eigen::Index>(payloads_.size());
  Eigen::Index joints = np;
  for (const BodyTether& t : ties_)
    if (t.mass > 0) joints += t.segments - 1;
  joint_mass_.resize(joints);
  joint_cda_.setZero(joints);
  joint_x_.resize(joints, 3);
  joint_v_.setZero(joints, 3);
  for (Eigen::Index p = 0; p < np; ++p) {
    const Payload& y = payloads_[static_cast<std::size_t>(p)];
    joint_mass_(p) = y.mass;
    joint_cda_(p) = y.drag_coefficient * y.area;
    joint_x_.row(p) = y.position.transpose();
  }
  Eigen::Index next = np;
  for (const BodyTether& t : ties_) {
    const Eigen::Vector3d xa = bodies_[static_cast<std::size_t>(t.a)]->X_.row(t.vertex_a).transpose();
    const Eigen::Vector3d xb = t.payload >= 0 ? payloads_[static_cast<std::size_t>(t.payload)].position
                                              : Eigen::Vector3d(bodies_[static_cast<std::size_t>(t.b)]->X_.row(t.vertex_b).transpose());
    std::vector<Node> nodes{{t.a, t.vertex_a}};
    if (t.mass > 0)
      for (int k = 1; k < t.segments; ++k) {
        joint_mass_(next) = t.mass / (t.segments - 1);
        joint_x_.row(next) = (xa + (xb - xa) * (static_cast<double>(k) / t.segments)).transpose();
        nodes.push_back({-1, static_cast<int>(next)});
        ++next;
      }
    nodes.push_back(t.payload >= 0 ? Node{-1, t.payload} : Node{t.b, t.vertex_b});
    const int pieces = static_cast<int>(nodes.size()) - 1;
    for (int k = 0; k < pieces; ++k)
      tie_segments_.push_back({nodes[static_cast<std::size_t>(k)], nodes[static_cast<std::size_t>(k) + 1],
                               t.length / pieces, t.stiffness * pieces});
    tie_nodes_.push_back(std::move(nodes));
  }
  const std::size_t n = bodies_.size();
  objectives_.assign(n, nullptr);
  env_.assign(n, 0);
  rig_.assign(n, 0);
  nv_.assign(n, 0);
  np_.assign(n, 0);
  x_.resize(n);
  g_.resize(n);
  p_.resize(n);
  o_.resize(n);
  distances_.assign(n, 0.0);
}

void JointStep::gather(const Vertices& X, std::size_t b, Vertices& x) const {
  x.resize(nv_[b] + np_[b], 3);
  x.topRows(nv_[b]) = X.middleRows(env_[b], nv_[b]);
  if (np_[b] > 0) x.bottomRows(np_[b]) = X.middleRows(rig_[b], np_[b]);
}

void JointStep::scatter(const Vertices& x, std::size_t b, Vertices& X) const {
  X.middleRows(env_[b], nv_[b]) = x.topRows(nv_[b]);
  if (np_[b] > 0) X.middleRows(rig_[b], np_[b]) = x.bottomRows(np_[b]);
}

void JointStep::scatter_add(const Vertices& x, std::size_t b, Vertices& X) const {
  X.middleRows(env_[b], nv_[b]) += x.topRows(nv_[b]);
  if (np_[b] > 0) X.middleRows(rig_[b], np_[b]) += x.bottomRows(np_[b]);
}

double JointStep::gradient(const Vertices& X, Vertices& G) {
  G.setZero(rows_, 3);
  double f = 0;
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    gather(X, b, x_[b]);
    f += objectives_[b]->gradient(x_[b], g_[b]);
    if (!std::isfinite(f)) return f;
    scatter_add(g_[b], b, G);
  }
  if (!tie_segments_.empty()) f += tie_terms(X, G);
  return contact_on_ ? f + contact_.terms(X, &G, true) : f;
}

Eigen::Vector3d JointStep::node_position(const Node& n) const {
  return n.body >= 0 ? Eigen::Vector3d(bodies_[static_cast<std::size_t>(n.body)]->X_.row(n.index).transpose())
                     : Eigen::Vector3d(joint_x_.row(n.index).transpose());
}

double JointStep::tie_terms(const Vertices& X, Vertices& G) const {
  double energy = 0;
  const double inv_h2 = 1.0 / (h_ * h_);
  for (Eigen::Index p = 0; p < joint_mass_.size(); ++p) {
    const Eigen::Vector3d d = (X.row(joint_row_ + p) - joint_tilde_.row(p)).transpose();
    energy += 0.5 * joint_mass_(p) * inv_h2 * d.squaredNorm();
    G.row(joint_row_ + p) += (joint_mass_(p) * inv_h2) * d.transpose();
    if (joint_drag_(p) > 0) {
      // h (k/6) |u|³ with u = (x − x_n)/h − wind: gradient ½ k |u| u
      const Eigen::Vector3d u = (X.row(joint_row_ + p) - joint_x_.row(p)).transpose() / h_ - wind_;
      const double sp = u.norm();
      energy += h_ * joint_drag_(p) / 6.0 * sp * sp * sp;
      G.row(joint_row_ + p) += (0.5 * joint_drag_(p) * sp) * u.transpose();
    }
  }
  for (const TieSegment& sg : tie_segments_) {
    const Eigen::Index a = row_of(sg.a), b = row_of(sg.b);
    const Eigen::Vector3d d = (X.row(b) - X.row(a)).transpose();
    const double l = d.norm();
    if (!(l > sg.rest)) continue;
    energy += 0.5 * sg.stiffness * (l - sg.rest) * (l - sg.rest);
    const Eigen::Vector3d f = (sg.stiffness * (l - sg.rest) / l) * d;  // ∂/∂x_b; −f on x_a
    G.row(b) += f.transpose();
    G.row(a) -= f.transpose();
  }
  return energy;
}

std::vector<Vertices> JointStep::tie_polylines() const {
  std::vector<Vertices> out;
  for (const std::vector<Node>& nodes : tie_nodes_) {
    Vertices line(static_cast<Eigen::Index>(nodes.size()), 3);
    for (std::size_t k = 0; k < nodes.size(); ++k)
      line.row(static_cast<Eigen::Index>(k)) = node_position(nodes[k]).transpose();
    out.push_back(std::move(line));
  }
  return out;
}

std::vector<Eigen::Vector3d> JointStep::payload_positions(bool velocities) const {
  std::vector<Eigen::Vector3d> out;
  for (std::size_t p = 0; p < payloads_.size(); ++p)
    out.emplace_back((velocities ? joint_v_ : joint_x_).row(static_cast<Eigen::Index>(p)).transpose());
  return out;
}

std::vector<double> JointStep::tie_tensions() const {
  std::vector<double> out;
  const std::vector<Vertices> lines = tie_polylines();
  for (std::size_t t = 0; t < lines.size(); ++t)
    out.push_back(first_segment_tension(lines[t], ties_[t].length, ties_[t].stiffness));
  return out;
}

void JointStep::linearize(const Vertices& X) {
  using Block = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;
  blocks_.setZero(env_rows_, 9);
  touched_.assign(static_cast<std::size_t>(env_rows_), 0);
  if (contact_on_) contact_.linearize(X, blocks_, touched_);
  // the strings: each segment's block, its diagonal share (envelope ends: into the bodies'
  // preconditioners with the contact's blocks; joints: into their own), the joints' inverses
  const Eigen::Index nj = joint_mass_.size();
  tie_blocks_.resize(static_cast<Eigen::Index>(tie_segments_.size()), 9);
  Eigen::Matrix<double, Eigen::Dynamic, 9, Eigen::RowMajor> joint(nj, 9);
  joint.setZero();
  for (std::size_t s = 0; s < tie_segments_.size(); ++s) {
    const TieSegment& sg = tie_segments_[s];
    const Block K = string_block((X.row(row_of(sg.b)) - X.row(row_of(sg.a))).transpose(), sg.rest, sg.stiffness);
    Eigen::Map<Block>(tie_blocks_.row(static_cast<Eigen::Index>(s)).data()) = K;
    for (const Node& n : {sg.a, sg.b}) {
      if (n.body >= 0) {
        const Eigen::Index r = row_of(n);
        Eigen::Map<Block>(blocks_.row(r).data()) += K;
        touched_[static_cast<std::size_t>(r)] = 1;
      } else {
        Eigen::Map<Block>(joint.row(n.index).data()) += K;
      }
    }
  }
  joint_inverse_.resize(nj, 9);
  joint_u_.setZero(nj, 3);
  for (Eigen::Index p = 0; p < nj; ++p) {
    Block B = Eigen::Map<Block>(joint.row(p).data());
    B.diagonal().array() += joint_mass_(p) / (h_ * h_);
    if (joint_drag_(p) > 0) {
      const Eigen::Vector3d u = (X.row(joint_row_ + p) - joint_x_.row(p)).transpose() / h_ - wind_;
      const double sp = u.norm();
      joint_u_.row(p) = u.transpose();
      if (sp > 0) B += (0.5 * joint_drag_(p) / h_) * (sp * Block::Identity() + u * u.transpose() / sp);
    }
    Eigen::Map<Block>(joint_inverse_.row(p).data()) = B.inverse();
  }
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    bodies_[b]->implicit_->world.add_preconditioner_blocks(blocks_, env_[b], touched_);
    gather(X, b, x_[b]);
    objectives_[b]->linearize(x_[b]);
  }
}

void JointStep::hessian_times(const Vertices& P, Vertices& out) {
  out.resize(rows_, 3);
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    gather(P, b, p_[b]);
    objectives_[b]->hessian_times(p_[b], o_[b]);
    scatter(o_[b], b, out);
  }
  using Block = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;
  const Eigen::Index nj = joint_mass_.size();
  for (Eigen::Index p = 0; p < nj; ++p) {
    out.row(joint_row_ + p) = (joint_mass_(p) / (h_ * h_)) * P.row(joint_row_ + p);
    const double sp = joint_u_.row(p).norm();
    if (joint_drag_(p) > 0 && sp > 0) {
      // the drag, linearised where the joint's block was
      const Eigen::Vector3d u = joint_u_.row(p).transpose(), q = P.row(joint_row_ + p).transpose();
      out.row(joint_row_ + p) += ((0.5 * joint_drag_(p) / h_) * (sp * q + u * u.dot(q) / sp)).transpose();
    }
  }
  for (std::size_t s = 0; s < tie_segments_.size(); ++s) {
    const TieSegment& sg = tie_segments_[s];
    const Eigen::Index a = row_of(sg.a), b = row_of(sg.b);
    const Eigen::Vector3d t = Eigen::Map<const Block>(tie_blocks_.row(static_cast<Eigen::Index>(s)).data()) *
                              (P.row(b) - P.row(a)).transpose();
    out.row(b) += t.transpose();
    out.row(a) -= t.transpose();
  }
  if (contact_on_) contact_.hessian_times(P, out);
}

Eigen::VectorXd JointStep::hessian_diagonal() { return Eigen::VectorXd::Ones(3 * rows_); }

void JointStep::precondition(const Vertices& r, Vertices& z) {
  z.resize(rows_, 3);
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    gather(r, b, p_[b]);
    objectives_[b]->precondition(p_[b], o_[b]);
    scatter(o_[b], b, z);
  }
  using Block = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;
  for (Eigen::Index p = 0; p < joint_mass_.size(); ++p)
    z.row(joint_row_ + p) =
        (Eigen::Map<const Block>(joint_inverse_.row(p).data()) * r.row(joint_row_ + p).transpose()).transpose();
}

void JointStep::negative_curvature() {
  for (Objective* o : objectives_) o->negative_curvature();
}

double JointStep::max_step(const Vertices& X, const Vertices& P) {
  double alpha = contact_on_ ? contact_.max_step(X, P) : 1.0;
  for (std::size_t b = 0; b < bodies_.size() && alpha > 0; ++b) {
    gather(X, b, x_[b]);
    gather(P, b, p_[b]);
    alpha = std::min(alpha, objectives_[b]->max_step(x_[b], p_[b]));
  }
  return alpha;
}

void JointStep::substep(double h, int halvings) {
  const std::size_t n = bodies_.size();
  std::vector<double> moles(n);
  NewtonOptions no;
  no.gradient_tolerance = std::numeric_limits<double>::infinity();
  double hh = std::numeric_limits<double>::infinity();
  bool membrane = false;
  Eigen::Index env = 0, rig = env_rows_;
  for (std::size_t b = 0; b < n; ++b) {
    Simulation::Impl& s = *bodies_[b];
    moles[b] = s.implicit_inflow(h);
    s.implicit_prepare(h);
    const ImplicitPrep& pr = s.implicit_->prep;
    no.gradient_tolerance = std::min(no.gradient_tolerance, pr.newton.gradient_tolerance);
    no.max_iterations = pr.newton.max_iterations;
    hh = std::min(hh, pr.hh);
    membrane = membrane || s.env_.membrane.has_value();
    objectives_[b] = &s.implicit_objective();
    nv_[b] = s.X_.rows();
    np_[b] = s.implicit_unknowns().rows() - nv_[b];
    env_[b] = env;
    env += nv_[b];
  }
  for (std::size_t b = 0; b < n; ++b) {
    rig_[b] = rig;
    rig += np_[b];
  }
  joint_row_ = rig;
  const Eigen::Index nj = joint_mass_.size();
  rows_ = rig + nj;
  h_ = h;
  joint_tilde_ = joint_x_ + h * joint_v_;
  joint_tilde_.rowwise() += (h * h) * gravity_.transpose();
  // the payloads' drag: the air at the step's end (as a body's own payloads, implicit_step.cpp)
  const Simulation::Impl& first = *bodies_.front();
  wind_ = first.envr_.wind_at(first.time_ + h);
  joint_drag_.setZero(nj);
  for (Eigen::Index p = 0; p < nj; ++p)
    if (joint_cda_(p) > 0) joint_drag_(p) = joint_cda_(p) * first.envr_.ambient.at(joint_x_(p, 2)).density;
  X_.resize(rows_, 3);
  start_.resize(rows_, 3);
  xn_env_.resize(env_rows_, 3);
  xfrom_env_.resize(env_rows_, 3);
  for (std::size_t b = 0; b < n; ++b) {
    Simulation::Impl& s = *bodies_[b];
    scatter(s.implicit_unknowns(), b, X_);
    scatter(s.implicit_start(), b, start_);
    xn_env_.middleRows(env_[b], nv_[b]) = s.X_;
    xfrom_env_.middleRows(env_[b], nv_[b]) = s.implicit_->prep.x_from->topRows(nv_[b]);
  }
  X_.bottomRows(nj) = joint_tilde_;  // the joints' prediction, from x_n
  start_.bottomRows(nj) = joint_x_;
  if (contact_on_) contact_.begin_step(xn_env_, xfrom_env_, d_hat_, kappa_, velocity_ * hh);
  // Newton's start, reachable from x_n without crossing a surface
  shift_ = X_ - start_;
  const double t = max_step(start_, shift_);
  if (t < 1.0) X_ = start_ + t * shift_;
  NewtonResult r = minimize_newton(*this, X_, no, &newton_);
  if (!r.converged && r.iterations == 0 && !std::isfinite(r.gradient_norm) && membrane) {
    X_ = start_;  // a start past Gent's limit (implicit_step.cpp)
    r = minimize_newton(*this, X_, no, &newton_);
  }
  for (Simulation::Impl* s : bodies_) {
    s->newton_iterations_ += r.iterations;
    s->cg_iterations_ += r.cg_iterations;
  }
  if (!r.converged) {
    for (std::size_t b = 0; b < n; ++b) {
      bodies_[b]->implicit_abandon();
      bodies_[b]->gas_.moles = moles[b];
    }
    if (halvings >= Simulation::Impl::kMaxHalvings)
      bodies_.front()->diverge(
          h, "the Newton solve of the implicit step of the world's " + std::to_string(n) +
                 " bodies together did not converge (|grad| " + num(r.gradient_norm) + " N after " +
                 std::to_string(r.iterations) + " iterations), with the step halved " +
                 std::to_string(halvings) + " times");
    for (Simulation::Impl* s : bodies_) ++s->halved_steps_;
    substep(h / 2, halvings + 1);
    substep(h / 2, halvings + 1);
    return;
  }
  std::fill(distances_.begin(), distances_.end(), std::numeric_limits<double>::infinity());
  if (contact_on_) contact_.body_distances(X_, distances_);
  joint_v_ = (X_.bottomRows(nj) - joint_x_) / h;
  joint_x_ = X_.bottomRows(nj);
  for (std::size_t b = 0; b < n; ++b) {
    Simulation::Impl& s = *bodies_[b];
    Vertices& u = s.implicit_unknowns();
    gather(X_, b, u);
    s.implicit_finish();
    s.contact_report_.min_distance = std::min(s.contact_report_.min_distance, distances_[b]);
  }
  for (std::size_t b = 0; b < n; ++b) bodies_[b]->implicit_commit(h);
}

namespace {
using Box = Eigen::AlignedBox3d;
Box bounds(const Vertices& X) {
  return Box(X.colwise().minCoeff().transpose(), X.colwise().maxCoeff().transpose());
}
}  // namespace

bool JointStep::apart(double h) const {
  // each body's box at x_n, grown by twice the way it could go in h at its fastest vertex's
  // speed (and gravity's), and by d̂: no two may meet
  std::vector<Box> box;
  for (const Simulation::Impl* b : bodies_) {
    const double speed = b->Vel_.rowwise().norm().maxCoeff() + h * b->envr_.gravity.norm();
    const double grow = 2.0 * h * speed + d_hat_;
    Box x = bounds(b->X_);
    x.min().array() -= grow;
    x.max().array() += grow;
    box.push_back(x);
  }
  for (std::size_t i = 0; i < box.size(); ++i)
    for (std::size_t j = i + 1; j < box.size(); ++j)
      if (box[i].intersects(box[j])) return false;
  return true;
}

bool JointStep::alone_substep(double h) {
  // every body's own implicit substep, its self contact its own (joint_ off for it); then the
  // boxes swept from x_n to x_n+1 (a vertex moves on a straight line in the step), grown by d̂,
  // must still be apart, or the step is taken again jointly
  std::vector<Box> swept;
  for (Simulation::Impl* b : bodies_) {
    Box x = bounds(b->X_);
    b->joint_ = false;
    try {
      b->implicit_substep(h, 0);
    } catch (...) {
      b->joint_ = true;
      throw;
    }
    b->joint_ = true;
    x.extend(bounds(b->X_));
    x.min().array() -= d_hat_;
    x.max().array() += d_hat_;
    swept.push_back(x);
  }
  for (std::size_t i = 0; i < swept.size(); ++i)
    for (std::size_t j = i + 1; j < swept.size(); ++j)
      if (swept[i].intersects(swept[j])) return false;
  return true;
}

void JointStep::step() {
  const SimulationOptions& o = bodies_.front()->opt_;
  const double h = o.dt / o.substeps;
  std::vector<Simulation::Impl::SubstepStart> starts(bodies_.size());
  for (int k = 0; k < o.substeps; ++k) {
    for (std::size_t b = 0; b < bodies_.size(); ++b) starts[b] = bodies_[b]->begin_substep();
    joint_x0_ = joint_x_;
    joint_v0_ = joint_v_;
    try {
      // bodies far apart and not tied take their own steps, as alone (a scene whose bodies
      // never meet pays nothing for the joint solve); the check after it falls back on the
      // joint step if two of them came near
      bool done = false;
      if (ties_.empty() && apart(h)) {
        done = alone_substep(h);
        if (!done)
          for (std::size_t b = 0; b < bodies_.size(); ++b) {
            bodies_[b]->roll_back(starts[b]);
            starts[b] = bodies_[b]->begin_substep();
          }
      }
      if (!done) substep(h, 0);
      for (Simulation::Impl* s : bodies_)
        if (s->envr_.ambient.model != Ambient::Model::Constant) (void)s->ambient_pressure();
    } catch (...) {
      for (std::size_t b = 0; b < bodies_.size(); ++b) bodies_[b]->roll_back(starts[b]);
      joint_x_ = joint_x0_;
      joint_v_ = joint_v0_;
      throw;
    }
    for (Simulation::Impl* s : bodies_) (void)s->check_pop();
  }
  for (Simulation::Impl* s : bodies_) ++s->steps_;
}

}  // namespace balloon::detail
