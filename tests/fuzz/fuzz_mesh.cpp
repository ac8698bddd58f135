// libFuzzer target: mesh import from bytes. The first byte picks the format (obj, off, ply, stl, vtu);
// the rest is the file. Any input must either parse or throw balloon::IoError: never crash, hang,
// read out of bounds or allocate without bound, and a message must be printable ASCII (no byte of
// the input reaches a terminal raw). A parsed soup then goes through triangulation and
// welding, whose results must index valid vertices.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "balloon/errors.hpp"
#include "balloon/geometry/weld.hpp"
#include "balloon/io/mesh_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  static const char* formats[] = {"obj", "off", "ply", "stl", "vtu"};
  const std::string format = formats[data[0] % 5];
  const std::string bytes(reinterpret_cast<const char*>(data + 1), size - 1);
  balloon::ReadLimits limits;
  limits.max_vertices = 100000;
  limits.max_faces = 100000;
  try {
    balloon::PolygonSoup soup = balloon::parse_mesh(bytes, format, "fuzz." + format, limits);
    long non_triangles = 0;
    const balloon::Faces F = balloon::triangulate(soup.V, soup.polygons, &non_triangles);
    if (F.rows() > 0 && (F.minCoeff() < 0 || F.maxCoeff() >= soup.V.rows())) std::abort();
    const balloon::WeldResult w = balloon::weld_vertices(soup.V, 0.0);
    for (int i : w.map)
      if (i < 0 || i >= w.V.rows()) std::abort();
  } catch (const balloon::Error& e) {
    // IoError or InvalidInput; its message quotes the input as printable ASCII only.
    for (const char* c = e.what(); *c; ++c)
      if (static_cast<unsigned char>(*c) < 0x20 || static_cast<unsigned char>(*c) > 0x7e) std::abort();
  }
  return 0;
}
