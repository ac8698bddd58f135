// The IPC contact kernels (physics/contact_primitives.hpp) against independent truth: distances
// against a brute-force minimisation over the triangle or the pair of segments (a dense grid
// refined by zooming in), gradients and Hessians against central finite differences on every
// distance type, the barrier and the mollifier against finite differences and their limits, the
// PSD projection against its definition, and the additive CCD against the exact distance sampled
// finely along each trajectory (random ones, ones constructed to collide, and the special cases).
#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <map>
#include <random>

#include "physics/contact_primitives.hpp"

using namespace balloon::detail;
using Eigen::Vector3d;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Vector3d random_point(std::mt19937& rng, double scale = 1.0) {
  std::uniform_real_distribution<double> u(-scale, scale);
  const double x = u(rng), y = u(rng), z = u(rng);
  return {x, y, z};
}

double uniform(std::mt19937& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

/// The smallest corner angle's sine of the triangle, a quality measure (1 for none degenerate).
double min_sine(const Vector3d& a, const Vector3d& b, const Vector3d& c) {
  const std::array<Vector3d, 3> v = {a, b, c};
  double s = 1.0;
  for (int i = 0; i < 3; ++i) {
    const Vector3d e1 = v[(i + 1) % 3] - v[i], e2 = v[(i + 2) % 3] - v[i];
    s = std::min(s, e1.cross(e2).norm() / (e1.norm() * e2.norm()));
  }
  return s;
}

/// min f(u, v) over the parameters where `inside` holds, by brute force: a 64 × 64 grid, then 50
/// levels each searching ±8 steps around the best point with half the previous step. Every value
/// is f at a point of the domain, so the result is an upper bound of the minimum (up to the
/// rounding of f); for these convex quadratics it converges to it.
template <class F, class Inside>
double brute_minimum(const F& f, const Inside& inside) {
  double best = kInf, bu = 0, bv = 0;
  const int n = 64;
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j <= n; ++j) {
      const double u = double(i) / n, v = double(j) / n;
      if (!inside(u, v)) continue;
      const double value = f(u, v);
      if (value < best) best = value, bu = u, bv = v;
    }
  }
  double h = 1.0 / n;
  for (int level = 0; level < 50; ++level) {
    h *= 0.5;
    const double cu = bu, cv = bv;
    for (int i = -8; i <= 8; ++i) {
      for (int j = -8; j <= 8; ++j) {
        const double u = cu + i * h, v = cv + j * h;
        if (!inside(u, v)) continue;
        const double value = f(u, v);
        if (value < best) best = value, bu = u, bv = v;
      }
    }
  }
  return best;
}

double brute_point_triangle(const Vector3d& p, const Vector3d& t0, const Vector3d& t1,
                            const Vector3d& t2) {
  return brute_minimum(
      [&](double u, double v) { return (t0 + u * (t1 - t0) + v * (t2 - t0) - p).squaredNorm(); },
      [](double u, double v) { return u >= 0 && v >= 0 && u + v <= 1; });
}

double brute_edge_edge(const Vector3d& a0, const Vector3d& a1, const Vector3d& b0,
                       const Vector3d& b1) {
  return brute_minimum(
      [&](double u, double v) { return (a0 + u * (a1 - a0) - b0 - v * (b1 - b0)).squaredNorm(); },
      [](double u, double v) { return u >= 0 && u <= 1 && v >= 0 && v <= 1; });
}

/// The exact value `exact` against the brute-force upper bound `brute`: brute ≥ exact − rounding
/// and brute ≤ exact (1 + 1e-9) + rounding.
void check_against_brute(double exact, double brute, double scale2) {
  const double rounding = 1e-14 * scale2;
  CHECK(brute >= exact - rounding);
  CHECK(brute <= exact * (1 + 1e-9) + rounding);
}

using Points = std::array<Vector3d, 4>;

Vector12d stack(const Points& x) {
  Vector12d s;
  s << x[0], x[1], x[2], x[3];
  return s;
}

Points unstack(const Vector12d& s) {
  return {s.segment<3>(0), s.segment<3>(3), s.segment<3>(6), s.segment<3>(9)};
}

/// Central differences of a scalar function F(Points) and of a gradient G(Points) (12), with step
/// h, against the analytic gradient and Hessian: relative errors (norm-wise).
struct FdErrors {
  double grad = 0, hess = 0;
};

template <class F, class G>
FdErrors fd_errors(const Points& x, const F& f, const G& gradient, const Vector12d& grad,
                   const Matrix12d& hess, double h) {
  const Vector12d s = stack(x);
  Vector12d fd_grad;
  Matrix12d fd_hess;
  for (int i = 0; i < 12; ++i) {
    Vector12d plus = s, minus = s;
    plus[i] += h;
    minus[i] -= h;
    fd_grad[i] = (f(unstack(plus)) - f(unstack(minus))) / (2 * h);
    fd_hess.col(i) = (gradient(unstack(plus)) - gradient(unstack(minus))) / (2 * h);
  }
  return {(fd_grad - grad).norm() / std::max(grad.norm(), 1e-300),
          (fd_hess - hess).norm() / std::max(hess.norm(), 1e-300)};
}

/// True when every coordinate perturbed by ±h keeps the type `type(x)`.
template <class Type>
bool type_stable(const Points& x, const Type& type, double h) {
  const auto t = type(x);
  const Vector12d s = stack(x);
  for (int i = 0; i < 12; ++i) {
    for (const double sign : {-1.0, 1.0}) {
      Vector12d y = s;
      y[i] += sign * h;
      if (type(unstack(y)) != t) return false;
    }
  }
  return true;
}

/// A random triangle of corners in [−1, 1]³ with no corner angle below asin(0.2).
std::array<Vector3d, 3> random_triangle(std::mt19937& rng) {
  while (true) {
    const Vector3d a = random_point(rng), b = random_point(rng), c = random_point(rng);
    if (min_sine(a, b, c) > 0.2) return {a, b, c};
  }
}

double pt_distance(const Points& x) {
  return std::sqrt(point_triangle_distance2(x[0], x[1], x[2], x[3]));
}
double ee_distance(const Points& x) {
  return std::sqrt(edge_edge_distance2(x[0], x[1], x[2], x[3]));
}

Points at(const Points& x, const Points& dx, double t) {
  return {x[0] + t * dx[0], x[1] + t * dx[1], x[2] + t * dx[2], x[3] + t * dx[3]};
}

/// The additive CCD guarantee, sampled: toi in [0, t_max]; the exact distance at 2001 times of
/// [0, toi] is ≥ eta d0 (up to rounding); and unless toi = t_max, the gap left at toi is at most
/// 1% of the allowed approach (1 − eta) d0 (not needlessly conservative).
template <class Distance>
void check_ccd(const Distance& distance, const Points& x, const Points& dx, double toi,
               double t_max, double eta) {
  REQUIRE(toi >= 0);
  REQUIRE(toi <= t_max);
  const double d0 = distance(x);
  double lowest = kInf;
  for (int k = 0; k <= 2000; ++k) lowest = std::min(lowest, distance(at(x, dx, toi * k / 2000)));
  CHECK(lowest >= eta * d0 - 1e-12);
  if (toi < t_max) CHECK(distance(at(x, dx, toi)) <= eta * d0 + 0.01 * (1 - eta) * d0 + 1e-12);
}

}  // namespace

// --- distances -----------------------------------------------------------------------------------

TEST_CASE("contact point-triangle distance against brute force on every type", "[contact]") {
  std::mt19937 rng(20200701);
  std::map<PointTriangleType, int> seen;
  for (int trial = 0; trial < 1500; ++trial) {
    const auto [t0, t1, t2] = random_triangle(rng);
    const Vector3d p = random_point(rng, 2.0);
    const double d2 = point_triangle_distance2(p, t0, t1, t2);
    check_against_brute(d2, brute_point_triangle(p, t0, t1, t2), 16.0);
    // The closest point: barycentric coordinates ≥ 0 summing to 1, at distance² d2.
    const PointTriangleClosest closest = point_triangle_closest(p, t0, t1, t2);
    const Vector3d& w = closest.barycentric;
    CHECK(w.minCoeff() >= 0);
    CHECK(w.sum() == Approx(1.0).margin(1e-14));
    CHECK((w[0] * t0 + w[1] * t1 + w[2] * t2 - p).squaredNorm() ==
          Approx(d2).epsilon(1e-10).margin(1e-14));
    ++seen[closest.type];
  }
  REQUIRE(seen.size() == 7);
  for (const auto& [type, count] : seen) CHECK(count >= 20);
}

TEST_CASE("contact point-triangle distance on degenerate triangles", "[contact]") {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 300; ++trial) {
    const Vector3d a = random_point(rng), b = random_point(rng), p = random_point(rng, 2.0);
    // Coincident corners, a repeated corner, three collinear corners.
    const std::array<std::array<Vector3d, 3>, 3> triangles = {
        {{a, a, a}, {a, a, b}, {a, b, a + uniform(rng, -0.5, 1.5) * (b - a)}}};
    for (const auto& t : triangles) {
      const double d2 = point_triangle_distance2(p, t[0], t[1], t[2]);
      REQUIRE(std::isfinite(d2));
      check_against_brute(d2, brute_point_triangle(p, t[0], t[1], t[2]), 16.0);
      CHECK(point_triangle_closest(p, t[0], t[1], t[2]).type != PointTriangleType::Face);
      double d2_again;
      Vector12d grad;
      Matrix12d hess;
      point_triangle_distance2_derivatives(p, t[0], t[1], t[2], d2_again, grad, &hess);
      CHECK(d2_again == Approx(d2).epsilon(1e-12).margin(1e-15));
      CHECK(grad.allFinite());
      CHECK(hess.allFinite());
    }
  }
}

TEST_CASE("contact edge-edge distance against brute force on every type", "[contact]") {
  std::mt19937 rng(20210801);
  std::map<EdgeEdgeType, int> seen;
  for (int trial = 0; trial < 3000; ++trial) {
    const Vector3d a0 = random_point(rng), a1 = random_point(rng), b0 = random_point(rng),
                   b1 = random_point(rng);
    const double d2 = edge_edge_distance2(a0, a1, b0, b1);
    check_against_brute(d2, brute_edge_edge(a0, a1, b0, b1), 4.0);
    const EdgeEdgeClosest closest = edge_edge_closest(a0, a1, b0, b1);
    CHECK(closest.sa >= 0);
    CHECK(closest.sa <= 1);
    CHECK(closest.sb >= 0);
    CHECK(closest.sb <= 1);
    CHECK((a0 + closest.sa * (a1 - a0) - b0 - closest.sb * (b1 - b0)).squaredNorm() ==
          Approx(d2).epsilon(1e-10).margin(1e-14));
    ++seen[closest.type];
  }
  REQUIRE(seen.size() == 9);
  for (const auto& [type, count] : seen) CHECK(count >= 20);
}

TEST_CASE("contact edge-edge distance on parallel and degenerate edges", "[contact]") {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 300; ++trial) {
    const Vector3d a0 = random_point(rng), a1 = random_point(rng), off = random_point(rng, 0.3);
    const Vector3d dir = a1 - a0;
    const double s0 = uniform(rng, -1.5, 1.5), s1 = uniform(rng, -1.5, 1.5);
    // Exactly parallel (b along a, offset), a zero-length edge, two zero-length edges.
    const std::array<Points, 3> pairs = {
        {{a0, a1, a0 + s0 * dir + off, a0 + s1 * dir + off}, {a0, a0, off, a1}, {a0, a0, a1, a1}}};
    for (const Points& e : pairs) {
      const double d2 = edge_edge_distance2(e[0], e[1], e[2], e[3]);
      REQUIRE(std::isfinite(d2));
      check_against_brute(d2, brute_edge_edge(e[0], e[1], e[2], e[3]), 16.0);
      CHECK(edge_edge_closest(e[0], e[1], e[2], e[3]).type != EdgeEdgeType::LineLine);
      double d2_again;
      Vector12d grad;
      Matrix12d hess;
      edge_edge_distance2_derivatives(e[0], e[1], e[2], e[3], d2_again, grad, &hess);
      CHECK(d2_again == Approx(d2).epsilon(1e-12).margin(1e-15));
      CHECK(grad.allFinite());
      CHECK(hess.allFinite());
    }
  }
}

TEST_CASE("contact point-plane signed distance", "[contact]") {
  const Vector3d o(1, 2, 3), n = Vector3d(1, 2, 2) / 3.0;
  CHECK(point_plane_signed_distance(o + 0.5 * n, o, n) == Approx(0.5));
  CHECK(point_plane_signed_distance(o - 2.0 * n + Vector3d(2, -1, 0), o, n) == Approx(-2.0));
}

// --- derivatives ---------------------------------------------------------------------------------

TEST_CASE("contact point-triangle gradient and Hessian against finite differences", "[contact]") {
  std::mt19937 rng(314);
  const double h = 1e-5;
  const auto f = [](const Points& x) { return point_triangle_distance2(x[0], x[1], x[2], x[3]); };
  const auto gradient = [](const Points& x) {
    double d2;
    Vector12d g;
    point_triangle_distance2_derivatives(x[0], x[1], x[2], x[3], d2, g, nullptr);
    return g;
  };
  const auto type = [](const Points& x) {
    return point_triangle_closest(x[0], x[1], x[2], x[3]).type;
  };
  std::map<PointTriangleType, int> tested;
  for (int trial = 0; trial < 600; ++trial) {
    const auto [t0, t1, t2] = random_triangle(rng);
    const Points x = {random_point(rng, 2.0), t0, t1, t2};
    if (!type_stable(x, type, 10 * h)) continue;
    double d2;
    Vector12d grad;
    Matrix12d hess;
    point_triangle_distance2_derivatives(x[0], x[1], x[2], x[3], d2, grad, &hess);
    CHECK(d2 == Approx(f(x)).epsilon(1e-12));
    CHECK((hess - hess.transpose()).norm() <= 1e-12 * hess.norm());
    const FdErrors e = fd_errors(x, f, gradient, grad, hess, h);
    CHECK(e.grad < 1e-6);
    CHECK(e.hess < 1e-6);
    ++tested[type(x)];
  }
  REQUIRE(tested.size() == 7);
  for (const auto& [t, count] : tested) CHECK(count >= 10);
}

TEST_CASE("contact edge-edge gradient and Hessian against finite differences", "[contact]") {
  std::mt19937 rng(2718);
  const double h = 1e-5;
  const auto f = [](const Points& x) { return edge_edge_distance2(x[0], x[1], x[2], x[3]); };
  const auto gradient = [](const Points& x) {
    double d2;
    Vector12d g;
    edge_edge_distance2_derivatives(x[0], x[1], x[2], x[3], d2, g, nullptr);
    return g;
  };
  const auto type = [](const Points& x) { return edge_edge_closest(x[0], x[1], x[2], x[3]).type; };
  std::map<EdgeEdgeType, int> tested;
  for (int trial = 0; trial < 1500; ++trial) {
    const Points x = {random_point(rng), random_point(rng), random_point(rng), random_point(rng)};
    if (!type_stable(x, type, 10 * h)) continue;
    double d2;
    Vector12d grad;
    Matrix12d hess;
    edge_edge_distance2_derivatives(x[0], x[1], x[2], x[3], d2, grad, &hess);
    CHECK(d2 == Approx(f(x)).epsilon(1e-12));
    CHECK((hess - hess.transpose()).norm() <= 1e-12 * hess.norm());
    const FdErrors e = fd_errors(x, f, gradient, grad, hess, h);
    CHECK(e.grad < 1e-6);
    CHECK(e.hess < 1e-6);
    ++tested[type(x)];
  }
  REQUIRE(tested.size() == 9);
  for (const auto& [t, count] : tested) CHECK(count >= 10);
}

TEST_CASE("contact edge-edge mollifier against finite differences and its limits", "[contact]") {
  const double eps = 0.7;
  CHECK(mollifier(0.0, eps) == 0.0);
  CHECK(mollifier(eps, eps) == 1.0);
  CHECK(mollifier(2 * eps, eps) == 1.0);
  CHECK(mollifier(eps * (1 - 1e-9), eps) == Approx(1.0).margin(1e-15));
  CHECK(mollifier_first(eps, eps) == 0.0);
  CHECK(mollifier_first(eps * (1 - 1e-9), eps) == Approx(0.0).margin(1e-8));
  CHECK(mollifier_first(0.0, eps) == Approx(2 / eps));
  CHECK(mollifier_second(0.5 * eps, eps) == Approx(-2 / (eps * eps)));
  for (const double c : {0.1, 0.3, 0.6}) {
    const double hc = 1e-6;
    CHECK((mollifier(c + hc, eps) - mollifier(c - hc, eps)) / (2 * hc) ==
          Approx(mollifier_first(c, eps)).epsilon(1e-8));
    CHECK((mollifier_first(c + hc, eps) - mollifier_first(c - hc, eps)) / (2 * hc) ==
          Approx(mollifier_second(c, eps)).epsilon(1e-8));
  }

  std::mt19937 rng(1618);
  const double h = 1e-6;
  int mollified = 0;
  for (int trial = 0; trial < 300; ++trial) {
    // Rest edges of length ~1; current edges nearly parallel, so c = |ea × eb|² < ε_x mostly.
    const Points rest = {random_point(rng), random_point(rng), random_point(rng),
                         random_point(rng)};
    const double eps_x = edge_edge_mollifier_threshold(rest[0], rest[1], rest[2], rest[3]);
    CHECK(eps_x ==
          Approx(1e-3 * (rest[1] - rest[0]).squaredNorm() * (rest[3] - rest[2]).squaredNorm()));
    const Vector3d a0 = random_point(rng), dir = random_point(rng), b0 = random_point(rng);
    const Points x = {a0, a0 + dir, b0,
                      b0 + uniform(rng, 0.5, 1.5) * dir + random_point(rng, 0.03)};
    const auto f = [eps_x](const Points& y) {
      return edge_edge_mollifier(y[0], y[1], y[2], y[3], eps_x);
    };
    const auto gradient = [eps_x](const Points& y) {
      double m;
      Vector12d g;
      edge_edge_mollifier_derivatives(y[0], y[1], y[2], y[3], eps_x, m, g, nullptr);
      return g;
    };
    const double c = edge_edge_cross2(x[0], x[1], x[2], x[3]);
    if (!(c < 0.9 * eps_x)) continue;  // away from the kink at ε_x for the differences
    double m;
    Vector12d grad;
    Matrix12d hess;
    edge_edge_mollifier_derivatives(x[0], x[1], x[2], x[3], eps_x, m, grad, &hess);
    CHECK(m == Approx(f(x)).epsilon(1e-14));
    CHECK(m == Approx(mollifier(c, eps_x)).epsilon(1e-14));
    const FdErrors e = fd_errors(x, f, gradient, grad, hess, h);
    CHECK(e.grad < 1e-6);
    CHECK(e.hess < 1e-6);
    ++mollified;
  }
  CHECK(mollified >= 50);
  // Beyond ε_x: m = 1 with zero derivatives.
  double m;
  Vector12d grad;
  Matrix12d hess;
  const Vector3d o = Vector3d::Zero();
  edge_edge_mollifier_derivatives(o, Vector3d(1, 0, 0), Vector3d(0, 0, 1), Vector3d(0, 1, 1), 1e-3,
                                  m, grad, &hess);
  CHECK(m == 1.0);
  CHECK(grad.isZero(0.0));
  CHECK(hess.isZero(0.0));
}

TEST_CASE("contact mollified edge-edge barrier gradient against finite differences", "[contact]") {
  // E(x) = m(c(x)) b(d²(x)) with ∇E = b ∇m + m ∇b, ∇b = b′(d²) ∇d² (the header's product rule).
  std::mt19937 rng(42);
  const double s_hat = 0.04, h = 1e-7;
  const Points rest = {Vector3d(0, 0, 0), Vector3d(1, 0, 0), Vector3d(0, 0, 0.1),
                       Vector3d(0, 1, 0.1)};
  const double eps_x = edge_edge_mollifier_threshold(rest[0], rest[1], rest[2], rest[3]);
  const auto energy = [&](const Points& y) {
    return edge_edge_mollifier(y[0], y[1], y[2], y[3], eps_x) *
           barrier(edge_edge_distance2(y[0], y[1], y[2], y[3]), s_hat);
  };
  int tested = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Points x = {Vector3d(0, 0, 0), Vector3d(1, 0, 0),
                      Vector3d(uniform(rng, 0.1, 0.4), uniform(rng, -0.02, 0.02), 0.1),
                      Vector3d(uniform(rng, 0.6, 0.9), uniform(rng, -0.02, 0.02),
                               0.1 + uniform(rng, -0.02, 0.02))};
    double d2, m;
    Vector12d g_d2, g_m;
    edge_edge_distance2_derivatives(x[0], x[1], x[2], x[3], d2, g_d2, nullptr);
    edge_edge_mollifier_derivatives(x[0], x[1], x[2], x[3], eps_x, m, g_m, nullptr);
    if (!(d2 < s_hat) || !(m < 1)) continue;
    const Vector12d grad = barrier(d2, s_hat) * g_m + m * barrier_first(d2, s_hat) * g_d2;
    const Vector12d s = stack(x);
    Vector12d fd;
    for (int i = 0; i < 12; ++i) {
      Vector12d plus = s, minus = s;
      plus[i] += h;
      minus[i] -= h;
      fd[i] = (energy(unstack(plus)) - energy(unstack(minus))) / (2 * h);
    }
    CHECK((fd - grad).norm() <= 1e-6 * grad.norm());
    ++tested;
  }
  CHECK(tested >= 50);
}

// --- the barrier ---------------------------------------------------------------------------------

TEST_CASE("contact barrier and its derivatives against finite differences", "[contact]") {
  std::mt19937 rng(99);
  for (const double s_hat : {1e-6, 1e-2, 1.0}) {
    for (int trial = 0; trial < 200; ++trial) {
      const double s = s_hat * uniform(rng, 0.01, 0.99), h = 1e-6 * s;
      CHECK(barrier(s, s_hat) > 0);
      CHECK(barrier(s, s_hat) == Approx(-(s - s_hat) * (s - s_hat) * std::log(s / s_hat)));
      CHECK((barrier(s + h, s_hat) - barrier(s - h, s_hat)) / (2 * h) ==
            Approx(barrier_first(s, s_hat)).epsilon(1e-6));
      CHECK((barrier_first(s + h, s_hat) - barrier_first(s - h, s_hat)) / (2 * h) ==
            Approx(barrier_second(s, s_hat)).epsilon(1e-6));
      CHECK(barrier_first(s, s_hat) < 0);
      CHECK(barrier_second(s, s_hat) > 0);
    }
  }
}

TEST_CASE("contact barrier is C2 at s_hat and infinite at zero", "[contact]") {
  const double s_hat = 1e-4;
  CHECK(barrier(s_hat, s_hat) == 0.0);
  CHECK(barrier_first(s_hat, s_hat) == 0.0);
  CHECK(barrier_second(s_hat, s_hat) == 0.0);
  CHECK(barrier(2 * s_hat, s_hat) == 0.0);
  CHECK(barrier_first(2 * s_hat, s_hat) == 0.0);
  CHECK(barrier_second(2 * s_hat, s_hat) == 0.0);
  // Just below ŝ every value tends to 0: b ~ δ³, b′ ~ δ², b″ ~ δ with δ = ŝ − s.
  const double below = s_hat * (1 - 1e-6);
  CHECK(std::abs(barrier(below, s_hat)) < 1e-17 * s_hat * s_hat);
  CHECK(std::abs(barrier_first(below, s_hat)) < 1e-11 * s_hat);
  CHECK(std::abs(barrier_second(below, s_hat)) < 1e-5);
  // Towards 0 it grows without bound, like ŝ² ln(ŝ/s).
  double previous = 0;
  for (int k = 1; k <= 300; k += 10) {
    const double s = s_hat * std::pow(10.0, -k), b = barrier(s, s_hat);
    CHECK(b > previous);
    CHECK(b >= (1 - 1e-12) * (s - s_hat) * (s - s_hat) * k * std::log(10.0));
    previous = b;
  }
  CHECK(barrier(0.0, s_hat) == kInf);
  CHECK(barrier(-1.0, s_hat) == kInf);
  CHECK(barrier_first(0.0, s_hat) == -kInf);
  CHECK(barrier_second(0.0, s_hat) == kInf);
  // The smallest positive s raises no floating-point exception (the main traps them).
  const double tiny = std::numeric_limits<double>::denorm_min();
  for (const double sh : {1e-8, 1.0, 1e8}) {
    CHECK(barrier(tiny, sh) > 0);
    CHECK(barrier_first(tiny, sh) < 0);
    CHECK(barrier_second(tiny, sh) > 0);
  }
  // The unsquared barrier is the same function of its argument.
  CHECK(distance_barrier(0.003, 0.01) == barrier(0.003, 0.01));
  CHECK(distance_barrier_first(0.003, 0.01) == barrier_first(0.003, 0.01));
  CHECK(distance_barrier_second(0.003, 0.01) == barrier_second(0.003, 0.01));
}

// --- PSD projection ------------------------------------------------------------------------------

TEST_CASE("contact project_psd clamps the eigenvalues and keeps a PSD matrix", "[contact]") {
  std::mt19937 rng(5);
  std::normal_distribution<double> normal;
  for (int trial = 0; trial < 100; ++trial) {
    Matrix12d A;
    for (int i = 0; i < 12; ++i)
      for (int j = 0; j < 12; ++j) A(i, j) = normal(rng);
    const Matrix12d S = 0.5 * (A + A.transpose());
    const Matrix12d P = project_psd<12>(S);
    CHECK((P - P.transpose()).norm() == 0.0);
    const Eigen::SelfAdjointEigenSolver<Matrix12d> eigen(P);
    CHECK(eigen.eigenvalues().minCoeff() >= -1e-12 * S.norm());
    // The positive part: P − S is PSD too (S = S₊ − S₋), and P S₋ = 0.
    const Eigen::SelfAdjointEigenSolver<Matrix12d> rest(P - S);
    CHECK(rest.eigenvalues().minCoeff() >= -1e-12 * S.norm());
    CHECK((P * (P - S)).norm() <= 1e-12 * S.squaredNorm());
    // A positive definite input comes back unchanged; a singular PSD one to rounding.
    const Matrix12d spd = A.transpose() * A + Matrix12d::Identity();
    CHECK(project_psd<12>(spd) == spd);
    const Eigen::Matrix<double, 12, 5> B = A.leftCols<5>();
    const Matrix12d singular = B * B.transpose();
    CHECK((project_psd<12>(singular) - singular).norm() <= 1e-12 * singular.norm());
  }
  const Eigen::Matrix3d zero = Eigen::Matrix3d::Zero();
  CHECK(project_psd<3>(zero) == zero);
  Eigen::Matrix2d m;
  m << 1, 0, 0, -2;
  Eigen::Matrix2d expected;
  expected << 1, 0, 0, 0;
  CHECK(project_psd<2>(m).isApprox(expected));
}

// --- CCD -----------------------------------------------------------------------------------------

TEST_CASE("contact point-triangle CCD keeps the distance on random trajectories", "[contact]") {
  std::mt19937 rng(1001);
  const double eta = 0.1;
  int stopped = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const auto [t0, t1, t2] = random_triangle(rng);
    const Points x = {random_point(rng, 1.2), t0, t1, t2};
    const Points dx = {random_point(rng, 3.0), random_point(rng, 0.5), random_point(rng, 0.5),
                       random_point(rng, 0.5)};
    const double toi =
        point_triangle_ccd(x[0], x[1], x[2], x[3], dx[0], dx[1], dx[2], dx[3], 1.0, eta);
    check_ccd(pt_distance, x, dx, toi, 1.0, eta);
    stopped += toi < 1.0;
  }
  CHECK(stopped >= 20);  // some of them come close
}

TEST_CASE("contact point-triangle CCD stops before a constructed collision", "[contact]") {
  std::mt19937 rng(1002);
  const double eta = 0.1;
  for (int trial = 0; trial < 300; ++trial) {
    // The point meets the moving triangle's interior point w at time T.
    const auto [t0, t1, t2] = random_triangle(rng);
    const Points dt = {Vector3d::Zero(), random_point(rng, 0.5), random_point(rng, 0.5),
                       random_point(rng, 0.5)};
    Vector3d w(uniform(rng, 0.05, 1), uniform(rng, 0.05, 1), uniform(rng, 0.05, 1));
    w /= w.sum();
    const double T = uniform(rng, 0.2, 0.9);
    const Vector3d dp = random_point(rng, 2.0);
    const Vector3d hit =
        w[0] * (t0 + T * dt[1]) + w[1] * (t1 + T * dt[2]) + w[2] * (t2 + T * dt[3]);
    const Points x = {hit - T * dp, t0, t1, t2};
    const Points dx = {dp, dt[1], dt[2], dt[3]};
    REQUIRE(pt_distance(at(x, dx, T)) <= 1e-12);
    if (pt_distance(x) < 1e-3) continue;
    const double toi =
        point_triangle_ccd(x[0], x[1], x[2], x[3], dx[0], dx[1], dx[2], dx[3], 1.0, eta);
    CHECK(toi < T);
    check_ccd(pt_distance, x, dx, toi, 1.0, eta);
  }
}

TEST_CASE("contact point-triangle CCD head-on and the special cases", "[contact]") {
  const Vector3d t0(-1, -1, 0), t1(2, -1, 0), t2(-1, 2, 0), z = Vector3d::Zero();
  const Vector3d p(0.1, 0.2, 1.0);
  // Straight at the plane at unit speed from distance 1: the distance reaches 0.1 at t = 0.9.
  const double head_on = point_triangle_ccd(p, t0, t1, t2, Vector3d(0, 0, -1), z, z, z);
  CHECK(head_on >= 0.8);
  CHECK(head_on <= 0.9 + 1e-12);
  // The triangle coming up instead (the same relative motion).
  const Vector3d up(0, 0, 1);
  CHECK(point_triangle_ccd(p, t0, t1, t2, z, up, up, up) == Approx(head_on).epsilon(1e-12));
  // No motion, a common translation, separating motion, a parallel pass: t_max.
  CHECK(point_triangle_ccd(p, t0, t1, t2, z, z, z, z, 0.7) == 0.7);
  const Vector3d v(0.3, -2, 0.5);
  CHECK(point_triangle_ccd(p, t0, t1, t2, v, v, v, v) == 1.0);
  CHECK(point_triangle_ccd(p, t0, t1, t2, Vector3d(0, 0, 3), z, z, z) == 1.0);
  CHECK(point_triangle_ccd(p, t0, t1, t2, z, -up, -up, -up, 2.0) == 2.0);
  CHECK(point_triangle_ccd(p, t0, t1, t2, Vector3d(0.2, 0.1, 0), z, z, z) == 1.0);
  // Starting in contact: 0.
  CHECK(point_triangle_ccd(Vector3d(0, 0, 0), t0, t1, t2, -up, z, z, z) == 0.0);
  CHECK(point_triangle_ccd(t1, t0, t1, t2, -up, z, z, z) == 0.0);
  // Degenerate triangles (a point, a segment) moving: finite, and the guarantee holds.
  const std::array<Points, 2> degenerate = {{{p, t0, t0, t0}, {p, t0, t1, 0.5 * (t0 + t1)}}};
  const Points moves = {Vector3d(0.1, 0.1, -1.5), Vector3d(0, 0.3, 0), Vector3d(0, 0, 0.2),
                        Vector3d(0.1, 0, 0)};
  for (const Points& x : degenerate) {
    const double toi =
        point_triangle_ccd(x[0], x[1], x[2], x[3], moves[0], moves[1], moves[2], moves[3]);
    REQUIRE(std::isfinite(toi));
    check_ccd(pt_distance, x, moves, toi, 1.0, 0.1);
  }
}

TEST_CASE("contact point-triangle CCD at the iteration bound stays conservative", "[contact]") {
  // Sliding at a constant 1e-9 over a large triangle: each step advances 0.9e-9, so the bound of
  // 10⁶ steps ends the loop near t = 9e-4 with the distance still 1e-9.
  const Vector3d t0(-10, -10, 0), t1(20, -10, 0), t2(-10, 20, 0), z = Vector3d::Zero();
  const Points x = {Vector3d(0, 0, 1e-9), t0, t1, t2};
  const Points dx = {Vector3d(1, 0, 0), z, z, z};
  const double toi = point_triangle_ccd(x[0], x[1], x[2], x[3], dx[0], z, z, z);
  CHECK(toi > 0);
  CHECK(toi < 1e-3);
  CHECK(pt_distance(at(x, dx, toi)) == Approx(1e-9).epsilon(1e-6));
}

TEST_CASE("contact edge-edge CCD keeps the distance on random trajectories", "[contact]") {
  std::mt19937 rng(2001);
  const double eta = 0.1;
  int stopped = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const Points x = {random_point(rng), random_point(rng), random_point(rng), random_point(rng)};
    const Points dx = {random_point(rng, 1.0), random_point(rng, 1.0), random_point(rng, 1.0),
                       random_point(rng, 1.0)};
    const double toi = edge_edge_ccd(x[0], x[1], x[2], x[3], dx[0], dx[1], dx[2], dx[3], 1.0, eta);
    check_ccd(ee_distance, x, dx, toi, 1.0, eta);
    stopped += toi < 1.0;
  }
  CHECK(stopped >= 20);
}

TEST_CASE("contact edge-edge CCD stops before constructed crossings", "[contact]") {
  std::mt19937 rng(2002);
  const double eta = 0.1;
  for (int trial = 0; trial < 300; ++trial) {
    // Edge a's point sa meets edge b's point sb at time T (b translated to make it so).
    Points x = {random_point(rng), random_point(rng), random_point(rng), random_point(rng)};
    const Points dx = {random_point(rng, 1.0), random_point(rng, 1.0), random_point(rng, 1.0),
                       random_point(rng, 1.0)};
    const double sa = uniform(rng, 0.05, 0.95), sb = uniform(rng, 0.05, 0.95);
    const double T = uniform(rng, 0.2, 0.9);
    const Points xT = at(x, dx, T);
    const Vector3d shift = (xT[0] + sa * (xT[1] - xT[0])) - (xT[2] + sb * (xT[3] - xT[2]));
    x[2] += shift;
    x[3] += shift;
    REQUIRE(ee_distance(at(x, dx, T)) <= 1e-12);
    if (ee_distance(x) < 1e-3) continue;
    const double toi = edge_edge_ccd(x[0], x[1], x[2], x[3], dx[0], dx[1], dx[2], dx[3], 1.0, eta);
    CHECK(toi < T);
    check_ccd(ee_distance, x, dx, toi, 1.0, eta);
  }
}

TEST_CASE("contact edge-edge CCD head-on and the special cases", "[contact]") {
  const Vector3d a0(-1, 0, 1), a1(1, 0, 1), b0(0, -1, 0), b1(0, 1, 0), z = Vector3d::Zero();
  const Vector3d down(0, 0, -1);
  // Crossed edges, a coming straight down at unit speed from distance 1.
  const double head_on = edge_edge_ccd(a0, a1, b0, b1, down, down, z, z);
  CHECK(head_on >= 0.8);
  CHECK(head_on <= 0.9 + 1e-12);
  CHECK(edge_edge_ccd(a0, a1, b0, b1, z, z, z, z, 0.5) == 0.5);
  CHECK(edge_edge_ccd(a0, a1, b0, b1, down, down, down, down) == 1.0);
  CHECK(edge_edge_ccd(a0, a1, b0, b1, -down, -down, z, z) == 1.0);
  CHECK(edge_edge_ccd(a0, a1, b0, b1, Vector3d(0, 0.5, 0), Vector3d(0, 0.5, 0), z, z) == 1.0);
  // Touching or crossing at the start: 0.
  CHECK(edge_edge_ccd(a0 + down, a1 + down, b0, b1, down, down, z, z) == 0.0);
  CHECK(edge_edge_ccd(a0, a1, a1, b1, down, z, z, z) == 0.0);
  // Zero-length and parallel edges moving: finite, and the guarantee holds.
  const std::array<Points, 3> special = {
      {{a0, a0, b0, b1}, {a0, a0, b0, b0}, {a0, a1, Vector3d(-0.5, 0, 0), Vector3d(0.5, 0, 0)}}};
  const Points moves = {Vector3d(0.2, 0.1, -1.5), Vector3d(0.9, 0, -1), Vector3d(0, 0.1, 0.2),
                        Vector3d(0, 0, 0.1)};
  for (const Points& x : special) {
    const double toi =
        edge_edge_ccd(x[0], x[1], x[2], x[3], moves[0], moves[1], moves[2], moves[3]);
    REQUIRE(std::isfinite(toi));
    check_ccd(ee_distance, x, moves, toi, 1.0, 0.1);
  }
}

TEST_CASE("contact point-plane CCD is exact", "[contact]") {
  const Vector3d o(0, 0, 1), n(0, 0, 1);
  // From distance 1 at unit speed: |s| = eta d0 = 0.1 at t = 0.9; from below the same.
  CHECK(point_plane_ccd(Vector3d(3, 4, 2), Vector3d(0.5, 0, -1), o, n) == Approx(0.9));
  CHECK(point_plane_ccd(Vector3d(3, 4, 0), Vector3d(0, 0, 2), o, n, 1.0, 0.5) == Approx(0.25));
  CHECK(point_plane_ccd(Vector3d(3, 4, 2), Vector3d(0, 0, -0.5), o, n) == 1.0);  // at 1.8
  CHECK(point_plane_ccd(Vector3d(3, 4, 2), Vector3d(0, 0, -0.5), o, n, 3.0) == Approx(1.8));
  CHECK(point_plane_ccd(Vector3d(3, 4, 2), Vector3d(1, 1, 0), o, n) == 1.0);   // parallel
  CHECK(point_plane_ccd(Vector3d(3, 4, 2), Vector3d(0, 0, 1), o, n) == 1.0);   // away
  CHECK(point_plane_ccd(Vector3d(3, 4, 1), Vector3d(0, 0, -1), o, n) == 0.0);  // on it
  CHECK(point_plane_ccd(Vector3d(3, 4, 2), Vector3d(0, 0, -1e-300), o, n) == 1.0);
}
