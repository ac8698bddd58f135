#pragma once
/// \file frame_format.hpp
/// The formats a run's frames can be written in (`output.frame_format`, docs/formats.md) and their
/// names; the writers are in frame_writers.hpp.

#include <string>
#include <vector>

#include "balloon/io/export.hpp"

namespace balloon {

/// What `output.frame_format` names.
enum class FrameFormat {
  Ply,       ///< "ply": frame_NNNNNN.ply, binary, with normals, `strain` (and `body` for several bodies)
  PlyAscii,  ///< "ply_ascii": the same as ASCII
  Obj,       ///< "obj": frame_NNNNNN.obj (one `o body_N` group per body for several bodies)
  Vtu,       ///< "vtu": frame_NNNNNN.vtu (MeshFormat::Vtu) and frames.pvd listing them with their times
  Pc2,       ///< "pc2": envelope.obj (the first frame) and frames.pc2 holding every frame
  Glb,       ///< "glb": frame_NNNNNN.glb (MeshFormat::Glb)
};

/// The scene's name of a format: "ply", "ply_ascii", "obj", "vtu", "pc2" or "glb".
const char* frame_format_name(FrameFormat format);

/// Every format's name, in the order of the enum.
std::vector<std::string> frame_format_names();

/// The format a name stands for. Throws InvalidInput naming the value and the allowed names.
FrameFormat parse_frame_format(const std::string& name);

/// The mesh file format of a frame format's files (for Pc2, that of envelope.obj: Obj).
MeshFormat frame_mesh_format(FrameFormat format);

}  // namespace balloon
