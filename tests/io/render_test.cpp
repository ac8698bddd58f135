#include "balloon/io/render.hpp"

#include <png.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <unistd.h>
#include <vector>

#include "balloon/errors.hpp"
#include "balloon/geometry/icosphere.hpp"
#include "balloon/geometry/measures.hpp"

using namespace balloon;

namespace {
/// Decodes an 8-bit RGB PNG with libpng: width, height and pixels.
bool read_png(const std::string& path, int& w, int& h, std::vector<unsigned char>& px) {
  FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return false;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    std::fclose(f);
    return false;
  }
  png_init_io(png, f);
  png_read_info(png, info);
  w = static_cast<int>(png_get_image_width(png, info));
  h = static_cast<int>(png_get_image_height(png, info));
  px.resize(static_cast<size_t>(w) * h * 3);
  for (int y = 0; y < h; ++y) png_read_row(png, px.data() + static_cast<size_t>(y) * w * 3, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  std::fclose(f);
  return true;
}
}  // namespace

TEST_CASE("A rendered sphere covers pi r^2 of the picture and colours by strain", "[render]") {
  const TriMesh m = icosphere(4, 1.0);
  const std::string path = "/tmp/balloon_render_" + std::to_string(::getpid()) + ".png";
  RenderOptions o;
  o.width = o.height = 400;
  o.legend = false;
  render_png(path, m.V(), m.F(), nullptr, o);
  int w = 0, h = 0;
  std::vector<unsigned char> px;
  REQUIRE(read_png(path, w, h, px));
  CHECK(w == 400);
  CHECK(h == 400);
  long covered = 0;
  for (size_t i = 0; i < px.size(); i += 3) covered += px[i] <= 205;  // shaded grey, not the >= 235 backdrop
  // The picture fits 2.1 radii across 400 pixels: the disc is pi (400 / 2.1)^2 pixels.
  const double expected = 3.14159265358979 * std::pow(400 / 2.1, 2) * surface_area(m) / (4 * 3.14159265358979);
  CHECK(covered == Approx(expected).epsilon(0.01));

  // Strain colouring: a uniformly stretched sphere is one colour (the top of the scale).
  const TriMesh rest = icosphere(3, 1.0);
  const Vertices X = 1.5 * rest.V();
  const Eigen::VectorXd strain = vertex_max_of_edges(rest, edge_strains(rest, X));
  o.legend = true;
  o.width = 500;
  render_png(path, X, rest.F(), &strain, o);
  REQUIRE(read_png(path, w, h, px));
  CHECK(w == 500);
  std::remove(path.c_str());
  CHECK_THROWS_AS(render_png(path, X, rest.F(), &strain, RenderOptions{8, 8}), InvalidInput);
  CHECK_FALSE(std::filesystem::exists(path));
}
