#include "balloon/io/mesh_reader.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "balloon/errors.hpp"
#include "common/fp_guard.hpp"
#include "io/assimp_reader.hpp"
#include "io/mesh_formats.hpp"

namespace balloon {
namespace {

/// Throws "NAME, WHERE: WHAT". `name` (a file name) is escaped here; callers escape what they quote
/// from the file in `where` and `what` (printable(), errors.hpp).
[[noreturn]] void fail(const std::string& name, const std::string& where, const std::string& what) {
  throw IoError(printable(name) + (where.empty() ? "" : ", " + where) + ": " + what);
}

/// Bytes of the file quoted in a message: printable, at most 40 of them.
std::string quote(std::string_view bytes) { return printable(bytes, 40); }

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; }

/// Splits one line into whitespace-separated tokens.
void split(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_space(line[i])) ++i;
    const size_t s = i;
    while (i < line.size() && !is_space(line[i])) ++i;
    if (i > s) out.push_back(line.substr(s, i - s));
  }
}

bool parse_double(std::string_view t, double& x) {
  if (!t.empty() && t[0] == '+') t.remove_prefix(1);
  const auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), x);
  return ec == std::errc() && p == t.data() + t.size();
}

/// Three numbers from tok[first], tok[first + 1], tok[first + 2] (false if missing or malformed).
bool parse_xyz(const std::vector<std::string_view>& tok, size_t first, double p[3]) {
  return tok.size() >= first + 3 && parse_double(tok[first], p[0]) && parse_double(tok[first + 1], p[1]) &&
         parse_double(tok[first + 2], p[2]);
}

bool parse_long(std::string_view t, long& x) {
  if (!t.empty() && t[0] == '+') t.remove_prefix(1);
  const auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), x);
  return ec == std::errc() && p == t.data() + t.size();
}

/// Iterates the lines of a text, with 1-based numbers.
class Lines {
 public:
  explicit Lines(std::string_view text) : text_(text) {}
  bool next(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    const size_t end = text_.find('\n', pos_);
    const size_t stop = end == std::string_view::npos ? text_.size() : end;
    line = text_.substr(pos_, stop - pos_);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos_ = stop + 1;
    ++number_;
    return true;
  }
  long number() const { return number_; }
  size_t offset() const { return std::min(pos_, text_.size()); }

 private:
  std::string_view text_;
  size_t pos_ = 0;
  long number_ = 0;
};

std::string at_line(long n) { return "line " + std::to_string(n); }

void check_limits(const std::string& name, long nv, long nf, const ReadLimits& limits) {
  if (nv > limits.max_vertices)
    fail(name, "", std::to_string(nv) + " vertices exceed the limit of " +
                       std::to_string(limits.max_vertices) + "; decimate the mesh or raise the limit");
  if (nf > limits.max_faces)
    fail(name, "", std::to_string(nf) + " faces exceed the limit of " +
                       std::to_string(limits.max_faces) + "; decimate the mesh or raise the limit");
}

void finish_vertices(PolygonSoup& soup, const std::vector<double>& xyz) {
  soup.V.resize(static_cast<Eigen::Index>(xyz.size() / 3), 3);
  std::copy(xyz.begin(), xyz.end(), soup.V.data());
}

void check_indices(const std::string& name, const PolygonSoup& soup) {
  const long nv = soup.V.rows();
  for (size_t p = 0; p < soup.polygons.size(); ++p)
    for (int i : soup.polygons[p])
      if (i < 0 || i >= nv)
        fail(name, "face " + std::to_string(p), "refers to vertex " + std::to_string(i + 1) +
                                                     " (1-based), but the file has " +
                                                     std::to_string(nv) + " vertices");
}

void check_finite(const std::string& name, const std::string& where, const double* x, const ReadLimits& limits) {
  for (int k = 0; k < 3; ++k) {
    if (!std::isfinite(x[k]))
      fail(name, where, "a vertex coordinate is not finite (NaN or infinity); fix the file");
    if (std::abs(x[k]) > limits.max_coordinate) {
      char b[64];
      std::snprintf(b, sizeof b, "%.3g", x[k]);
      fail(name, where, std::string("a vertex coordinate is ") + b + ", beyond the limit of " +
                            std::to_string(static_cast<long long>(limits.max_coordinate)) +
                            ": check the file's units or scale the mesh");
    }
  }
}

// ------------------------------------------------------------------------------------- OBJ
PolygonSoup parse_obj(std::string_view text, const std::string& name, const ReadLimits& limits) {
  PolygonSoup soup;
  soup.format = "obj";
  soup.parts = 0;
  std::vector<double> xyz;
  std::vector<std::string_view> tok;
  Lines lines(text);
  std::string_view raw;
  std::string joined;
  while (lines.next(raw)) {
    std::string_view line = raw;
    // Line continuation: a trailing backslash joins the next line.
    if (!line.empty() && line.back() == '\\') {
      joined.assign(line.substr(0, line.size() - 1));
      std::string_view more;
      while (lines.next(more)) {
        if (!more.empty() && more.back() == '\\') {
          joined.append(" ").append(more.substr(0, more.size() - 1));
        } else {
          joined.append(" ").append(more);
          break;
        }
      }
      line = joined;
    }
    const size_t hash = line.find('#');
    if (hash != std::string_view::npos) line = line.substr(0, hash);
    split(line, tok);
    if (tok.empty()) continue;
    const std::string_view key = tok[0];
    if (key == "v") {
      double p[3];
      if (!parse_xyz(tok, 1, p)) fail(name, at_line(lines.number()), "a vertex needs three numbers ('v x y z')");
      check_finite(name, at_line(lines.number()), p, limits);
      xyz.insert(xyz.end(), p, p + 3);
      if (static_cast<long>(xyz.size() / 3) > limits.max_vertices)
        check_limits(name, static_cast<long>(xyz.size() / 3), 0, limits);
    } else if (key == "f") {
      if (tok.size() < 4) fail(name, at_line(lines.number()), "a face needs at least three corners");
      std::vector<int> poly;
      poly.reserve(tok.size() - 1);
      const long nv = static_cast<long>(xyz.size() / 3);
      for (size_t k = 1; k < tok.size(); ++k) {
        const std::string_view t = tok[k].substr(0, tok[k].find('/'));
        long idx = 0;
        if (!parse_long(t, idx) || idx == 0)
          fail(name, at_line(lines.number()),
               "face corner '" + quote(tok[k]) + "' is not a vertex index (1-based, or negative "
               "to count back)");
        const long zero_based = idx > 0 ? idx - 1 : nv + idx;
        if (zero_based < 0 || zero_based > limits.max_vertices)
          fail(name, at_line(lines.number()),
               "face corner " + std::to_string(idx) + " refers to a vertex that does not exist");
        poly.push_back(static_cast<int>(zero_based));
      }
      soup.polygons.push_back(std::move(poly));
      if (static_cast<long>(soup.polygons.size()) > limits.max_faces)
        check_limits(name, 0, static_cast<long>(soup.polygons.size()), limits);
    } else if (key == "l" || key == "p") {
      ++soup.skipped_elements;
    } else if (key == "o") {
      ++soup.parts;
    }
  }
  soup.parts = std::max(soup.parts, 1);
  finish_vertices(soup, xyz);
  check_indices(name, soup);
  return soup;
}

// ------------------------------------------------------------------------------------- OFF
PolygonSoup parse_off(std::string_view text, const std::string& name, const ReadLimits& limits) {
  PolygonSoup soup;
  soup.format = "off";
  Lines lines(text);
  std::string_view raw;
  std::vector<std::string_view> tok;
  // Next non-empty line with comments removed, split into tokens.
  auto next_tokens = [&]() {
    while (lines.next(raw)) {
      const size_t hash = raw.find('#');
      split(hash == std::string_view::npos ? raw : raw.substr(0, hash), tok);
      if (!tok.empty()) return true;
    }
    return false;
  };
  if (!next_tokens()) fail(name, "", "the file is empty");
  const std::string head(tok[0]);
  if (head.size() < 3 || head.compare(head.size() - 3, 3, "OFF") != 0 || head == "4OFF" ||
      head == "nOFF")
    fail(name, at_line(lines.number()),
         "an OFF file starts with 'OFF' (got '" + quote(head) + "'); is the extension right?");
  std::vector<std::string_view> counts(tok.begin() + 1, tok.end());
  if (!counts.empty() && counts[0] == "BINARY")
    fail(name, at_line(lines.number()), "binary OFF is not supported; save it as ASCII OFF");
  if (counts.empty()) {
    if (!next_tokens()) fail(name, "", "the file ends before the vertex and face counts");
    counts = tok;
  }
  long nv = 0, nf = 0;
  if (counts.size() < 2 || !parse_long(counts[0], nv) || !parse_long(counts[1], nf) || nv < 0 || nf < 0)
    fail(name, at_line(lines.number()), "expected the counts 'vertices faces edges'");
  check_limits(name, nv, nf, limits);
  if (nv > static_cast<long>(text.size()) || nf > static_cast<long>(text.size()))
    fail(name, at_line(lines.number()), "the counts promise more than the file holds: it is truncated");
  std::vector<double> xyz;
  xyz.reserve(static_cast<size_t>(nv) * 3);
  for (long i = 0; i < nv; ++i) {
    if (!next_tokens())
      fail(name, "", "the file ends after " + std::to_string(i) + " of " + std::to_string(nv) +
                         " vertices: it is truncated");
    double p[3];
    if (!parse_xyz(tok, 0, p)) fail(name, at_line(lines.number()), "a vertex needs three numbers");
    check_finite(name, at_line(lines.number()), p, limits);
    xyz.insert(xyz.end(), p, p + 3);
  }
  soup.polygons.reserve(static_cast<size_t>(nf));
  for (long f = 0; f < nf; ++f) {
    if (!next_tokens())
      fail(name, "", "the file ends after " + std::to_string(f) + " of " + std::to_string(nf) +
                         " faces: it is truncated");
    long n = 0;
    if (!parse_long(tok[0], n) || n < 1 || static_cast<size_t>(n) + 1 > tok.size())
      fail(name, at_line(lines.number()), "a face is 'n i1 ... in' with n indices");
    std::vector<int> poly(static_cast<size_t>(n));
    for (long k = 0; k < n; ++k) {
      long idx = 0;
      if (!parse_long(tok[static_cast<size_t>(k) + 1], idx) || idx < 0 || idx >= nv)
        fail(name, at_line(lines.number()), "face index '" + quote(tok[static_cast<size_t>(k) + 1]) +
                                                "' is not a vertex (0.." + std::to_string(nv - 1) + ")");
      poly[static_cast<size_t>(k)] = static_cast<int>(idx);
    }
    if (n < 3) {
      ++soup.skipped_elements;
      continue;
    }
    soup.polygons.push_back(std::move(poly));
  }
  finish_vertices(soup, xyz);
  return soup;
}

// ------------------------------------------------------------------------------------- PLY
enum class PlyType { I8, U8, I16, U16, I32, U32, F32, F64 };

bool ply_type(std::string_view s, PlyType& t) {
  static const std::pair<const char*, PlyType> names[] = {
      {"char", PlyType::I8},    {"int8", PlyType::I8},     {"uchar", PlyType::U8},
      {"uint8", PlyType::U8},   {"short", PlyType::I16},   {"int16", PlyType::I16},
      {"ushort", PlyType::U16}, {"uint16", PlyType::U16},  {"int", PlyType::I32},
      {"int32", PlyType::I32},  {"uint", PlyType::U32},    {"uint32", PlyType::U32},
      {"float", PlyType::F32},  {"float32", PlyType::F32}, {"double", PlyType::F64},
      {"float64", PlyType::F64}};
  for (const auto& [n, v] : names)
    if (s == n) {
      t = v;
      return true;
    }
  return false;
}

size_t ply_size(PlyType t) {
  switch (t) {
    case PlyType::I8: case PlyType::U8: return 1;
    case PlyType::I16: case PlyType::U16: return 2;
    case PlyType::I32: case PlyType::U32: case PlyType::F32: return 4;
    case PlyType::F64: return 8;
  }
  return 1;
}

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::F32;
  bool is_list = false;
  PlyType count_type = PlyType::U8;
};

struct PlyElement {
  std::string name;
  long count = 0;
  std::vector<PlyProperty> props;
};

/// Reads binary or ASCII PLY values in sequence.
class PlyStream {
 public:
  PlyStream(std::string_view body, int format, const std::string& name)
      : body_(body), format_(format), name_(name) {}

  double read(PlyType t) {
    if (format_ == 0) return read_ascii();
    const size_t n = ply_size(t);
    if (pos_ + n > body_.size())
      fail(name_, "byte " + std::to_string(pos_ + header_), "the binary data ends early: the file is truncated");
    unsigned char b[8];
    std::memcpy(b, body_.data() + pos_, n);
    pos_ += n;
    if (format_ == 2) std::reverse(b, b + n);  // big-endian on a little-endian host
    switch (t) {
      case PlyType::I8: { int8_t v; std::memcpy(&v, b, 1); return v; }
      case PlyType::U8: return b[0];
      case PlyType::I16: { int16_t v; std::memcpy(&v, b, 2); return v; }
      case PlyType::U16: { uint16_t v; std::memcpy(&v, b, 2); return v; }
      case PlyType::I32: { int32_t v; std::memcpy(&v, b, 4); return v; }
      case PlyType::U32: { uint32_t v; std::memcpy(&v, b, 4); return v; }
      case PlyType::F32: { float v; std::memcpy(&v, b, 4); return static_cast<double>(v); }
      case PlyType::F64: { double v; std::memcpy(&v, b, 8); return v; }
    }
    return 0;
  }
  size_t remaining() const { return body_.size() - pos_; }
  void set_header_size(size_t h) { header_ = h; }

 private:
  double read_ascii() {
    while (pos_ < body_.size() && is_space(body_[pos_])) ++pos_;
    const size_t s = pos_;
    while (pos_ < body_.size() && !is_space(body_[pos_])) ++pos_;
    if (pos_ == s) fail(name_, "", "the ASCII data ends early: the file is truncated");
    double x = 0;
    if (!parse_double(body_.substr(s, pos_ - s), x))
      fail(name_, "byte " + std::to_string(s + header_),
           "'" + quote(body_.substr(s, pos_ - s)) + "' is not a number");
    return x;
  }

  std::string_view body_;
  size_t pos_ = 0;
  size_t header_ = 0;
  int format_;  // 0 ascii, 1 binary little-endian, 2 binary big-endian
  const std::string& name_;
};

PolygonSoup parse_ply(std::string_view text, const std::string& name, const ReadLimits& limits) {
  PolygonSoup soup;
  Lines lines(text);
  std::string_view line;
  std::vector<std::string_view> tok;
  if (!lines.next(line) || line != "ply")
    fail(name, "line 1", "a PLY file starts with the line 'ply'; is the extension right?");
  int format = -1;
  std::vector<PlyElement> elements;
  bool ended = false;
  while (lines.next(line)) {
    split(line, tok);
    if (tok.empty()) continue;
    if (tok[0] == "end_header") {
      ended = true;
      break;
    }
    if (tok[0] == "comment" || tok[0] == "obj_info") continue;
    if (tok[0] == "format") {
      if (tok.size() < 2) fail(name, at_line(lines.number()), "'format' needs a value");
      if (tok[1] == "ascii") format = 0;
      else if (tok[1] == "binary_little_endian") format = 1;
      else if (tok[1] == "binary_big_endian") format = 2;
      else fail(name, at_line(lines.number()), "unknown PLY format '" + quote(tok[1]) + "'");
    } else if (tok[0] == "element") {
      PlyElement e;
      if (tok.size() < 3 || !parse_long(tok[2], e.count) || e.count < 0)
        fail(name, at_line(lines.number()), "'element NAME COUNT' expected");
      e.name = std::string(tok[1]);
      elements.push_back(e);
    } else if (tok[0] == "property") {
      if (elements.empty()) fail(name, at_line(lines.number()), "a property before any element");
      PlyProperty p;
      if (tok.size() >= 5 && tok[1] == "list") {
        p.is_list = true;
        if (!ply_type(tok[2], p.count_type) || !ply_type(tok[3], p.type))
          fail(name, at_line(lines.number()), "unknown property type");
        p.name = std::string(tok[4]);
      } else if (tok.size() >= 3 && ply_type(tok[1], p.type)) {
        p.name = std::string(tok[2]);
      } else {
        fail(name, at_line(lines.number()), "'property TYPE NAME' or 'property list T T NAME' expected");
      }
      elements.back().props.push_back(p);
    } else {
      fail(name, at_line(lines.number()), "unknown header line '" + quote(line) + "'");
    }
  }
  if (!ended) fail(name, "", "the header has no 'end_header': the file is truncated or not PLY");
  if (format < 0) fail(name, "", "the header has no 'format' line");
  soup.format = format == 0 ? "ply-ascii" : (format == 1 ? "ply-binary-le" : "ply-binary-be");

  const size_t header_size = lines.offset();
  PlyStream in(text.substr(header_size), format, name);
  in.set_header_size(header_size);
  std::vector<double> xyz;
  for (const PlyElement& e : elements) {
    // Every item takes at least one byte (binary) or two characters (ASCII): a count larger than
    // that is a lie, caught before anything is allocated.
    if (static_cast<size_t>(e.count) > in.remaining())
      fail(name, "element '" + quote(e.name) + "'",
           "the header promises " + std::to_string(e.count) + " items but the file is shorter: it is truncated");
    const bool is_vertex = e.name == "vertex";
    const bool is_face = e.name == "face";
    int ix = -1, iy = -1, iz = -1, iface = -1;
    for (size_t k = 0; k < e.props.size(); ++k) {
      const std::string& n = e.props[k].name;
      if (n == "x") ix = static_cast<int>(k);
      if (n == "y") iy = static_cast<int>(k);
      if (n == "z") iz = static_cast<int>(k);
      if ((n == "vertex_indices" || n == "vertex_index") && e.props[k].is_list) iface = static_cast<int>(k);
    }
    if (is_vertex) {
      if (ix < 0 || iy < 0 || iz < 0) fail(name, "element 'vertex'", "needs properties x, y and z");
      check_limits(name, e.count, 0, limits);
      xyz.reserve(static_cast<size_t>(e.count) * 3);
    }
    if (is_face) {
      if (iface < 0) fail(name, "element 'face'", "needs a list property 'vertex_indices'");
      check_limits(name, 0, e.count, limits);
      soup.polygons.reserve(static_cast<size_t>(e.count));
    }
    for (long item = 0; item < e.count; ++item) {
      double p[3] = {0, 0, 0};
      std::vector<int> poly;
      for (size_t k = 0; k < e.props.size(); ++k) {
        const PlyProperty& prop = e.props[k];
        if (prop.is_list) {
          const double n = in.read(prop.count_type);
          if (!(n >= 0) || n > static_cast<double>(in.remaining()) + 1)
            fail(name, "element '" + quote(e.name) + "' item " + std::to_string(item),
                 "a list length of " + std::to_string(n) + " is impossible here");
          const auto len = static_cast<size_t>(n);
          for (size_t j = 0; j < len; ++j) {
            const double v = in.read(prop.type);
            if (is_face && static_cast<int>(k) == iface) {
              if (!(v >= 0) || v >= static_cast<double>(limits.max_vertices) || v != std::floor(v))
                fail(name, "face " + std::to_string(item), "index " + std::to_string(v) + " is not a vertex");
              poly.push_back(static_cast<int>(v));
            }
          }
        } else {
          const double v = in.read(prop.type);
          if (is_vertex) {
            if (static_cast<int>(k) == ix) p[0] = v;
            if (static_cast<int>(k) == iy) p[1] = v;
            if (static_cast<int>(k) == iz) p[2] = v;
          }
        }
      }
      if (is_vertex) {
        check_finite(name, "vertex " + std::to_string(item), p, limits);
        xyz.insert(xyz.end(), p, p + 3);
      }
      if (is_face) {
        if (poly.size() < 3) ++soup.skipped_elements;
        else soup.polygons.push_back(std::move(poly));
      }
    }
  }
  finish_vertices(soup, xyz);
  check_indices(name, soup);
  return soup;
}

// ------------------------------------------------------------------------------------- STL
PolygonSoup parse_stl(std::string_view text, const std::string& name, const ReadLimits& limits) {
  PolygonSoup soup;
  std::vector<double> xyz;
  if (text.size() >= 84) {
    uint32_t n = 0;
    std::memcpy(&n, text.data() + 80, 4);
    if (84 + 50 * static_cast<uint64_t>(n) == text.size()) {
      soup.format = "stl-binary";
      check_limits(name, 3L * n, n, limits);
      xyz.reserve(9 * static_cast<size_t>(n));
      soup.polygons.reserve(n);
      for (uint32_t f = 0; f < n; ++f) {
        const char* rec = text.data() + 84 + 50 * static_cast<size_t>(f) + 12;  // skip the normal
        std::vector<int> tri(3);
        for (int k = 0; k < 3; ++k) {
          float c[3];
          std::memcpy(c, rec + 12 * k, 12);
          const double p[3] = {c[0], c[1], c[2]};
          check_finite(name, "triangle " + std::to_string(f), p, limits);
          tri[static_cast<size_t>(k)] = static_cast<int>(xyz.size() / 3);
          xyz.insert(xyz.end(), p, p + 3);
        }
        soup.polygons.push_back(std::move(tri));
      }
      finish_vertices(soup, xyz);
      return soup;
    }
  }
  // ASCII: "solid … facet normal … outer loop vertex x y z … endloop endfacet … endsolid".
  size_t first = 0;
  while (first < text.size() && is_space(text[first])) ++first;
  if (text.substr(first, 5) != "solid") {
    if (text.size() >= 84) {
      uint32_t n = 0;
      std::memcpy(&n, text.data() + 80, 4);
      fail(name, "", "binary STL whose header promises " + std::to_string(n) + " triangles (" +
                         std::to_string(84 + 50 * static_cast<uint64_t>(n)) + " bytes), but the file has " +
                         std::to_string(text.size()) + " bytes: it is truncated or not STL");
    }
    fail(name, "", "neither ASCII STL (starts with 'solid') nor binary STL (84-byte header): "
                   "the file is truncated or not STL");
  }
  soup.format = "stl-ascii";
  soup.parts = 0;
  Lines lines(text);
  std::string_view line;
  std::vector<std::string_view> tok;
  std::vector<int> facet;
  bool in_facet = false;
  while (lines.next(line)) {
    split(line, tok);
    if (tok.empty()) continue;
    if (tok[0] == "solid") {
      ++soup.parts;
    } else if (tok[0] == "facet") {
      if (in_facet) fail(name, at_line(lines.number()), "'facet' inside a facet (missing 'endfacet')");
      in_facet = true;
      facet.clear();
    } else if (tok[0] == "vertex") {
      double p[3];
      if (!in_facet || !parse_xyz(tok, 1, p))
        fail(name, at_line(lines.number()), "'vertex x y z' inside a facet expected");
      check_finite(name, at_line(lines.number()), p, limits);
      facet.push_back(static_cast<int>(xyz.size() / 3));
      xyz.insert(xyz.end(), p, p + 3);
      check_limits(name, static_cast<long>(xyz.size() / 3), 0, limits);
    } else if (tok[0] == "endfacet") {
      if (!in_facet) fail(name, at_line(lines.number()), "'endfacet' without 'facet'");
      in_facet = false;
      if (facet.size() < 3) ++soup.skipped_elements;
      else soup.polygons.push_back(facet);
      check_limits(name, 0, static_cast<long>(soup.polygons.size()), limits);
    } else if (tok[0] == "outer" || tok[0] == "endloop" || tok[0] == "endsolid") {
      // structure only
    } else {
      fail(name, at_line(lines.number()), "unexpected '" + quote(tok[0]) + "' in ASCII STL");
    }
  }
  if (in_facet) fail(name, "", "the file ends inside a facet: it is truncated");
  soup.parts = std::max(soup.parts, 1);
  finish_vertices(soup, xyz);
  return soup;
}

}  // namespace

std::string file_extension(const std::string& path) {
  const std::string file = std::filesystem::path(path).filename().string();
  const size_t dot = file.rfind('.');
  if (dot == std::string::npos || dot == 0) return "";
  std::string ext = file.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

PolygonSoup parse_mesh(std::string_view bytes, const std::string& format, const std::string& name,
                       const ReadLimits& limits) {
  if (bytes.empty()) fail(name, "", "the file is empty");
  // Number parsing may overflow on purpose (1e999 is then refused): IEEE semantics, so the traps
  // of the test build are masked while parsing.
  detail::FpTrapGuard guard;
  PolygonSoup soup;
  if (format == "obj") soup = parse_obj(bytes, name, limits);
  else if (format == "off") soup = parse_off(bytes, name, limits);
  else if (format == "ply") soup = parse_ply(bytes, name, limits);
  else if (format == "stl") soup = parse_stl(bytes, name, limits);
  else if (format == "vtu") soup = detail::parse_vtu(bytes, name, limits);
  else fail(name, "", "balloon's own readers know obj, off, ply, stl and vtu, not '" + printable(format) + "'");
  soup.reader = "balloon";
  return soup;
}

PolygonSoup read_mesh_file(const std::string& path, MeshReader reader, const ReadLimits& limits) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) throw IoError(printable(path) + ": no such file; check the path");
  if (fs::is_directory(st)) throw IoError(printable(path) + ": is a directory, not a mesh file");
  const std::string ext = file_extension(path);
  const bool native = ext == "obj" || ext == "off" || ext == "ply" || ext == "stl" || ext == "vtu";
  if (reader == MeshReader::Native && !native)
    throw IoError(printable(path) + ": balloon's own readers know .obj, .off, .ply, .stl and .vtu, not '." + printable(ext) + "'");
  if (reader == MeshReader::Assimp && ext == "vtu")
    throw IoError(printable(path) + ": assimp does not read VTU files; use balloon's own reader (the default)");
  if (reader == MeshReader::Assimp || (reader == MeshReader::Auto && !native)) {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) throw IoError(printable(path) + ": cannot be opened for reading (" + std::strerror(errno) + ")");
    if (probe.peek() == std::ifstream::traits_type::eof()) throw IoError(printable(path) + ": the file is empty");
    return detail::read_with_assimp(path, limits);
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(printable(path) + ": cannot be opened for reading (" + std::strerror(errno) + ")");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw IoError(printable(path) + ": read error (" + std::strerror(errno) + ")");
  const std::string bytes = buffer.str();
  return parse_mesh(bytes, ext, path, limits);
}

}  // namespace balloon
