#pragma once
/// \file check_report.hpp
/// What `balloon check` does, as a library call: import (or build) a mesh, validate it, measure
/// it, and set CGAL's reference measures next to ours; and the report as JSON text (exactly what
/// `balloon check --json` prints). The command line and the Python module share it.

#include <string>
#include <vector>

#include "balloon/geometry/measures.hpp"
#include "balloon/geometry/reference_measures.hpp"
#include "balloon/geometry/validation.hpp"
#include "balloon/io/import.hpp"

namespace balloon {

/// The options of `balloon check`, one per flag. The import options apply to a mesh file only.
struct CheckOptions {
  double radius = 1.0;          ///< radius of an `icosphere:LEVEL` mesh, m (--radius)
  bool weld = true;             ///< false: --no-weld
  double weld_tolerance = 0.0;  ///< --weld-tolerance, relative to the bounding-box diagonal
  /// --repair: each "degenerate" (remove degenerate faces), "stitch" (stitch borders) or "all".
  std::vector<std::string> repairs;
  bool keep_largest = false;    ///< --keep-largest
  MeshReader reader = MeshReader::Auto;  ///< --reader
  long max_faces = 20'000'000;  ///< --max-faces
  bool self_intersections = true;  ///< false: --no-self-intersections
  ValidationOptions::Threads threads = ValidationOptions::Threads::Auto;  ///< --sequential, --parallel
};

/// Everything `balloon check` found.
struct CheckResult {
  std::string mesh;          ///< the spec checked: a path or "icosphere:LEVEL"
  bool from_file = false;    ///< false for icosphere:LEVEL
  double radius = 1.0;       ///< the icosphere's radius (from_file false)
  ImportReport import;       ///< what the importer did (from_file true)
  ValidationReport report;   ///< the validation of the mesh as imported
  MeshMeasures measures;     ///< ours
  bool has_reference = false;  ///< closed, consistently oriented and manifold: CGAL's measures ran
  ReferenceMeasures reference;
  /// Wall time of each part, s.
  double load_seconds = 0, validate_seconds = 0, measure_seconds = 0, reference_seconds = 0;
  /// No defect among the checks that ran (report.is_valid_envelope()): `balloon check` exits 0.
  bool valid() const { return report.is_valid_envelope(); }
};

/// Checks `mesh`: a mesh file (imported by import_mesh with options.import) or icosphere:LEVEL.
/// Throws InvalidInput for a bad spec (not icosphere:LEVEL with LEVEL 0..7, a radius that is not
/// positive and finite) or, for a file, a repair that is none of the three, IoError when the file cannot be read (or has more faces than
/// options.max_faces). A defective mesh is no error: the result says what is wrong.
CheckResult check_mesh(const std::string& mesh, const CheckOptions& options = {});

/// The one-line verdict ("valid envelope", "NOT a valid envelope (2 defect kinds)", with
/// "self-intersections not checked" where that test did not run).
std::string check_verdict(const ValidationReport& report);

/// The result as the JSON text `balloon check --json` prints (indented by 2, ASCII only; no
/// trailing newline): mesh, valid, self_intersections_checked, verdict, counts, defects,
/// measures, cgal (when it ran), import (a file) or sphere (an icosphere), seconds.
std::string check_report_json(const CheckResult& result);

}  // namespace balloon
