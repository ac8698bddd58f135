#include "physics/mesh_contact.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "balloon/errors.hpp"
#include "physics/barrier.hpp"

namespace balloon::detail {
namespace {

using Block = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

Eigen::Vector3d row(const Vertices& X, int i) {
  return X.row(i).transpose();
}

/// True when the segment (a, b) meets the triangle (t0, t1, t2) (Möller–Trumbore in double,
/// touching included).
bool segment_hits_triangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                           const Eigen::Vector3d& t0, const Eigen::Vector3d& t1,
                           const Eigen::Vector3d& t2) {
  const Eigen::Vector3d d = b - a, e1 = t1 - t0, e2 = t2 - t0;
  const Eigen::Vector3d pv = d.cross(e2);
  const double det = e1.dot(pv);
  const double scale = e1.norm() * e2.norm() * d.norm();
  if (!(std::abs(det) > 1e-14 * scale))
    return false;  // parallel (or degenerate): no crossing counted
  const Eigen::Vector3d tv = a - t0;
  const double u = tv.dot(pv) / det;
  if (u < 0 || u > 1) return false;
  const Eigen::Vector3d qv = tv.cross(e1);
  const double v = d.dot(qv) / det;
  if (v < 0 || u + v > 1) return false;
  const double t = e2.dot(qv) / det;
  return t >= 0 && t <= 1;
}

}  // namespace

void MeshContact::set_envelope(const Faces& F, const Edges& E, const Vertices& rest, bool self,
                               double self_friction) {
  F_ = &F;
  E_ = &E;
  rest_ = &rest;
  self_ = self;
  self_friction_ = self_friction;
  if (self_ && !self_broad_) self_broad_ = std::make_unique<BroadPhase>();
}

void MeshContact::set_bodies(std::vector<int> body_of_vertex, std::vector<char> self_of_body,
                             bool between) {
  body_ = std::move(body_of_vertex);
  body_self_ = std::move(self_of_body);
  between_ = between;
}

void MeshContact::body_distances(const Vertices& X, std::vector<double>& min) const {
  for (const Pair& p : pairs_) {
    double d2 = 0;
    (void)pair_energy(p, X, d2, nullptr, nullptr);
    if (!(d2 < d_hat_ * d_hat_)) continue;
    const double d = std::sqrt(d2);
    for (int k = 0; k < 4; ++k)
      if (p.dof[k] >= 0) {
        double& m = min[static_cast<std::size_t>(body_[static_cast<std::size_t>(p.dof[k])])];
        m = std::min(m, d);
      }
  }
}

void MeshContact::set_surfaces(std::vector<ContactSurface> surfaces) {
  surfaces_ = std::move(surfaces);
  while (broad_.size() < surfaces_.size()) broad_.push_back(std::make_unique<BroadPhase>());
}

void MeshContact::add_pairs(const CandidatePairs& c, int surface, std::vector<Pair>& out) const {
  const Faces& F = *F_;
  const Edges& E = *E_;
  const ContactSurface* s = surface >= 0 ? &surfaces_[static_cast<std::size_t>(surface)] : nullptr;
  auto fixed = [](int v) { return v; };  // a vertex of the surface, read through its V at use
  // several bodies as one envelope: a pair within one body counts only with its self contact,
  // one between bodies only when they touch
  auto skip = [&](int a, int b) {
    if (s || body_.empty()) return false;
    const int ba = body_[static_cast<std::size_t>(a)];
    if (ba != body_[static_cast<std::size_t>(b)]) return !between_;
    return !body_self_[static_cast<std::size_t>(ba)];
  };
  for (const auto& [v, f] : c.vertex_face) {
    if (skip(v, F(f, 0))) continue;
    Pair p;
    p.surface = surface;
    p.dof[0] = v;
    for (int k = 0; k < 3; ++k) {
      if (s)
        p.fixed[k + 1] = fixed((*s->F)(f, k));
      else
        p.dof[k + 1] = F(f, k);
    }
    out.push_back(p);
  }
  for (const auto& [f, v] : c.face_vertex) {  // (not in self mode)
    Pair p;
    p.surface = surface;
    p.fixed[0] = fixed(v);
    for (int k = 0; k < 3; ++k) p.dof[k + 1] = F(f, k);
    out.push_back(p);
  }
  for (const auto& [ea, eb] : c.edge_edge) {
    if (skip(E(ea, 0), s ? E(ea, 0) : E(eb, 0))) continue;
    Pair p;
    p.edge_edge = true;
    p.surface = surface;
    p.dof[0] = E(ea, 0);
    p.dof[1] = E(ea, 1);
    Eigen::Vector3d b0, b1;
    if (s) {
      p.fixed[2] = fixed((*s->E)(eb, 0));
      p.fixed[3] = fixed((*s->E)(eb, 1));
      b0 = row(*s->V, (*s->E)(eb, 0));
      b1 = row(*s->V, (*s->E)(eb, 1));
    } else {
      p.dof[2] = E(eb, 0);
      p.dof[3] = E(eb, 1);
      b0 = row(*rest_, p.dof[2]);
      b1 = row(*rest_, p.dof[3]);
    }
    p.eps_x = edge_edge_mollifier_threshold(row(*rest_, p.dof[0]), row(*rest_, p.dof[1]), b0, b1);
    out.push_back(p);
  }
}

void MeshContact::gather(const Vertices& X, const Vertices* Xend, double inflation, bool surfaces,
                         std::vector<Pair>& out) {
  out.clear();
  const Eigen::Index nv = rest_->rows();
  const Vertices* x0 = &X;
  if (X.rows() != nv) {
    top_ = X.topRows(nv);
    x0 = &top_;
  }
  ContactMesh A;
  A.x0 = x0;
  A.x1 = Xend;
  A.F = F_;
  A.E = E_;
  if (surfaces) {
    // the envelope's box over the sweep, grown by the inflation: a surface whose own box misses
    // it has no pair (most of a world's other bodies, most of the time)
    Eigen::RowVector3d lo = x0->colwise().minCoeff(), hi = x0->colwise().maxCoeff();
    if (Xend) {
      lo = lo.cwiseMin(Xend->colwise().minCoeff());
      hi = hi.cwiseMax(Xend->colwise().maxCoeff());
    }
    lo.array() -= 2.0 * inflation;
    hi.array() += 2.0 * inflation;
    surface_ref_.resize(surfaces_.size());
    for (std::size_t s = 0; s < surfaces_.size(); ++s) {
      const Vertices& SV = *surfaces_[s].V;
      if (surfaces_[s].collider < 0) surface_ref_[s] = SV;  // a body: where it stood
      if (SV.rows() == 0 || (SV.colwise().minCoeff().array() > hi.array()).any() ||
          (SV.colwise().maxCoeff().array() < lo.array()).any())
        continue;
      ContactMesh B;
      B.x0 = surfaces_[s].V;
      B.F = surfaces_[s].F;
      B.E = surfaces_[s].E;
      broad_[s]->candidates(A, B, inflation, cand_);
      add_pairs(cand_, static_cast<int>(s), out);
    }
  } else if (self_) {
    self_broad_->self_candidates(A, inflation, cand_);
    add_pairs(cand_, -1, out);
  }
}

bool MeshContact::within(const Vertices& Y, const Vertices& a, const Vertices& b, bool relative,
                         double margin) const {
  const Eigen::Index nv = a.rows();
  if (nv == 0) return false;
  const double m2 = margin * margin;
  // Y (or, for self pairs, Y moved by one common translation τ, tried as the one that puts its
  // mean on a's or on b's) within margin_ of every segment [a_i, b_i]
  auto fits = [&](const Eigen::RowVector3d& tau) {
    for (Eigen::Index i = 0; i < nv; ++i) {
      const Eigen::RowVector3d y = Y.row(i) + tau, p = a.row(i);
      const Eigen::RowVector3d d = b.row(i) - p;
      const double len2 = d.squaredNorm();
      const double t = len2 > 0 ? std::clamp((y - p).dot(d) / len2, 0.0, 1.0) : 0.0;
      if ((y - p - t * d).squaredNorm() > m2) return false;
    }
    return true;
  };
  if (fits(Eigen::RowVector3d::Zero())) return true;
  if (!relative) return false;
  const Eigen::RowVector3d my = Y.topRows(nv).colwise().mean();
  return fits(a.colwise().mean() - my) || fits(b.colwise().mean() - my);
}

void MeshContact::refresh(const Vertices& X, const Vertices* P, bool bodies_may_move) {
  const Eigen::Index nv = rest_->rows();
  bool changed = false;
  const Vertices* end = nullptr;
  if (P) {
    end_ = X.topRows(nv) + P->topRows(nv);
    end = &end_;
  }
  // each list holds while every vertex stays within the margin it was made with
  auto covered = [&](const Vertices& a, const Vertices& b, bool relative, double m) {
    return m > 0 && within(X, a, b, relative, m) && (!end || within(*end, a, b, relative, m));
  };
  // the other bodies' list holds while each of their vertices stays within that margin of where
  // it stood when the list was made (both sides then close in by at most twice the margin)
  bool bodies_moved = false;
  if (bodies_may_move) {
    bodies_moved = surface_ref_.size() != surfaces_.size();
    const double m2 = surface_margin_ * surface_margin_;
    for (std::size_t k = 0; k < surfaces_.size() && !bodies_moved; ++k) {
      if (surfaces_[k].collider >= 0) continue;
      const Vertices& now = *surfaces_[k].V;
      const Vertices& ref = surface_ref_[k];
      if (ref.rows() != now.rows()) {
        bodies_moved = true;
        break;
      }
      for (Eigen::Index i = 0; i < now.rows() && !bodies_moved; ++i)
        bodies_moved = (now.row(i) - ref.row(i)).squaredNorm() > m2;
    }
  }
  if (!surfaces_.empty() &&
      (bodies_moved || !covered(surface_a_, surface_b_, false, surface_margin_))) {
    surface_margin_ = margin_;
    surface_a_ = X.topRows(nv);
    surface_b_ = end ? *end : surface_a_;
    gather(X, end, 0.5 * d_hat_ + surface_margin_, true, surface_pairs_);
    changed = true;
  } else if (surfaces_.empty() && !surface_pairs_.empty()) {
    surface_pairs_.clear();
    changed = true;
  }
  if (self_ && !covered(self_a_, self_b_, true, self_margin_)) {
    self_margin_ = margin_;
    self_a_ = X.topRows(nv);
    self_b_ = end ? *end : self_a_;
    gather(X, end, 0.5 * d_hat_ + self_margin_, false, self_pairs_);
    changed = true;
  } else if (!self_ && !self_pairs_.empty()) {
    self_pairs_.clear();
    changed = true;
  }
  if (changed || pairs_.size() != surface_pairs_.size() + self_pairs_.size()) {
    pairs_ = surface_pairs_;
    pairs_.insert(pairs_.end(), self_pairs_.begin(), self_pairs_.end());
  }
}

void MeshContact::corners(const Pair& p, const Vertices& X, Eigen::Vector3d x[4]) const {
  for (int k = 0; k < 4; ++k)
    x[k] = p.dof[k] >= 0 ? row(X, p.dof[k])
                         : row(*surfaces_[static_cast<std::size_t>(p.surface)].V, p.fixed[k]);
}

double MeshContact::pair_energy(const Pair& p, const Vertices& X, double& d2, Vector12d* g,
                                Matrix12d* H) const {
  Eigen::Vector3d x[4];
  corners(p, X, x);
  const double s_hat = d_hat_ * d_hat_;
  // the squared distance (cheaply first: most candidates are beyond d̂)
  d2 = p.edge_edge ? edge_edge_distance2(x[0], x[1], x[2], x[3])
                   : point_triangle_distance2(x[0], x[1], x[2], x[3]);
  if (d2 >= s_hat) return 0.0;
  if (!(d2 > 0)) return std::numeric_limits<double>::infinity();
  const double d = std::sqrt(d2);
  const double b = kappa_ * plane_barrier(d, d_hat_);
  double m = 1.0;
  if (p.edge_edge) m = edge_edge_mollifier(x[0], x[1], x[2], x[3], p.eps_x);
  if (!g) return m * b;
  Vector12d gs;
  Matrix12d Hs;
  double s = 0;
  if (p.edge_edge)
    edge_edge_distance2_derivatives(x[0], x[1], x[2], x[3], s, gs, H ? &Hs : nullptr);
  else
    point_triangle_distance2_derivatives(x[0], x[1], x[2], x[3], s, gs, H ? &Hs : nullptr);
  const double b1 = kappa_ * plane_barrier_first(d, d_hat_);
  const Vector12d gd = gs / (2.0 * d);  // ∇d
  Vector12d gb = b1 * gd;               // ∇(κ b)
  Matrix12d Hb;
  if (H) {
    const double b2 = kappa_ * plane_barrier_second(d, d_hat_);
    // ∇²d = ∇²s/(2d) − ∇s ∇sᵀ/(4d³) = ∇²s/(2d) − ∇d ∇dᵀ/d
    Hb = b2 * gd * gd.transpose() + b1 * (Hs / (2.0 * d) - gd * gd.transpose() / d);
  }
  if (p.edge_edge && m < 1.0) {
    Vector12d gm;
    Matrix12d Hm;
    double mm = 0;
    edge_edge_mollifier_derivatives(x[0], x[1], x[2], x[3], p.eps_x, mm, gm, H ? &Hm : nullptr);
    if (H) *H = b * Hm + gm * gb.transpose() + gb * gm.transpose() + m * Hb;
    *g = b * gm + m * gb;
  } else {
    *g = m * gb;
    if (H) *H = m * Hb;
  }
  return m * b;
}

void MeshContact::begin_step(const Vertices& x_n, const Vertices& x_from, double d_hat,
                             double kappa, double eps) {
  d_hat_ = d_hat;
  kappa_ = kappa;
  eps_ = eps;
  x_from_ = &x_from;
  if (base_margin_ <= 0) {
    // the lists' margin: twice d̂, or a twentieth of the mean rest edge if that is more
    double mean_edge = 0;
    for (Eigen::Index e = 0; e < E_->rows(); ++e)
      mean_edge += (rest_->row((*E_)(e, 0)) - rest_->row((*E_)(e, 1))).norm();
    mean_edge /= static_cast<double>(std::max<Eigen::Index>(1, E_->rows()));
    base_margin_ = std::max(2.0 * d_hat, 0.05 * mean_edge);
  }
  margin_ = base_margin_;
  // other bodies moved since the last step: their list is checked against where they stood
  bool bodies = false;
  for (const ContactSurface& c : surfaces_) bodies = bodies || c.collider < 0;
  refresh(x_n, nullptr, bodies);
  friction_.clear();
  for (const Pair& p : pairs_) {
    const double mu =
        p.surface >= 0 ? surfaces_[static_cast<std::size_t>(p.surface)].friction : self_friction_;
    if (!(mu > 0)) continue;
    double d2 = 0;
    Vector12d g;
    if (!(pair_energy(p, x_n, d2, &g, nullptr) > 0)) continue;
    const double d = std::sqrt(d2);
    const double lambda = -kappa * plane_barrier_first(d, d_hat);
    if (!(lambda > 0)) continue;
    Eigen::Vector3d x[4];
    corners(p, x_n, x);
    Friction f;
    f.pair = p;
    Eigen::Vector3d a, b;  // the closest points
    if (p.edge_edge) {
      const EdgeEdgeClosest c = edge_edge_closest(x[0], x[1], x[2], x[3]);
      f.weight[0] = 1 - c.sa;
      f.weight[1] = c.sa;
      f.weight[2] = -(1 - c.sb);
      f.weight[3] = -c.sb;
      a = x[0] + c.sa * (x[1] - x[0]);
      b = x[2] + c.sb * (x[3] - x[2]);
    } else {
      const PointTriangleClosest c = point_triangle_closest(x[0], x[1], x[2], x[3]);
      f.weight[0] = 1;
      for (int k = 0; k < 3; ++k) f.weight[k + 1] = -c.barycentric(k);
      a = x[0];
      b = c.barycentric(0) * x[1] + c.barycentric(1) * x[2] + c.barycentric(2) * x[3];
    }
    if (!((a - b).norm() > 0)) continue;
    f.normal = (a - b).normalized();
    f.mu_lambda = mu * lambda;
    friction_.push_back(f);
  }
}

double MeshContact::max_step(const Vertices& X, const Vertices& P) {
  refresh(X, &P, false);
  double alpha = 1.0;
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  for (const Pair& p : pairs_) {
    Eigen::Vector3d x[4], dx[4];
    corners(p, X, x);
    for (int k = 0; k < 4; ++k) dx[k] = p.dof[k] >= 0 ? row(P, p.dof[k]) : zero;
    const double t =
        p.edge_edge ? edge_edge_ccd(x[0], x[1], x[2], x[3], dx[0], dx[1], dx[2], dx[3], alpha)
                    : point_triangle_ccd(x[0], x[1], x[2], x[3], dx[0], dx[1], dx[2], dx[3], alpha);
    alpha = std::min(alpha, t);
  }
  return alpha;
}

double MeshContact::friction_term(const Friction& f, const Vertices& X,
                                  Eigen::Vector3d* force_dir) const {
  Eigen::Vector3d u = Eigen::Vector3d::Zero();
  for (int k = 0; k < 4; ++k)
    if (f.pair.dof[k] >= 0)
      u += f.weight[k] * (row(X, f.pair.dof[k]) - row(*x_from_, f.pair.dof[k]));
  u -= f.normal * f.normal.dot(u);
  const double y = u.norm();
  if (force_dir)
    *force_dir = y > 0 ? Eigen::Vector3d((f.mu_lambda * friction_factor(y, eps_)) * u)
                       : Eigen::Vector3d::Zero();
  return f.mu_lambda * friction_f0(y, eps_);
}

double MeshContact::terms(const Vertices& X, Vertices* G, bool friction) const {
  double energy = 0;
  Vector12d g;
  for (const Pair& p : pairs_) {
    double d2 = 0;
    const double e = pair_energy(p, X, d2, G ? &g : nullptr, nullptr);
    if (!(e < std::numeric_limits<double>::infinity())) return e;
    if (e == 0 && d2 >= d_hat_ * d_hat_) continue;
    energy += e;
    if (G)
      for (int k = 0; k < 4; ++k)
        if (p.dof[k] >= 0) G->row(p.dof[k]) += g.segment<3>(3 * k).transpose();
  }
  if (!friction) return energy;
  for (const Friction& f : friction_) {
    Eigen::Vector3d t;
    energy += friction_term(f, X, G ? &t : nullptr);
    if (G)
      for (int k = 0; k < 4; ++k)
        if (f.pair.dof[k] >= 0) G->row(f.pair.dof[k]) += (f.weight[k] * t).transpose();
  }
  return energy;
}

void MeshContact::linearize(const Vertices& X,
                            Eigen::Matrix<double, Eigen::Dynamic, 9, Eigen::RowMajor>& blocks,
                            std::vector<char>& touched) {
  hessians_.clear();
  Vector12d g;
  Matrix12d H;
  auto keep = [&](int index, const int dof[4], Matrix12d M) {
    for (int k = 0; k < 4; ++k)
      if (dof[k] < 0) {
        M.middleRows<3>(3 * k).setZero();
        M.middleCols<3>(3 * k).setZero();
      }
    M = project_psd<12>(M);
    for (int k = 0; k < 4; ++k)
      if (dof[k] >= 0) {
        Eigen::Map<Block>(blocks.row(dof[k]).data()) += M.block<3, 3>(3 * k, 3 * k);
        touched[static_cast<std::size_t>(dof[k])] = 1;
      }
    hessians_.emplace_back(index, M);
  };
  for (std::size_t i = 0; i < pairs_.size(); ++i) {
    double d2 = 0;
    const double e = pair_energy(pairs_[i], X, d2, &g, &H);
    if (!(d2 < d_hat_ * d_hat_) || !std::isfinite(e)) continue;
    keep(static_cast<int>(i), pairs_[i].dof, H);
  }
  // friction: c_k c_l H3 with H3 the tangent Hessian of μλ f₀(|T u|) (as for a plane)
  for (const Friction& f : friction_) {
    Eigen::Vector3d u = Eigen::Vector3d::Zero();
    for (int k = 0; k < 4; ++k)
      if (f.pair.dof[k] >= 0)
        u += f.weight[k] * (row(X, f.pair.dof[k]) - row(*x_from_, f.pair.dof[k]));
    const Block T = Block::Identity() - f.normal * f.normal.transpose();
    u = T * u;
    const Block H3 = friction_hessian(T, u, f.mu_lambda, eps_);
    Matrix12d M = Matrix12d::Zero();
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b) M.block<3, 3>(3 * a, 3 * b) = (f.weight[a] * f.weight[b]) * H3;
    // (positive semi-definite already: c cᵀ ⊗ H3; the projection only drops fixed corners)
    keep(-1, f.pair.dof, M);
  }
  // friction entries carry index −1: their dofs are needed in the product
  friction_dofs_.clear();
  for (const Friction& f : friction_) friction_dofs_.push_back(f.pair);
}

void MeshContact::hessian_times(const Vertices& P, Vertices& out) const {
  std::size_t next_friction = 0;
  for (const auto& [index, M] : hessians_) {
    const Pair& p =
        index >= 0 ? pairs_[static_cast<std::size_t>(index)] : friction_dofs_[next_friction++];
    Vector12d v = Vector12d::Zero();
    for (int k = 0; k < 4; ++k)
      if (p.dof[k] >= 0) v.segment<3>(3 * k) = P.row(p.dof[k]).transpose();
    const Vector12d w = M * v;
    for (int k = 0; k < 4; ++k)
      if (p.dof[k] >= 0) out.row(p.dof[k]) += w.segment<3>(3 * k).transpose();
  }
}

void MeshContact::report(const Vertices& X, std::vector<Eigen::Vector3d>& force,
                         double& min_distance) const {
  Vector12d g;
  for (const Pair& p : pairs_) {
    double d2 = 0;
    const double e = pair_energy(p, X, d2, &g, nullptr);
    if (!(d2 < d_hat_ * d_hat_)) continue;
    min_distance = std::min(min_distance, std::sqrt(d2));
    if (!std::isfinite(e) || p.surface < 0) continue;
    const int c = surfaces_[static_cast<std::size_t>(p.surface)].collider;
    if (c < 0) continue;
    for (int k = 0; k < 4; ++k)
      if (p.dof[k] >= 0) force[static_cast<std::size_t>(c)] -= g.segment<3>(3 * k);
  }
  for (const Friction& f : friction_) {
    if (f.pair.surface < 0) continue;
    const int c = surfaces_[static_cast<std::size_t>(f.pair.surface)].collider;
    if (c < 0) continue;
    Eigen::Vector3d t;
    friction_term(f, X, &t);
    double sum = 0;
    for (int k = 0; k < 4; ++k)
      if (f.pair.dof[k] >= 0) sum += f.weight[k];
    force[static_cast<std::size_t>(c)] -= sum * t;
  }
}

void MeshContact::check_clear(const Vertices& X, const std::vector<std::string>& names) {
  const Eigen::Index nv = rest_->rows();
  const Vertices top = X.topRows(nv);
  ContactMesh A;
  A.x0 = &top;
  A.F = F_;
  A.E = E_;
  const Faces& F = *F_;
  const Edges& E = *E_;
  for (std::size_t s = 0; s < surfaces_.size(); ++s) {
    const ContactSurface& S = surfaces_[s];
    // boxes of faces and edges that overlap (grown by a hair): edge of one against face of the
    // other
    CandidatePairs c;
    ContactMesh B;
    B.x0 = S.V;
    B.F = S.F;
    B.E = S.E;
    broad_[s]->candidates(A, B, 0.0, c);
    auto fail = [&](const std::string& what) {
      throw InvalidInput("the envelope starts intersecting " + names[s] + " (" + what +
                         "): move the envelope's position (or the collider) so they start apart");
    };
    for (const auto& [v, f] : c.vertex_face) {
      double d2 = point_triangle_distance2(row(top, v), row(*S.V, (*S.F)(f, 0)),
                                           row(*S.V, (*S.F)(f, 1)), row(*S.V, (*S.F)(f, 2)));
      if (!(d2 > 0)) fail("vertex " + std::to_string(v) + " lies on its face " + std::to_string(f));
    }
    // every envelope edge against every surface face whose boxes overlap, and the reverse
    for (Eigen::Index e = 0; e < E.rows(); ++e) {
      const Eigen::Vector3d a = row(top, E(e, 0)), b = row(top, E(e, 1));
      const Eigen::Vector3d lo = a.cwiseMin(b), hi = a.cwiseMax(b);
      for (Eigen::Index f = 0; f < S.F->rows(); ++f) {
        const Eigen::Vector3d t0 = row(*S.V, (*S.F)(f, 0)), t1 = row(*S.V, (*S.F)(f, 1)),
                              t2 = row(*S.V, (*S.F)(f, 2));
        const Eigen::Vector3d flo = t0.cwiseMin(t1).cwiseMin(t2),
                              fhi = t0.cwiseMax(t1).cwiseMax(t2);
        if ((lo.array() > fhi.array()).any() || (flo.array() > hi.array()).any()) continue;
        if (segment_hits_triangle(a, b, t0, t1, t2))
          fail("its edge " + std::to_string(e) + " crosses face " + std::to_string(f));
      }
    }
    for (Eigen::Index e = 0; e < S.E->rows(); ++e) {
      const Eigen::Vector3d a = row(*S.V, (*S.E)(e, 0)), b = row(*S.V, (*S.E)(e, 1));
      const Eigen::Vector3d lo = a.cwiseMin(b), hi = a.cwiseMax(b);
      for (Eigen::Index f = 0; f < F.rows(); ++f) {
        const Eigen::Vector3d t0 = row(top, F(f, 0)), t1 = row(top, F(f, 1)),
                              t2 = row(top, F(f, 2));
        const Eigen::Vector3d flo = t0.cwiseMin(t1).cwiseMin(t2),
                              fhi = t0.cwiseMax(t1).cwiseMax(t2);
        if ((lo.array() > fhi.array()).any() || (flo.array() > hi.array()).any()) continue;
        if (segment_hits_triangle(a, b, t0, t1, t2))
          fail("its face " + std::to_string(f) + " is crossed by the collider's edge " +
               std::to_string(e));
      }
    }
  }
}

}  // namespace balloon::detail
