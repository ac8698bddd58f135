#pragma once
/// \file mesh_reader.hpp
/// Reading polygon meshes from files, exactly as stored (no welding, no repair).
///
/// OBJ, OFF, PLY (ASCII, binary little- and big-endian), STL (ASCII and binary) and VTU (VTK XML
/// UnstructuredGrid, ASCII or base64 binary, uncompressed) are read by balloon's own
/// double-precision readers, so a mesh balloon writes reads back bit for bit.
/// Every other format assimp knows (glTF/GLB, 3DS, DAE, FBX, …) is read through assimp, whose
/// Debian build stores coordinates in single precision. glTF and GLB files are Y-up by their
/// specification; they are turned to balloon's Z-up on reading: glTF (x, y, z) -> (x, -z, y).

#include <Eigen/Core>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "balloon/geometry/tri_mesh.hpp"

namespace balloon {

/// A polygon soup as a file stores it.
struct PolygonSoup {
  Vertices V;                               ///< #V by 3 positions, as stored
  std::vector<std::vector<int>> polygons;   ///< 0-based vertex indices, any number of corners
  std::string format;                       ///< "obj", "off", "ply-ascii", "ply-binary-le", "stl-binary", …
  std::string reader;                       ///< "balloon" or "assimp"
  long skipped_elements = 0;                ///< points and lines, which are not surface
  int parts = 1;                            ///< objects / solids / meshes the file held
  /// Per-vertex arrays the file stores, by name, #V rows each (VTU point data with one or three
  /// components, e.g. a balloon frame's `strain`, `velocity`, `body`); empty for other formats.
  std::map<std::string, Eigen::MatrixXd> point_data;
};

/// Which reader to use.
enum class MeshReader {
  Auto,     ///< balloon's own for OBJ, OFF, PLY, STL; assimp for the rest
  Native,   ///< balloon's own only (error for other formats)
  Assimp,   ///< assimp for every format (single precision)
};

/// Limits that protect against hostile or accidental huge inputs.
struct ReadLimits {
  long max_vertices = 20'000'000;
  long max_faces = 20'000'000;
  /// Largest |coordinate| accepted, in file units: beyond it the file is in the wrong units or
  /// broken (and squares of its coordinates would overflow).
  double max_coordinate = 1e9;
};

/// Reads the mesh file at `path`; the format comes from the extension, checked against the content.
/// Throws IoError if the file is missing, a directory, unreadable, empty, truncated or malformed
/// (the message names the file, the line or byte offset, the defect and the fix), or over `limits`.
PolygonSoup read_mesh_file(const std::string& path, MeshReader reader = MeshReader::Auto,
                           const ReadLimits& limits = {});

/// Parses a mesh held in memory with balloon's own readers. `format` is "obj", "off", "ply",
/// "stl" or "vtu". `name` is used in messages. Throws IoError as read_mesh_file does.
PolygonSoup parse_mesh(std::string_view bytes, const std::string& format,
                       const std::string& name = "<memory>", const ReadLimits& limits = {});

/// The lower-case extension of `path` without the dot ("" if none).
std::string file_extension(const std::string& path);

}  // namespace balloon
