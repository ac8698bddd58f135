#pragma once
/// \file forces.hpp
/// The physics kernels: small, pure, allocation-free loops over edges and faces. Positions X,
/// velocities and outputs are #V by 3 (row i = vertex i). "Accumulate" kernels add into `out`.

#include <Eigen/Core>
#include <cmath>

#include "balloon/geometry/tri_mesh.hpp"
#include "physics/spring_kernel.hpp"

namespace balloon {

/// Spring energy Σ_e ½ k_e (L_e − L0_e)², and (if G is not null) accumulates its gradient:
/// ∂U/∂x_i = −k_e (L − L0) ê_ij, ∂U/∂x_j = +k_e (L − L0) ê_ij, ê_ij the unit vector from i to j.
/// (The force on i, −∂U/∂x_i = k_e (L − L0) ê_ij, pulls i toward j when the spring is stretched.)
double spring_energy(const Edges& E, const Eigen::VectorXd& rest, const Eigen::VectorXd& k,
                     const Vertices& X, Vertices* G);

/// Accumulates the spring Hessian times P: per edge, H_e = k [ê êᵀ + (1 − L0/L)(I − ê êᵀ)] acting
/// on P_j − P_i. With `psd`, the factor (1 − L0/L) is clamped at 0 (compressed springs get no
/// negative lateral stiffness), which keeps the matrix positive semi-definite.
void spring_hessian_times(const Edges& E, const Eigen::VectorXd& rest, const Eigen::VectorXd& k,
                          const Vertices& X, const Vertices& P, bool psd, Vertices& out);

/// Accumulates the 3×3 diagonal blocks of the spring Hessian (for preconditioning): block i gets
/// Σ_e∋i H_e. `blocks` is #V by 9 (row-major 3×3 per vertex).
void spring_hessian_diagonal(const Edges& E, const Eigen::VectorXd& rest, const Eigen::VectorXd& k,
                             const Vertices& X, bool psd, Eigen::Matrix<double, Eigen::Dynamic, 9, Eigen::RowMajor>& blocks);

/// Volume gradient ∇V: row i = Σ_{f ∋ i} A_f n_f / 3 = Σ_f (1/6)(b − a) × (c − a). Overwrites GV.
/// For a closed mesh this is exactly ∂V/∂x_i, so the pressure force on vertex i is
/// (p − p_ambient) ∇V_i (SPEC: (p − p_amb) A_f n_f / 3 from each incident face).
void volume_gradient(const Faces& F, const Vertices& X, Vertices& GV);

/// Accumulates (∇²V) P, the Hessian of the enclosed volume times P (per face:
/// δ g_a = (1/6)[(δb − δa) × (c − a) + (b − a) × (δc − δa)], and cyclically).
void volume_hessian_times(const Faces& F, const Vertices& X, const Vertices& P, double scale,
                          Vertices& out);

/// What one pass over the edges says about a state: spring energy, the largest L/L0 and where,
/// and the largest |L − L_before| / L0 against the lengths of the previous pass (`lengths`, #E,
/// updated in place; pass an empty vector the first time).
struct EdgeSurvey {
  double spring_energy = 0;
  double max_stretch = 0;
  int max_stretch_edge = -1;
  double max_jump = 0;
  int max_jump_edge = -1;
};
EdgeSurvey survey_edges(const Edges& E, const Eigen::VectorXd& rest, const Eigen::VectorXd& k,
                        const Vertices& X, Eigen::VectorXd& lengths);

/// The Hessian of the enclosed volume as edge blocks, scaled: for edge e = (i, j) = E.row(e),
/// ∂²V/∂x_i∂x_j = [w_e]× (w_e × p = the block times p) and ∂²V/∂x_j∂x_i = −[w_e]×, with
/// w_e = (x_l − x_k)/6 summed over the faces using e, k opposite e in a face that runs i → j and
/// l in one that runs j → i; ∂²V/∂x_i² = 0 (V is linear in each vertex). So (∇²V P)_i gets
/// w_e × P_j and (∇²V P)_j gets −w_e × P_i, the same product as volume_hessian_times without its
/// face pass. Precondition: a closed, consistently oriented mesh (where the corner terms of
/// ∂²V/∂x_i² cancel; on an open mesh this is the Hessian of the origin-referenced Σ a·(b × c)/6).
/// Writes scale · w_e to W (#E by 3).
void volume_hessian_edge_vectors(const TriMesh& mesh, const Vertices& X, double scale, Vertices& W);

/// The same survey of lengths already measured (lengths[e], #E doubles), with jumps against
/// before[e] when `before` is not null.
EdgeSurvey survey_lengths(const Eigen::VectorXd& rest, const Eigen::VectorXd& k, const double* lengths,
                          const double* before);

/// Combines the survey of one range of edges into that of the ranges before it: sums the energy,
/// keeps the larger maxima (the earlier edge on a tie, as one pass over both ranges would).
void merge_survey(EdgeSurvey& into, const EdgeSurvey& later);

/// The explicit integrators' hot loop, over the edges [begin, end) only (so ranges can run on
/// separate threads into separate `out` buffers): accumulates spring plus edge-damping forces
/// k (L − L0) ê + c ((v_j − v_i)·ê) ê on i and the opposite on j into `out` (#V by 3), writes
/// L_e to lengths[e], and surveys the range, with jumps against before[e] when `before` is not
/// null. Precondition: `lengths` (and `before`) hold #E doubles. Runs detail::
/// spring_damping_survey_avx2 or _scalar (below; bit-identical results).
EdgeSurvey spring_damping_survey(const Edges& E, const Eigen::VectorXd& rest, const Eigen::VectorXd& k,
                                 double c, const Vertices& X, const Vertices& Vel, Eigen::Index begin,
                                 Eigen::Index end, const double* before, double* lengths, Vertices& out);

// The AVX2 kernel (edge_kernel_avx2.cpp) is built where GCC or Clang target x86-64; it is compiled
// for AVX2 function by function (target attributes), so the rest of the build stays baseline.
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define BALLOON_AVX2_KERNELS 1
#else
#define BALLOON_AVX2_KERNELS 0
#endif

namespace detail {

/// The survey of a run of edges, one edge at a time (every edge pass that surveys uses it, so the
/// scalar and the SIMD kernels agree exactly): energy summed in edge order, the largest L / L0
/// with the earlier edge on a tie, the largest |L − before| / L0 likewise.
struct SurveyAccumulator {
  const double* rest;
  const double* k;
  const double* before;  // lengths of the previous pass, or null
  double energy = 0, best = 0, jump_best = 0;
  Eigen::Index best_e = -1, jump_e = -1;

  void add(Eigen::Index e, double L) {
    energy += spring_energy_term(k[e], rest[e], L);
    add_extremes(e, L);
  }
  /// The maxima only (the SIMD kernel sums the energy itself, in the same order).
  void add_extremes(Eigen::Index e, double L) {
    // L / L0 > best without a division per edge (L0 > 0); divide only at a new maximum
    if (L > best * rest[e]) {
      best = L / rest[e];
      best_e = e;
    }
    if (before && std::abs(L - before[e]) > jump_best * rest[e]) {
      jump_best = std::abs(L - before[e]) / rest[e];
      jump_e = e;
    }
  }
  EdgeSurvey result() const {
    EdgeSurvey s;
    s.spring_energy = energy;
    s.max_stretch = best;
    s.max_stretch_edge = static_cast<int>(best_e);
    s.max_jump = jump_best;
    s.max_jump_edge = static_cast<int>(jump_e);
    return s;
  }
};

/// One edge of spring_damping_survey, in scalar double: adds the spring and damping force to
/// f (#V by 3, row-major) and returns L. The SIMD kernel does the same operations in the same
/// order (no fused multiply-add), so its forces and lengths are bit-identical to these.
inline double spring_damping_edge(const int* ed, const double* x, const double* v, const double* rest,
                                  const double* k, double c, Eigen::Index e, double* f) {
  const int i = ed[2 * e], j = ed[2 * e + 1];
  const double dx = x[3 * j] - x[3 * i], dy = x[3 * j + 1] - x[3 * i + 1], dz = x[3 * j + 2] - x[3 * i + 2];
  const double L = std::sqrt(dx * dx + dy * dy + dz * dz);
  const double inv = 1.0 / L;
  const double ux = dx * inv, uy = dy * inv, uz = dz * inv;
  // stretching rate (v_j − v_i)·ê; damping opposes it
  const double rate = (v[3 * j] - v[3 * i]) * ux + (v[3 * j + 1] - v[3 * i + 1]) * uy + (v[3 * j + 2] - v[3 * i + 2]) * uz;
  const double s = spring_tension(k[e], rest[e], L) + c * rate;
  f[3 * i] += s * ux;
  f[3 * i + 1] += s * uy;
  f[3 * i + 2] += s * uz;
  f[3 * j] -= s * ux;
  f[3 * j + 1] -= s * uy;
  f[3 * j + 2] -= s * uz;
  return L;
}

/// spring_damping_survey's two implementations. spring_damping_survey runs the AVX2 one when the
/// CPU has AVX2 (checked once, at run time; the default build targets any x86-64) and the
/// environment variable BALLOON_SCALAR_KERNELS is unset or 0, the scalar one otherwise. Both
/// give bit-identical results (tested); they are here for that test and the timing tool.
EdgeSurvey spring_damping_survey_scalar(const Edges& E, const Eigen::VectorXd& rest, const Eigen::VectorXd& k,
                                        double c, const Vertices& X, const Vertices& Vel, Eigen::Index begin,
                                        Eigen::Index end, const double* before, double* lengths, Vertices& out);
/// Precondition: avx2_kernels_available().
EdgeSurvey spring_damping_survey_avx2(const Edges& E, const Eigen::VectorXd& rest, const Eigen::VectorXd& k,
                                      double c, const Vertices& X, const Vertices& Vel, Eigen::Index begin,
                                      Eigen::Index end, const double* before, double* lengths, Vertices& out);
/// volume_gradient_range's two implementations, chosen the same way (bit-identical results).
double volume_gradient_range_scalar(const Faces& F, const Vertices& X, const Eigen::Vector3d& ref,
                                    Eigen::Index begin, Eigen::Index end, Vertices& GV);
double volume_gradient_range_avx2(const Faces& F, const Vertices& X, const Eigen::Vector3d& ref,
                                  Eigen::Index begin, Eigen::Index end, Vertices& GV);
/// Whether this build has the AVX2 kernel and this CPU runs it.
bool avx2_kernels_available();
/// Whether spring_damping_survey runs the AVX2 kernel (available, and BALLOON_SCALAR_KERNELS
/// unset or 0; read once per process).
bool avx2_kernels_enabled();

}  // namespace detail

/// Six times the volume enclosed by the faces [begin, end) relative to the point `ref` (a point
/// near the mesh, such as its vertex centroid, keeps the digits), Σ (a − r) × (b − r) · (c − r),
/// and their volume gradient (1/6)(b − a) × (c − a) accumulated into GV (#V by 3). Runs detail::
/// volume_gradient_range_avx2 or _scalar, as spring_damping_survey does (bit-identical results).
double volume_gradient_range(const Faces& F, const Vertices& X, const Eigen::Vector3d& ref,
                             Eigen::Index begin, Eigen::Index end, Vertices& GV);

/// Per vertex, the sum of the magnitudes |k_e (L − L0)| of its springs' forces (#V): the scale of
/// the forces acting on it, which their net sum (zero at equilibrium) is measured against.
Eigen::VectorXd spring_force_sums(const Edges& E, const Eigen::VectorXd& rest, const Eigen::VectorXd& k,
                                  const Vertices& X);

/// Largest L / L0 over all edges, and the edge where it occurs.
double max_stretch(const Edges& E, const Eigen::VectorXd& rest, const Vertices& X, int* edge);

}  // namespace balloon
