#include "balloon/physics/membrane.hpp"
#include "physics/membrane_pass.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "balloon/errors.hpp"

namespace balloon {
namespace {

std::string num(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", x);
  return b;
}

}  // namespace

void check_membrane_material(const MembraneMaterial& m) {
  for (double v : {m.shear_modulus, m.c1, m.c2, m.jm, m.thickness})
    if (!std::isfinite(v)) throw InvalidInput("membrane parameters must be finite numbers");
  if (!(m.thickness > 0))
    throw InvalidInput("membrane thickness must be positive, got " + num(m.thickness) + " m");
  switch (m.law) {
    case MembraneLaw::NeoHookean:
      if (!(m.shear_modulus > 0))
        throw InvalidInput("shear_modulus must be positive, got " + num(m.shear_modulus) + " Pa");
      break;
    case MembraneLaw::MooneyRivlin:
      if (!(m.c1 >= 0 && m.c2 >= 0 && m.c1 + m.c2 > 0))
        throw InvalidInput("Mooney-Rivlin needs c1 >= 0, c2 >= 0 and c1 + c2 > 0, got c1 " +
                           num(m.c1) + " Pa, c2 " + num(m.c2) + " Pa");
      break;
    case MembraneLaw::Gent:
      if (!(m.shear_modulus > 0))
        throw InvalidInput("shear_modulus must be positive, got " + num(m.shear_modulus) + " Pa");
      if (!(m.jm > 0)) throw InvalidInput("Gent's jm must be positive, got " + num(m.jm));
      break;
  }
}

const char* membrane_law_name(MembraneLaw law) {
  switch (law) {
    case MembraneLaw::NeoHookean: return "neo_hookean";
    case MembraneLaw::MooneyRivlin: return "mooney_rivlin";
    case MembraneLaw::Gent: return "gent";
  }
  return "unknown";
}

MembraneMaterial latex_membrane() {
  MembraneMaterial m;
  m.law = MembraneLaw::Gent;
  m.shear_modulus = 401.2e3;
  m.jm = 172.7;
  m.thickness = 2.0e-4;
  return m;
}

StrainEnergy strain_energy(const MembraneMaterial& m, double I1, double I2) {
  StrainEnergy s;
  switch (m.law) {
    case MembraneLaw::NeoHookean:
      s.W = 0.5 * m.shear_modulus * (I1 - 3.0);
      s.W1 = 0.5 * m.shear_modulus;
      break;
    case MembraneLaw::MooneyRivlin:
      s.W = m.c1 * (I1 - 3.0) + m.c2 * (I2 - 3.0);
      s.W1 = m.c1;
      s.W2 = m.c2;
      break;
    case MembraneLaw::Gent: {
      const double r = 1.0 - (I1 - 3.0) / m.jm;  // > 0 inside the limit
      if (!(r > 0)) {
        const double inf = std::numeric_limits<double>::infinity();
        s.W = s.W1 = s.W11 = inf;
        return s;
      }
      s.W = -0.5 * m.shear_modulus * m.jm * std::log(r);
      s.W1 = 0.5 * m.shear_modulus / r;
      s.W11 = 0.5 * m.shear_modulus / (m.jm * r * r);
      break;
    }
  }
  return s;
}

MembraneRest membrane_rest(const Eigen::Vector3d& x0, const Eigen::Vector3d& x1,
                           const Eigen::Vector3d& x2) {
  const Eigen::Vector3d e1 = x1 - x0, e2 = x2 - x0, n = e1.cross(e2);
  const double twice_area = n.norm();
  if (!(twice_area > 0) || !(e1.norm() > 0))
    throw InvalidInput("a membrane triangle has zero rest area (degenerate face)");
  const Eigen::Vector3d u = e1.normalized(), v = (n / twice_area).cross(u);
  Eigen::Matrix2d Dm;
  Dm << e1.dot(u), e2.dot(u), e1.dot(v), e2.dot(v);
  MembraneRest r;
  r.B = Dm.inverse();
  r.area = 0.5 * twice_area;
  return r;
}

double membrane_element(const MembraneMaterial& m, const MembraneRest& rest,
                        const TriangleCorners& x, TriangleGradient* gradient,
                        TriangleHessian* hessian, bool project, double* largest_stretch) {
  // F = Ds B, Ds = [x1 − x0, x2 − x0]; its columns f1, f2; C = [[a, c], [c, b]].
  Eigen::Matrix<double, 3, 2> Ds;
  Ds.col(0) = x.col(1) - x.col(0);
  Ds.col(1) = x.col(2) - x.col(0);
  const Eigen::Matrix<double, 3, 2> F = Ds * rest.B;
  const Eigen::Vector3d f1 = F.col(0), f2 = F.col(1);
  const double a = f1.squaredNorm(), b = f2.squaredNorm(), c = f1.dot(f2);
  const double t = a + b, d = a * b - c * c;
  // λ1² = the larger eigenvalue of C = (t + √((a − b)² + 4c²)) / 2
  if (largest_stretch) *largest_stretch = std::sqrt(0.5 * (t + std::sqrt((a - b) * (a - b) + 4.0 * c * c)));
  if (!(d > 0)) {  // collapsed: no finite energy
    const double nan = std::numeric_limits<double>::quiet_NaN();
    if (gradient) gradient->setConstant(nan);
    if (hessian) hessian->setConstant(nan);
    return std::numeric_limits<double>::infinity();
  }
  const double I1 = t + 1.0 / d, I2 = d + t / d;
  const StrainEnergy s = strain_energy(m, I1, I2);
  const double k = m.thickness * rest.area;
  if (!gradient && !hessian) return k * s.W;
  if (!std::isfinite(s.W)) {  // past Gent's limit
    const double nan = std::numeric_limits<double>::quiet_NaN();
    if (gradient) gradient->setConstant(nan);
    if (hessian) hessian->setConstant(nan);
    return s.W;
  }

  // W as a function of t = tr C and d = det C.
  const double I1_d = -1.0 / (d * d), I1_dd = 2.0 / (d * d * d);
  const double I2_t = 1.0 / d, I2_d = 1.0 - t / (d * d), I2_td = -1.0 / (d * d),
               I2_dd = 2.0 * t / (d * d * d);
  const double W_t = s.W1 + s.W2 * I2_t;
  const double W_d = s.W1 * I1_d + s.W2 * I2_d;
  // ∂t/∂F and ∂d/∂F, as 6-vectors [∂/∂f1; ∂/∂f2]
  Eigen::Matrix<double, 6, 1> gt, gd;
  gt << 2.0 * f1, 2.0 * f2;
  gd << 2.0 * b * f1 - 2.0 * c * f2, 2.0 * a * f2 - 2.0 * c * f1;
  const Eigen::Matrix<double, 6, 1> gF = k * (W_t * gt + W_d * gd);  // ∂E/∂F

  // G maps F to corners: f_j = Σ_v x_v G(v, j)
  Eigen::Matrix<double, 3, 2> G;
  G.row(0) = -(rest.B.row(0) + rest.B.row(1));
  G.row(1) = rest.B.row(0);
  G.row(2) = rest.B.row(1);
  if (gradient)
    for (int v = 0; v < 3; ++v)
      gradient->segment<3>(3 * v) = G(v, 0) * gF.head<3>() + G(v, 1) * gF.tail<3>();
  if (hessian) {
    const double W_tt = s.W11 + 2.0 * s.W12 * I2_t + s.W22 * I2_t * I2_t;
    const double W_td =
        s.W11 * I1_d + s.W12 * (I2_d + I1_d * I2_t) + s.W22 * I2_t * I2_d + s.W2 * I2_td;
    const double W_dd = s.W11 * I1_d * I1_d + 2.0 * s.W12 * I1_d * I2_d + s.W22 * I2_d * I2_d +
                        s.W1 * I1_dd + s.W2 * I2_dd;
    const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
    Eigen::Matrix<double, 6, 6> Hd;  // ∂²d/∂F²
    Hd.block<3, 3>(0, 0) = 2.0 * b * I - 2.0 * f2 * f2.transpose();
    Hd.block<3, 3>(3, 3) = 2.0 * a * I - 2.0 * f1 * f1.transpose();
    Hd.block<3, 3>(0, 3) = 4.0 * f1 * f2.transpose() - 2.0 * f2 * f1.transpose() - 2.0 * c * I;
    Hd.block<3, 3>(3, 0) = Hd.block<3, 3>(0, 3).transpose();
    Eigen::Matrix<double, 6, 6> HF = W_tt * gt * gt.transpose() +
                                     W_td * (gt * gd.transpose() + gd * gt.transpose()) +
                                     W_dd * gd * gd.transpose() + W_d * Hd;
    HF.diagonal().array() += 2.0 * W_t;  // W_t ∂²t/∂F², ∂²t/∂F² = 2 I
    HF *= k;
    if (project) {
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(HF);
      const Eigen::Matrix<double, 6, 1> lam = eig.eigenvalues().cwiseMax(0.0);
      HF = eig.eigenvectors() * lam.asDiagonal() * eig.eigenvectors().transpose();
    }
    for (int v = 0; v < 3; ++v)
      for (int w = 0; w < 3; ++w) {
        Eigen::Matrix3d blk = Eigen::Matrix3d::Zero();
        for (int j = 0; j < 2; ++j)
          for (int l = 0; l < 2; ++l) blk += G(v, j) * G(w, l) * HF.block<3, 3>(3 * j, 3 * l);
        hessian->block<3, 3>(3 * v, 3 * w) = blk;
      }
  }
  return k * s.W;
}

TriangleCorners face_corners(const Vertices& X, const Faces& F, Eigen::Index f) {
  TriangleCorners x;
  for (int v = 0; v < 3; ++v) x.col(v) = X.row(F(f, v)).transpose();
  return x;
}

double membrane_energy(const MembraneMaterial& m, const std::vector<MembraneRest>& rest, const Faces& F,
                       const Vertices& X, Vertices* G, Eigen::VectorXd* force_sums) {
  const bool want = G != nullptr || force_sums != nullptr;
  double U = 0;
  TriangleGradient g;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    U += membrane_element(m, rest[f], face_corners(X, F, f), want ? &g : nullptr);
    for (int v = 0; v < 3; ++v) {
      if (G) G->row(F(f, v)) += g.segment<3>(3 * v).transpose();
      if (force_sums) (*force_sums)(F(f, v)) += g.segment<3>(3 * v).norm();
    }
  }
  return U;
}

MembraneSurvey membrane_pass(const MembraneMaterial& m, const std::vector<MembraneRest>& rest,
                             const Faces& F, const Vertices& X, Eigen::Index begin, Eigen::Index end,
                             double factor, Vertices& out) {
  MembraneSurvey survey;
  TriangleGradient g;
  const int* f = F.data();
  const double* x = X.data();
  double* o = out.data();
  for (Eigen::Index t = begin; t < end; ++t) {
    TriangleCorners corners;
    for (int v = 0; v < 3; ++v)
      for (int k = 0; k < 3; ++k) corners(k, v) = x[3 * f[3 * t + v] + k];
    double stretch = 0;
    survey.energy += membrane_element(m, rest[t], corners, &g, nullptr, true, &stretch);
    if (stretch > survey.max_stretch) {
      survey.max_stretch = stretch;
      survey.max_stretch_face = static_cast<int>(t);
    }
    for (int v = 0; v < 3; ++v)
      for (int k = 0; k < 3; ++k) o[3 * f[3 * t + v] + k] += factor * g(3 * v + k);
  }
  return survey;
}

void merge_survey(MembraneSurvey& into, const MembraneSurvey& later) {
  into.energy += later.energy;
  if (later.max_stretch > into.max_stretch) {
    into.max_stretch = later.max_stretch;
    into.max_stretch_face = later.max_stretch_face;
  }
}

double max_principal_stretch(const std::vector<MembraneRest>& rest, const Faces& F, const Vertices& X,
                             int* face) {
  double best = 0;
  int where = -1;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const double s = principal_stretches(rest[f], face_corners(X, F, f))(0);
    if (s > best) {
      best = s;
      where = static_cast<int>(f);
    }
  }
  if (face) *face = where;
  return best;
}

double gent_limit_stretch(const MembraneMaterial& m) {
  if (m.law != MembraneLaw::Gent) return std::numeric_limits<double>::infinity();
  // 2λ² + λ⁻⁴ − 3 rises monotonically for λ > 1: bisect for it = Jm.
  double lo = 1.0, hi = 2.0;
  auto excess = [&](double l) { return 2.0 * l * l + 1.0 / (l * l * l * l) - 3.0 - m.jm; };
  while (excess(hi) < 0) hi *= 2.0;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (excess(mid) < 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

Eigen::Vector2d principal_stretches(const MembraneRest& rest, const TriangleCorners& x) {
  Eigen::Matrix<double, 3, 2> Ds;
  Ds.col(0) = x.col(1) - x.col(0);
  Ds.col(1) = x.col(2) - x.col(0);
  const Eigen::Matrix<double, 3, 2> F = Ds * rest.B;
  const Eigen::Matrix2d C = F.transpose() * F;
  const Eigen::Vector2d e =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(C, Eigen::EigenvaluesOnly).eigenvalues();
  return Eigen::Vector2d(std::sqrt(std::max(e(1), 0.0)), std::sqrt(std::max(e(0), 0.0)));
}

double sphere_gauge(const MembraneMaterial& m, double rest_radius, double lambda) {
  const double l2 = lambda * lambda;
  const double I1 = 2.0 * l2 + 1.0 / (l2 * l2), I2 = l2 * l2 + 2.0 / l2;
  const StrainEnergy s = strain_energy(m, I1, I2);
  const double dI1 = 4.0 * lambda - 4.0 / (l2 * l2 * lambda),
               dI2 = 4.0 * l2 * lambda - 4.0 / (l2 * lambda);
  return m.thickness * (s.W1 * dI1 + s.W2 * dI2) / (rest_radius * l2);
}

}  // namespace balloon
