#include "balloon/geometry/silhouette.hpp"

#include <catch2/catch.hpp>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <iostream>

#include "balloon/errors.hpp"
#include "balloon/geometry/icosphere.hpp"
#include "balloon/physics/drag.hpp"
#include "support/test_meshes.hpp"

using namespace balloon;

namespace {
constexpr double kPi = 3.14159265358979323846;

/// Area of the 2D convex hull (Andrew's monotone chain) of the vertices projected along dir:
/// the exact silhouette of a convex polyhedron, computed without any ray.
double convex_hull_area(const Vertices& X, const Eigen::Vector3d& dir) {
  const Eigen::Vector3d a = std::abs(dir.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d u = dir.cross(a).normalized(), w = dir.cross(u);
  std::vector<std::pair<double, double>> p;
  for (Eigen::Index i = 0; i < X.rows(); ++i) p.emplace_back(X.row(i).dot(u.transpose()), X.row(i).dot(w.transpose()));
  std::sort(p.begin(), p.end());
  auto cross = [](auto o, auto a2, auto b) { return (a2.first - o.first) * (b.second - o.second) - (a2.second - o.second) * (b.first - o.first); };
  std::vector<std::pair<double, double>> h(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  double area = 0;
  for (size_t i = 0; i < h.size(); ++i) {
    const auto& q = h[i];
    const auto& r = h[(i + 1) % h.size()];
    area += q.first * r.second - r.first * q.second;
  }
  return 0.5 * std::abs(area);
}

/// A torus of radii R (ring) and r (tube) around z, n × m quads split in two.
test::Soup torus(double R, double r, int n, int m) {
  test::Soup s;
  s.V.resize(n * m, 3);
  s.F.resize(2 * n * m, 3);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      const double t = 2 * kPi * i / n, p = 2 * kPi * j / m;
      s.V.row(i * m + j) << (R + r * std::cos(p)) * std::cos(t), (R + r * std::cos(p)) * std::sin(t), r * std::sin(p);
    }
  int f = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      const int a = i * m + j, b = ((i + 1) % n) * m + j, c = ((i + 1) % n) * m + (j + 1) % m, d = i * m + (j + 1) % m;
      s.F.row(f++) << a, b, c;
      s.F.row(f++) << a, c, d;
    }
  return s;
}

double silhouette(const test::Soup& s, const Eigen::Vector3d& dir, int grid, int refine, unsigned seed = 1) {
  SilhouetteCaster caster(s.F, s.V.rows());
  SilhouetteOptions o;
  o.grid = grid;
  o.refine = refine;
  o.seed = seed;
  return caster.area(s.V, dir.normalized(), o).area;
}
}  // namespace

TEST_CASE("Convex meshes: silhouette = 2D convex hull of the projection = face projection", "[silhouette]") {
  const TriMesh sphere = icosphere(4, 0.15);
  const test::Soup ell = test::ellipsoid(4, 0.3, 0.2, 0.1);
  const test::Soup cube = test::cube(1.0);
  for (const auto& [name, s] : {std::pair{"sphere", test::Soup{sphere.V(), sphere.F()}}, {"ellipsoid", ell}, {"cube", cube}}) {
    for (const Eigen::Vector3d& d : {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(1, 2, 3).normalized(), Eigen::Vector3d(-1, 0.3, 0.2).normalized()}) {
      const double hull = convex_hull_area(s.V, d);
      const double proj = face_projection_area(s.V, s.F, d);
      CHECK(proj == Approx(hull).epsilon(1e-12));  // exact for convex shapes
      double last = 1;
      for (int grid : {32, 128, 512}) {
        const double err = std::abs(silhouette(s, d, grid, 1) / hull - 1.0);
        INFO(name << " grid " << grid << ": relative error " << err);
        CHECK(err < std::max(2.0 * last, 1e-4));  // falls (up to noise) as rays grow
        last = err;
      }
      CHECK(last < 2e-4);
      CHECK(std::abs(silhouette(s, d, 128, 8) / hull - 1.0) < 2e-4);  // refined outline
    }
  }
}

TEST_CASE("Ellipsoid seen along z: pi a b within the mesh's own discretisation error", "[silhouette]") {
  const double a = 0.3, b = 0.2, c = 0.1;
  const test::Soup s = test::ellipsoid(5, a, b, c);
  const double mesh_outline = convex_hull_area(s.V, Eigen::Vector3d::UnitZ());
  const double exact = kPi * a * b;
  const double discretisation = std::abs(mesh_outline / exact - 1.0);
  const double ray = silhouette(s, Eigen::Vector3d::UnitZ(), 256, 8);
  INFO("mesh outline error " << discretisation << ", silhouette " << ray / exact - 1.0);
  CHECK(discretisation < 1e-3);
  CHECK(std::abs(ray / exact - 1.0) < discretisation + 2e-4);
}

TEST_CASE("Concave shapes: the silhouette is right where the face projection overcounts", "[silhouette]") {
  const double R = 1.0, r = 0.25;
  const test::Soup t = torus(R, r, 160, 64);
  SECTION("torus face-on: an annulus, 4 pi R r; projection agrees (every line crosses twice)") {
    const double exact = 4 * kPi * R * r;
    const double s = silhouette(t, Eigen::Vector3d::UnitZ(), 512, 8);
    const double p = face_projection_area(t.V, t.F, Eigen::Vector3d::UnitZ());
    CHECK(s == Approx(exact).epsilon(2e-3));  // the 160 x 64 mesh is itself 1e-3 off the torus
    CHECK(p == Approx(exact).epsilon(2e-3));
  }
  SECTION("torus edge-on: a stadium, 4 R r + pi r^2; projection overcounts") {
    const double exact = 4 * R * r + kPi * r * r;
    const double s = silhouette(t, Eigen::Vector3d::UnitY(), 512, 8);
    const double p = face_projection_area(t.V, t.F, Eigen::Vector3d::UnitY());
    std::cout << "torus edge-on: exact " << exact << ", silhouette " << s << ", face projection " << p
              << " (" << 100 * (p / exact - 1) << "% over)\n";
    CHECK(s == Approx(exact).epsilon(2e-3));
    CHECK(p > 1.3 * exact);  // the overcount, shown
  }
  SECTION("dumbbell of two overlapping spheres seen along their axis: one disc") {
    const test::Soup two = test::two_spheres(4, 1.0);  // radius 1, centres 1 apart along x
    const double s = silhouette(two, Eigen::Vector3d::UnitX(), 512, 8);
    const double p = face_projection_area(two.V, two.F, Eigen::Vector3d::UnitX());
    const double disc = convex_hull_area(two.V.topRows(two.V.rows() / 2), Eigen::Vector3d::UnitX());
    std::cout << "dumbbell along its axis: disc " << disc << ", silhouette " << s << ", face projection " << p << "\n";
    CHECK(s == Approx(disc).epsilon(2e-4));
    CHECK(p == Approx(2 * disc).epsilon(1e-3));  // counts both discs
  }
}

TEST_CASE("Silhouette error falls at least as fast as 1/sqrt(N) rays (stratified does better)", "[silhouette]") {
  const TriMesh m = icosphere(5, 1.0);
  const test::Soup s{m.V(), m.F()};
  const Eigen::Vector3d d = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
  const double exact = convex_hull_area(s.V, d);
  std::vector<double> rays, errors;
  SilhouetteCaster caster(s.F, s.V.rows());
  caster.update(s.V);
  for (int grid : {16, 32, 64, 128, 256}) {
    // RMS error over independent jitter seeds.
    double sum = 0;
    long n = 0;
    const int seeds = 12;
    for (int seed = 1; seed <= seeds; ++seed) {
      SilhouetteOptions o;
      o.grid = grid;
      o.refine = 1;
      o.seed = static_cast<unsigned>(seed);
      const SilhouetteResult r = caster.area(d, o);
      sum += std::pow(r.area / exact - 1.0, 2);
      n = r.rays;
    }
    rays.push_back(static_cast<double>(n));
    errors.push_back(std::sqrt(sum / seeds));
  }
  // Least-squares slope of log(error) against log(rays).
  double mx = 0, my = 0;
  for (size_t i = 0; i < rays.size(); ++i) {
    mx += std::log(rays[i]) / static_cast<double>(rays.size());
    my += std::log(errors[i]) / static_cast<double>(rays.size());
  }
  double sxy = 0, sxx = 0;
  for (size_t i = 0; i < rays.size(); ++i) {
    sxy += (std::log(rays[i]) - mx) * (std::log(errors[i]) - my);
    sxx += std::pow(std::log(rays[i]) - mx, 2);
  }
  const double slope = sxy / sxx;
  std::cout << "silhouette RMS error vs rays: slope " << slope << " (1/sqrt(N) is -0.5; stratified theory -0.75)\n";
  for (size_t i = 0; i < rays.size(); ++i) std::cout << "  rays " << rays[i] << "  rms relative error " << errors[i] << "\n";
  CHECK(slope < -0.5);
}

TEST_CASE("The caster refits after deformation and rejects bad input", "[silhouette]") {
  const TriMesh m = icosphere(3, 1.0);
  SilhouetteCaster caster(m.F(), m.num_vertices());
  CHECK_THROWS_AS(caster.area(Eigen::Vector3d::UnitZ()), InvalidInput);
  caster.update(m.V());
  const double a1 = caster.area(Eigen::Vector3d::UnitZ()).area;
  caster.update(2.0 * m.V());  // refit, not rebuild
  const double a2 = caster.area(Eigen::Vector3d::UnitZ()).area;
  CHECK(a2 == Approx(4 * a1).epsilon(1e-3));
  // Far from the origin (10 km up) the float upload keeps its precision.
  Vertices far = m.V();
  far.col(2).array() += 1e4;
  caster.update(far);
  CHECK(caster.area(Eigen::Vector3d::UnitZ()).area == Approx(a1).epsilon(1e-4));
  CHECK_THROWS_AS(caster.area(Eigen::Vector3d(1, 1, 0)), InvalidInput);
}

TEST_CASE("options_for_accuracy meets the accuracy it promises", "[silhouette]") {
  const TriMesh m = icosphere(5, 0.15);
  const test::Soup ell = test::ellipsoid(5, 0.3, 0.15, 0.1);
  for (double acc : {1e-2, 1e-3, 2e-4}) {
    const SilhouetteOptions o = SilhouetteCaster::options_for_accuracy(acc);
    for (const auto& s : {test::Soup{m.V(), m.F()}, ell}) {
      SilhouetteCaster caster(s.F, s.V.rows());
      caster.update(s.V);
      double worst = 0;
      for (unsigned seed = 1; seed <= 8; ++seed) {
        const Eigen::Vector3d d = Eigen::Vector3d(std::sin(seed), std::cos(3.0 * seed), 0.5).normalized();
        SilhouetteOptions os = o;
        os.seed = seed;
        worst = std::max(worst, std::abs(caster.area(d, os).area / convex_hull_area(s.V, d) - 1.0));
      }
      INFO("accuracy " << acc << ": grid " << o.grid << " x refine " << o.refine << ", worst error " << worst);
      CHECK(worst < acc);
    }
  }
}
