#pragma once
// Private: reading any format assimp knows into a PolygonSoup.

#include <string>

#include "balloon/io/mesh_reader.hpp"

namespace balloon::detail {

/// Reads `path` with assimp (aiProcess_PreTransformVertices to bake node transforms; polygons are
/// kept as stored). glTF and GLB (Y up by their specification) are turned Z up:
/// (x, y, z) -> (x, -z, y). Throws IoError with assimp's own message when it cannot read the file.
PolygonSoup read_with_assimp(const std::string& path, const ReadLimits& limits);

}  // namespace balloon::detail
