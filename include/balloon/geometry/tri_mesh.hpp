#pragma once
/// \file tri_mesh.hpp
/// A triangle mesh as flat arrays, with its topology built once.

#include <Eigen/Core>
#include <vector>

namespace balloon {

/// Vertex positions, #V by 3 (row i = vertex i).
using Vertices = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
/// Triangles, #F by 3 vertex indices; counter-clockwise seen from outside for an outward mesh.
using Faces = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;
/// Unique undirected edges, #E by 2 vertex indices with row(e)(0) < row(e)(1).
using Edges = Eigen::Matrix<int, Eigen::Dynamic, 2, Eigen::RowMajor>;

/// Checks that every coordinate of V is finite and every index of F is in [0, #V).
/// Throws InvalidInput naming the first offending vertex or face otherwise. Uses std::isfinite
/// per coordinate, so it raises no floating-point exception on NaN or infinity.
void require_index_valid(const Vertices& V, const Faces& F);

/// True when every coordinate is finite (std::isfinite per entry: raises no floating-point
/// exception on NaN or infinity, unlike Eigen's allFinite()).
bool all_finite(const Vertices& V);

/// A triangle mesh: `V` (#V by 3, double) and `F` (#F by 3, int) plus the topology that the
/// measures and the solver need, built once at construction:
///  - `edges()`        #E by 2, unique undirected edges, sorted lexicographically (i < j);
///  - `face_edges()`   #F by 3, entry (f, k) is the edge from corner k to corner k+1 of face f;
///  - `edge_faces(e)`  the faces that use edge e (2 for every edge of a closed manifold mesh);
///  - `vertex_faces(i)` the faces incident to vertex i;
///  - `rest_lengths()` #E, the edge lengths of the positions given at construction.
///
/// The mesh need not be closed or manifold (validation reports that); it must be index-valid.
class TriMesh {
 public:
  TriMesh() = default;

  /// Builds the topology of (V, F).
  /// Preconditions: every index of F is in [0, #V); every coordinate is finite; no face repeats
  /// a vertex. Throws InvalidInput naming the first offending face or vertex otherwise.
  TriMesh(Vertices V, Faces F);

  const Vertices& V() const { return V_; }
  const Faces& F() const { return F_; }
  const Edges& edges() const { return edges_; }
  const Faces& face_edges() const { return face_edges_; }
  const Eigen::VectorXd& rest_lengths() const { return rest_lengths_; }

  int num_vertices() const { return static_cast<int>(V_.rows()); }
  int num_faces() const { return static_cast<int>(F_.rows()); }
  int num_edges() const { return static_cast<int>(edges_.rows()); }

  /// Faces using edge e, as a pointer range [first, last).
  std::pair<const int*, const int*> edge_faces(int e) const {
    return {ef_faces_.data() + ef_offsets_[e], ef_faces_.data() + ef_offsets_[e + 1]};
  }
  /// Number of faces using edge e.
  int edge_face_count(int e) const { return ef_offsets_[e + 1] - ef_offsets_[e]; }

  /// Faces incident to vertex i, as a pointer range [first, last).
  std::pair<const int*, const int*> vertex_faces(int i) const {
    return {vf_faces_.data() + vf_offsets_[i], vf_faces_.data() + vf_offsets_[i + 1]};
  }

 private:
  Vertices V_;
  Faces F_;
  Edges edges_;
  Faces face_edges_;
  Eigen::VectorXd rest_lengths_;
  std::vector<int> ef_offsets_, ef_faces_;  // CSR: edge -> faces
  std::vector<int> vf_offsets_, vf_faces_;  // CSR: vertex -> faces
};

}  // namespace balloon
