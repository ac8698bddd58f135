#include "balloon/geometry/tri_mesh.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <string>

#include "balloon/errors.hpp"

namespace balloon {

bool all_finite(const Vertices& V) {
  const double* d = V.data();
  for (Eigen::Index i = 0; i < V.size(); ++i)
    if (!std::isfinite(d[i])) return false;
  return true;
}

void require_index_valid(const Vertices& V, const Faces& F) {
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    for (int k = 0; k < 3; ++k) {
      if (!std::isfinite(V(i, k))) {
        throw InvalidInput("vertex " + std::to_string(i) +
                           " has a non-finite coordinate (NaN or infinity): fix or remove it");
      }
    }
  }
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      if (F(f, k) < 0 || F(f, k) >= V.rows()) {
        throw InvalidInput("face " + std::to_string(f) + " refers to vertex " +
                           std::to_string(F(f, k)) + ", but the mesh has " +
                           std::to_string(V.rows()) + " vertices (valid indices are 0.." +
                           std::to_string(V.rows() - 1) + ")");
      }
    }
  }
}

TriMesh::TriMesh(Vertices V, Faces F) : V_(std::move(V)), F_(std::move(F)) {
  require_index_valid(V_, F_);
  const Eigen::Index nv = V_.rows();
  const Eigen::Index nf = F_.rows();
  for (Eigen::Index f = 0; f < nf; ++f) {
    if (F_(f, 0) == F_(f, 1) || F_(f, 1) == F_(f, 2) || F_(f, 2) == F_(f, 0)) {
      throw InvalidInput("face " + std::to_string(f) + " uses the same vertex twice (" +
                         std::to_string(F_(f, 0)) + ", " + std::to_string(F_(f, 1)) + ", " +
                         std::to_string(F_(f, 2)) + "); remove the collapsed face");
    }
  }

  // Unique edges: sort (min, max, face, corner) records, then collapse equal keys.
  struct HalfEdge {
    int a, b, face, corner;
  };
  std::vector<HalfEdge> half(static_cast<size_t>(nf) * 3);
  for (Eigen::Index f = 0; f < nf; ++f) {
    for (int k = 0; k < 3; ++k) {
      const int i = F_(f, k);
      const int j = F_(f, (k + 1) % 3);
      half[static_cast<size_t>(f) * 3 + k] = {std::min(i, j), std::max(i, j), static_cast<int>(f), k};
    }
  }
  std::sort(half.begin(), half.end(), [](const HalfEdge& x, const HalfEdge& y) {
    return x.a != y.a ? x.a < y.a : (x.b != y.b ? x.b < y.b : x.face < y.face);
  });
  std::vector<std::array<int, 2>> edge_list;
  face_edges_.resize(nf, 3);
  ef_offsets_.clear();
  ef_faces_.clear();
  ef_faces_.reserve(half.size());
  for (size_t h = 0; h < half.size(); ++h) {
    if (h == 0 || half[h].a != half[h - 1].a || half[h].b != half[h - 1].b) {
      ef_offsets_.push_back(static_cast<int>(ef_faces_.size()));
      edge_list.push_back({half[h].a, half[h].b});
    }
    face_edges_(half[h].face, half[h].corner) = static_cast<int>(edge_list.size()) - 1;
    ef_faces_.push_back(half[h].face);
  }
  ef_offsets_.push_back(static_cast<int>(ef_faces_.size()));

  const auto ne = static_cast<Eigen::Index>(edge_list.size());
  edges_.resize(ne, 2);
  rest_lengths_.resize(ne);
  for (Eigen::Index e = 0; e < ne; ++e) {
    edges_(e, 0) = edge_list[static_cast<size_t>(e)][0];
    edges_(e, 1) = edge_list[static_cast<size_t>(e)][1];
    rest_lengths_(e) = (V_.row(edges_(e, 1)) - V_.row(edges_(e, 0))).norm();
  }

  // Vertex -> faces (CSR, faces in increasing order).
  vf_offsets_.assign(static_cast<size_t>(nv) + 1, 0);
  for (Eigen::Index f = 0; f < nf; ++f) {
    for (int k = 0; k < 3; ++k) ++vf_offsets_[static_cast<size_t>(F_(f, k)) + 1];
  }
  std::partial_sum(vf_offsets_.begin(), vf_offsets_.end(), vf_offsets_.begin());
  vf_faces_.assign(static_cast<size_t>(nf) * 3, 0);
  std::vector<int> fill(vf_offsets_.begin(), vf_offsets_.end() - 1);
  for (Eigen::Index f = 0; f < nf; ++f) {
    for (int k = 0; k < 3; ++k) vf_faces_[static_cast<size_t>(fill[F_(f, k)]++)] = static_cast<int>(f);
  }
}

}  // namespace balloon
