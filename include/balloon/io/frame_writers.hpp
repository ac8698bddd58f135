#pragma once
/// \file frame_writers.hpp
/// A run's mesh frames in the format a scene asks for (`output.frame_format`, docs/formats.md):
/// one file per frame (PLY, OBJ, GLB; VTU with the ParaView collection frames.pvd), or one Point
/// Cache 2 file of every frame beside the mesh it deforms (frames.pc2 and envelope.obj, for
/// Blender's Mesh Cache modifier). Every file is whole whenever the run stops: per-frame files and
/// frames.pvd are written to a temporary name and renamed; frames.pc2 grows under a temporary
/// name, its sample count kept current, and is renamed into place by finish().

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "balloon/geometry/tri_mesh.hpp"
#include "balloon/io/export.hpp"
#include "balloon/io/frame_format.hpp"

namespace balloon {

/// One frame's state.
struct Frame {
  double time = 0;                          ///< s
  const Vertices* positions = nullptr;      ///< #V by 3, required
  const Eigen::VectorXd* strain = nullptr;  ///< #V per-vertex strain, or null (zeros)
  const Vertices* velocities = nullptr;     ///< #V by 3 (VTU), or null (zeros)
  std::string comment;                      ///< one line for the file's header (PLY, OBJ, VTU)
};

/// Writes a run's frames, numbered from 0, into one directory.
class FrameWriter {
 public:
  /// Frames of a mesh of `vertices` vertices and faces F (indices into the frames' positions), to
  /// be written into the existing directory `out_dir`. `vertex_body` (#V, non-decreasing, or
  /// empty for one body) tells which body each vertex is of; `body_names` names them (GLB nodes,
  /// envelope.obj's header); `strain_colour_max` tops GLB's vertex colour scale. Nothing is
  /// written before the first frame. Throws InvalidInput if F indexes outside the vertices or
  /// vertex_body has the wrong size.
  FrameWriter(std::string out_dir, FrameFormat format, Eigen::Index vertices, Faces F,
              Eigen::VectorXi vertex_body = {}, std::vector<std::string> body_names = {},
              double strain_colour_max = 0.0);
  /// An unfinished cache's temporary file is removed (finish() puts it in place).
  ~FrameWriter();
  FrameWriter(const FrameWriter&) = delete;
  FrameWriter& operator=(const FrameWriter&) = delete;

  /// Writes frame number frames(): its file (and rewrites frames.pvd), or for Pc2 its sample (the
  /// first frame writes envelope.obj too). Throws InvalidInput if the positions (or strain,
  /// velocities) are missing or have another vertex count than the writer's: a cache needs the
  /// same vertices in the same order in every frame, popped or not. Throws IoError if a file
  /// cannot be written; that frame is then not counted, the files already written stay whole, and
  /// for Pc2 the cache (which cannot be completed) is removed.
  void write(const Frame& frame);

  /// Puts the outputs that span the frames in place: frames.pc2, with every sample written (a
  /// no-op for the other formats, whose files are in place already, and once the cache is in
  /// place or lost). Call it wherever the run stops. Throws IoError if it cannot be renamed.
  void finish();

  /// Frames written so far.
  long frames() const { return static_cast<long>(times_.size()); }
  /// Their times, s.
  const std::vector<double>& times() const { return times_; }
  /// The format.
  FrameFormat format() const { return format_; }
  /// "frame_000123": the stem of frame i's file (and of a picture of it).
  static std::string frame_stem(long i);

 private:
  class Cache;
  std::string out_dir_;
  FrameFormat format_;
  Eigen::Index vertices_;
  Faces F_;
  Eigen::VectorXi body_;
  std::vector<std::string> names_;
  double colour_max_;
  std::vector<double> times_;
  std::string pvd_;  // frames.pvd's <DataSet> lines so far
  std::unique_ptr<Cache> cache_;
};

}  // namespace balloon
