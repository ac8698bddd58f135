#include "support/files.hpp"
#include "balloon/io/export.hpp"

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "balloon/errors.hpp"
#include "balloon/geometry/icosphere.hpp"
#include "balloon/geometry/measures.hpp"
#include "balloon/io/import.hpp"
#include "balloon/io/mesh_reader.hpp"

using namespace balloon;
namespace fs = std::filesystem;

using balloon::test::scratch_dir;
using balloon::test::slurp;

namespace {
Vertices deformed_sphere(const TriMesh& m) {
  // A non-trivial deformation with full-precision coordinates, far from the origin.
  Vertices X = m.V();
  for (Eigen::Index i = 0; i < X.rows(); ++i) {
    X(i, 0) *= 1.0 + 0.3 * X(i, 2) * X(i, 2);
    X(i, 2) += std::sin(3.0 * X(i, 1)) / 7.0 + 1234.5678901234567;
  }
  return X;
}

}  // namespace

TEST_CASE("Export then import gives the same V and F: binary PLY exactly, ASCII to 1e-12", "[export]") {
  const TriMesh m = icosphere(3, 0.15);
  const Vertices X = deformed_sphere(m);
  const fs::path dir = scratch_dir("roundtrip");
  const double volume = enclosed_volume(X, m.F());
  struct Case {
    MeshFormat format;
    const char* name;
    bool exact;
  };
  for (const Case& c : {Case{MeshFormat::PlyBinary, "b.ply", true}, Case{MeshFormat::PlyAscii, "a.ply", false},
                        Case{MeshFormat::Obj, "a.obj", false}}) {
    DYNAMIC_SECTION(c.name) {
      const fs::path path = dir / c.name;
      ExportOptions o;
      o.format = c.format;
      write_mesh(path.string(), X, m.F(), o);
      const PolygonSoup s = read_mesh_file(path.string());
      REQUIRE(s.V.rows() == X.rows());
      REQUIRE(s.polygons.size() == static_cast<size_t>(m.num_faces()));
      for (int f = 0; f < m.num_faces(); ++f)
        CHECK(s.polygons[static_cast<size_t>(f)] == std::vector<int>{m.F()(f, 0), m.F()(f, 1), m.F()(f, 2)});
      const double err = (s.V - X).cwiseAbs().maxCoeff() / X.cwiseAbs().maxCoeff();
      if (c.exact) CHECK(err == 0.0);
      else CHECK(err < 1e-12);
      // Through the whole import policy: still valid, same volume.
      const ImportResult r = import_mesh(path.string());
      CHECK(r.report.accepted());
      CHECK(enclosed_volume(r.V, r.F) == Approx(volume).epsilon(1e-12));
    }
  }
  fs::remove_all(dir);
}

TEST_CASE("PLY export carries per-vertex strain and normals", "[export]") {
  const TriMesh m = icosphere(2, 1.0);
  Vertices X = 1.5 * m.V();
  const Eigen::VectorXd strain = vertex_max_of_edges(m, edge_strains(m, X));
  CHECK((strain.array() - 0.5).abs().maxCoeff() < 1e-12);  // uniform stretch by 1.5
  const fs::path dir = scratch_dir("strain");
  ExportOptions o;
  o.format = MeshFormat::PlyAscii;
  o.vertex_strain = &strain;
  o.normals = true;
  write_mesh((dir / "s.ply").string(), X, m.F(), o);
  const std::string text = slurp(dir / "s.ply");
  CHECK_THAT(text, Catch::Contains("property double strain") && Catch::Contains("property double nx"));
  // The first vertex line: x y z nx ny nz strain, normal = position direction on a sphere.
  std::istringstream body(text.substr(text.find("end_header\n") + 11));
  double v[7];
  for (double& x : v) body >> x;
  const Eigen::Vector3d p(v[0], v[1], v[2]), n(v[3], v[4], v[5]);
  CHECK(p.normalized().dot(n) > 0.99);
  CHECK(v[6] == Approx(0.5).epsilon(1e-12));
  const PolygonSoup back = read_mesh_file((dir / "s.ply").string());
  CHECK((back.V - X).cwiseAbs().maxCoeff() < 1e-12);
  fs::remove_all(dir);
}

TEST_CASE("A failed write leaves nothing behind and says why", "[export]") {
  const TriMesh m = icosphere(1, 1.0);
  CHECK_THROWS_AS(write_mesh("/nonexistent/dir/x.ply", m.V(), m.F()), IoError);
  CHECK_THROWS_WITH(write_mesh("/nonexistent/dir/x.ply", m.V(), m.F()), Catch::Contains("/nonexistent/dir/x.ply"));
  const fs::path dir = scratch_dir("fail");
  Vertices bad = m.V();
  bad(3, 1) = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(write_mesh((dir / "nan.ply").string(), bad, m.F()), InvalidInput);
  CHECK(fs::is_empty(dir));  // no file, no temporary
  // An existing file is replaced whole.
  ExportOptions obj;
  obj.format = MeshFormat::Obj;
  write_mesh((dir / "x.obj").string(), m.V(), m.F(), obj);
  write_mesh((dir / "x.obj").string(), 2.0 * m.V(), m.F(), obj);
  const PolygonSoup s = read_mesh_file((dir / "x.obj").string());
  CHECK(s.V == 2.0 * m.V());
  CHECK(std::distance(fs::directory_iterator(dir), fs::directory_iterator()) == 1);
  fs::remove_all(dir);
}

TEST_CASE("Frame names and formats", "[export]") {
  CHECK(frame_file_name(123, MeshFormat::PlyBinary) == "frame_000123.ply");
  CHECK(frame_file_name(7, MeshFormat::Obj) == "frame_000007.obj");
  CHECK(mesh_format_for("out/a.obj") == MeshFormat::Obj);
  CHECK(mesh_format_for("a.ply") == MeshFormat::PlyBinary);
  CHECK_THROWS_AS(mesh_format_for("a.stl"), InvalidInput);
}
