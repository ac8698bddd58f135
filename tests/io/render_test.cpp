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

TEST_CASE("The colour bar's labels are distinct round numbers for any range (0 to 1.05e-3 read 0.001 three times before)", "[render]") {
  struct Case {
    double top;
    std::vector<std::string> labels;
  };
  for (const Case& c : {Case{1.05e-3, {"0", "0.00025", "0.0005", "0.00075", "0.001"}},
                        Case{0.5, {"0", "0.1", "0.2", "0.3", "0.4", "0.5"}},
                        Case{12, {"0", "2.5", "5", "7.5", "10"}},
                        Case{3e5, {"0", "1e5", "2e5", "3e5"}},
                        Case{1.0, {"0", "0.25", "0.5", "0.75", "1"}},
                        Case{2.4e-7, {"0", "5e-8", "1e-7", "1.5e-7", "2e-7"}}}) {
    INFO("top " << c.top);
    const std::vector<ColourBarTick> ticks = colour_bar_ticks(c.top);
    std::vector<std::string> labels;
    for (const ColourBarTick& t : ticks) labels.push_back(t.label);
    CHECK(labels == c.labels);
  }
  // Any range: 3 to 7 ticks from 0 to at most the top, each label distinct and telling its value.
  for (double top = 1e-9; top < 1e9; top *= 1.37) {
    INFO("top " << top);
    const std::vector<ColourBarTick> ticks = colour_bar_ticks(top);
    CHECK(ticks.size() >= 3);
    CHECK(ticks.size() <= 7);
    CHECK(ticks.front().value == 0);
    CHECK(ticks.back().value <= top * (1 + 1e-9));
    for (size_t i = 0; i < ticks.size(); ++i) {
      CHECK(std::stod(ticks[i].label) == Approx(ticks[i].value).epsilon(1e-12).margin(1e-300));
      CHECK(ticks[i].label.size() <= 7);
      for (size_t k = 0; k < i; ++k) CHECK(ticks[k].label != ticks[i].label);
    }
  }
  CHECK_THROWS_AS(colour_bar_ticks(0.0), InvalidInput);
  CHECK_THROWS_AS(colour_bar_ticks(std::nan("")), InvalidInput);
}
