#include "balloon/geometry/icosphere.hpp"

#include <cmath>
#include <string>

#include "balloon/errors.hpp"
#include "balloon/geometry/validation.hpp"
#include "geometry/cgal_mesh.hpp"

namespace balloon {
namespace {

using cgal::Mesh;
using cgal::Point;

Point on_sphere(double x, double y, double z, double radius) {
  const double s = radius / std::sqrt(x * x + y * y + z * z);
  return {x * s, y * s, z * s};
}

Mesh icosahedron(double radius) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  const double p[12][3] = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                           {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                           {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  const int f[20][3] = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                        {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                        {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                        {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  Mesh mesh;
  Mesh::Vertex_index v[12];
  for (int i = 0; i < 12; ++i) v[i] = mesh.add_vertex(on_sphere(p[i][0], p[i][1], p[i][2], radius));
  for (const auto& tri : f) mesh.add_face(v[tri[0]], v[tri[1]], v[tri[2]]);
  return mesh;
}

/// One 1→4 split: every edge gets its midpoint (projected to the sphere), every face four children.
Mesh split(const Mesh& in, double radius) {
  Mesh out;
  out.reserve(in.number_of_vertices() + in.number_of_edges(), in.number_of_edges() * 4,
              in.number_of_faces() * 4);
  for (auto v : in.vertices()) out.add_vertex(in.point(v));  // same indices as `in`
  std::vector<Mesh::Vertex_index> mid(in.num_edges());
  for (auto e : in.edges()) {
    const Point& a = in.point(in.vertex(e, 0));
    const Point& b = in.point(in.vertex(e, 1));
    mid[e.idx()] = out.add_vertex(
        on_sphere(0.5 * (a.x() + b.x()), 0.5 * (a.y() + b.y()), 0.5 * (a.z() + b.z()), radius));
  }
  for (auto f : in.faces()) {
    Mesh::Vertex_index c[3], m[3];
    auto h = in.halfedge(f);
    for (int k = 0; k < 3; ++k) {
      c[k] = Mesh::Vertex_index(in.source(h).idx());
      m[k] = mid[in.edge(h).idx()];  // midpoint of edge c[k] -> c[k+1]
      h = in.next(h);
    }
    out.add_face(c[0], m[0], m[2]);
    out.add_face(c[1], m[1], m[0]);
    out.add_face(c[2], m[2], m[1]);
    out.add_face(m[0], m[1], m[2]);
  }
  return out;
}

}  // namespace

int icosphere_spec_level(const std::string& spec) {
  const std::string prefix = "icosphere:";
  if (spec.rfind(prefix, 0) != 0) return -1;
  const std::string rest = spec.substr(prefix.size());
  size_t used = 0;
  int level = -1;
  try {
    level = std::stoi(rest, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (rest.empty() || used != rest.size())
    throw InvalidInput("'" + printable(spec, 80) + "' is not a mesh spec: write icosphere:LEVEL with LEVEL 0.." +
                       std::to_string(kMaxIcosphereLevel) + ", or give a mesh file");
  return level;
}

TriMesh icosphere(int level, double radius) {
  if (level < 0 || level > kMaxIcosphereLevel) {
    throw InvalidInput("icosphere level " + std::to_string(level) + " is out of range: use 0.." +
                       std::to_string(kMaxIcosphereLevel) + " (level 7 has 163842 vertices)");
  }
  if (!(radius > 0.0) || !std::isfinite(radius)) {
    throw InvalidInput("icosphere radius must be a positive finite number of metres, got " +
                       std::to_string(radius));
  }
  Mesh mesh = icosahedron(radius);
  for (int l = 0; l < level; ++l) mesh = split(mesh, radius);

  Vertices V;
  Faces F;
  cgal::to_arrays(mesh, V, F);
  const ValidationReport report = validate(V, F);
  if (!report.is_valid_envelope()) {
    // Cannot happen for a correct construction; if it does, the construction is broken.
    throw InvalidInput("internal: icosphere level " + std::to_string(level) +
                       " failed validation: " + report.summary());
  }
  return TriMesh(std::move(V), std::move(F));
}

}  // namespace balloon
