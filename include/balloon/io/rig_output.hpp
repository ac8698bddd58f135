#pragma once
/// \file rig_output.hpp
/// Tethers and payloads in a run's outputs: payload columns of timeseries.csv and the strings
/// beside each frame as OBJ polylines (`l` elements), which Blender and ParaView read.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "balloon/geometry/tri_mesh.hpp"
#include "balloon/physics/contact.hpp"

namespace balloon {

/// ",payload0_x,payload0_y,payload0_z,..." for `count` payloads ("" for none).
std::string payload_columns(std::size_t count);
/// ",x,y,z" per position, appended to `out`.
void append_payload_values(std::string& out, const std::vector<Eigen::Vector3d>& positions);
/// The strings as OBJ text: each polyline's points as `v` lines, then one `l` element through
/// them; `comment` heads the file.
std::string tethers_obj(const std::vector<Vertices>& polylines, const std::string& comment);

/// Appends every edge of the mesh colliders as a two-point line (how pictures show them).
void collider_lines(const Colliders& colliders, std::vector<Vertices>& lines);

/// Reads the polylines back from such a file (its `v` and `l` lines; other lines are skipped).
/// Throws IoError if it cannot be read, InvalidInput (naming the file and line) for a malformed
/// `v` or `l` line or an index out of range.
std::vector<Vertices> read_tethers_obj(const std::string& path);

}  // namespace balloon
