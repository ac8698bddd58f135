#include "balloon/io/render.hpp"

#include <png.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "balloon/errors.hpp"
#include "balloon/io/export.hpp"
#include "common/fp_guard.hpp"
#include "geometry/embree_scene.hpp"

namespace balloon {
namespace {

using Rgb = std::array<unsigned char, 3>;

Rgb colour(double t) { return strain_colour(t); }

/// A 3×5 pixel font for the legend's numbers and its label.
const char* glyph(char ch) {
  switch (ch) {
    case '0': return "111101101101111";
    case '1': return "010110010010111";
    case '2': return "111001111100111";
    case '3': return "111001111001111";
    case '4': return "101101111001001";
    case '5': return "111100111001111";
    case '6': return "111100111101111";
    case '7': return "111001001001001";
    case '8': return "111101111101111";
    case '9': return "111101111001111";
    case '.': return "000000000000010";
    case '-': return "000000111000000";
    case 'e': return "000011111100011";
    case 's': return "000011110001110";
    case 't': return "010111010010011";
    case 'r': return "000101110100100";
    case 'a': return "000011101101011";
    case 'i': return "010000010010010";
    case 'n': return "000110101101101";
    default: return "000000000000000";
  }
}

struct Image {
  int w, h;
  std::vector<unsigned char> px;
  Image(int width, int height) : w(width), h(height), px(static_cast<size_t>(width) * height * 3, 255) {}
  void set(int x, int y, const Rgb& c) {
    if (x < 0 || y < 0 || x >= w || y >= h) return;
    const size_t i = (static_cast<size_t>(y) * w + x) * 3;
    px[i] = c[0];
    px[i + 1] = c[1];
    px[i + 2] = c[2];
  }
  void text(int x, int y, const std::string& s, int scale, const Rgb& c) {
    for (char ch : s) {
      const char* g = glyph(ch);
      for (int r = 0; r < 5; ++r)
        for (int q = 0; q < 3; ++q)
          if (g[r * 3 + q] == '1')
            for (int a = 0; a < scale; ++a)
              for (int b = 0; b < scale; ++b) set(x + q * scale + a, y + r * scale + b, c);
      x += 4 * scale;
    }
  }
};

void write_png(const std::string& path, const Image& img) {
  std::string bytes;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) throw IoError(printable(path) + ": cannot start the PNG encoder");
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw IoError(printable(path) + ": PNG encoding failed");
  }
  png_set_write_fn(
      png, &bytes,
      [](png_structp p, png_bytep data, png_size_t n) {
        static_cast<std::string*>(png_get_io_ptr(p))->append(reinterpret_cast<const char*>(data), n);
      },
      nullptr);
  png_set_IHDR(png, info, static_cast<png_uint_32>(img.w), static_cast<png_uint_32>(img.h), 8, PNG_COLOR_TYPE_RGB,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < img.h; ++y)
    png_write_row(png, const_cast<png_bytep>(img.px.data() + static_cast<size_t>(y) * img.w * 3));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  write_file_atomically(path, bytes);
}

}  // namespace

std::array<unsigned char, 3> strain_colour(double t) {
  static const double stops[5][3] = {{68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}};
  t = std::isnan(t) ? 0.0 : std::clamp(t, 0.0, 1.0) * 4.0;
  const int i = std::min(3, static_cast<int>(t));
  const double f = t - i;
  Rgb c;
  for (int k = 0; k < 3; ++k) c[static_cast<size_t>(k)] = static_cast<unsigned char>(stops[i][k] + f * (stops[i + 1][k] - stops[i][k]));
  return c;
}

std::vector<ColourBarTick> colour_bar_ticks(double top) {
  if (!(std::isfinite(top) && top > 0))
    throw InvalidInput("the colour bar needs a finite top of its scale above 0, got " + std::to_string(top));
  // The round step nearest (in ratio) to a quarter of the range.
  const double raw = top / 4.0;
  const double decade = std::pow(10.0, std::floor(std::log10(raw)));
  double step = decade;
  for (const double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (std::abs(std::log(m * decade / raw)) < std::abs(std::log(step / raw))) step = m * decade;
  std::vector<ColourBarTick> ticks;
  for (int k = 0;; ++k) {
    const double v = k * step;
    if (v > top * (1 + 1e-9)) break;
    // %.3g tells every multiple of 1, 2, 2.5 or 5 x 10^n up to 7 steps exactly; the exponent is
    // written short ("1e+05" -> "1e5", "2.5e-07" -> "2.5e-7") for the picture's small font.
    char b[32];
    std::snprintf(b, sizeof b, "%.3g", v);
    std::string label = b;
    if (const size_t e = label.find('e'); e != std::string::npos) {
      std::string mantissa = label.substr(0, e), exponent = label.substr(e + 1);
      const bool negative = !exponent.empty() && exponent[0] == '-';
      if (!exponent.empty() && (exponent[0] == '+' || exponent[0] == '-')) exponent.erase(0, 1);
      exponent.erase(0, std::min(exponent.find_first_not_of('0'), exponent.size() - 1));
      label = mantissa + "e" + (negative ? "-" : "") + exponent;
    }
    ticks.push_back({v, label});
  }
  return ticks;
}

void render_png(const std::string& path, const Vertices& X, const Faces& F, const Eigen::VectorXd* strain,
                const RenderOptions& o) {
  if (o.width < 16 || o.height < 16 || o.width > 8192 || o.height > 8192)
    throw InvalidInput("image size must be 16..8192 pixels a side, got " + std::to_string(o.width) + " x " + std::to_string(o.height));
  if (strain && strain->size() != X.rows())
    throw InvalidInput("the strain has " + std::to_string(strain->size()) + " values for " + std::to_string(X.rows()) + " vertices");
  require_index_valid(X, F);
  if (!(o.view.norm() > 0)) throw InvalidInput("the view direction must not be zero");
  const Eigen::Vector3d d = o.view.normalized();
  Eigen::Vector3d right = d.cross(o.up);
  if (right.norm() < 1e-9) right = d.cross(Eigen::Vector3d::UnitY());
  right.normalize();
  const Eigen::Vector3d up = right.cross(d);

  detail::EmbreeMesh mesh(F, X.rows());
  mesh.update(X);
  const Eigen::Vector3d c = mesh.centre();
  double radius = 0;
  for (Eigen::Index i = 0; i < X.rows(); ++i) radius = std::max(radius, (X.row(i).transpose() - c).norm());
  for (const Vertices& l : o.lines)
    for (Eigen::Index k = 0; k < l.rows(); ++k)
      if (!l.row(k).allFinite()) throw InvalidInput("a line to draw has a point that is not finite");
  for (const Eigen::Vector3d& p : o.points)
    if (!p.allFinite()) throw InvalidInput("a point to draw is not finite");
  for (const auto& [p, n] : o.planes)
    if (!p.allFinite() || !n.allFinite() || !(n.norm() > 0)) throw InvalidInput("a plane to draw needs a finite point and a non-zero normal");
  if (o.fit_all) {
    for (const Vertices& l : o.lines)
      for (Eigen::Index k = 0; k < l.rows(); ++k) radius = std::max(radius, (l.row(k).transpose() - c).norm());
    for (const Eigen::Vector3d& p : o.points) radius = std::max(radius, (p - c).norm());
  }
  const int font = std::max(1, o.height / 200);
  double smax = o.strain_max;
  if (strain && smax <= 0) smax = std::max(1e-6, strain->maxCoeff());
  std::vector<ColourBarTick> ticks;
  size_t longest = 0;
  if (o.legend && strain) {
    ticks = colour_bar_ticks(smax);
    for (const ColourBarTick& t : ticks) longest = std::max(longest, t.label.size());
  }
  // The legend fits its longest label: bar, tick mark, gap and text (4 font pixels a character).
  const int bar_w_min = 8;
  const int legend_w = o.legend && strain
                           ? std::max({40 + 30 * font, o.width / 7,
                                       4 * font + std::max(bar_w_min, o.width / 42) + 5 * font +
                                           static_cast<int>(4 * longest) * font + 2 * font})
                           : 0;
  const int view_w = std::max(o.width - legend_w, 8);  // a tiny picture keeps some view (labels may clip)
  const double scale = 2.1 * radius / std::min(view_w, o.height);  // metres per pixel

  Image img(o.width, o.height);
  // depth along the view of what each pixel shows (+inf: the background)
  std::vector<double> depth(static_cast<std::size_t>(o.width) * static_cast<std::size_t>(o.height),
                            std::numeric_limits<double>::infinity());
  const double square = radius / 3.0;  // the planes' chequer
  // each plane once: its point relative to the centre, its unit normal and two axes in it
  struct DrawnPlane {
    Eigen::Vector3d q, n, a, b;
  };
  std::vector<DrawnPlane> drawn;
  for (const auto& [pp, pn] : o.planes) {
    DrawnPlane dp;
    dp.q = pp - c;
    dp.n = pn.normalized();
    dp.a = dp.n.cross(std::abs(dp.n.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX()).normalized();
    dp.b = dp.n.cross(dp.a);
    drawn.push_back(dp);
  }
  const Eigen::Vector3d light = (-d + 0.4 * up - 0.3 * right).normalized();
  {
    detail::FpTrapGuard guard;
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    for (int y = 0; y < o.height; ++y)
      for (int x = 0; x < view_w; ++x) {
        const Eigen::Vector3d origin = (x + 0.5 - view_w / 2.0) * scale * right - (y + 0.5 - o.height / 2.0) * scale * up - 3.0 * radius * d;
        RTCRayHit rh;
        rh.ray.org_x = static_cast<float>(origin.x());
        rh.ray.org_y = static_cast<float>(origin.y());
        rh.ray.org_z = static_cast<float>(origin.z());
        rh.ray.dir_x = static_cast<float>(d.x());
        rh.ray.dir_y = static_cast<float>(d.y());
        rh.ray.dir_z = static_cast<float>(d.z());
        rh.ray.tnear = 0.0f;
        rh.ray.tfar = std::numeric_limits<float>::infinity();
        rh.ray.mask = 0xFFFFFFFFu;
        rh.ray.flags = 0;
        rh.ray.time = 0.0f;
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(mesh.scene(), &ctx, &rh);
        const double t_mesh = rh.hit.geomID == RTC_INVALID_GEOMETRY_ID ? std::numeric_limits<double>::infinity()
                                                                       : static_cast<double>(rh.ray.tfar);
        // the nearest plane in front of the envelope
        double t_plane = t_mesh;
        const DrawnPlane* hit = nullptr;
        Eigen::Vector3d plane_hit = Eigen::Vector3d::Zero();  // relative to the centre
        for (const DrawnPlane& dp : drawn) {
          const double dn = dp.n.dot(d);
          if (std::abs(dn) < 1e-9) continue;
          const double t = dp.n.dot(dp.q - origin) / dn;
          if (!(t > 0 && t < t_plane)) continue;
          // a disc of twice the picture's radius about the picture's centre: a plane seen edge-on
          // does not fill the picture to the horizon
          const Eigen::Vector3d at = origin + t * d;
          if ((at - dp.n * dp.n.dot(at - dp.q)).norm() > 2.0 * radius) continue;
          t_plane = t;
          plane_hit = at;
          hit = &dp;
        }
        if (hit) {
          // chequered, in the plane's own axes
          const Eigen::Vector3d world = plane_hit + c;
          const Eigen::Vector3d& plane_n = hit->n;
          const long ia = static_cast<long>(std::floor(world.dot(hit->a) / square)),
                     ib = static_cast<long>(std::floor(world.dot(hit->b) / square));
          const double shade = 0.55 + 0.45 * std::abs(plane_n.dot(light));
          const unsigned char g = static_cast<unsigned char>(((ia + ib) % 2 == 0 ? 190.0 : 150.0) * shade);
          img.set(x, y, {g, g, static_cast<unsigned char>(std::min(255.0, g * 1.08))});
          depth[static_cast<std::size_t>(y) * static_cast<std::size_t>(o.width) + static_cast<std::size_t>(x)] = t_plane;
          continue;
        }
        if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) {
          const unsigned char g = static_cast<unsigned char>(235 + 15.0 * y / o.height);
          img.set(x, y, {g, g, g});
          continue;
        }
        depth[static_cast<std::size_t>(y) * static_cast<std::size_t>(o.width) + static_cast<std::size_t>(x)] = t_mesh;
        Eigen::Vector3d n(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z);
        n.normalize();
        const double lambert = std::abs(n.dot(light));
        Rgb base = {200, 200, 205};
        if (strain) {
          const auto f = static_cast<Eigen::Index>(rh.hit.primID);
          const double u = rh.hit.u, v = rh.hit.v;
          const double s = (1 - u - v) * (*strain)(F(f, 0)) + u * (*strain)(F(f, 1)) + v * (*strain)(F(f, 2));
          base = colour(s / smax);
        }
        const double shade = 0.3 + 0.7 * lambert;
        img.set(x, y, {static_cast<unsigned char>(base[0] * shade), static_cast<unsigned char>(base[1] * shade),
                       static_cast<unsigned char>(base[2] * shade)});
      }
  }
  // lines and points over the picture where nothing nearer hides them: a point X is at pixel
  // ((X − c)·right / scale + view_w/2, −(X − c)·up / scale + height/2), depth (X − c)·d + 3 radius
  auto pixel_of = [&](const Eigen::Vector3d& at, double& px, double& py, double& t) {
    const Eigen::Vector3d q = at - c;
    px = q.dot(right) / scale + view_w / 2.0 - 0.5;
    py = -q.dot(up) / scale + o.height / 2.0 - 0.5;
    t = q.dot(d) + 3.0 * radius;
  };
  const Rgb ink_line = {40, 35, 30};
  auto plot = [&](int x, int y, double t) {
    if (x < 0 || y < 0 || x >= view_w || y >= o.height) return;
    if (t <= depth[static_cast<std::size_t>(y) * static_cast<std::size_t>(o.width) + static_cast<std::size_t>(x)] + 1e-3 * radius)
      img.set(x, y, ink_line);
  };
  const int thick = std::max(1, o.height / 400);
  for (const Vertices& l : o.lines)
    for (Eigen::Index k = 0; k + 1 < l.rows(); ++k) {
      double x0, y0, t0, x1, y1, t1;
      pixel_of(l.row(k).transpose(), x0, y0, t0);
      pixel_of(l.row(k + 1).transpose(), x1, y1, t1);
      const int steps = std::max(1, static_cast<int>(std::ceil(std::max(std::abs(x1 - x0), std::abs(y1 - y0)))));
      if (steps > 100000) continue;  // far outside the picture
      for (int q = 0; q <= steps; ++q) {
        const double f = static_cast<double>(q) / steps;
        const int x = static_cast<int>(std::lround(x0 + f * (x1 - x0))), y = static_cast<int>(std::lround(y0 + f * (y1 - y0)));
        for (int dy = 0; dy < thick; ++dy)
          for (int dx = 0; dx < thick; ++dx) plot(x + dx, y + dy, t0 + f * (t1 - t0));
      }
    }
  for (const Eigen::Vector3d& p : o.points) {
    double px, py, t;
    pixel_of(p, px, py, t);
    const int half = 3 * thick;
    for (int dy = -half; dy <= half; ++dy)
      for (int dx = -half; dx <= half; ++dx) plot(static_cast<int>(std::lround(px)) + dx, static_cast<int>(std::lround(py)) + dy, t);
  }
  if (o.legend && strain) {
    const int bar_w = std::max(bar_w_min, o.width / 42), x0 = view_w + 4 * font, top = o.height / 8,
              bottom = o.height - o.height / 8;
    for (int y = top; y <= bottom; ++y) {
      const Rgb col = colour(static_cast<double>(bottom - y) / (bottom - top));
      for (int x = x0; x < x0 + bar_w; ++x) img.set(x, y, col);
    }
    const Rgb ink = {30, 30, 30};
    for (const ColourBarTick& t : ticks) {
      const int y = bottom - static_cast<int>(std::lround(t.value / smax * (bottom - top)));
      for (int x = x0 + bar_w; x < x0 + bar_w + 4 * font; ++x) img.set(x, y, ink);
      img.text(x0 + bar_w + 5 * font, y - 2 * font, t.label, font, ink);
    }
    img.text(x0 - font, top - 9 * font, "strain", font, ink);
  }
  write_png(path, img);
}

}  // namespace balloon
