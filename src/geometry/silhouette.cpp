#include "balloon/geometry/silhouette.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "balloon/errors.hpp"
#include "common/fp_guard.hpp"
#include "geometry/embree_scene.hpp"

namespace balloon {
namespace {

/// Orthonormal u, w with u × w = dir.
void basis(const Eigen::Vector3d& d, Eigen::Vector3d& u, Eigen::Vector3d& w) {
  const Eigen::Vector3d a = std::abs(d.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  u = d.cross(a).normalized();
  w = d.cross(u);
}

/// Casts rays at the given (a, b) points of the projection plane along dir; hit[k] = 1 if ray k
/// hits. Rays go in packets of 16 (rtcOccluded16).
void cast(RTCScene scene, const Eigen::Vector3d& origin_base, const Eigen::Vector3d& u, const Eigen::Vector3d& w,
          const Eigen::Vector3d& dir, const std::vector<double>& a, const std::vector<double>& b,
          std::vector<char>& hit) {
  const size_t n = a.size();
  hit.assign(n, 0);
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  alignas(64) RTCRay16 ray;
  alignas(64) int valid[16];
  for (size_t start = 0; start < n; start += 16) {
    const size_t count = std::min<size_t>(16, n - start);
    for (size_t k = 0; k < 16; ++k) {
      valid[k] = k < count ? -1 : 0;
      const size_t i = start + std::min(k, count - 1);
      const Eigen::Vector3d o = origin_base + a[i] * u + b[i] * w;
      ray.org_x[k] = static_cast<float>(o.x());
      ray.org_y[k] = static_cast<float>(o.y());
      ray.org_z[k] = static_cast<float>(o.z());
      ray.dir_x[k] = static_cast<float>(dir.x());
      ray.dir_y[k] = static_cast<float>(dir.y());
      ray.dir_z[k] = static_cast<float>(dir.z());
      ray.tnear[k] = 0.0f;
      ray.tfar[k] = std::numeric_limits<float>::infinity();
      ray.time[k] = 0.0f;
      ray.mask[k] = 0xFFFFFFFFu;
      ray.id[k] = static_cast<unsigned>(k);
      ray.flags[k] = 0;
    }
    rtcOccluded16(valid, scene, &ctx, &ray);
    for (size_t k = 0; k < count; ++k) hit[start + k] = ray.tfar[k] < 0.0f;  // occluded: tfar = -inf
  }
}

}  // namespace

SilhouetteCaster::SilhouetteCaster(const Faces& F, Eigen::Index num_vertices)
    : mesh_(std::make_unique<detail::EmbreeMesh>(F, num_vertices)) {}
SilhouetteCaster::~SilhouetteCaster() = default;
SilhouetteCaster::SilhouetteCaster(SilhouetteCaster&&) noexcept = default;

void SilhouetteCaster::update(const Vertices& X) {
  X_ = X;
  mesh_->update(X);
}

SilhouetteResult SilhouetteCaster::area(const Vertices& X, const Eigen::Vector3d& dir, const SilhouetteOptions& o) {
  update(X);
  return area(dir, o);
}

SilhouetteResult SilhouetteCaster::area(const Eigen::Vector3d& dir, const SilhouetteOptions& o) const {
  if (mesh_->updates() == 0) throw InvalidInput("silhouette: no positions uploaded (call update first)");
  if (!(std::abs(dir.norm() - 1.0) < 1e-6)) throw InvalidInput("silhouette: the direction must be a unit vector");
  if (o.grid < 1) throw InvalidInput("silhouette: grid must be at least 1");
  Eigen::Vector3d u, w;
  basis(dir, u, w);
  // Projected bounding rectangle (relative to the uploaded centre), padded a little.
  const Eigen::Vector3d c = mesh_->centre();
  double umin = 1e300, umax = -1e300, wmin = 1e300, wmax = -1e300, dmin = 1e300, dmax = -1e300;
  for (Eigen::Index i = 0; i < X_.rows(); ++i) {
    const Eigen::Vector3d p = X_.row(i).transpose() - c;
    umin = std::min(umin, p.dot(u));
    umax = std::max(umax, p.dot(u));
    wmin = std::min(wmin, p.dot(w));
    wmax = std::max(wmax, p.dot(w));
    dmin = std::min(dmin, p.dot(dir));
    dmax = std::max(dmax, p.dot(dir));
  }
  const double pad = 1e-6 * std::max(umax - umin, wmax - wmin);
  umin -= pad; umax += pad; wmin -= pad; wmax += pad;
  const Eigen::Vector3d origin = (dmin - 1.0 - (dmax - dmin)) * dir;  // behind the whole mesh

  // Square-ish cells: `grid` along the longer side.
  const double width = umax - umin, height = wmax - wmin;
  const int nu = std::max(1, static_cast<int>(std::lround(o.grid * (width >= height ? 1.0 : width / height))));
  const int nw = std::max(1, static_cast<int>(std::lround(o.grid * (height >= width ? 1.0 : height / width))));
  const double du = width / nu, dw = height / nw, cell = du * dw;
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> jitter(0.0, 1.0);
  std::vector<double> a(static_cast<size_t>(nu) * nw), b(a.size());
  for (int j = 0; j < nw; ++j)
    for (int i = 0; i < nu; ++i) {
      a[static_cast<size_t>(j) * nu + i] = umin + (i + jitter(rng)) * du;
      b[static_cast<size_t>(j) * nu + i] = wmin + (j + jitter(rng)) * dw;
    }
  std::vector<char> hit;
  SilhouetteResult r;
  r.rectangle_area = width * height;
  detail::FpTrapGuard guard;
  cast(mesh_->scene(), origin, u, w, dir, a, b, hit);
  r.rays = static_cast<long>(a.size());
  auto at = [&](int i, int j) { return hit[static_cast<size_t>(j) * nu + i]; };
  // Outline cells: a ray that disagrees with a 4-neighbour's. A cell can straddle the outline
  // while its own and its neighbours' rays agree, so the refined set is that, grown by one ring.
  std::vector<char> differs(hit.size(), 0);
  for (int j = 0; j < nw; ++j)
    for (int i = 0; i < nu; ++i) {
      const char h = at(i, j);
      for (const auto& [di, dj] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
        const int ii = i + di, jj = j + dj;
        const char n = (ii < 0 || jj < 0 || ii >= nu || jj >= nw) ? 0 : at(ii, jj);
        if (n != h) differs[static_cast<size_t>(j) * nu + i] = 1;
      }
    }
  std::vector<char> refine_cell = differs;
  if (o.refine > 1) {
    for (int j = 0; j < nw; ++j)
      for (int i = 0; i < nu; ++i)
        if (differs[static_cast<size_t>(j) * nu + i])
          for (int dj = -1; dj <= 1; ++dj)
            for (int di = -1; di <= 1; ++di) {
              const int ii = i + di, jj = j + dj;
              if (ii >= 0 && jj >= 0 && ii < nu && jj < nw) refine_cell[static_cast<size_t>(jj) * nu + ii] = 1;
            }
  }
  double covered = 0, variance = 0;
  std::vector<int> edge;
  for (int j = 0; j < nw; ++j)
    for (int i = 0; i < nu; ++i) {
      const size_t k = static_cast<size_t>(j) * nu + i;
      if (refine_cell[k] && o.refine > 1) {
        edge.push_back(static_cast<int>(k));
      } else {
        covered += hit[k];
        if (differs[k]) variance += 0.25;
      }
    }
  r.edge_cells = static_cast<long>(edge.size());
  if (!edge.empty()) {
    const int rr = o.refine;
    std::vector<double> ea, eb;
    ea.reserve(edge.size() * rr * rr);
    eb.reserve(ea.capacity());
    for (int idx : edge) {
      const int i = idx % nu, j = idx / nu;
      for (int sj = 0; sj < rr; ++sj)
        for (int si = 0; si < rr; ++si) {
          ea.push_back(umin + (i + (si + jitter(rng)) / rr) * du);
          eb.push_back(wmin + (j + (sj + jitter(rng)) / rr) * dw);
        }
    }
    std::vector<char> sub;
    cast(mesh_->scene(), origin, u, w, dir, ea, eb, sub);
    r.rays += static_cast<long>(ea.size());
    const double per = 1.0 / (rr * rr);
    for (size_t e = 0; e < edge.size(); ++e) {
      double frac = 0;
      for (int k = 0; k < rr * rr; ++k) frac += sub[e * rr * rr + k];
      frac *= per;
      covered += frac;
      // Stratified sub-samples along an outline: about one sub-cell row straddles it.
      variance += 0.25 * per * per * rr;
    }
  }
  r.area = covered * cell;
  r.error_estimate = std::sqrt(variance) * cell;
  return r;
}

SilhouetteOptions SilhouetteCaster::options_for_accuracy(double relative_accuracy) {
  SilhouetteOptions o;
  o.refine = 8;
  // Measured on a sphere (grids 16..64, refine 8, 8 seeds): one-sigma relative error
  // ≈ N^-1.5 refine^-1.5. Aim 4 sigma at the requested accuracy (3 sigma was the worst of 16
  // samples): N = (4 / (acc refine^1.5))^(2/3).
  const double n = std::pow(4.0 / (std::max(relative_accuracy, 1e-7) * std::pow(o.refine, 1.5)), 2.0 / 3.0);
  o.grid = std::clamp(static_cast<int>(std::ceil(n)), 16, 2048);
  return o;
}

}  // namespace balloon
