#pragma once
/// \file render.hpp
/// Pictures of an envelope: Embree ray casting, shaded, coloured by edge strain, with a legend.

#include <Eigen/Core>
#include <string>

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
};

/// Renders the mesh (X #V by 3, F #F by 3) orthographically, fitted to the frame, shaded by a
/// headlight, coloured by `vertex_strain` (#V, interpolated across faces; null for plain grey),
/// and writes a PNG to `path` (temporary file + rename). Throws InvalidInput for a bad size or
/// strain vector, IoError if the file cannot be written.
void render_png(const std::string& path, const Vertices& X, const Faces& F,
                const Eigen::VectorXd* vertex_strain, const RenderOptions& options = {});

}  // namespace balloon
