#include "balloon/geometry/weld.hpp"

#include <cmath>
#include <string>
#include <unordered_map>

#include "balloon/errors.hpp"

namespace balloon {
namespace {

struct CellHash {
  size_t operator()(const std::array<long long, 3>& c) const {
    size_t h = static_cast<size_t>(c[0]) * 73856093u;
    h ^= static_cast<size_t>(c[1]) * 19349663u;
    h ^= static_cast<size_t>(c[2]) * 83492791u;
    return h;
  }
};

struct ExactHash {
  size_t operator()(const std::array<double, 3>& p) const {
    std::hash<double> h;
    return h(p[0]) ^ (h(p[1]) * 31u) ^ (h(p[2]) * 1000003u);
  }
};

}  // namespace

WeldResult weld_vertices(const Vertices& V, double tolerance) {
  if (!(tolerance >= 0.0) || !std::isfinite(tolerance))
    throw InvalidInput("weld tolerance must be a finite number >= 0, got " + std::to_string(tolerance));
  const Eigen::Index n = V.rows();
  WeldResult r;
  r.map.assign(static_cast<size_t>(n), -1);
  std::vector<Eigen::Index> kept;
  kept.reserve(static_cast<size_t>(n));
  if (tolerance == 0.0) {
    std::unordered_map<std::array<double, 3>, int, ExactHash> seen;
    seen.reserve(static_cast<size_t>(n));
    for (Eigen::Index i = 0; i < n; ++i) {
      // +0.0 and -0.0 are the same position.
      const std::array<double, 3> key = {V(i, 0) + 0.0, V(i, 1) + 0.0, V(i, 2) + 0.0};
      auto [it, inserted] = seen.emplace(key, static_cast<int>(kept.size()));
      if (inserted) kept.push_back(i);
      else ++r.merged;
      r.map[static_cast<size_t>(i)] = it->second;
    }
  } else {
    const double cell = tolerance;
    const double tol2 = tolerance * tolerance;
    std::unordered_map<std::array<long long, 3>, std::vector<int>, CellHash> grid;
    grid.reserve(static_cast<size_t>(n));
    for (Eigen::Index i = 0; i < n; ++i) {
      std::array<long long, 3> c;
      for (int k = 0; k < 3; ++k) c[static_cast<size_t>(k)] = static_cast<long long>(std::floor(V(i, k) / cell));
      int found = -1;
      for (long long dx = -1; dx <= 1 && found < 0; ++dx)
        for (long long dy = -1; dy <= 1 && found < 0; ++dy)
          for (long long dz = -1; dz <= 1 && found < 0; ++dz) {
            auto it = grid.find({c[0] + dx, c[1] + dy, c[2] + dz});
            if (it == grid.end()) continue;
            for (int k : it->second)
              if ((V.row(kept[static_cast<size_t>(k)]) - V.row(i)).squaredNorm() <= tol2) {
                found = k;
                break;
              }
          }
      if (found < 0) {
        found = static_cast<int>(kept.size());
        kept.push_back(i);
        grid[c].push_back(found);
      } else {
        ++r.merged;
      }
      r.map[static_cast<size_t>(i)] = found;
    }
  }
  r.V.resize(static_cast<Eigen::Index>(kept.size()), 3);
  for (size_t k = 0; k < kept.size(); ++k) r.V.row(static_cast<Eigen::Index>(k)) = V.row(kept[k]);
  return r;
}

Faces triangulate(const Vertices& V, const std::vector<std::vector<int>>& polygons, long* non_triangles) {
  long count = 0;
  size_t tris = 0;
  for (const auto& p : polygons)
    if (p.size() >= 3) tris += p.size() - 2;
  Faces F(static_cast<Eigen::Index>(tris), 3);
  Eigen::Index t = 0;
  for (const auto& p : polygons) {
    if (p.size() < 3) continue;
    if (p.size() > 3) ++count;
    if (p.size() == 4) {
      const double d02 = (V.row(p[0]) - V.row(p[2])).squaredNorm();
      const double d13 = (V.row(p[1]) - V.row(p[3])).squaredNorm();
      if (d13 < d02) {
        F.row(t++) << p[0], p[1], p[3];
        F.row(t++) << p[1], p[2], p[3];
        continue;
      }
    }
    for (size_t k = 1; k + 1 < p.size(); ++k) F.row(t++) << p[0], p[k], p[k + 1];
  }
  if (non_triangles) *non_triangles = count;
  return F;
}

long remove_unused_vertices(Vertices& V, Faces& F) {
  std::vector<int> index(static_cast<size_t>(V.rows()), -1);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) index[static_cast<size_t>(F(f, k))] = 0;
  int next = 0;
  for (int& i : index)
    if (i == 0) i = next++;
  const long removed = static_cast<long>(V.rows()) - next;
  if (removed == 0) return 0;
  Vertices kept(next, 3);
  for (Eigen::Index i = 0; i < V.rows(); ++i)
    if (index[static_cast<size_t>(i)] >= 0) kept.row(index[static_cast<size_t>(i)]) = V.row(i);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) F(f, k) = index[static_cast<size_t>(F(f, k))];
  V = std::move(kept);
  return removed;
}

}  // namespace balloon
