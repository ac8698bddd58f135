#pragma once
/// \file render.hpp
/// Pictures of an envelope: Embree ray casting, shaded, coloured by edge strain, with a legend.

#include <Eigen/Core>
#include <array>
#include <string>
#include <utility>
#include <vector>

#include "balloon/geometry/tri_mesh.hpp"

namespace balloon {

struct RenderOptions {
  int width = 800;
  int height = 600;
  /// Direction the camera looks along (from the camera towards the envelope).
  Eigen::Vector3d view = Eigen::Vector3d(-1.0, -0.8, -0.45);
  /// Up direction of the image.
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  /// Strain at the top of the colour scale; ≤ 0 picks the largest strain in the picture.
  double strain_max = 0.0;
  /// Draw the colour bar with its scale.
  bool legend = true;
  /// Polylines drawn as dark lines where nothing nearer hides them (tethers; each #points by 3), m.
  std::vector<Vertices> lines;
  /// Points drawn as dark squares where nothing nearer hides them (payloads), m.
  std::vector<Eigen::Vector3d> points;
  /// Planes (a point and a normal each) drawn as a chequered ground where a pixel's ray meets
  /// one before the envelope (floors, ceilings, walls), squares of a third of the picture's
  /// radius, within twice that radius of the picture's centre.
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> planes;
  /// The picture is fitted to the envelope, the lines and the points (false: to the envelope).
  bool fit_all = true;
};

/// The colour scale of the pictures (and of GLB frames' vertex colours): viridis-like, dark blue
/// at 0 through teal and green to yellow at 1, as 8-bit RGB. `fraction` is clamped to [0, 1].
std::array<unsigned char, 3> strain_colour(double fraction);

/// One labelled tick of the colour bar.
struct ColourBarTick {
  double value;       ///< the strain at the tick
  std::string label;  ///< how it is written, e.g. "0.00025", "2.5", "1e5"
};

/// The colour bar's ticks for a scale from 0 to `top` (> 0, finite): 0 and the multiples of a
/// round step (1, 2, 2.5 or 5 times a power of ten, about top / 4) up to `top`, three to seven
/// of them, each labelled with as few digits as tell it exactly ("%.3g", exponents written
/// "1e5", "2.5e-7"), so the labels are distinct for any range. Throws InvalidInput for a top
/// that is not finite and > 0.
std::vector<ColourBarTick> colour_bar_ticks(double top);

/// Renders the mesh (X #V by 3, F #F by 3) orthographically, fitted to the frame, shaded by a
/// headlight, coloured by `vertex_strain` (#V, interpolated across faces; null for plain grey),
/// and writes a PNG to `path` (temporary file + rename). Throws InvalidInput for a bad size or
/// strain vector, IoError if the file cannot be written.
void render_png(const std::string& path, const Vertices& X, const Faces& F,
                const Eigen::VectorXd* vertex_strain, const RenderOptions& options = {});

}  // namespace balloon
