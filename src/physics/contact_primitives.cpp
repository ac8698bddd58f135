#include "physics/contact_primitives.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace balloon::detail {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
/// ∂(a 3-vector)/∂(the 12 stacked coordinates).
using Jacobian = Eigen::Matrix<double, 3, 12>;

constexpr double kInfinity = std::numeric_limits<double>::infinity();
/// sin² of the angle below which two edges count as parallel (no LineLine) and a triangle as
/// degenerate (no Face): |a × b|² ≤ kParallel |a|² |b|².
constexpr double kParallel = 1e-20;
/// The additive CCD stops once the remaining gap is this fraction of the allowed approach.
constexpr double kCcdStopFraction = 0.01;

// --- overflow-free arithmetic for the barrier --------------------------------------------------

/// x / y for y > 0, saturated to ±∞ beyond 1e300 in magnitude (no overflow raised).
double bounded_quotient(double x, double y) {
  if (y < 1.0 && std::abs(x) > y * 1e300) return std::copysign(kInfinity, x);
  return x / y;
}

/// x y, saturated to ±∞ beyond 1e300 in magnitude (no overflow raised).
double bounded_product(double x, double y) {
  if (std::abs(x) > 1.0 && std::abs(y) > 1e300 / std::abs(x)) {
    return std::copysign(kInfinity, x) * std::copysign(1.0, y);
  }
  return x * y;
}

/// ln(s/ŝ) for 0 < s < ŝ without forming a ratio that may underflow to 0: log1p((s − ŝ)/ŝ) near
/// ŝ (accurate there), ln s − ln ŝ far below it.
double log_ratio(double s, double s_hat) {
  if (s > 0.5 * s_hat) return std::log1p((s - s_hat) / s_hat);
  return std::log(s) - std::log(s_hat);
}

// --- the smooth distance formulas on 12 stacked coordinates -------------------------------------

/// [v]×, the matrix with [v]× w = v × w.
Matrix3d cross_matrix(const Vector3d& v) {
  Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

/// Aᵀ B (12 × 12) for two 3 × 12 matrices, coefficient by coefficient: Eigen's default product
/// would take its general (blocked, OpenMP-aware) path for these sizes, several times slower.
Matrix12d transpose_times(const Jacobian& A, const Jacobian& B) {
  return A.transpose().lazyProduct(B);
}

/// D with D x = x_i − x_j (x the stacked coordinates, i and j point slots 0..3).
Jacobian difference(int i, int j) {
  Jacobian d = Jacobian::Zero();
  d.block<3, 3>(0, 3 * i).setIdentity();
  d.block<3, 3>(0, 3 * j) -= Matrix3d::Identity();
  return d;
}

/// n = u × v with u = U x and v = V x (U, V differences), and its Jacobian
///   J = ∂n/∂x = [u]× V − [v]× U   (dn = du × v + u × dv).
struct CrossProduct {
  Jacobian U, V, J;
  Vector3d n;
};

CrossProduct cross_of(const Vector12d& x, const Jacobian& U, const Jacobian& V) {
  const Vector3d u = U * x, v = V * x;
  return {U, V, cross_matrix(u) * V - cross_matrix(v) * U, u.cross(v)};
}

/// ∂²(w·n)/∂x² with w held fixed: w·(du₁ × dv₂ + du₂ × dv₁) = dx₁ᵀ (M + Mᵀ) dx₂, M = Vᵀ [w]× U.
Matrix12d cross_hessian(const CrossProduct& c, const Vector3d& w) {
  const Eigen::Matrix<double, 3, 12> WU = cross_matrix(w) * c.U;
  const Matrix12d m = transpose_times(c.V, WU);
  return m + m.transpose();
}

/// f = A / B from A, B and their derivatives:
///   ∇f = (∇A − f ∇B)/B,   ∇²f = (∇²A − ∇f ∇Bᵀ − ∇B ∇fᵀ − f ∇²B)/B.
void quotient(double A, const Vector12d& gA, const Matrix12d* HA, double B, const Vector12d& gB,
              const Matrix12d* HB, double& f, Vector12d& g, Matrix12d* H) {
  f = A / B;
  g = (gA - f * gB) / B;
  if (H) *H = (*HA - g * gB.transpose() - gB * g.transpose() - f * *HB) / B;
}

/// Point–point |x_i − x_j|²: ∇ = 2 Dᵀ r, ∇² = 2 Dᵀ D with r = D x.
void point_point(const Vector12d& x, int i, int j, double& f, Vector12d& g, Matrix12d* H) {
  const Jacobian D = difference(i, j);
  const Vector3d r = D * x;
  f = r.squaredNorm();
  g = 2.0 * D.transpose() * r;
  if (H) *H = 2.0 * transpose_times(D, D);
}

/// Point–line |(a − p) × (b − p)|² / |b − a|² for the point in slot ip and the line through
/// slots ia, ib. Numerator N = |n|²: ∇N = 2 Jᵀ n, ∇²N = 2 Jᵀ J + 2 ∂²(n·n)/∂x²|n fixed;
/// denominator E = |e|², e = b − a: ∇E = 2 Dᵀ e, ∇²E = 2 Dᵀ D.
void point_line(const Vector12d& x, int ip, int ia, int ib, double& f, Vector12d& g, Matrix12d* H) {
  const CrossProduct c = cross_of(x, difference(ia, ip), difference(ib, ip));
  const Jacobian D = difference(ib, ia);
  const Vector3d e = D * x;
  const Vector12d gN = 2.0 * c.J.transpose() * c.n, gE = 2.0 * D.transpose() * e;
  Matrix12d HN, HE;
  if (H) {
    HN = 2.0 * transpose_times(c.J, c.J) + 2.0 * cross_hessian(c, c.n);
    HE = 2.0 * transpose_times(D, D);
  }
  quotient(c.n.squaredNorm(), gN, &HN, e.squaredNorm(), gE, &HE, f, g, H);
}

/// (q·n)² / |n|² with q = Q x and n = U x × V x: the point–plane (q = p − t0, n the triangle's
/// normal) and line–line (q = eb0 − ea0, n = ea × eb) distances. With the triple product
/// τ = q·n: ∇τ = Qᵀ n + Jᵀ q, ∇²τ = Qᵀ J + Jᵀ Q + ∂²(q·n)/∂x²|q fixed; A = τ², ∇A = 2τ ∇τ,
/// ∇²A = 2 ∇τ ∇τᵀ + 2τ ∇²τ; B = |n|² as in point_line.
void triple_over_cross(const Vector12d& x, const Jacobian& Q, const Jacobian& U, const Jacobian& V,
                       double& f, Vector12d& g, Matrix12d* H) {
  const CrossProduct c = cross_of(x, U, V);
  const Vector3d q = Q * x;
  const double tau = q.dot(c.n);
  const Vector12d g_tau = Q.transpose() * c.n + c.J.transpose() * q;
  const Vector12d gA = 2.0 * tau * g_tau, gB = 2.0 * c.J.transpose() * c.n;
  Matrix12d HA, HB;
  if (H) {
    const Matrix12d QtJ = transpose_times(Q, c.J);
    const Matrix12d H_tau = QtJ + QtJ.transpose() + cross_hessian(c, q);
    HA = 2.0 * g_tau * g_tau.transpose() + 2.0 * tau * H_tau;
    HB = 2.0 * transpose_times(c.J, c.J) + 2.0 * cross_hessian(c, c.n);
  }
  quotient(tau * tau, gA, &HA, c.n.squaredNorm(), gB, &HB, f, g, H);
}

Vector12d stack(const Vector3d& a, const Vector3d& b, const Vector3d& c, const Vector3d& d) {
  Vector12d x;
  x << a, b, c, d;
  return x;
}

// --- closest features ---------------------------------------------------------------------------

/// Where on the segment (a, b) the closest point to p lies: at a, at b, or inside at a + s(b − a).
enum class SegmentFeature { A, B, Inside };
struct SegmentClosest {
  SegmentFeature feature;
  double s;
};

/// The foot's parameter s = (p − a)·e/|e|², e = b − a, compared without dividing (s ≤ 0 → a,
/// s ≥ 1 → b); a zero-length segment is its point a.
SegmentClosest point_segment_closest(const Vector3d& p, const Vector3d& a, const Vector3d& b) {
  const Vector3d e = b - a;
  const double ee = e.squaredNorm(), num = (p - a).dot(e);
  if (!(ee > 0) || num <= 0) return {SegmentFeature::A, 0.0};
  if (num >= ee) return {SegmentFeature::B, 1.0};
  return {SegmentFeature::Inside, num / ee};
}

/// The squared distance by the formula of the feature: |p − a|², |p − b|² or
/// |(a − p) × (b − p)|² / |b − a|².
double point_segment_distance2(const Vector3d& p, const Vector3d& a, const Vector3d& b,
                               SegmentFeature feature) {
  switch (feature) {
    case SegmentFeature::A:
      return (p - a).squaredNorm();
    case SegmentFeature::B:
      return (p - b).squaredNorm();
    case SegmentFeature::Inside:
      break;
  }
  return (a - p).cross(b - p).squaredNorm() / (b - a).squaredNorm();
}

/// True when |a × b|² ≤ kParallel |a|² |b|² (also when a or b is zero).
bool nearly_parallel(const Vector3d& a, const Vector3d& b, double cross2) {
  return !(cross2 > kParallel * a.squaredNorm() * b.squaredNorm());
}

// --- additive CCD
// ----------------------------------------------------------------------------------

using Points = std::array<Vector3d, 4>;

/// The loop of point_triangle_ccd / edge_edge_ccd: x(t) = x + t dx (dx with the mean removed),
/// l_p the bound on the rate at which the distance shrinks, distance2 the pair's d².
template <class Distance2>
double additive_ccd(const Points& x, const Points& dx, double l_p, const Distance2& distance2,
                    double t_max, double eta) {
  if (!(t_max > 0)) return 0.0;
  eta = std::clamp(eta, 0.0, 1.0);
  const double d0 = std::sqrt(distance2(x));
  if (!(d0 > 0)) return 0.0;
  if (!(l_p > 0)) return t_max;
  const double floor = eta * d0;
  const double stop_gap = kCcdStopFraction * (d0 - floor);
  double t = 0.0, d = d0;
  Points xt;
  for (long iteration = 0; iteration < kCcdMaxIterations; ++iteration) {
    // From t the distance is ≥ d − l_p τ ≥ floor for τ ≤ gap / l_p.
    const double gap = d - floor;
    if (gap >= (t_max - t) * l_p) return t_max;  // covers the rest of [t, t_max]
    if (gap <= stop_gap) return t;
    t += gap / l_p;  // < t_max by the test above
    for (std::size_t i = 0; i < 4; ++i) xt[i] = x[i] + t * dx[i];
    d = std::sqrt(distance2(xt));
  }
  return t;
}

/// Removes the mean of the four displacements (a common translation leaves the distance alone).
void subtract_mean(Points& dx) {
  const Vector3d mean = 0.25 * (dx[0] + dx[1] + dx[2] + dx[3]);
  for (Vector3d& d : dx) d -= mean;
}

}  // namespace

// --- point–triangle ------------------------------------------------------------------------------

PointTriangleClosest point_triangle_closest(const Vector3d& p, const Vector3d& t0,
                                            const Vector3d& t1, const Vector3d& t2) {
  const Vector3d e1 = t1 - t0, e2 = t2 - t0, q = p - t0;
  const Vector3d n = e1.cross(e2);
  const double nn = n.squaredNorm();
  if (!nearly_parallel(e1, e2, nn)) {
    // The projection's barycentric coordinates: w1 = n·(q × e2)/|n|², w2 = n·(e1 × q)/|n|².
    const double w1 = n.dot(q.cross(e2)) / nn, w2 = n.dot(e1.cross(q)) / nn;
    if (w1 >= 0 && w2 >= 0 && w1 + w2 <= 1) {
      return {PointTriangleType::Face, Vector3d(1.0 - w1 - w2, w1, w2)};
    }
  }
  // The closest of the three edges (ties keep the first).
  const std::array<SegmentClosest, 3> on = {point_segment_closest(p, t0, t1),
                                            point_segment_closest(p, t1, t2),
                                            point_segment_closest(p, t2, t0)};
  const std::array<double, 3> d2 = {point_segment_distance2(p, t0, t1, on[0].feature),
                                    point_segment_distance2(p, t1, t2, on[1].feature),
                                    point_segment_distance2(p, t2, t0, on[2].feature)};
  const std::size_t k = d2[0] <= d2[1] ? (d2[0] <= d2[2] ? 0 : 2) : (d2[1] <= d2[2] ? 1 : 2);
  // Edge k runs from corner k to corner (k + 1) mod 3.
  const std::size_t a = k, b = (k + 1) % 3;
  Vector3d w = Vector3d::Zero();
  const double s = on[k].s;
  w[static_cast<Eigen::Index>(a)] = 1.0 - s;
  w[static_cast<Eigen::Index>(b)] += s;
  static constexpr PointTriangleType kVertex[3] = {
      PointTriangleType::Vertex0, PointTriangleType::Vertex1, PointTriangleType::Vertex2};
  static constexpr PointTriangleType kEdge[3] = {
      PointTriangleType::Edge01, PointTriangleType::Edge12, PointTriangleType::Edge20};
  switch (on[k].feature) {
    case SegmentFeature::A:
      return {kVertex[a], w};
    case SegmentFeature::B:
      return {kVertex[b], w};
    case SegmentFeature::Inside:
      break;
  }
  return {kEdge[k], w};
}

double point_triangle_distance2(const Vector3d& p, const Vector3d& t0, const Vector3d& t1,
                                const Vector3d& t2) {
  switch (point_triangle_closest(p, t0, t1, t2).type) {
    case PointTriangleType::Vertex0:
      return (p - t0).squaredNorm();
    case PointTriangleType::Vertex1:
      return (p - t1).squaredNorm();
    case PointTriangleType::Vertex2:
      return (p - t2).squaredNorm();
    case PointTriangleType::Edge01:
      return point_segment_distance2(p, t0, t1, SegmentFeature::Inside);
    case PointTriangleType::Edge12:
      return point_segment_distance2(p, t1, t2, SegmentFeature::Inside);
    case PointTriangleType::Edge20:
      return point_segment_distance2(p, t2, t0, SegmentFeature::Inside);
    case PointTriangleType::Face:
      break;
  }
  const Vector3d n = (t1 - t0).cross(t2 - t0);
  const double h = (p - t0).dot(n);
  return h * h / n.squaredNorm();
}

void point_triangle_distance2_derivatives(const Vector3d& p, const Vector3d& t0, const Vector3d& t1,
                                          const Vector3d& t2, double& d2, Vector12d& grad,
                                          Matrix12d* hess) {
  const Vector12d x = stack(p, t0, t1, t2);  // slots: p 0, t0 1, t1 2, t2 3
  switch (point_triangle_closest(p, t0, t1, t2).type) {
    case PointTriangleType::Vertex0:
      return point_point(x, 0, 1, d2, grad, hess);
    case PointTriangleType::Vertex1:
      return point_point(x, 0, 2, d2, grad, hess);
    case PointTriangleType::Vertex2:
      return point_point(x, 0, 3, d2, grad, hess);
    case PointTriangleType::Edge01:
      return point_line(x, 0, 1, 2, d2, grad, hess);
    case PointTriangleType::Edge12:
      return point_line(x, 0, 2, 3, d2, grad, hess);
    case PointTriangleType::Edge20:
      return point_line(x, 0, 3, 1, d2, grad, hess);
    case PointTriangleType::Face:
      break;
  }
  triple_over_cross(x, difference(0, 1), difference(2, 1), difference(3, 1), d2, grad, hess);
}

// --- edge–edge -----------------------------------------------------------------------------------

EdgeEdgeClosest edge_edge_closest(const Vector3d& ea0, const Vector3d& ea1, const Vector3d& eb0,
                                  const Vector3d& eb1) {
  const Vector3d u = ea1 - ea0, v = eb1 - eb0, w = ea0 - eb0;
  const double D = u.cross(v).squaredNorm();  // = |u|²|v|² − (u·v)²
  if (!nearly_parallel(u, v, D)) {
    // The lines' closest points ea0 + sa u, eb0 + sb v: sa = (b e − c d)/D, sb = (a e − b d)/D
    // with a = u·u, b = u·v, c = v·v, d = u·w, e = v·w; inside both segments → LineLine.
    const double a = u.squaredNorm(), b = u.dot(v), c = v.squaredNorm(), d = u.dot(w), e = v.dot(w);
    const double sa_num = b * e - c * d, sb_num = a * e - b * d;
    if (sa_num > 0 && sa_num < D && sb_num > 0 && sb_num < D) {
      return {EdgeEdgeType::LineLine, sa_num / D, sb_num / D};
    }
  }
  // The four endpoint-to-segment pairs (ties keep the first).
  const std::array<SegmentClosest, 4> on = {
      point_segment_closest(ea0, eb0, eb1), point_segment_closest(ea1, eb0, eb1),
      point_segment_closest(eb0, ea0, ea1), point_segment_closest(eb1, ea0, ea1)};
  const std::array<double, 4> d2 = {point_segment_distance2(ea0, eb0, eb1, on[0].feature),
                                    point_segment_distance2(ea1, eb0, eb1, on[1].feature),
                                    point_segment_distance2(eb0, ea0, ea1, on[2].feature),
                                    point_segment_distance2(eb1, ea0, ea1, on[3].feature)};
  std::size_t k = 0;
  for (std::size_t i = 1; i < 4; ++i) {
    if (d2[i] < d2[k]) k = i;
  }
  const double s = on[k].s;
  const SegmentFeature f = on[k].feature;
  switch (k) {
    case 0:  // ea0 against eb
      if (f == SegmentFeature::Inside) return {EdgeEdgeType::A0EdgeB, 0.0, s};
      return {f == SegmentFeature::A ? EdgeEdgeType::A0B0 : EdgeEdgeType::A0B1, 0.0, s};
    case 1:  // ea1 against eb
      if (f == SegmentFeature::Inside) return {EdgeEdgeType::A1EdgeB, 1.0, s};
      return {f == SegmentFeature::A ? EdgeEdgeType::A1B0 : EdgeEdgeType::A1B1, 1.0, s};
    case 2:  // eb0 against ea
      if (f == SegmentFeature::Inside) return {EdgeEdgeType::EdgeAB0, s, 0.0};
      return {f == SegmentFeature::A ? EdgeEdgeType::A0B0 : EdgeEdgeType::A1B0, s, 0.0};
    default:  // eb1 against ea
      if (f == SegmentFeature::Inside) return {EdgeEdgeType::EdgeAB1, s, 1.0};
      return {f == SegmentFeature::A ? EdgeEdgeType::A0B1 : EdgeEdgeType::A1B1, s, 1.0};
  }
}

double edge_edge_distance2(const Vector3d& ea0, const Vector3d& ea1, const Vector3d& eb0,
                           const Vector3d& eb1) {
  switch (edge_edge_closest(ea0, ea1, eb0, eb1).type) {
    case EdgeEdgeType::A0B0:
      return (ea0 - eb0).squaredNorm();
    case EdgeEdgeType::A0B1:
      return (ea0 - eb1).squaredNorm();
    case EdgeEdgeType::A1B0:
      return (ea1 - eb0).squaredNorm();
    case EdgeEdgeType::A1B1:
      return (ea1 - eb1).squaredNorm();
    case EdgeEdgeType::A0EdgeB:
      return point_segment_distance2(ea0, eb0, eb1, SegmentFeature::Inside);
    case EdgeEdgeType::A1EdgeB:
      return point_segment_distance2(ea1, eb0, eb1, SegmentFeature::Inside);
    case EdgeEdgeType::EdgeAB0:
      return point_segment_distance2(eb0, ea0, ea1, SegmentFeature::Inside);
    case EdgeEdgeType::EdgeAB1:
      return point_segment_distance2(eb1, ea0, ea1, SegmentFeature::Inside);
    case EdgeEdgeType::LineLine:
      break;
  }
  const Vector3d n = (ea1 - ea0).cross(eb1 - eb0);
  const double h = (eb0 - ea0).dot(n);
  return h * h / n.squaredNorm();
}

void edge_edge_distance2_derivatives(const Vector3d& ea0, const Vector3d& ea1, const Vector3d& eb0,
                                     const Vector3d& eb1, double& d2, Vector12d& grad,
                                     Matrix12d* hess) {
  const Vector12d x = stack(ea0, ea1, eb0, eb1);  // slots: ea0 0, ea1 1, eb0 2, eb1 3
  switch (edge_edge_closest(ea0, ea1, eb0, eb1).type) {
    case EdgeEdgeType::A0B0:
      return point_point(x, 0, 2, d2, grad, hess);
    case EdgeEdgeType::A0B1:
      return point_point(x, 0, 3, d2, grad, hess);
    case EdgeEdgeType::A1B0:
      return point_point(x, 1, 2, d2, grad, hess);
    case EdgeEdgeType::A1B1:
      return point_point(x, 1, 3, d2, grad, hess);
    case EdgeEdgeType::A0EdgeB:
      return point_line(x, 0, 2, 3, d2, grad, hess);
    case EdgeEdgeType::A1EdgeB:
      return point_line(x, 1, 2, 3, d2, grad, hess);
    case EdgeEdgeType::EdgeAB0:
      return point_line(x, 2, 0, 1, d2, grad, hess);
    case EdgeEdgeType::EdgeAB1:
      return point_line(x, 3, 0, 1, d2, grad, hess);
    case EdgeEdgeType::LineLine:
      break;
  }
  triple_over_cross(x, difference(2, 0), difference(1, 0), difference(3, 2), d2, grad, hess);
}

// --- the edge–edge mollifier ---------------------------------------------------------------------

double edge_edge_mollifier_threshold(const Vector3d& ea0_rest, const Vector3d& ea1_rest,
                                     const Vector3d& eb0_rest, const Vector3d& eb1_rest) {
  return 1e-3 * (ea0_rest - ea1_rest).squaredNorm() * (eb0_rest - eb1_rest).squaredNorm();
}

double edge_edge_cross2(const Vector3d& ea0, const Vector3d& ea1, const Vector3d& eb0,
                        const Vector3d& eb1) {
  return (ea1 - ea0).cross(eb1 - eb0).squaredNorm();
}

double mollifier(double c, double eps_x) {
  if (!(c < eps_x)) return 1.0;
  const double r = c / eps_x;
  return (2.0 - r) * r;  // −c²/ε² + 2c/ε
}

double mollifier_first(double c, double eps_x) {
  if (!(c < eps_x)) return 0.0;
  return 2.0 * (eps_x - c) / (eps_x * eps_x);  // 2/ε − 2c/ε²
}

double mollifier_second(double c, double eps_x) {
  if (!(c < eps_x)) return 0.0;
  return -2.0 / (eps_x * eps_x);
}

double edge_edge_mollifier(const Vector3d& ea0, const Vector3d& ea1, const Vector3d& eb0,
                           const Vector3d& eb1, double eps_x) {
  return mollifier(edge_edge_cross2(ea0, ea1, eb0, eb1), eps_x);
}

void edge_edge_mollifier_derivatives(const Vector3d& ea0, const Vector3d& ea1, const Vector3d& eb0,
                                     const Vector3d& eb1, double eps_x, double& m, Vector12d& grad,
                                     Matrix12d* hess) {
  const Vector12d x = stack(ea0, ea1, eb0, eb1);
  const CrossProduct c = cross_of(x, difference(1, 0), difference(3, 2));
  const double cross2 = c.n.squaredNorm();
  m = mollifier(cross2, eps_x);
  if (!(cross2 < eps_x)) {
    grad.setZero();
    if (hess) hess->setZero();
    return;
  }
  // c = |n|²: ∇c = 2 Jᵀ n, ∇²c = 2 Jᵀ J + 2 ∂²(n·n)/∂x²|n fixed.
  const Vector12d g_c = 2.0 * c.J.transpose() * c.n;
  const double m1 = mollifier_first(cross2, eps_x);
  grad = m1 * g_c;
  if (hess) {
    const Matrix12d H_c = 2.0 * transpose_times(c.J, c.J) + 2.0 * cross_hessian(c, c.n);
    *hess = mollifier_second(cross2, eps_x) * g_c * g_c.transpose() + m1 * H_c;
  }
}

// --- the barrier ---------------------------------------------------------------------------------

double barrier(double s, double s_hat) {
  if (!(s > 0)) return kInfinity;
  if (s >= s_hat) return 0.0;
  const double d = s - s_hat;
  return -d * d * log_ratio(s, s_hat);
}

double barrier_first(double s, double s_hat) {
  if (!(s > 0)) return -kInfinity;
  if (s >= s_hat) return 0.0;
  const double d = s - s_hat;
  const double r = bounded_quotient(d, s);  // (s − ŝ)/s
  return -2.0 * d * log_ratio(s, s_hat) - bounded_product(d, r);
}

double barrier_second(double s, double s_hat) {
  if (!(s > 0)) return kInfinity;
  if (s >= s_hat) return 0.0;
  const double d = s - s_hat;
  const double r = bounded_quotient(d, s);  // (s − ŝ)/s, in (−∞, 0)
  return -2.0 * log_ratio(s, s_hat) - 4.0 * r + bounded_product(r, r);
}

// --- additive CCD
// ----------------------------------------------------------------------------------

double point_triangle_ccd(const Vector3d& p, const Vector3d& t0, const Vector3d& t1,
                          const Vector3d& t2, const Vector3d& dp, const Vector3d& dt0,
                          const Vector3d& dt1, const Vector3d& dt2, double t_max, double eta) {
  Points dx = {dp, dt0, dt1, dt2};
  subtract_mean(dx);
  const double l_p =
      dx[0].norm() +
      std::sqrt(std::max({dx[1].squaredNorm(), dx[2].squaredNorm(), dx[3].squaredNorm()}));
  const auto distance2 = [](const Points& x) {
    return point_triangle_distance2(x[0], x[1], x[2], x[3]);
  };
  return additive_ccd({p, t0, t1, t2}, dx, l_p, distance2, t_max, eta);
}

double edge_edge_ccd(const Vector3d& ea0, const Vector3d& ea1, const Vector3d& eb0,
                     const Vector3d& eb1, const Vector3d& dea0, const Vector3d& dea1,
                     const Vector3d& deb0, const Vector3d& deb1, double t_max, double eta) {
  Points dx = {dea0, dea1, deb0, deb1};
  subtract_mean(dx);
  const double l_p = std::sqrt(std::max(dx[0].squaredNorm(), dx[1].squaredNorm())) +
                     std::sqrt(std::max(dx[2].squaredNorm(), dx[3].squaredNorm()));
  const auto distance2 = [](const Points& x) {
    return edge_edge_distance2(x[0], x[1], x[2], x[3]);
  };
  return additive_ccd({ea0, ea1, eb0, eb1}, dx, l_p, distance2, t_max, eta);
}

double point_plane_ccd(const Vector3d& p, const Vector3d& dp, const Vector3d& o, const Vector3d& n,
                       double t_max, double eta) {
  if (!(t_max > 0)) return 0.0;
  eta = std::clamp(eta, 0.0, 1.0);
  const double s0 = point_plane_signed_distance(p, o, n);
  const double d0 = std::abs(s0);
  if (!(d0 > 0)) return 0.0;
  const double v = -std::copysign(1.0, s0) * n.dot(dp);  // the approach speed
  const double allowed = (1.0 - eta) * d0;
  if (!(v > 0) || allowed >= v * t_max) return t_max;
  return allowed / v;
}

}  // namespace balloon::detail
