#include "balloon/physics/newton.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>

namespace balloon {
namespace {

using Vec = Eigen::Map<Eigen::VectorXd>;

Vec flat(Vertices& X) { return Vec(X.data(), X.size()); }

double max_row_norm(const Vertices& G) {  // max_i |G_i|, one square root; NaN if any row is not finite
  const double* g = G.data();
  double best = 0;
  bool finite = true;
  for (Eigen::Index i = 0; i < G.rows(); ++i) {
    const double r2 = g[3 * i] * g[3 * i] + g[3 * i + 1] * g[3 * i + 1] + g[3 * i + 2] * g[3 * i + 2];
    finite = finite && std::isfinite(r2);
    if (finite) best = std::max(best, r2);
  }
  return finite ? std::sqrt(best) : std::numeric_limits<double>::quiet_NaN();
}

/// The orthogonal projection onto the complement of the rigid motions at X: an orthonormal
/// basis of the 3 translations and the 3 rotations ω × (x_i − c) (Gram–Schmidt), removed from P.
class RigidProjector {
 public:
  void set(const Vertices& X) {
    const Eigen::Index n = X.rows();
    const Eigen::RowVector3d c = X.colwise().mean();
    count_ = 0;
    for (int k = 0; k < 6; ++k) {
      Vertices b = Vertices::Zero(n, 3);
      if (k < 3) {
        b.col(k).setOnes();
      } else {
        const Eigen::Vector3d axis = Eigen::Vector3d::Unit(k - 3);
        for (Eigen::Index i = 0; i < n; ++i) {
          const Eigen::Vector3d r = (X.row(i) - c).transpose();
          b.row(i) = axis.cross(r).transpose();
        }
      }
      const double before = b.norm();
      for (int pass = 0; pass < 2; ++pass)  // twice: orthogonal to rounding even for a long, thin body
        for (int j = 0; j < count_; ++j) b -= (basis_[j].array() * b.array()).sum() * basis_[j];
      const double norm = b.norm();
      if (norm > 1e-10 * before) basis_[count_++] = b / norm;  // (on a line only 5 modes are independent)
    }
  }
  void apply(Vertices& P) const {
    for (int j = 0; j < count_; ++j) P -= (basis_[j].array() * P.array()).sum() * basis_[j];
  }

 private:
  Vertices basis_[6];
  int count_ = 0;
};

/// Preconditioned CG on H p = −g; returns the number of iterations.
int solve_step(Objective& f, const Vertices& G, Vertices& p, double rel_tol, int max_iter,
               const RigidProjector* rigid, NewtonWorkspace& w) {
  const bool own = f.has_preconditioner();
  Eigen::VectorXd& inv = w.inv_diag;
  if (!own) {
    const Eigen::VectorXd diag = f.hessian_diagonal();
    const double floor = 1e-12 * std::max(diag.cwiseAbs().maxCoeff(), 1e-300);
    inv = diag.unaryExpr([floor](double d) { return 1.0 / std::max(d, floor); });
  }
  auto precondition = [&](Vertices& r, Vertices& z) {
    if (own) f.precondition(r, z);
    else flat(z) = inv.cwiseProduct(flat(r));
    if (rigid) rigid->apply(z);
  };

  p.setZero(G.rows(), 3);
  Vertices& r = w.r;
  Vertices& z = w.z;
  Vertices& d = w.d;
  Vertices& Hd = w.Hd;
  r = -G;
  z.resize(G.rows(), 3);
  Hd.resize(G.rows(), 3);
  if (rigid) rigid->apply(r);
  precondition(r, z);
  d = z;
  double rz = flat(r).dot(flat(z));
  const double r0 = flat(r).norm();
  int it = 0;
  for (; it < max_iter; ++it) {
    f.hessian_times(d, Hd);
    if (rigid) rigid->apply(Hd);
    const double dHd = flat(d).dot(flat(Hd));
    if (!(dHd > 0)) {
      f.negative_curvature();
      if (it == 0) flat(p) = flat(z);  // negative curvature at once: preconditioned descent
      break;
    }
    const double alpha = rz / dHd;
    flat(p) += alpha * flat(d);
    flat(r) -= alpha * flat(Hd);
    if (flat(r).norm() <= rel_tol * r0) {
      ++it;
      break;
    }
    precondition(r, z);
    const double rz_new = flat(r).dot(flat(z));
    flat(d) = flat(z) + (rz_new / rz) * flat(d);
    rz = rz_new;
  }
  if (rigid) rigid->apply(p);
  return it;
}

}  // namespace

NewtonResult minimize_newton(Objective& f, Vertices& X, const NewtonOptions& o, NewtonWorkspace* workspace) {
  NewtonResult res;
  NewtonWorkspace local;
  NewtonWorkspace& w = workspace ? *workspace : local;
  Vertices& G = w.G;
  Vertices& Gt = w.Gt;
  Vertices& Xt = w.Xt;
  Vertices& p = w.p;
  RigidProjector rigid;
  double fx = f.gradient(X, G);
  double gn = max_row_norm(G);  // of the current G, kept up to date below
  const double g0 = std::isfinite(gn) ? std::max(gn, 1e-300) : 1.0;  // (no comparison with a NaN)
  for (res.iterations = 0; res.iterations < o.max_iterations; ++res.iterations) {
    if (!std::isfinite(gn)) break;
    if (gn <= o.gradient_tolerance) {
      res.converged = true;
      break;
    }
    f.linearize(X);
    const double eta = std::min(0.5, std::sqrt(gn / g0));
    if (o.remove_rigid_motion) rigid.set(X);
    res.cg_iterations += solve_step(f, G, p, eta, o.max_cg_iterations, o.remove_rigid_motion ? &rigid : nullptr, w);
    double slope = flat(G).dot(flat(p));
    if (!(slope < 0)) {  // not a descent direction: fall back to steepest descent
      p = -G;
      if (o.remove_rigid_motion) rigid.apply(p);
      slope = flat(G).dot(flat(p));
      const double scale = gn > 0 ? 1e-3 / gn : 0.0;
      p *= scale;
      slope *= scale;
    }
    double alpha = f.max_step(X, p);
    bool accepted = false;
    for (int ls = 0; ls < 40; ++ls) {
      Xt.resize(X.rows(), 3);
      Xt.noalias() = X + alpha * p;
      const double ft = f.gradient(Xt, Gt);
      const bool finite = std::isfinite(ft) && all_finite(Gt);
      const bool armijo = ft <= fx + 1e-4 * alpha * slope;
      const bool flat_but_better =
          std::abs(ft - fx) <= 1e-12 * std::max(1.0, std::abs(fx)) && max_row_norm(Gt) < gn;
      if (finite && (armijo || flat_but_better)) {
        X.swap(Xt);
        G.swap(Gt);
        fx = ft;
        gn = max_row_norm(G);
        accepted = true;
        break;
      }
      alpha *= 0.5;
    }
    if (!accepted) break;
  }
  res.gradient_norm = gn;
  res.value = fx;
  return res;
}

}  // namespace balloon
