#include "balloon/io/mesh_reader.hpp"

#include <catch2/catch.hpp>
#include <cstring>
#include <string>

#include "balloon/errors.hpp"
#include "support/printable_check.hpp"

using namespace balloon;

namespace {
std::string ply_binary_tetra(bool big_endian) {
  std::string s = "ply\nformat ";
  s += big_endian ? "binary_big_endian" : "binary_little_endian";
  s += " 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
       "property uchar red\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n";
  auto put = [&s, big_endian](const void* p, size_t n) {
    std::string b(static_cast<const char*>(p), n);
    if (big_endian) std::reverse(b.begin(), b.end());
    s += b;
  };
  const float v[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (const auto& p : v) {
    for (float c : p) put(&c, 4);
    const unsigned char red = 200;
    put(&red, 1);
  }
  const int f[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  for (const auto& t : f) {
    const unsigned char n = 3;
    put(&n, 1);
    for (int i : t) put(&i, 4);
  }
  return s;
}
}  // namespace

TEST_CASE("OBJ: vertices, faces with slashes, negative indices, quads, comments", "[reader]") {
  const std::string obj =
      "# a unit square pyramid\n"
      "o pyramid\n"
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0 # w omitted\n"
      "v 0.5 0.5 \\\n 1.0\n"  // line continuation
      "vn 0 0 1\nvt 0 0\n"
      "f 1/1/1 4/1/1 3/1/1 2/1/1\n"  // the base as one quad
      "f 1//1 2//1 5//1\n"
      "f -4 -3 -1\n"  // 2 3 5
      "f 3 4 5\n"
      "f 4 1 5\n"
      "l 1 2\n";
  const PolygonSoup s = parse_mesh(obj, "obj", "pyramid.obj");
  REQUIRE(s.V.rows() == 5);
  CHECK(s.V(4, 2) == 1.0);
  REQUIRE(s.polygons.size() == 5);
  CHECK(s.polygons[0] == std::vector<int>{0, 3, 2, 1});
  CHECK(s.polygons[2] == std::vector<int>{1, 2, 4});
  CHECK(s.skipped_elements == 1);
  CHECK(s.parts == 1);
  CHECK(s.reader == "balloon");
}

TEST_CASE("OBJ: errors name the file and the line", "[reader]") {
  CHECK_THROWS_WITH(parse_mesh("v 0 0\n", "obj", "a.obj"), Catch::Contains("a.obj, line 1"));
  CHECK_THROWS_WITH(parse_mesh("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n", "obj", "a.obj"),
                    Catch::Contains("vertex 9"));
  CHECK_THROWS_WITH(parse_mesh("v 0 0 nan\n", "obj", "a.obj"), Catch::Contains("not finite"));
  CHECK_THROWS_WITH(parse_mesh("v 0 0 0\nf 1 x 2\n", "obj", "a.obj"), Catch::Contains("line 2"));
  CHECK_THROWS_AS(parse_mesh("", "obj", "a.obj"), IoError);
}

TEST_CASE("OFF: counts, comments, colours, truncation", "[reader]") {
  const std::string off =
      "OFF\n# tetrahedron\n4 4 6\n0 0 0\n1 0 0\n0 1 0\n0 0 1 255 0 0\n"
      "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3 0.5 0.5 0.5\n";
  const PolygonSoup s = parse_mesh(off, "off", "t.off");
  CHECK(s.V.rows() == 4);
  CHECK(s.polygons.size() == 4);
  CHECK(s.polygons[3] == std::vector<int>{1, 2, 3});
  CHECK_THROWS_WITH(parse_mesh("OFF\n4 4 6\n0 0 0\n1 0 0\n", "off", "t.off"),
                    Catch::Contains("truncated"));
  CHECK_THROWS_WITH(parse_mesh("ply\n", "off", "t.off"), Catch::Contains("starts with 'OFF'"));
  CHECK_THROWS_WITH(parse_mesh("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 5\n", "off", "t.off"),
                    Catch::Contains("not a vertex"));
}

TEST_CASE("PLY: ASCII, binary little- and big-endian, extra properties", "[reader]") {
  const std::string ascii =
      "ply\nformat ascii 1.0\ncomment x\nelement vertex 4\nproperty double x\nproperty double y\n"
      "property double z\nproperty float confidence\nelement face 4\n"
      "property list uchar int vertex_indices\nend_header\n"
      "0 0 0 1\n1 0 0 1\n0 1 0 1\n0 0 1 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  const PolygonSoup a = parse_mesh(ascii, "ply", "t.ply");
  CHECK(a.format == "ply-ascii");
  CHECK(a.V.rows() == 4);
  CHECK(a.polygons.size() == 4);
  for (bool big : {false, true}) {
    const PolygonSoup b = parse_mesh(ply_binary_tetra(big), "ply", "t.ply");
    CHECK(b.format == (big ? "ply-binary-be" : "ply-binary-le"));
    CHECK(b.V == a.V);
    CHECK(b.polygons == a.polygons);
  }
}

TEST_CASE("PLY: truncated or lying files are refused with a reason", "[reader]") {
  const std::string full = ply_binary_tetra(false);
  for (size_t cut : {full.size() - 1, full.size() - 20, full.find("end_header") + 11}) {
    CHECK_THROWS_WITH(parse_mesh(full.substr(0, cut), "ply", "t.ply"), Catch::Contains("truncated"));
  }
  CHECK_THROWS_WITH(parse_mesh("ply\nformat ascii 1.0\nelement vertex 99999999999\nend_header\n", "ply", "t.ply"),
                    Catch::Contains("t.ply"));
  CHECK_THROWS_WITH(parse_mesh("solid x\n", "ply", "t.ply"), Catch::Contains("starts with the line 'ply'"));
}

TEST_CASE("STL: ASCII with two solids, binary, truncated binary", "[reader]") {
  const std::string ascii =
      "solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\n"
      "endfacet\nendsolid a\nsolid b\nfacet normal 0 0 1\nouter loop\nvertex 0 0 1\nvertex 1 0 1\n"
      "vertex 0 1 1\nendloop\nendfacet\nendsolid b\n";
  const PolygonSoup a = parse_mesh(ascii, "stl", "t.stl");
  CHECK(a.format == "stl-ascii");
  CHECK(a.parts == 2);
  CHECK(a.V.rows() == 6);  // STL never shares corners
  CHECK(a.polygons.size() == 2);

  std::string bin(80, ' ');
  const uint32_t n = 2;
  bin.append(reinterpret_cast<const char*>(&n), 4);
  for (int t = 0; t < 2; ++t) {
    float rec[12] = {0, 0, 1, 0, 0, static_cast<float>(t), 1, 0, static_cast<float>(t), 0, 1, static_cast<float>(t)};
    bin.append(reinterpret_cast<const char*>(rec), 48);
    bin.append(2, '\0');
  }
  const PolygonSoup b = parse_mesh(bin, "stl", "t.stl");
  CHECK(b.format == "stl-binary");
  CHECK(b.V.rows() == 6);
  CHECK(b.V(5, 2) == 1.0);
  CHECK_THROWS_WITH(parse_mesh(bin.substr(0, bin.size() - 7), "stl", "t.stl"),
                    Catch::Contains("truncated"));
}

TEST_CASE("read_mesh_file: missing file, directory, empty file, unknown extension", "[reader]") {
  CHECK_THROWS_WITH(read_mesh_file("/nonexistent/x.obj"), Catch::Contains("no such file"));
  CHECK_THROWS_WITH(read_mesh_file("/tmp"), Catch::Contains("is a directory"));
  CHECK_THROWS_WITH(read_mesh_file("x.glb", MeshReader::Native), Catch::Contains("no such file"));
  CHECK(file_extension("a/b/C.PLY") == "ply");
  CHECK(file_extension("noext") == "");
}

namespace {
/// The message parse_mesh refuses `bytes` with ("(accepted)" if it does not).
std::string refusal(const std::string& bytes, const std::string& format, const std::string& name = "m") {
  try {
    parse_mesh(bytes, format, name);
  } catch (const IoError& e) {
    return e.what();
  }
  return "(accepted)";
}
}  // namespace

TEST_CASE("Readers quote the file's bytes in messages as printable text: ESC, CR, NUL, 0xff escaped", "[reader][printable]") {
  using namespace std::string_literals;
  // A binary STL whose header starts with "solid" (common) is read as ASCII STL and refused at
  // its first binary token.
  const std::string s = refusal("solid x\n\x1b[31m\0\xff\x91W\r\n"s, "stl", "a.stl");
  CHECK(s == "a.stl, line 2: unexpected '\\x1b[31m\\x00\\xff\\x91W' in ASCII STL");
  CHECK(test::printable_ascii(s));
  const std::string o = refusal("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 \x1b]0;title\x07\n", "obj", "a.obj");
  CHECK(o == "a.obj, line 4: face corner '\\x1b]0;title\\x07' is not a vertex index (1-based, or negative to count back)");
  const std::string off = refusal("\x1b[2JOF\n", "off", "a.off");
  CHECK(off == "a.off, line 1: an OFF file starts with 'OFF' (got '\\x1b[2JOF'); is the extension right?");
  const std::string off2 = refusal("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 \x9b""2\n", "off", "a.off");
  CHECK_THAT(off2, Catch::Contains("face index '\\x9b2' is not a vertex"));
  const std::string ply = refusal("ply\nformat ascii 1.0\nelement \x1b[5m 2\nend_header\n", "ply", "a.ply");
  CHECK_THAT(ply, Catch::StartsWith("a.ply, element '\\x1b[5m': the header promises 2 items"));
  const std::string ply2 = refusal("ply\nformat \xff\xfe 1.0\nend_header\n", "ply", "a.ply");
  CHECK_THAT(ply2, Catch::Contains("unknown PLY format '\\xff\\xfe'"));
  const std::string ply3 = refusal("ply\nformat ascii 1.0\n\x1b[8mhidden\nend_header\n", "ply", "a.ply");
  CHECK_THAT(ply3, Catch::Contains("unknown header line '\\x1b[8mhidden'"));
  const std::string ply4 = refusal("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                                   "property float z\nend_header\n0 0 \x1b[1m\n", "ply", "a.ply");
  CHECK_THAT(ply4, Catch::Contains("'\\x1b[1m' is not a number"));
  for (const std::string& m : {o, off, off2, ply, ply2, ply3, ply4}) CHECK(test::printable_ascii(m));
  // Quotes are cut at 40 bytes of the file.
  const std::string longer = refusal("solid\n" + std::string(100, 'Z') + "\n", "stl");
  CHECK_THAT(longer, Catch::Contains("'" + std::string(40, 'Z') + "...'"));
  // The file name and the format are escaped too.
  CHECK_THAT(refusal("", "obj", "evil\x1b[31m\r.obj"), Catch::StartsWith("evil\\x1b[31m\\r.obj: the file is empty"));
  CHECK_THAT(refusal("x", "\x1b[0m", "m"), Catch::Contains("not '\\x1b[0m'"));
  CHECK_THROWS_WITH(read_mesh_file("/nonexistent/\x1b[31mx.obj"), Catch::StartsWith("/nonexistent/\\x1b[31mx.obj: no such file"));
}
