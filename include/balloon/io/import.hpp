#pragma once
/// \file import.hpp
/// Envelopes from files: read, triangulate, weld, validate, and fix only what is safe or asked for.
///
/// The policy (every step is recorded in the report, in order):
///  1. read the file as stored (mesh_reader.hpp); triangulate polygons;
///  2. weld vertices by position (exact, or within a tolerance relative to the bounding-box
///     diagonal) and drop vertices no face uses;
///  3. explicit repairs, only when asked: remove degenerate faces, stitch borders;
///  4. orientation: a closed, manifold, consistently oriented but inward mesh is flipped; a closed
///     mesh with inconsistent winding is oriented with CGAL (orient_polygon_soup, then
///     orient_to_bound_a_volume);
///  5. several components: kept as they are (and refused), or the largest is kept when asked;
///  6. validate; the envelope is accepted only with no defect left.

#include <string>
#include <vector>

#include "balloon/geometry/tri_mesh.hpp"
#include "balloon/geometry/validation.hpp"
#include "balloon/io/mesh_reader.hpp"

namespace balloon {

struct ImportOptions {
  MeshReader reader = MeshReader::Auto;
  ReadLimits limits;
  bool weld = true;               ///< weld vertices by position (assimp and STL split them)
  double weld_tolerance = 0.0;    ///< relative to the bounding-box diagonal; 0 = exact positions
  bool remove_degenerate = false; ///< repair: drop zero-area and duplicate faces
  bool stitch = false;            ///< repair: stitch coincident boundary edges
  bool keep_largest = false;      ///< keep only the largest connected component
  bool self_intersections = true; ///< run CGAL's self-intersection test (the costly check)
};

/// One thing the importer did, with what it changed.
struct ImportStep {
  std::string name;    ///< "read", "triangulate", "weld", "remove_unused", "remove_degenerate",
                       ///< "stitch", "flip", "orient", "keep_largest"
  long count = 0;      ///< how many vertices / faces / components it changed
  std::string detail;  ///< one sentence, including any defect the step caused
};

struct ImportReport {
  std::string path;
  std::string format;
  std::string reader;
  long file_vertices = 0;
  long file_polygons = 0;
  long non_triangle_polygons = 0;
  long skipped_elements = 0;
  int parts = 1;
  ValidationReport as_stored;     ///< the triangulated file before welding (no self-intersection test)
  ValidationReport welded;        ///< after welding, before repairs and orientation
  ValidationReport final;         ///< what the envelope is
  std::vector<ImportStep> steps;
  bool accepted() const { return final.is_valid_envelope(); }
  /// Multi-line human-readable account: the steps, then the verdict with each defect's sentence
  /// and the option that would fix it, where there is one. The path and format are quoted with
  /// printable() (errors.hpp).
  std::string describe() const;
};

/// The import option that may repair a defect of this kind ("--repair degenerate", ...), or null.
const char* repair_hint(DefectKind kind);

/// The imported mesh, valid or not, with its report.
struct ImportResult {
  Vertices V;  ///< #V by 3
  Faces F;     ///< #F by 3
  ImportReport report;
};

/// Runs the import policy on `path`. Never refuses a readable mesh: the report says what is wrong.
/// Throws IoError when the file cannot be read (missing, unreadable, malformed, over the limits).
ImportResult import_mesh(const std::string& path, const ImportOptions& options = {});

/// Runs the import policy on an in-memory soup (as from read_mesh_file or parse_mesh).
ImportResult import_soup(PolygonSoup soup, const std::string& name, const ImportOptions& options = {});

/// Imports an envelope that must be valid. Throws IoError as import_mesh does, and InvalidInput
/// (whose message is the report's account, naming the file, each defect and the fix) when the
/// mesh is not a valid envelope after the policy.
TriMesh load_envelope(const std::string& path, const ImportOptions& options = {},
                      ImportReport* report = nullptr);

}  // namespace balloon
