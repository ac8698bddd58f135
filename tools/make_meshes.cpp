// Makes the envelopes in meshes/ (and, with --bench, large meshes for timing the importer).
//
//   build/balloon_make_meshes meshes            # heart_foil.obj, twisty_long.obj, bear.obj
//   build/balloon_make_meshes --bench /tmp/big  # icosphere6.ply, bumpy6.ply (81920 faces each)
//
// Every mesh is validated (closed, manifold, outward, no self-intersection, no degenerate face)
// before it is written; the tool fails rather than write an invalid envelope.

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <functional>
#include <iostream>
#include <string>

#include "balloon/errors.hpp"
#include "balloon/geometry/icosphere.hpp"
#include "balloon/geometry/measures.hpp"
#include "balloon/geometry/validation.hpp"
#include "balloon/io/export.hpp"

using namespace balloon;

namespace {

constexpr double kPi = 3.14159265358979323846;

/// A radial surface: every icosphere direction d moved to r(d) d, with r the outermost root of
/// inside(p) along the ray (found by marching inward from r_max, then bisecting). A radial graph
/// with r > 0 cannot cross itself; validation checks the triangles too.
Vertices radial(const TriMesh& sphere, const std::function<double(const Eigen::Vector3d&)>& f,
                double r_max) {
  Vertices V = sphere.V();
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    const Eigen::Vector3d d = V.row(i).transpose().normalized();
    double hi = r_max, lo = r_max;
    const int steps = 400;
    for (int s = 1; s <= steps; ++s) {
      lo = r_max * (1.0 - static_cast<double>(s) / steps);
      if (f(lo * d) < 0) break;  // inside
      hi = lo;
    }
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      (f(mid * d) < 0 ? lo : hi) = mid;
    }
    V.row(i) = (0.5 * (lo + hi)) * d.transpose();
  }
  return V;
}

/// A heart-shaped foil balloon, 0.45 m tall and 0.1 m thick (Taubin's heart surface, flattened).
Vertices heart(const TriMesh& s) {
  const double scale = 0.2;
  Vertices V = radial(
      s,
      [](const Eigen::Vector3d& p) {
        const double x = p.x(), y = p.y() * 2.2, z = p.z();  // y: thickness of the foil
        const double a = x * x + 2.25 * y * y + z * z - 1.0;
        return a * a * a - x * x * z * z * z - 0.1125 * y * y * z * z * z;
      },
      2.0);
  return scale * V;
}

/// A bear-like parade character: body, head, ears, arms and legs as a metaball field (0.6 m tall).
Vertices bear(const TriMesh& s) {
  struct Ball {
    Eigen::Vector3d c;
    double r;
  };
  const Ball balls[] = {{{0, 0, 0}, 0.55},          {{0, 0, 0.75}, 0.38},        // body, head
                        {{0.27, 0, 1.07}, 0.14},    {{-0.27, 0, 1.07}, 0.14},    // ears
                        {{0.48, 0.1, 0.2}, 0.2},    {{-0.48, 0.1, 0.2}, 0.2},    // arms
                        {{0.25, 0.1, -0.5}, 0.24},  {{-0.25, 0.1, -0.5}, 0.24},  // legs
                        {{0, -0.33, 0.7}, 0.14}};                                // snout
  Vertices V = radial(
      s,
      [&balls](const Eigen::Vector3d& p) {
        double field = 0;
        for (const Ball& b : balls) field += std::exp(-(p - b.c).squaredNorm() / (b.r * b.r));
        return 0.5 - field;
      },
      2.0);
  return 0.4 * V;
}

/// A long modelling balloon, 1.2 m, bent in a gentle arc and pinched into four bubbles by twists.
/// A tube of rings around a curved centre line, closed by a pole vertex at each end.
void twisty(Vertices& V, Faces& F) {
  const int rings = 160, around = 24;
  const double length = 1.2, radius = 0.025, bend = 0.6;  // bend: arc radius (m)
  auto centre = [&](double t) {  // t in [0, 1]
    const double a = (t - 0.5) * length / bend;
    return Eigen::Vector3d(bend * std::sin(a), 0.0, bend * (1.0 - std::cos(a)));
  };
  auto tangent = [&](double t) {
    const double a = (t - 0.5) * length / bend;
    return Eigen::Vector3d(std::cos(a), 0.0, std::sin(a));
  };
  auto rho = [&](double t) {
    const double end = std::sqrt(std::max(0.0, 1.0 - std::pow(std::max(0.0, std::abs(2 * t - 1) - 0.9) / 0.1, 2)));
    const double pinch = 1.0 - 0.45 * std::pow(std::cos(4 * kPi * t), 8);  // four bubbles
    return radius * end * pinch;
  };
  V.resize(rings * around + 2, 3);
  F.resize(2 * around * rings, 3);
  for (int i = 0; i < rings; ++i) {
    const double t = (i + 1.0) / (rings + 1.0);
    const Eigen::Vector3d c = centre(t), T = tangent(t), N(0, 1, 0), B = T.cross(N);
    for (int j = 0; j < around; ++j) {
      const double phi = 2 * kPi * j / around;
      V.row(i * around + j) = (c + rho(t) * (std::cos(phi) * N + std::sin(phi) * B)).transpose();
    }
  }
  const int p0 = rings * around, p1 = p0 + 1;
  V.row(p0) = centre(0).transpose();
  V.row(p1) = centre(1).transpose();
  int f = 0;
  for (int j = 0; j < around; ++j) {
    const int jn = (j + 1) % around;
    F.row(f++) << p0, jn, j;
    F.row(f++) << p1, (rings - 1) * around + j, (rings - 1) * around + jn;
  }
  for (int i = 0; i + 1 < rings; ++i)
    for (int j = 0; j < around; ++j) {
      const int jn = (j + 1) % around;
      const int a = i * around + j, b = i * around + jn, c = (i + 1) * around + j, d = (i + 1) * around + jn;
      F.row(f++) << a, b, d;
      F.row(f++) << a, d, c;
    }
  F.conservativeResize(f, 3);
  // Orientation: make it outward if the construction wound it inward.
  if (enclosed_volume(V, F) < 0) F.col(1).swap(F.col(2));
}

void write_valid(const std::string& path, const Vertices& V, const Faces& F, MeshFormat format) {
  const ValidationReport r = validate(V, F);
  if (!r.is_valid_envelope()) throw InvalidInput(path + " would not be a valid envelope: " + r.summary());
  ExportOptions o;
  o.format = format;
  o.comment = "made by tools/make_meshes.cpp (balloon_make_meshes)";
  write_mesh(path, V, F, o);
  const MeshMeasures m = measure(V, F);
  std::printf("%-28s %6ld vertices %6ld faces  volume %.6g m^3  area %.6g m^2\n", path.c_str(),
              r.vertices, r.faces, m.volume, m.area);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    if (argc == 3 && std::string(argv[1]) == "--bench") {
      const std::string dir = argv[2];
      const TriMesh s = icosphere(6, 0.15);
      write_valid(dir + "/icosphere6.ply", s.V(), s.F(), MeshFormat::PlyBinary);
      // Bumpy: the sphere with a few percent of smooth radial noise.
      Vertices B = s.V();
      for (Eigen::Index i = 0; i < B.rows(); ++i) {
        const Eigen::Vector3d d = B.row(i).transpose().normalized();
        const double bump = 1.0 + 0.05 * std::sin(7 * d.x()) * std::sin(9 * d.y()) * std::sin(5 * d.z() + 1);
        B.row(i) *= bump;
      }
      write_valid(dir + "/bumpy6.ply", B, s.F(), MeshFormat::PlyBinary);
      return 0;
    }
    if (argc != 2) {
      std::cerr << "usage: balloon_make_meshes DIR | --bench DIR\n";
      return 2;
    }
    const std::string dir = argv[1];
    const TriMesh s4 = icosphere(4, 1.0);
    write_valid(dir + "/heart_foil.obj", heart(s4), s4.F(), MeshFormat::Obj);
    write_valid(dir + "/bear.obj", bear(s4), s4.F(), MeshFormat::Obj);
    Vertices V;
    Faces F;
    twisty(V, F);
    write_valid(dir + "/twisty_long.obj", V, F, MeshFormat::Obj);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "balloon_make_meshes: " << e.what() << "\n";
    return 1;
  }
}
