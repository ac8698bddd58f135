#pragma once
/// \file export.hpp
/// Writing (deformed) meshes as OBJ, PLY, VTU (ParaView) and GLB (glTF 2.0 binary). Every file is
/// written to a temporary name beside its target and renamed into place only when complete, so a
/// reader never sees half a file. (Sequences of frames, and the Point Cache 2 format: frame_writers.hpp.)

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "balloon/geometry/tri_mesh.hpp"

namespace balloon {

enum class MeshFormat {
  Obj,        ///< Wavefront OBJ, `%.17g` coordinates (round-trips doubles exactly)
  PlyAscii,   ///< PLY ASCII, double coordinates, `%.17g`
  PlyBinary,  ///< PLY binary little-endian, double coordinates (exact)
  /// VTK XML UnstructuredGrid (ParaView), base64 binary, Float64 points (exact), VTK_TRIANGLE
  /// cells and the point data `strain`, `velocity` (3 components) and `body` (Int32; 0 for one
  /// body); the time as the field TimeValue. Written by balloon itself (no VTK).
  Vtu,
  /// glTF 2.0 binary through assimp's "glb2" exporter: one mesh (and node) per body, float32
  /// positions in glTF's frame (+Y up: balloon's (x, y, z) is stored as (x, z, -y); balloon's
  /// importer turns it back), vertex normals (with `normals`) and, with a strain, COLOR_0 by
  /// render's colour scale (0 to strain_colour_max).
  Glb,
};

/// Extra per-vertex data for PLY (OBJ ignores it).
struct ExportOptions {
  MeshFormat format = MeshFormat::PlyBinary;
  const Eigen::VectorXd* vertex_strain = nullptr;  ///< #V, written as property `strain`
  bool normals = false;                             ///< area-weighted vertex normals nx, ny, nz
  /// #V, non-decreasing: which body each vertex belongs to (several bodies in one file). PLY:
  /// property `body` (int); OBJ: one `o body_N` group per body, with its vertices and faces.
  const Eigen::VectorXi* vertex_body = nullptr;
  std::string comment;                              ///< one line, written in the header
  /// VTU: #V by 3 vertex velocities, written as point data `velocity` (zeros when null).
  const Vertices* vertex_velocity = nullptr;
  /// VTU: the frame's time in s, written as the field TimeValue (not written when NaN).
  double time = std::numeric_limits<double>::quiet_NaN();
  /// GLB: the name of each body's mesh and node, by body index (missing ones: "body_N").
  std::vector<std::string> body_names;
  /// GLB: the strain at the top of the vertex colours' scale (<= 0: the largest strain given).
  double strain_colour_max = 0.0;
};

/// Writes (V #V by 3, F #F by 3) to `path` in options.format. Throws IoError (naming the file and
/// the system's reason: no such directory, permission denied, disk full; or assimp's, for GLB) if
/// it cannot be written completely; then no file is left at `path` or under a temporary name.
/// Throws InvalidInput if F indexes outside V, vertex_strain, vertex_velocity or vertex_body has
/// the wrong size, vertex_body decreases, or a face joins vertices of two bodies.
void write_mesh(const std::string& path, const Vertices& V, const Faces& F,
                const ExportOptions& options = {});

/// The format named by a path's extension: .obj -> Obj, .ply -> PlyBinary, .vtu -> Vtu,
/// .glb -> Glb. Throws InvalidInput for anything else.
MeshFormat mesh_format_for(const std::string& path);

/// The file extension of a format, without the dot: "obj", "ply", "vtu", "glb".
const char* mesh_format_extension(MeshFormat format);

/// "frame_000123.ply" (or .obj, .vtu, .glb) for frame `index` (>= 0).
std::string frame_file_name(long index, MeshFormat format);

/// Writes `contents` to `path` through a temporary file and a rename. Throws IoError.
void write_file_atomically(const std::string& path, const std::string& contents);

/// A file written piece by piece that appears under its name only when complete: it lives under
/// a hidden temporary name beside the target until commit() renames it; destroyed without
/// commit(), it is removed. Memory stays bounded however much is written.
class AtomicWriter {
 public:
  /// Creates the temporary file. Throws IoError (naming `path` and the system's reason).
  explicit AtomicWriter(std::string path);
  ~AtomicWriter();
  AtomicWriter(const AtomicWriter&) = delete;
  AtomicWriter& operator=(const AtomicWriter&) = delete;
  /// Appends bytes (buffered). Throws IoError on a failed write (disk full), removing the file.
  void write(const std::string& bytes);
  /// Flushes, syncs and renames into place. Throws IoError, leaving nothing behind.
  void commit();

 private:
  void flush();
  [[noreturn]] void fail(const char* what, int err);
  std::string path_, tmp_, buffer_;
  int fd_ = -1;
};

}  // namespace balloon
