#include "balloon/geometry/measures.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <limits>

namespace balloon {

Eigen::Vector3d vertex_centroid(const Vertices& V) {
  if (V.rows() == 0) return Eigen::Vector3d::Zero();
  return V.colwise().sum().transpose() / static_cast<double>(V.rows());
}

MeshMeasures measure(const Vertices& V, const Faces& F) {
  const Eigen::Vector3d ref = vertex_centroid(V);
  double six_volume = 0;
  double twice_area = 0;
  Eigen::Vector3d twice_area_vector = Eigen::Vector3d::Zero();
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();  // Σ 6 V_tet (a + b + c) / 4, relative to ref
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)).transpose() - ref;
    const Eigen::Vector3d b = V.row(F(f, 1)).transpose() - ref;
    const Eigen::Vector3d c = V.row(F(f, 2)).transpose() - ref;
    const double v6 = a.cross(b).dot(c);
    six_volume += v6;
    moment += v6 * (a + b + c);
    const Eigen::Vector3d n2 = (b - a).cross(c - a);
    twice_area += n2.norm();
    twice_area_vector += n2;
  }
  MeshMeasures m;
  m.volume = six_volume / 6.0;
  m.area = 0.5 * twice_area;
  m.area_vector = 0.5 * twice_area_vector;
  // Tetrahedron (ref, a, b, c) has centroid (a + b + c) / 4 relative to ref.
  m.centroid = six_volume != 0.0 ? Eigen::Vector3d(ref + moment / (4.0 * six_volume)) : ref;
  return m;
}

double enclosed_volume(const Vertices& V, const Faces& F) {
  const Eigen::Vector3d ref = vertex_centroid(V);
  double six_volume = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)).transpose() - ref;
    const Eigen::Vector3d b = V.row(F(f, 1)).transpose() - ref;
    const Eigen::Vector3d c = V.row(F(f, 2)).transpose() - ref;
    six_volume += a.cross(b).dot(c);
  }
  return six_volume / 6.0;
}

double surface_area(const Vertices& V, const Faces& F) {
  double twice_area = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)).transpose();
    twice_area += (V.row(F(f, 1)).transpose() - a).cross(V.row(F(f, 2)).transpose() - a).norm();
  }
  return 0.5 * twice_area;
}

Eigen::Vector3d area_vector(const Vertices& V, const Faces& F) {
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  const Eigen::Vector3d ref = vertex_centroid(V);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)).transpose() - ref;
    const Eigen::Vector3d b = V.row(F(f, 1)).transpose() - ref;
    const Eigen::Vector3d c = V.row(F(f, 2)).transpose() - ref;
    s += (b - a).cross(c - a);
  }
  return 0.5 * s;
}

Eigen::VectorXd edge_strains(const TriMesh& mesh, const Vertices& X) {
  const Edges& E = mesh.edges();
  Eigen::VectorXd s(E.rows());
  for (Eigen::Index e = 0; e < E.rows(); ++e) {
    const double L = (X.row(E(e, 1)) - X.row(E(e, 0))).norm();
    s(e) = (L - mesh.rest_lengths()(e)) / mesh.rest_lengths()(e);
  }
  return s;
}

Eigen::VectorXd vertex_max_of_edges(const TriMesh& mesh, const Eigen::VectorXd& edge_values) {
  Eigen::VectorXd out =
      Eigen::VectorXd::Constant(mesh.num_vertices(), -std::numeric_limits<double>::infinity());
  const Edges& E = mesh.edges();
  for (Eigen::Index e = 0; e < E.rows(); ++e)
    for (int k = 0; k < 2; ++k) out(E(e, k)) = std::max(out(E(e, k)), edge_values(e));
  return out;
}

Eigen::Vector3d volume_centroid(const Vertices& V, const Faces& F) { return measure(V, F).centroid; }

Eigen::MatrixXd vertex_normals(const Vertices& V, const Faces& F) {
  Eigen::MatrixXd N = Eigen::MatrixXd::Zero(V.rows(), 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::RowVector3d a = V.row(F(f, 0));
    const Eigen::RowVector3d n = (V.row(F(f, 1)) - a).cross(V.row(F(f, 2)) - a);  // 2 A_f n_f
    for (int k = 0; k < 3; ++k) N.row(F(f, k)) += n;
  }
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    const double len = N.row(i).norm();
    if (len > 0) N.row(i) /= len;
  }
  return N;
}

}  // namespace balloon
