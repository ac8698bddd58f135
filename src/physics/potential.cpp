#include "balloon/physics/potential.hpp"

#include <limits>

#include "balloon/geometry/measures.hpp"
#include "physics/forces.hpp"

namespace balloon {

Potential::Potential(const EnvelopeModel& envelope, const Gas* gas, double ambient_pressure)
    : env_(envelope), gas_(gas), p_ambient_(ambient_pressure) {}

double Potential::energy(const Vertices& X) const {
  const TriMesh& m = env_.rest;
  double U = env_.membrane ? membrane_energy(*env_.membrane, env_.membrane_rest, m.F(), X)
                           : spring_energy(m.edges(), m.rest_lengths(), env_.stiffness, X, nullptr);
  if (gas_) {
    const double V = enclosed_volume(X, m.F());
    U += gas_->energy(V) + p_ambient_ * V;
  }
  return U;
}

double Potential::gradient(const Vertices& X, Vertices& G) const {
  const TriMesh& m = env_.rest;
  G.setZero(X.rows(), 3);
  double U = env_.membrane ? membrane_energy(*env_.membrane, env_.membrane_rest, m.F(), X, &G)
                           : spring_energy(m.edges(), m.rest_lengths(), env_.stiffness, X, &G);
  if (gas_) {
    const double V = enclosed_volume(X, m.F());
    if (!(V > 0)) return std::numeric_limits<double>::infinity();  // inverted: see Gas::energy
    U += gas_->energy(V) + p_ambient_ * V;
    Vertices GV;
    balloon::volume_gradient(m.F(), X, GV);
    G -= (gas_->pressure(V) - p_ambient_) * GV;  // ∂U/∂x = −(p − p_amb) ∇V
  }
  return U;
}

void Potential::linearize(const Vertices& X) {
  X_ = X;
  if (env_.membrane) {
    const Faces& F = env_.rest.F();
    membrane_hessians_.resize(F.rows());
    for (Eigen::Index f = 0; f < F.rows(); ++f)
      membrane_element(*env_.membrane, env_.membrane_rest[f], face_corners(X, F, f), nullptr,
                       &membrane_hessians_[f]);
  }
  if (gas_) {
    volume_ = enclosed_volume(X, env_.rest.F());
    pressure_ = gas_->pressure(volume_);
    dp_dv_ = gas_->dpressure_dvolume(volume_);
    balloon::volume_gradient(env_.rest.F(), X, grad_volume_);
  }
}

void Potential::hessian_times(const Vertices& P, Vertices& out, bool psd) const {
  const TriMesh& m = env_.rest;
  out.setZero(P.rows(), 3);
  if (env_.membrane) {
    const Faces& F = m.F();
    for (Eigen::Index f = 0; f < F.rows(); ++f) {
      TriangleGradient p;
      for (int v = 0; v < 3; ++v) p.segment<3>(3 * v) = P.row(F(f, v)).transpose();
      const TriangleGradient hp = membrane_hessians_[f] * p;
      for (int v = 0; v < 3; ++v) out.row(F(f, v)) += hp.segment<3>(3 * v).transpose();
    }
  } else {
    spring_hessian_times(m.edges(), m.rest_lengths(), env_.stiffness, X_, P, psd, out);
  }
  if (gas_) {
    // ∇U_gas+amb = −(p − p_amb) ∇V  ⇒  H = −(dp/dV) ∇V ∇Vᵀ − (p − p_amb) ∇²V.
    const double gv_p = (grad_volume_.array() * P.array()).sum();
    out += (-dp_dv_ * gv_p) * grad_volume_;
    if (!psd) volume_hessian_times(m.F(), X_, P, -(pressure_ - p_ambient_), out);
  }
}

void Potential::add_hessian_diagonal(Eigen::VectorXd& diag) const {
  const TriMesh& m = env_.rest;
  Eigen::Matrix<double, Eigen::Dynamic, 9, Eigen::RowMajor> blocks =
      Eigen::Matrix<double, Eigen::Dynamic, 9, Eigen::RowMajor>::Zero(X_.rows(), 9);
  if (env_.membrane) {
    const Faces& F = m.F();
    for (Eigen::Index f = 0; f < F.rows(); ++f)
      for (int v = 0; v < 3; ++v)
        for (int k = 0; k < 3; ++k)
          blocks(F(f, v), 4 * k) += membrane_hessians_[f](3 * v + k, 3 * v + k);
  } else {
    spring_hessian_diagonal(m.edges(), m.rest_lengths(), env_.stiffness, X_, true, blocks);
  }
  for (Eigen::Index i = 0; i < X_.rows(); ++i)
    for (int k = 0; k < 3; ++k) {
      diag(3 * i + k) += blocks(i, 4 * k);
      if (gas_) diag(3 * i + k) += -dp_dv_ * grad_volume_(i, k) * grad_volume_(i, k);
    }
}

}  // namespace balloon
