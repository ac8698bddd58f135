#pragma once
// Private to balloon_io: the bytes of the VTU and GLB mesh files (write_mesh writes them whole,
// through a temporary file), and balloon's own VTU reader.

#include <Eigen/Core>
#include <string>
#include <string_view>

#include "balloon/geometry/tri_mesh.hpp"
#include "balloon/io/export.hpp"
#include "balloon/io/mesh_reader.hpp"

namespace balloon::detail {

/// A VTK XML UnstructuredGrid of (V, F) with the point data of `options` (export.hpp, Vtu).
/// Preconditions: write_mesh's checks passed (indices, sizes).
std::string vtu_bytes(const Vertices& V, const Faces& F, const ExportOptions& options);

/// A glTF 2.0 binary of (V, F) made by assimp's "glb2" exporter (export.hpp, Glb). `path` names
/// the file in messages. Preconditions as vtu_bytes. Throws IoError when assimp cannot export.
std::string glb_bytes(const std::string& path, const Vertices& V, const Faces& F, const ExportOptions& options);

/// Reads a VTK XML UnstructuredGrid (.vtu): ASCII or base64 binary data arrays inline, without
/// compression, UInt32 or UInt64 headers, little-endian. Triangles, quads and polygons become
/// polygons; vertices, lines and volume cells are counted in skipped_elements; the point data
/// arrays (one or three components) go to soup.point_data. Throws IoError naming `name`, the array
/// and the defect (appended or compressed data: how to save the file instead), as every reader.
PolygonSoup parse_vtu(std::string_view bytes, const std::string& name, const ReadLimits& limits);

/// Standard base64 (RFC 4648, with '=' padding).
std::string base64_encode(std::string_view bytes);

}  // namespace balloon::detail
