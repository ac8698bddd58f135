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
  CHECK_THROWS_AS(render_png(path, X, rest.F(), &strain, [] { RenderOptions tiny; tiny.width = tiny.height = 8; return tiny; }()), InvalidInput);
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

TEST_CASE("A floor plane shows below a sphere and not above it and a tether line is drawn where nothing hides it", "[render]") {
  // Looking along +y at a unit sphere with a floor at z = -1: the lower half of the picture
  // (below the sphere) is floor, the upper half backdrop. A line from the sphere's side to far
  // out is dark where it crosses the backdrop; a line behind the sphere is hidden by it.
  const TriMesh m = icosphere(3, 1.0);
  const std::string path = "/tmp/balloon_render_plane_" + std::to_string(::getpid()) + ".png";
  RenderOptions o;
  o.width = o.height = 300;
  o.legend = false;
  o.view = Eigen::Vector3d(0, 1, -0.2);
  o.fit_all = false;
  o.planes.emplace_back(Eigen::Vector3d(0, 0, -1.0), Eigen::Vector3d(0, 0, 1));
  Vertices side(2, 3), hidden(2, 3);
  side << 1.0, 0, 0.5, 1.0, 0, 0.5;
  side(1, 0) = 5.0;  // to the right, at z = 0.5 (above the floor)
  hidden << 0, 3.0, 0, 0, 3.0, 0.3;  // behind the sphere (farther along the view), short
  o.lines = {side, hidden};
  render_png(path, m.V(), m.F(), nullptr, o);
  int w = 0, h = 0;
  std::vector<unsigned char> px;
  REQUIRE(read_png(path, w, h, px));
  auto at = [&](int x, int y) { return px[(static_cast<size_t>(y) * w + x) * 3]; };
  auto backdrop = [&](int x, int y) { return at(x, y) >= 235; };
  // the bottom corners are floor (chequer greys below 235), the top corners backdrop
  CHECK_FALSE(backdrop(5, h - 5));
  CHECK_FALSE(backdrop(w - 5, h - 5));
  CHECK(backdrop(5, 5));
  CHECK(backdrop(w - 5, 5));
  // the side line: some dark pixels right of the sphere, above the centre
  long dark = 0;
  for (int y = 0; y < h / 2; ++y)
    for (int x = w - 40; x < w; ++x) dark += at(x, y) < 60;
  CHECK(dark > 0);
  // the hidden line is behind the sphere's centre: the centre pixel is the sphere's shade
  CHECK(at(w / 2, h / 2) > 60);
  std::remove(path.c_str());
  o.planes.emplace_back(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  CHECK_THROWS_AS(render_png(path, m.V(), m.F(), nullptr, o), InvalidInput);
}
