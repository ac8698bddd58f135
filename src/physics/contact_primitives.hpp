#pragma once
/// \file contact_primitives.hpp
/// Internal: the pure geometric kernels of Incremental Potential Contact (Li et al. 2020,
/// "Incremental Potential Contact: Intersection- and Inversion-free, Large-Deformation Dynamics"),
/// for the implicit step's barrier contact. Nothing here knows a mesh: each function takes the
/// three or four points of one contact pair and returns numbers.
///
///  - squared distances point–triangle and edge–edge with their exact gradient and Hessian, by
///    IPC's distance types (the closest pair of features decides which smooth formula is active);
///  - IPC's edge–edge mollifier for nearly parallel edges;
///  - the barrier b(s) = −(s − ŝ)² ln(s/ŝ) (κ left to the caller) and its two derivatives;
///  - the projection of a symmetric matrix onto the positive semi-definite cone;
///  - conservative continuous collision detection (the additive CCD of Li, Kaufman and Jiang 2021,
///    "Codimensional Incremental Potential Contact"), point–triangle, edge–edge and point–plane.
///
/// Stacked degrees of freedom (12 of them): point–triangle (p, t0, t1, t2), edge–edge
/// (ea0, ea1, eb0, eb1), each point's x, y, z in turn; so grad(3 i + k) = ∂/∂(point i)_k.
///
/// No function raises a floating-point exception (invalid, divide by zero, overflow) for finite
/// inputs: where a value is infinite it is std::numeric_limits<double>::infinity(), never 1/0.

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

namespace balloon::detail {

using Vector12d = Eigen::Matrix<double, 12, 1>;
using Matrix12d = Eigen::Matrix<double, 12, 12>;

// --- point–triangle ------------------------------------------------------------------------------

/// Which feature of the triangle (t0, t1, t2) is closest to the point, so which formula is active:
///   Vertex i:  d² = |p − ti|²                                  (point–point)
///   Edge ij:   d² = |(ti − p) × (tj − p)|² / |tj − ti|²        (point–line)
///   Face:      d² = ((p − t0)·n)² / |n|²,  n = (t1 − t0) × (t2 − t0)   (point–plane)
enum class PointTriangleType { Vertex0, Vertex1, Vertex2, Edge01, Edge12, Edge20, Face };

/// The closest point of the triangle, w0 t0 + w1 t1 + w2 t2 with the barycentric coordinates
/// (w0, w1, w2) (non-negative, summing to 1), and the type that says which formula gives d².
struct PointTriangleClosest {
  PointTriangleType type = PointTriangleType::Face;
  Eigen::Vector3d barycentric = Eigen::Vector3d::Zero();
};

/// Classifies: if p's projection onto the triangle's plane lies in the (closed) triangle, Face;
/// otherwise the closest of the three edges (a vertex when the foot falls at or beyond an end).
/// A degenerate triangle (|n|² ≤ 1e-20 |t1 − t0|² |t2 − t0|², collinear or coincident corners)
/// has no Face: it is the union of its edges; a zero-length edge is its vertex.
PointTriangleClosest point_triangle_closest(const Eigen::Vector3d& p, const Eigen::Vector3d& t0,
                                            const Eigen::Vector3d& t1, const Eigen::Vector3d& t2);

/// The squared distance from p to the triangle (t0, t1, t2), by the active formula above.
double point_triangle_distance2(const Eigen::Vector3d& p, const Eigen::Vector3d& t0,
                                const Eigen::Vector3d& t1, const Eigen::Vector3d& t2);

/// d², its gradient (12, order p, t0, t1, t2) and, when `hess` is not null, its Hessian (12 × 12,
/// symmetric, not projected) of the active formula. Exact except on the boundaries between types,
/// where d² is C¹ but its Hessian jumps.
void point_triangle_distance2_derivatives(const Eigen::Vector3d& p, const Eigen::Vector3d& t0,
                                          const Eigen::Vector3d& t1, const Eigen::Vector3d& t2,
                                          double& d2, Vector12d& grad, Matrix12d* hess);

// --- edge–edge -----------------------------------------------------------------------------------

/// Which features of the segments ea = (ea0, ea1) and eb = (eb0, eb1) are closest:
///   AiBj:            d² = |eai − ebj|²                                  (point–point)
///   AiEdgeB:         d² = |(eb0 − eai) × (eb1 − eai)|² / |eb1 − eb0|²    (point–line)
///   EdgeABj:         d² = |(ea0 − ebj) × (ea1 − ebj)|² / |ea1 − ea0|²    (point–line)
///   LineLine:        d² = ((eb0 − ea0)·(ea × eb))² / |ea × eb|²,  ea = ea1 − ea0, eb = eb1 − eb0
enum class EdgeEdgeType { A0B0, A0B1, A1B0, A1B1, A0EdgeB, A1EdgeB, EdgeAB0, EdgeAB1, LineLine };

/// The closest points ea0 + sa (ea1 − ea0) and eb0 + sb (eb1 − eb0), sa, sb in [0, 1].
struct EdgeEdgeClosest {
  EdgeEdgeType type = EdgeEdgeType::LineLine;
  double sa = 0;
  double sb = 0;
};

/// Classifies: LineLine when the lines' closest points lie inside both segments and the edges are
/// not nearly parallel (|ea × eb|² > 1e-20 |ea|² |eb|²); otherwise the closest of the four
/// endpoint-to-segment pairs (the minimum over the square [0,1]² lies on its boundary). Nearly
/// parallel edges are therefore measured endpoint to segment, which is exact for parallel ones.
EdgeEdgeClosest edge_edge_closest(const Eigen::Vector3d& ea0, const Eigen::Vector3d& ea1,
                                  const Eigen::Vector3d& eb0, const Eigen::Vector3d& eb1);

/// The squared distance between the segments, by the active formula above.
double edge_edge_distance2(const Eigen::Vector3d& ea0, const Eigen::Vector3d& ea1,
                           const Eigen::Vector3d& eb0, const Eigen::Vector3d& eb1);

/// d², its gradient (12, order ea0, ea1, eb0, eb1) and, when `hess` is not null, its Hessian
/// (12 × 12, symmetric, not projected) of the active formula.
void edge_edge_distance2_derivatives(const Eigen::Vector3d& ea0, const Eigen::Vector3d& ea1,
                                     const Eigen::Vector3d& eb0, const Eigen::Vector3d& eb1,
                                     double& d2, Vector12d& grad, Matrix12d* hess);

// --- the edge–edge mollifier (IPC §4.3) ----------------------------------------------------------

/// ε_x = 1e-3 |ea0 − ea1|² |eb0 − eb1|² at the rest positions, m⁴.
double edge_edge_mollifier_threshold(const Eigen::Vector3d& ea0_rest,
                                     const Eigen::Vector3d& ea1_rest,
                                     const Eigen::Vector3d& eb0_rest,
                                     const Eigen::Vector3d& eb1_rest);

/// c = |(ea1 − ea0) × (eb1 − eb0)|², the quantity the mollifier reads.
double edge_edge_cross2(const Eigen::Vector3d& ea0, const Eigen::Vector3d& ea1,
                        const Eigen::Vector3d& eb0, const Eigen::Vector3d& eb1);

/// m(c) = −c²/ε_x² + 2c/ε_x for c < ε_x, 1 for c ≥ ε_x (C¹ at ε_x, m(0) = 0). ε_x > 0.
double mollifier(double c, double eps_x);
/// m′(c) = 2/ε_x − 2c/ε_x² for c < ε_x, else 0.
double mollifier_first(double c, double eps_x);
/// m″(c) = −2/ε_x² for c < ε_x, else 0.
double mollifier_second(double c, double eps_x);

/// m(c(x)) for the edges' current positions.
double edge_edge_mollifier(const Eigen::Vector3d& ea0, const Eigen::Vector3d& ea1,
                           const Eigen::Vector3d& eb0, const Eigen::Vector3d& eb1, double eps_x);

/// m, ∇m = m′(c) ∇c and, when `hess` is not null, ∇²m = m″(c) ∇c ∇cᵀ + m′(c) ∇²c (order ea0, ea1,
/// eb0, eb1). With the barrier B(x) = b(d²(x)) the mollified potential is m·B, whose derivatives
/// are ∇(mB) = B ∇m + m ∇B and ∇²(mB) = B ∇²m + ∇m ∇Bᵀ + ∇B ∇mᵀ + m ∇²B.
void edge_edge_mollifier_derivatives(const Eigen::Vector3d& ea0, const Eigen::Vector3d& ea1,
                                     const Eigen::Vector3d& eb0, const Eigen::Vector3d& eb1,
                                     double eps_x, double& m, Vector12d& grad, Matrix12d* hess);

// --- point–static plane --------------------------------------------------------------------------

/// n·(p − o): the signed distance from p to the plane through o with unit normal n, m.
inline double point_plane_signed_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& o,
                                          const Eigen::Vector3d& n) {
  return n.dot(p - o);
}

// --- the barrier (IPC eq. 6, κ factored out) -----------------------------------------------------

/// b(s) = −(s − ŝ)² ln(s/ŝ) for 0 < s < ŝ, 0 for s ≥ ŝ, +∞ for s ≤ 0. Used on squared distances
/// (s = d², ŝ = d̂²). C² at ŝ: b(ŝ) = b′(ŝ) = b″(ŝ) = 0. The caller multiplies by κ.
double barrier(double s, double s_hat);
/// b′(s) = −2(s − ŝ) ln(s/ŝ) − (s − ŝ)²/s for 0 < s < ŝ, 0 for s ≥ ŝ, −∞ for s ≤ 0.
double barrier_first(double s, double s_hat);
/// b″(s) = −2 ln(s/ŝ) − 4(s − ŝ)/s + (s − ŝ)²/s² for 0 < s < ŝ, 0 for s ≥ ŝ, +∞ for s ≤ 0.
double barrier_second(double s, double s_hat);

/// The same barrier on an unsquared distance d (the point–plane contact): b(d) = −(d − d̂)² ln(d/d̂)
/// for 0 < d < d̂, 0 for d ≥ d̂, +∞ for d ≤ 0; the same function of its argument as barrier().
inline double distance_barrier(double d, double d_hat) {
  return barrier(d, d_hat);
}
/// b′(d) = −2(d − d̂) ln(d/d̂) − (d − d̂)²/d (0 < d < d̂).
inline double distance_barrier_first(double d, double d_hat) {
  return barrier_first(d, d_hat);
}
/// b″(d) = −2 ln(d/d̂) − 4(d − d̂)/d + (d − d̂)²/d² (0 < d < d̂).
inline double distance_barrier_second(double d, double d_hat) {
  return barrier_second(d, d_hat);
}

// --- PSD projection ------------------------------------------------------------------------------

/// The nearest (Frobenius) positive semi-definite matrix to the symmetric part of A: A = V Λ Vᵀ
/// (Eigen's SelfAdjointEigenSolver), returns V max(Λ, 0) Vᵀ, symmetrised. A matrix whose
/// eigenvalues are all ≥ 0 is returned unchanged. N × N → N × N.
template <int N>
Eigen::Matrix<double, N, N> project_psd(const Eigen::Matrix<double, N, N>& A) {
  using Matrix = Eigen::Matrix<double, N, N>;
  const Matrix sym = 0.5 * (A + A.transpose());
  const Eigen::SelfAdjointEigenSolver<Matrix> eigen(sym);
  if (eigen.info() != Eigen::Success) return Matrix::Zero(sym.rows(), sym.cols());
  if (eigen.eigenvalues().minCoeff() >= 0.0) return A;
  const Matrix V = eigen.eigenvectors();
  const Matrix projected = V * eigen.eigenvalues().cwiseMax(0.0).asDiagonal() * V.transpose();
  return 0.5 * (projected + projected.transpose());
}

// --- conservative continuous collision detection (additive CCD)
// -----------------------------------

/// The iteration bound of the additive CCD loops; at the bound the conservative t so far is
/// returned.
constexpr long kCcdMaxIterations = 1000000;

/// Additive CCD for linear trajectories x(t) = x + t dx of the point p and the triangle's corners,
/// t in [0, t_max]. With d0 the distance at t = 0 and 0 ≤ eta < 1, returns t in [0, t_max] with
///   d(x(t′)) ≥ eta·d0 for every t′ in [0, t]   (so no contact on [0, t] when d0 > 0),
/// up to the rounding of the distance evaluations. t = t_max when that bound covers the whole
/// interval (no motion, separating motion, a pass far enough away). Otherwise t is one where the
/// remaining gap d(t) − eta·d0 has shrunk to at most 1% of the allowed approach (1 − eta)·d0 (so
/// t is close to the first time the distance reaches eta·d0 when the approach is steady), or
/// the t reached after kCcdMaxIterations steps. d0 = 0 returns 0.
///
/// The algorithm (Li, Kaufman, Jiang 2021, Alg. 1, with the gap as the stopping rule): subtract the
/// mean displacement (the distance is invariant under a common translation); the distance can
/// shrink no faster than l_p = |dp| + max_i |dti| (the largest relative speed of the point and a
/// point of the triangle); so from a time t with distance d it stays ≥ eta·d0 until
/// t + (d − eta·d0)/l_p: step there, measure the distance again, repeat.
double point_triangle_ccd(const Eigen::Vector3d& p, const Eigen::Vector3d& t0,
                          const Eigen::Vector3d& t1, const Eigen::Vector3d& t2,
                          const Eigen::Vector3d& dp, const Eigen::Vector3d& dt0,
                          const Eigen::Vector3d& dt1, const Eigen::Vector3d& dt2,
                          double t_max = 1.0, double eta = 0.1);

/// The same for the segments (ea0, ea1) and (eb0, eb1), with l_p = max(|dea0|, |dea1|) +
/// max(|deb0|, |deb1|) after the mean displacement is subtracted.
double edge_edge_ccd(const Eigen::Vector3d& ea0, const Eigen::Vector3d& ea1,
                     const Eigen::Vector3d& eb0, const Eigen::Vector3d& eb1,
                     const Eigen::Vector3d& dea0, const Eigen::Vector3d& dea1,
                     const Eigen::Vector3d& deb0, const Eigen::Vector3d& deb1, double t_max = 1.0,
                     double eta = 0.1);

/// The same guarantee, exactly, for the point p moving by t dp and the static plane through o with
/// unit normal n: with s(t) = n·(p + t dp − o) and d0 = |s(0)|, returns the first t at which
/// |s(t)| = eta·d0, i.e. (1 − eta) d0 / v with the approach speed v = −sign(s(0)) n·dp, or t_max
/// when v ≤ 0 or that time is past t_max; d0 = 0 returns 0.
double point_plane_ccd(const Eigen::Vector3d& p, const Eigen::Vector3d& dp,
                       const Eigen::Vector3d& o, const Eigen::Vector3d& n, double t_max = 1.0,
                       double eta = 0.1);

}  // namespace balloon::detail
