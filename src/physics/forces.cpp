#include "physics/forces.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>

#include "physics/spring_kernel.hpp"

namespace balloon {

using detail::spring_energy_term;
using detail::spring_lateral;
using detail::spring_tension;

double spring_energy(const Edges& E, const Eigen::VectorXd& rest, const Eigen::VectorXd& k,
                     const Vertices& X, Vertices* G) {
  double U = 0;
  for (Eigen::Index e = 0; e < E.rows(); ++e) {
    const int i = E(e, 0), j = E(e, 1);
    const Eigen::RowVector3d d = X.row(j) - X.row(i);
    const double L = d.norm();
    U += spring_energy_term(k(e), rest(e), L);
    if (G) {
      const Eigen::RowVector3d g = (spring_tension(k(e), rest(e), L) / L) * d;  // k (L − L0) ê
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
    const double lateral = spring_lateral(k(e), rest(e), L, psd);
    const Eigen::RowVector3d dp = P.row(j) - P.row(i);
    const double along = u.dot(dp);
    // H_e dp = k (ê·dp) ê + lateral (dp − (ê·dp) ê)
    const Eigen::RowVector3d h = k(e) * along * u + lateral * (dp - along * u);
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
    const double lateral = spring_lateral(k(e), rest(e), L, psd);
    const Eigen::Matrix3d uu = u * u.transpose();
    const Eigen::Matrix3d H = k(e) * uu + lateral * (Eigen::Matrix3d::Identity() - uu);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) {
        blocks(i, 3 * r + c) += H(r, c);
        blocks(j, 3 * r + c) += H(r, c);
      }
  }
}

void volume_gradient(const Faces& F, const Vertices& X, Vertices& GV) {
  // the face pass of volume_gradient_range (its volume, relative to the vertex centroid, unused)
  GV.setZero(X.rows(), 3);
  const Eigen::Vector3d ref = X.rows() > 0 ? Eigen::Vector3d(X.colwise().mean().transpose()) : Eigen::Vector3d::Zero();
  volume_gradient_range(F, X, ref, 0, F.rows(), GV);
}

void volume_hessian_times(const Faces& F, const Vertices& X, const Vertices& P, double scale,
                          Vertices& out) {
  // g(a, b, c) = (1/6)(b − a) × (c − a) for every corner; its directional derivative along P,
  // (1/6)(Δ(b − a) × (c − a) + (b − a) × Δ(c − a)), added to all three corners.
  const double* x = X.data();
  const double* p = P.data();
  const int* f = F.data();
  double* o = out.data();
  const double s6 = scale / 6.0;
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    const int a = f[3 * t], b = f[3 * t + 1], c = f[3 * t + 2];
    const double ux = x[3 * b] - x[3 * a], uy = x[3 * b + 1] - x[3 * a + 1], uz = x[3 * b + 2] - x[3 * a + 2];
    const double vx = x[3 * c] - x[3 * a], vy = x[3 * c + 1] - x[3 * a + 1], vz = x[3 * c + 2] - x[3 * a + 2];
    const double dux = p[3 * b] - p[3 * a], duy = p[3 * b + 1] - p[3 * a + 1], duz = p[3 * b + 2] - p[3 * a + 2];
    const double dvx = p[3 * c] - p[3 * a], dvy = p[3 * c + 1] - p[3 * a + 1], dvz = p[3 * c + 2] - p[3 * a + 2];
    const double nx = s6 * ((duy * vz - duz * vy) + (uy * dvz - uz * dvy));
    const double ny = s6 * ((duz * vx - dux * vz) + (uz * dvx - ux * dvz));
    const double nz = s6 * ((dux * vy - duy * vx) + (ux * dvy - uy * dvx));
    o[3 * a] += nx; o[3 * a + 1] += ny; o[3 * a + 2] += nz;
    o[3 * b] += nx; o[3 * b + 1] += ny; o[3 * b + 2] += nz;
    o[3 * c] += nx; o[3 * c + 1] += ny; o[3 * c + 2] += nz;
  }
}

void volume_hessian_edge_vectors(const TriMesh& mesh, const Vertices& X, double scale, Vertices& W) {
  const Faces& F = mesh.F();
  const Faces& FE = mesh.face_edges();
  const Edges& E = mesh.edges();
  W.setZero(E.rows(), 3);
  const double* x = X.data();
  double* w = W.data();
  const double s6 = scale / 6.0;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      const int e = FE(f, c);  // the edge from corner c to corner c + 1; corner c + 2 is opposite
      const int opposite = F(f, (c + 2) % 3);
      const double sign = F(f, c) == E(e, 0) ? -s6 : s6;
      for (int d = 0; d < 3; ++d) w[3 * e + d] += sign * x[3 * opposite + d];
    }
}

double volume_gradient_range(const Faces& F, const Vertices& X, const Eigen::Vector3d& ref,
                             Eigen::Index begin, Eigen::Index end, Vertices& GV) {
  return detail::avx2_kernels_enabled() ? detail::volume_gradient_range_avx2(F, X, ref, begin, end, GV)
                                        : detail::volume_gradient_range_scalar(F, X, ref, begin, end, GV);
}

double detail::volume_gradient_range_scalar(const Faces& F, const Vertices& X, const Eigen::Vector3d& ref,
                                            Eigen::Index begin, Eigen::Index end, Vertices& GV) {
  const double* x = X.data();
  const double rx = ref.x(), ry = ref.y(), rz = ref.z();
  const int* f = F.data();
  double* g = GV.data();
  double six = 0;
  for (Eigen::Index t = begin; t < end; ++t) {
    const int a = f[3 * t], b = f[3 * t + 1], c = f[3 * t + 2];
    const double ax = x[3 * a] - rx, ay = x[3 * a + 1] - ry, az = x[3 * a + 2] - rz;
    const double bx = x[3 * b] - rx, by = x[3 * b + 1] - ry, bz = x[3 * b + 2] - rz;
    const double cx = x[3 * c] - rx, cy = x[3 * c + 1] - ry, cz = x[3 * c + 2] - rz;
    // 6 V_tet = (a × b) · c
    six += (ay * bz - az * by) * cx + (az * bx - ax * bz) * cy + (ax * by - ay * bx) * cz;
    // ∇V contribution (1/6)(b − a) × (c − a), the same for all three corners
    const double ux = bx - ax, uy = by - ay, uz = bz - az, vx = cx - ax, vy = cy - ay, vz = cz - az;
    constexpr double kSixth = 1.0 / 6.0;  // a product, not three divisions per face
    const double nx = (uy * vz - uz * vy) * kSixth, ny = (uz * vx - ux * vz) * kSixth, nz = (ux * vy - uy * vx) * kSixth;
    g[3 * a] += nx; g[3 * a + 1] += ny; g[3 * a + 2] += nz;
    g[3 * b] += nx; g[3 * b + 1] += ny; g[3 * b + 2] += nz;
    g[3 * c] += nx; g[3 * c + 1] += ny; g[3 * c + 2] += nz;
  }
  return six;
}


using detail::SurveyAccumulator;

void merge_survey(EdgeSurvey& into, const EdgeSurvey& later) {
  into.spring_energy += later.spring_energy;
  if (later.max_stretch > into.max_stretch) {
    into.max_stretch = later.max_stretch;
    into.max_stretch_edge = later.max_stretch_edge;
  }
  if (later.max_jump > into.max_jump) {
    into.max_jump = later.max_jump;
    into.max_jump_edge = later.max_jump_edge;
  }
}

namespace detail {

EdgeSurvey spring_damping_survey_scalar(const Edges& E, const Eigen::VectorXd& rest, const Eigen::VectorXd& k,
                                        double c, const Vertices& X, const Vertices& Vel, Eigen::Index begin,
                                        Eigen::Index end, const double* before, double* lengths, Vertices& out) {
  const int* ed = E.data();
  const double* x = X.data();
  const double* v = Vel.data();
  const double* r = rest.data();
  const double* kk = k.data();
  double* f = out.data();
  SurveyAccumulator survey{r, kk, before};
  for (Eigen::Index e = begin; e < end; ++e) {
    const double L = spring_damping_edge(ed, x, v, r, kk, c, e, f);
    survey.add(e, L);
    lengths[e] = L;
  }
  return survey.result();
}

#if !BALLOON_AVX2_KERNELS
bool avx2_kernels_available() { return false; }
double volume_gradient_range_avx2(const Faces& F, const Vertices& X, const Eigen::Vector3d& ref, Eigen::Index begin,
                                  Eigen::Index end, Vertices& GV) {
  return volume_gradient_range_scalar(F, X, ref, begin, end, GV);
}
EdgeSurvey spring_damping_survey_avx2(const Edges& E, const Eigen::VectorXd& rest, const Eigen::VectorXd& k,
                                      double c, const Vertices& X, const Vertices& Vel, Eigen::Index begin,
                                      Eigen::Index end, const double* before, double* lengths, Vertices& out) {
  return spring_damping_survey_scalar(E, rest, k, c, X, Vel, begin, end, before, lengths, out);
}
#endif

bool avx2_kernels_enabled() {
  static const bool enabled = [] {
    const char* scalar = std::getenv("BALLOON_SCALAR_KERNELS");
    return avx2_kernels_available() && !(scalar && *scalar && std::string(scalar) != "0");
  }();
  return enabled;
}

}  // namespace detail

EdgeSurvey spring_damping_survey(const Edges& E, const Eigen::VectorXd& rest, const Eigen::VectorXd& k,
                                 double c, const Vertices& X, const Vertices& Vel, Eigen::Index begin,
                                 Eigen::Index end, const double* before, double* lengths, Vertices& out) {
  return detail::avx2_kernels_enabled()
             ? detail::spring_damping_survey_avx2(E, rest, k, c, X, Vel, begin, end, before, lengths, out)
             : detail::spring_damping_survey_scalar(E, rest, k, c, X, Vel, begin, end, before, lengths, out);
}

EdgeSurvey survey_edges(const Edges& E, const Eigen::VectorXd& rest, const Eigen::VectorXd& k,
                        const Vertices& X, Eigen::VectorXd& lengths) {
  const bool have_before = lengths.size() == E.rows();
  if (!have_before) lengths.resize(E.rows());
  const int* ed = E.data();
  const double* x = X.data();
  double* len = lengths.data();
  // before[e] is read before len[e] is overwritten, so one array serves both
  SurveyAccumulator survey{rest.data(), k.data(), have_before ? len : nullptr};
  for (Eigen::Index e = 0; e < E.rows(); ++e) {
    const int i = ed[2 * e], j = ed[2 * e + 1];
    const double dx = x[3 * j] - x[3 * i], dy = x[3 * j + 1] - x[3 * i + 1], dz = x[3 * j + 2] - x[3 * i + 2];
    const double L = std::sqrt(dx * dx + dy * dy + dz * dz);
    survey.add(e, L);
    len[e] = L;
  }
  return survey.result();
}

EdgeSurvey survey_lengths(const Eigen::VectorXd& rest, const Eigen::VectorXd& k, const double* lengths,
                          const double* before) {
  SurveyAccumulator survey{rest.data(), k.data(), before};
  for (Eigen::Index e = 0; e < rest.size(); ++e) survey.add(e, lengths[e]);
  return survey.result();
}

Eigen::VectorXd spring_force_sums(const Edges& E, const Eigen::VectorXd& rest, const Eigen::VectorXd& k,
                                  const Vertices& X) {
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(X.rows());
  for (Eigen::Index e = 0; e < E.rows(); ++e) {
    const int i = E(e, 0), j = E(e, 1);
    const double f = std::abs(spring_tension(k(e), rest(e), (X.row(j) - X.row(i)).norm()));
    sum(i) += f;
    sum(j) += f;
  }
  return sum;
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
