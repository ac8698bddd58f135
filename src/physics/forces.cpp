#include "balloon/physics/forces.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace balloon {

double spring_energy(const Edges& E, const Eigen::VectorXd& rest, const Eigen::VectorXd& k,
                     const Vertices& X, Vertices* G) {
  double U = 0;
  for (Eigen::Index e = 0; e < E.rows(); ++e) {
    const int i = E(e, 0), j = E(e, 1);
    const Eigen::RowVector3d d = X.row(j) - X.row(i);
    const double L = d.norm();
    const double s = L - rest(e);
    U += 0.5 * k(e) * s * s;
    if (G) {
      const Eigen::RowVector3d g = (k(e) * s / L) * d;  // k (L − L0) ê
      G->row(j) += g;
      G->row(i) -= g;
    }
  }
  return U;
}

void spring_hessian_times(const Edges& E, const Eigen::VectorXd& rest, const Eigen::VectorXd& k,
                          const Vertices& X, const Vertices& P, bool psd, Vertices& out) {
  for (Eigen::Index e = 0; e < E.rows(); ++e) {
    const int i = E(e, 0), j = E(e, 1);
    const Eigen::RowVector3d d = X.row(j) - X.row(i);
    const double L = d.norm();
    const Eigen::RowVector3d u = d / L;
    double lateral = 1.0 - rest(e) / L;
    if (psd) lateral = std::max(lateral, 0.0);
    const Eigen::RowVector3d dp = P.row(j) - P.row(i);
    const double along = u.dot(dp);
    // H_e dp = k [ (ê·dp) ê + lateral (dp − (ê·dp) ê) ]
    const Eigen::RowVector3d h = k(e) * (along * u + lateral * (dp - along * u));
    out.row(j) += h;
    out.row(i) -= h;
  }
}

void spring_hessian_diagonal(const Edges& E, const Eigen::VectorXd& rest, const Eigen::VectorXd& k,
                             const Vertices& X, bool psd,
                             Eigen::Matrix<double, Eigen::Dynamic, 9, Eigen::RowMajor>& blocks) {
  for (Eigen::Index e = 0; e < E.rows(); ++e) {
    const int i = E(e, 0), j = E(e, 1);
    const Eigen::Vector3d d = (X.row(j) - X.row(i)).transpose();
    const double L = d.norm();
    const Eigen::Vector3d u = d / L;
    double lateral = 1.0 - rest(e) / L;
    if (psd) lateral = std::max(lateral, 0.0);
    const Eigen::Matrix3d uu = u * u.transpose();
    const Eigen::Matrix3d H = k(e) * (uu + lateral * (Eigen::Matrix3d::Identity() - uu));
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) {
        blocks(i, 3 * r + c) += H(r, c);
        blocks(j, 3 * r + c) += H(r, c);
      }
  }
}

void volume_gradient(const Faces& F, const Vertices& X, Vertices& GV) {
  GV.setZero(X.rows(), 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const int a = F(f, 0), b = F(f, 1), c = F(f, 2);
    const Eigen::RowVector3d n = (X.row(b) - X.row(a)).cross(X.row(c) - X.row(a)) / 6.0;
    GV.row(a) += n;
    GV.row(b) += n;
    GV.row(c) += n;
  }
}

void volume_hessian_times(const Faces& F, const Vertices& X, const Vertices& P, double scale,
                          Vertices& out) {
  // g(a, b, c) = (1/6)(b − a) × (c − a) for every corner; its directional derivative along P.
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const int a = F(f, 0), b = F(f, 1), c = F(f, 2);
    const Eigen::RowVector3d ab = X.row(b) - X.row(a), ac = X.row(c) - X.row(a);
    const Eigen::RowVector3d dab = P.row(b) - P.row(a), dac = P.row(c) - P.row(a);
    const Eigen::RowVector3d dn = (scale / 6.0) * (dab.cross(ac) + ab.cross(dac));
    out.row(a) += dn;
    out.row(b) += dn;
    out.row(c) += dn;
  }
}

void edge_damping_forces(const Edges& E, double c, const Vertices& X, const Vertices& Vel,
                         Vertices& out) {
  if (c == 0.0) return;
  for (Eigen::Index e = 0; e < E.rows(); ++e) {
    const int i = E(e, 0), j = E(e, 1);
    const Eigen::RowVector3d d = X.row(j) - X.row(i);
    const Eigen::RowVector3d u = d / d.norm();
    const double rate = (Vel.row(i) - Vel.row(j)).dot(u);
    const Eigen::RowVector3d f = (c * rate) * u;
    out.row(i) -= f;
    out.row(j) += f;
  }
}

double max_stretch(const Edges& E, const Eigen::VectorXd& rest, const Vertices& X, int* edge) {
  double best = 0;
  int where = -1;
  for (Eigen::Index e = 0; e < E.rows(); ++e) {
    const double s = (X.row(E(e, 1)) - X.row(E(e, 0))).norm() / rest(e);
    if (s > best) {
      best = s;
      where = static_cast<int>(e);
    }
  }
  if (edge) *edge = where;
  return best;
}

}  // namespace balloon
