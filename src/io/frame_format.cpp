#include "balloon/io/frame_format.hpp"

#include "balloon/errors.hpp"

namespace balloon {
namespace {

constexpr FrameFormat kFormats[] = {FrameFormat::Ply, FrameFormat::PlyAscii, FrameFormat::Obj,
                                    FrameFormat::Vtu, FrameFormat::Pc2,      FrameFormat::Glb};

}  // namespace

const char* frame_format_name(FrameFormat f) {
  switch (f) {
    case FrameFormat::Ply: return "ply";
    case FrameFormat::PlyAscii: return "ply_ascii";
    case FrameFormat::Obj: return "obj";
    case FrameFormat::Vtu: return "vtu";
    case FrameFormat::Pc2: return "pc2";
    case FrameFormat::Glb: return "glb";
  }
  return "ply";
}

std::vector<std::string> frame_format_names() {
  std::vector<std::string> names;
  for (FrameFormat f : kFormats) names.emplace_back(frame_format_name(f));
  return names;
}

FrameFormat parse_frame_format(const std::string& name) {
  for (FrameFormat f : kFormats)
    if (name == frame_format_name(f)) return f;
  std::string list;
  for (const std::string& n : frame_format_names()) list += (list.empty() ? "" : ", ") + n;
  throw InvalidInput("\"" + printable(name, 40) + "\" is not a frame format; use one of " + list);
}

MeshFormat frame_mesh_format(FrameFormat f) {
  switch (f) {
    case FrameFormat::Ply: return MeshFormat::PlyBinary;
    case FrameFormat::PlyAscii: return MeshFormat::PlyAscii;
    case FrameFormat::Vtu: return MeshFormat::Vtu;
    case FrameFormat::Glb: return MeshFormat::Glb;
    case FrameFormat::Obj:
    case FrameFormat::Pc2: return MeshFormat::Obj;
  }
  return MeshFormat::PlyBinary;
}

}  // namespace balloon
