// What bounds the explicit integrators' edge pass: the fused kernel (spring_damping_survey, as
// the solver runs it) against its parts and two alternative layouts, on a level-5 icosphere.
//
//   build/balloon_edge_kernels [LEVEL]      (default 5)
//
// ns per edge, the minimum of 300 repetitions each (the minimum is what the code costs; load on
// the machine only adds to it). Rows:
//   fused          spring_damping_survey: gather, sqrt, division, damping, survey, scatter, as
//                  dispatched (the AVX2 kernel where the CPU has it and BALLOON_SCALAR_KERNELS is
//                  unset or 0, the scalar one otherwise)
//   scalar, AVX2   the two implementations it dispatches to, called directly (AVX2: 4 edges
//                  at a time; its forces, lengths and survey must be bit-identical to scalar's)
//   arithmetic     the same gathers and arithmetic, forces stored per edge, no scatter
//   scatter        only the scatter-adds of precomputed edge forces to both vertices
//   two-phase      arithmetic into per-edge forces, then each vertex gathers its edges' forces
//                  (an incidence list: no scatter, no read-modify-write)
//   face pass      volume_gradient_range over all faces (the explicit step's other pass over
//                  the mesh), ns per edge and per face: as dispatched, then scalar and AVX2 (bit-
//                  identical volume and gradient)
// Each alternative is checked against the fused kernel's forces.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "balloon/geometry/icosphere.hpp"
#include "physics/forces.hpp"

using namespace balloon;
using Clock = std::chrono::steady_clock;

namespace {
template <class Fn>
double best_us(Fn&& f) {
  double t = 1e300;
  for (int r = 0; r < 300; ++r) {
    const auto a = Clock::now();
    f();
    t = std::min(t, std::chrono::duration<double, std::micro>(Clock::now() - a).count());
  }
  return t;
}
}  // namespace

int main(int argc, char** argv) {
  const int level = argc > 1 ? std::atoi(argv[1]) : 5;
  const TriMesh m = icosphere(level, 0.15);
  const Vertices X = 1.25 * m.V();
  Vertices V(X.rows(), 3);
  for (Eigen::Index q = 0; q < V.size(); ++q) V.data()[q] = 1e-3 * std::sin(0.37 * static_cast<double>(q));
  const int ne = m.num_edges(), nv = m.num_vertices();
  const int* ed = m.edges().data();
  const double* x = X.data();
  const double* v = V.data();
  const Eigen::VectorXd k = Eigen::VectorXd::Constant(ne, 300.0);
  const double* r = m.rest_lengths().data();
  const double c = 0.01;
  std::vector<double> L(ne), fe(3 * static_cast<size_t>(ne));
  Vertices F_fused = Vertices::Zero(nv, 3), F_scatter = F_fused, F_two = F_fused;
  // incidence list: vertex i's entries are 2e (i = E(e, 0): gets +f_e) or 2e + 1 (gets −f_e)
  std::vector<int> off(static_cast<size_t>(nv) + 1, 0), inc(2 * static_cast<size_t>(ne));
  for (int e = 0; e < ne; ++e) {
    ++off[static_cast<size_t>(ed[2 * e]) + 1];
    ++off[static_cast<size_t>(ed[2 * e + 1]) + 1];
  }
  for (int i = 0; i < nv; ++i) off[static_cast<size_t>(i) + 1] += off[static_cast<size_t>(i)];
  std::vector<int> fill(off.begin(), off.end() - 1);
  for (int e = 0; e < ne; ++e) {
    inc[static_cast<size_t>(fill[static_cast<size_t>(ed[2 * e])]++)] = 2 * e;
    inc[static_cast<size_t>(fill[static_cast<size_t>(ed[2 * e + 1])]++)] = 2 * e + 1;
  }
  auto arithmetic = [&] {
    for (int e = 0; e < ne; ++e) {
      const int i = ed[2 * e], j = ed[2 * e + 1];
      const double dx = x[3 * j] - x[3 * i], dy = x[3 * j + 1] - x[3 * i + 1], dz = x[3 * j + 2] - x[3 * i + 2];
      const double len = std::sqrt(dx * dx + dy * dy + dz * dz), inv = 1.0 / len;
      const double rate = ((v[3 * j] - v[3 * i]) * dx + (v[3 * j + 1] - v[3 * i + 1]) * dy + (v[3 * j + 2] - v[3 * i + 2]) * dz) * inv;
      const double s = (k[e] * (len - r[e]) + c * rate) * inv;
      L[static_cast<size_t>(e)] = len;
      fe[3 * static_cast<size_t>(e)] = s * dx;
      fe[3 * static_cast<size_t>(e) + 1] = s * dy;
      fe[3 * static_cast<size_t>(e) + 2] = s * dz;
    }
  };
  auto scatter = [&] {
    double* f = F_scatter.data();
    for (int e = 0; e < ne; ++e) {
      const int i = ed[2 * e], j = ed[2 * e + 1];
      const double* g = &fe[3 * static_cast<size_t>(e)];
      f[3 * i] += g[0]; f[3 * i + 1] += g[1]; f[3 * i + 2] += g[2];
      f[3 * j] -= g[0]; f[3 * j + 1] -= g[1]; f[3 * j + 2] -= g[2];
    }
  };
  auto gather = [&] {
    double* f = F_two.data();
    for (int i = 0; i < nv; ++i) {
      double gx = 0, gy = 0, gz = 0;
      for (int q = off[static_cast<size_t>(i)]; q < off[static_cast<size_t>(i) + 1]; ++q) {
        const int entry = inc[static_cast<size_t>(q)];
        const double sign = (entry & 1) ? -1.0 : 1.0;
        const double* g = &fe[3 * static_cast<size_t>(entry >> 1)];
        gx += sign * g[0];
        gy += sign * g[1];
        gz += sign * g[2];
      }
      f[3 * i] = gx;
      f[3 * i + 1] = gy;
      f[3 * i + 2] = gz;
    }
  };
  const double t_fused = best_us([&] {
    F_fused.setZero();
    spring_damping_survey(m.edges(), m.rest_lengths(), k, c, X, V, 0, ne, nullptr, L.data(), F_fused);
  });
  Vertices F_scalar = Vertices::Zero(nv, 3), F_avx2 = F_scalar;
  std::vector<double> L_scalar(ne), L_avx2(ne);
  EdgeSurvey s_scalar, s_avx2;
  const double t_scalar = best_us([&] {
    F_scalar.setZero();
    s_scalar = detail::spring_damping_survey_scalar(m.edges(), m.rest_lengths(), k, c, X, V, 0, ne, L.data(),
                                                    L_scalar.data(), F_scalar);
  });
  const bool have_avx2 = detail::avx2_kernels_available();
  const double t_avx2 = have_avx2 ? best_us([&] {
    F_avx2.setZero();
    s_avx2 = detail::spring_damping_survey_avx2(m.edges(), m.rest_lengths(), k, c, X, V, 0, ne, L.data(),
                                                L_avx2.data(), F_avx2);
  })
                                  : 0.0;
  const bool same = !have_avx2 || (F_avx2 == F_scalar && L_avx2 == L_scalar &&
                                   s_avx2.spring_energy == s_scalar.spring_energy &&
                                   s_avx2.max_stretch == s_scalar.max_stretch &&
                                   s_avx2.max_stretch_edge == s_scalar.max_stretch_edge &&
                                   s_avx2.max_jump == s_scalar.max_jump && s_avx2.max_jump_edge == s_scalar.max_jump_edge);
  const double t_arith = best_us(arithmetic);
  const double t_scatter = best_us([&] {
    F_scatter.setZero();
    scatter();
  });
  const double t_two = best_us([&] {
    arithmetic();
    gather();
  });
  Vertices GV = Vertices::Zero(nv, 3);
  const Eigen::Vector3d ref = X.colwise().mean().transpose();
  const double t_face = best_us([&] {
    GV.setZero();
    volume_gradient_range(m.F(), X, ref, 0, m.num_faces(), GV);
  });
  Vertices GV_scalar = GV, GV_avx2 = GV;
  double six_scalar = 0, six_avx2 = 0;
  const double t_face_scalar = best_us([&] {
    GV_scalar.setZero();
    six_scalar = detail::volume_gradient_range_scalar(m.F(), X, ref, 0, m.num_faces(), GV_scalar);
  });
  const double t_face_avx2 = have_avx2 ? best_us([&] {
    GV_avx2.setZero();
    six_avx2 = detail::volume_gradient_range_avx2(m.F(), X, ref, 0, m.num_faces(), GV_avx2);
  })
                                       : 0.0;
  const bool same_face = !have_avx2 || (GV_avx2 == GV_scalar && six_avx2 == six_scalar);
  const double scale = F_fused.cwiseAbs().maxCoeff();
  const double d_scatter = (F_scatter - F_fused).cwiseAbs().maxCoeff() / scale;
  const double d_two = (F_two - F_fused).cwiseAbs().maxCoeff() / scale;
  std::printf("edge pass on icosphere level %d (%d edges, %d vertices): ns per edge, minimum of 300 repetitions\n", level, ne, nv);
  std::printf("  fused (the solver's kernel)   %6.2f   (%s)\n", 1e3 * t_fused / ne,
              detail::avx2_kernels_enabled() ? "AVX2" : "scalar");
  std::printf("  fused, scalar kernel          %6.2f\n", 1e3 * t_scalar / ne);
  if (have_avx2)
    std::printf("  fused, AVX2 kernel            %6.2f   (forces, lengths, survey %s the scalar kernel's)\n",
                1e3 * t_avx2 / ne, same ? "bit-identical to" : "DIFFERENT FROM");
  else
    std::printf("  fused, AVX2 kernel            (not on this CPU or build)\n");
  std::printf("  arithmetic, no scatter        %6.2f\n", 1e3 * t_arith / ne);
  std::printf("  scatter of precomputed forces %6.2f   (forces as fused to %.1e)\n", 1e3 * t_scatter / ne, d_scatter);
  std::printf("  two-phase: arithmetic, gather %6.2f   (forces as fused to %.1e)\n", 1e3 * t_two / ne, d_two);
  const double nf = m.num_faces();
  std::printf("  face pass (volume gradient)   %6.2f   (%.2f ns per face, %d faces; %s)\n", 1e3 * t_face / ne,
              1e3 * t_face / nf, m.num_faces(), detail::avx2_kernels_enabled() ? "AVX2" : "scalar");
  std::printf("  face pass, scalar             %6.2f   (%.2f ns per face)\n", 1e3 * t_face_scalar / ne,
              1e3 * t_face_scalar / nf);
  if (have_avx2)
    std::printf("  face pass, AVX2               %6.2f   (%.2f ns per face; volume, gradient %s the scalar pass's)\n",
                1e3 * t_face_avx2 / ne, 1e3 * t_face_avx2 / nf, same_face ? "bit-identical to" : "DIFFERENT FROM");
  return d_scatter < 1e-12 && d_two < 1e-12 && same && same_face ? 0 : 1;
}
