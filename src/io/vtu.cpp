// VTK XML UnstructuredGrid (.vtu): balloon's writer (base64 binary, Float64 points, triangles and
// the frame's point data) and its reader (the uncompressed inline subset: ASCII or base64).
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "balloon/errors.hpp"
#include "io/mesh_formats.hpp"

namespace balloon::detail {
namespace {

const char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

/// One inline data array: the uint64 byte count and the bytes, in one base64 stream.
void binary_array(std::string& s, const char* type, const char* name, int components, const void* data, size_t bytes) {
  s += "        <DataArray type=\"";
  s += type;
  s += '"';
  if (name) {
    s += " Name=\"";
    s += name;
    s += '"';
  }
  if (components > 1) s += " NumberOfComponents=\"" + std::to_string(components) + "\"";
  s += " format=\"binary\">";
  std::string raw(sizeof(std::uint64_t) + bytes, '\0');
  const std::uint64_t n = bytes;
  std::memcpy(raw.data(), &n, sizeof n);  // little-endian host (x86_64, aarch64), as the header says
  if (bytes) std::memcpy(raw.data() + sizeof n, data, bytes);
  s += base64_encode(raw);
  s += "</DataArray>\n";
}

/// Text of an attribute value or a name, XML-escaped (balloon's own names are plain ASCII).
std::string xml_text(const std::string& in) {
  std::string out;
  for (const char c : printable(in, 200)) {
    if (c == '&') out += "&amp;";
    else if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '"') out += "&quot;";
    else out += c;
  }
  return out;
}

// ---- reading ---------------------------------------------------------------------------------

[[noreturn]] void fail(const std::string& name, const std::string& what) { throw IoError(printable(name) + ": " + what); }

struct Tag {
  std::string name;
  std::map<std::string, std::string> attrs;
  bool closing = false, self_closing = false;
};

/// The XML subset VTK writes: tags with quoted attributes, text, comments, <?...?> and <!...>.
class Xml {
 public:
  Xml(std::string_view text, const std::string& name) : t_(text), name_(name) {}

  /// The next tag (text before it goes to *text when given); false at the end.
  bool next(Tag& tag, std::string_view* text = nullptr) {
    for (;;) {
      const size_t lt = t_.find('<', pos_);
      if (lt == std::string_view::npos) {
        if (text) *text = t_.substr(pos_);
        pos_ = t_.size();
        return false;
      }
      if (text) *text = t_.substr(pos_, lt - pos_);
      if (t_.compare(lt, 4, "<!--") == 0) {
        pos_ = skip_to(lt, "-->");
        continue;
      }
      if (t_.compare(lt, 2, "<?") == 0) {
        pos_ = skip_to(lt, "?>");
        continue;
      }
      if (t_.compare(lt, 2, "<!") == 0) {
        pos_ = skip_to(lt, ">");
        continue;
      }
      parse_tag(lt, tag);
      return true;
    }
  }
  size_t offset() const { return pos_; }

 private:
  size_t skip_to(size_t from, const char* end) {
    const size_t e = t_.find(end, from);
    if (e == std::string_view::npos) fail(name_, "byte " + std::to_string(from) + ": the XML ends inside a comment or declaration");
    return e + std::strlen(end);
  }
  static bool name_char(char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == ':' || c == '-' || c == '.';
  }
  void parse_tag(size_t lt, Tag& tag) {
    tag = Tag();
    size_t i = lt + 1;
    if (i < t_.size() && t_[i] == '/') {
      tag.closing = true;
      ++i;
    }
    const size_t n0 = i;
    while (i < t_.size() && name_char(t_[i])) ++i;
    tag.name = std::string(t_.substr(n0, i - n0));
    if (tag.name.empty()) bad(lt, "a tag without a name");
    for (;;) {
      while (i < t_.size() && std::isspace(static_cast<unsigned char>(t_[i]))) ++i;
      if (i >= t_.size()) bad(lt, "the XML ends inside the tag <" + printable(tag.name, 40) + ">");
      if (t_[i] == '>') {
        pos_ = i + 1;
        return;
      }
      if (t_[i] == '/' && i + 1 < t_.size() && t_[i + 1] == '>') {
        tag.self_closing = true;
        pos_ = i + 2;
        return;
      }
      const size_t a0 = i;
      while (i < t_.size() && name_char(t_[i])) ++i;
      const std::string key(t_.substr(a0, i - a0));
      while (i < t_.size() && std::isspace(static_cast<unsigned char>(t_[i]))) ++i;
      if (key.empty() || i >= t_.size() || t_[i] != '=') bad(a0, "a malformed attribute in <" + printable(tag.name, 40) + ">");
      ++i;
      while (i < t_.size() && std::isspace(static_cast<unsigned char>(t_[i]))) ++i;
      if (i >= t_.size() || (t_[i] != '"' && t_[i] != '\'')) bad(a0, "attribute '" + printable(key, 40) + "' has no quoted value");
      const char q = t_[i];
      const size_t v0 = ++i;
      const size_t v1 = t_.find(q, v0);
      if (v1 == std::string_view::npos) bad(a0, "attribute '" + printable(key, 40) + "' is not closed");
      tag.attrs[key] = std::string(t_.substr(v0, v1 - v0));
      i = v1 + 1;
    }
  }
  [[noreturn]] void bad(size_t at, const std::string& what) const {
    fail(name_, "byte " + std::to_string(at) + ": " + what + "; is this a complete VTK XML file?");
  }
  std::string_view t_;
  const std::string& name_;
  size_t pos_ = 0;
};

int base64_value(char c) {
  if (c >= 'A' && c <= 'Z') return c - 'A';
  if (c >= 'a' && c <= 'z') return c - 'a' + 26;
  if (c >= '0' && c <= '9') return c - '0' + 52;
  if (c == '+') return 62;
  if (c == '/') return 63;
  return -1;
}

/// Decodes base64 made of one or more padded streams (VTK writes the header and the data as
/// two); whitespace is ignored. False on any other character or a broken group.
bool base64_decode(std::string_view in, std::string& out) {
  out.clear();
  out.reserve(in.size() / 4 * 3);
  int group[4];
  int n = 0, pad = 0;
  for (const char c : in) {
    if (std::isspace(static_cast<unsigned char>(c))) continue;
    if (c == '=') {
      if (n < 2) return false;
      group[n++] = 0;
      ++pad;
    } else {
      const int v = base64_value(c);
      if (v < 0 || pad) return false;
      group[n++] = v;
    }
    if (n == 4) {
      const unsigned bits = (static_cast<unsigned>(group[0]) << 18) | (static_cast<unsigned>(group[1]) << 12) |
                            (static_cast<unsigned>(group[2]) << 6) | static_cast<unsigned>(group[3]);
      out += static_cast<char>((bits >> 16) & 0xff);
      if (pad < 2) out += static_cast<char>((bits >> 8) & 0xff);
      if (pad < 1) out += static_cast<char>(bits & 0xff);
      n = 0;
      pad = 0;
    }
  }
  return n == 0;
}

/// One <DataArray>: its attributes and where it sits.
struct Array {
  std::string section;  // Points, Cells, PointData, CellData, FieldData
  std::string name, type, format;
  int components = 1;
  std::vector<double> values;
};

size_t type_size(const std::string& t) {
  if (t == "Float64" || t == "Int64" || t == "UInt64") return 8;
  if (t == "Float32" || t == "Int32" || t == "UInt32") return 4;
  if (t == "Int16" || t == "UInt16") return 2;
  if (t == "Int8" || t == "UInt8") return 1;
  return 0;
}

template <typename T>
void append_values(const char* p, size_t count, std::vector<double>& out) {
  for (size_t i = 0; i < count; ++i) {
    T x;
    std::memcpy(&x, p + i * sizeof(T), sizeof(T));
    out.push_back(static_cast<double>(x));
  }
}

void decode_binary(const std::string& raw, const std::string& type, std::vector<double>& out) {
  const size_t count = raw.size() / type_size(type);
  const char* p = raw.data();
  if (type == "Float64") append_values<double>(p, count, out);
  else if (type == "Float32") append_values<float>(p, count, out);
  else if (type == "Int64") append_values<std::int64_t>(p, count, out);
  else if (type == "UInt64") append_values<std::uint64_t>(p, count, out);
  else if (type == "Int32") append_values<std::int32_t>(p, count, out);
  else if (type == "UInt32") append_values<std::uint32_t>(p, count, out);
  else if (type == "Int16") append_values<std::int16_t>(p, count, out);
  else if (type == "UInt16") append_values<std::uint16_t>(p, count, out);
  else if (type == "Int8") append_values<std::int8_t>(p, count, out);
  else append_values<std::uint8_t>(p, count, out);
}

/// The array's values from its text (ascii or binary).
void read_values(Array& a, std::string_view text, size_t header_bytes, const std::string& file) {
  const std::string what = "DataArray '" + printable(a.name.empty() ? a.section : a.name, 60) + "'";
  if (type_size(a.type) == 0)
    fail(file, what + " has type '" + printable(a.type, 40) + "'; VTU numbers are Float32/64, Int8..64 or UInt8..64");
  if (a.format == "ascii") {
    size_t i = 0;
    while (i < text.size()) {
      while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
      const size_t s = i;
      while (i < text.size() && !std::isspace(static_cast<unsigned char>(text[i]))) ++i;
      if (i == s) break;
      std::string_view tok = text.substr(s, i - s);
      if (tok[0] == '+') tok.remove_prefix(1);
      double x = 0;
      const auto [p, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), x);
      if (ec != std::errc() || p != tok.data() + tok.size())
        fail(file, what + ": '" + printable(text.substr(s, i - s), 40) + "' is not a number");
      a.values.push_back(x);
    }
    return;
  }
  if (a.format == "appended")
    fail(file, what + " is in the file's appended data, which balloon does not read; save the file with inline data "
                      "(ParaView: File > Save Data, Data Mode Ascii or Binary, Compressor Type None)");
  if (a.format != "binary")
    fail(file, what + " has format '" + printable(a.format, 40) + "'; VTU arrays are ascii, binary or appended");
  std::string raw;
  if (!base64_decode(text, raw)) fail(file, what + ": its binary data is not valid base64; the file is damaged");
  if (raw.size() < header_bytes) fail(file, what + ": its binary data is shorter than its size header; the file is truncated");
  std::uint64_t n = 0;
  if (header_bytes == 8) {
    std::memcpy(&n, raw.data(), 8);
  } else {
    std::uint32_t n32 = 0;
    std::memcpy(&n32, raw.data(), 4);
    n = n32;
  }
  if (n > raw.size() - header_bytes)
    fail(file, what + ": its header announces " + std::to_string(n) + " bytes, but " +
                   std::to_string(raw.size() - header_bytes) + " follow; the file is truncated");
  if (n % type_size(a.type) != 0)
    fail(file, what + ": " + std::to_string(n) + " bytes are not a whole number of " + printable(a.type, 20) + " values");
  decode_binary(raw.substr(header_bytes, static_cast<size_t>(n)), a.type, a.values);
}

struct Piece {
  long points = 0, cells = 0;
  std::vector<Array> arrays;
};

const Array* find_array(const Piece& p, const std::string& section, const std::string& name) {
  for (const Array& a : p.arrays)
    if (a.section == section && (name.empty() || a.name == name)) return &a;
  return nullptr;
}

long whole(double x, const std::string& file, const std::string& what) {
  if (!(x >= 0 && x <= 2147483647.0) || x != std::floor(x))
    fail(file, what + " holds " + std::to_string(x) + ", not an index (a whole number from 0)");
  return static_cast<long>(x);
}

}  // namespace

std::string base64_encode(std::string_view in) {
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(in[i]) << 16) | (static_cast<unsigned char>(in[i + 1]) << 8) |
                       static_cast<unsigned char>(in[i + 2]);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += kAlphabet[v & 63];
  }
  if (i < in.size()) {
    unsigned v = static_cast<unsigned char>(in[i]) << 16;
    if (i + 1 < in.size()) v |= static_cast<unsigned char>(in[i + 1]) << 8;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += i + 1 < in.size() ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::string vtu_bytes(const Vertices& V, const Faces& F, const ExportOptions& o) {
  const size_t nv = static_cast<size_t>(V.rows()), nf = static_cast<size_t>(F.rows());
  std::string s;
  s.reserve(nv * 120 + nf * 40 + 1024);
  s += "<?xml version=\"1.0\"?>\n";
  if (!o.comment.empty()) s += "<!-- " + xml_text(o.comment) + " -->\n";
  s += "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n";
  s += "  <UnstructuredGrid>\n";
  if (std::isfinite(o.time)) {
    char t[64];
    std::snprintf(t, sizeof t, "%.17g", o.time);
    s += "    <FieldData>\n";
    s += "      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">";
    s += t;
    s += "</DataArray>\n    </FieldData>\n";
  }
  s += "    <Piece NumberOfPoints=\"" + std::to_string(nv) + "\" NumberOfCells=\"" + std::to_string(nf) + "\">\n";
  s += "      <PointData Scalars=\"strain\" Vectors=\"velocity\">\n";
  {
    std::vector<double> strain(nv, 0.0);
    if (o.vertex_strain)
      for (size_t i = 0; i < nv; ++i) strain[i] = (*o.vertex_strain)(static_cast<Eigen::Index>(i));
    binary_array(s, "Float64", "strain", 1, strain.data(), nv * sizeof(double));
    std::vector<double> vel(nv * 3, 0.0);
    if (o.vertex_velocity) std::memcpy(vel.data(), o.vertex_velocity->data(), nv * 3 * sizeof(double));
    binary_array(s, "Float64", "velocity", 3, vel.data(), nv * 3 * sizeof(double));
    std::vector<std::int32_t> body(nv, 0);
    if (o.vertex_body)
      for (size_t i = 0; i < nv; ++i) body[i] = (*o.vertex_body)(static_cast<Eigen::Index>(i));
    binary_array(s, "Int32", "body", 1, body.data(), nv * sizeof(std::int32_t));
  }
  s += "      </PointData>\n      <Points>\n";
  binary_array(s, "Float64", "Points", 3, V.data(), nv * 3 * sizeof(double));
  s += "      </Points>\n      <Cells>\n";
  {
    std::vector<std::int64_t> connectivity(nf * 3), offsets(nf);
    for (size_t f = 0; f < nf; ++f) {
      for (int k = 0; k < 3; ++k) connectivity[f * 3 + static_cast<size_t>(k)] = F(static_cast<Eigen::Index>(f), k);
      offsets[f] = static_cast<std::int64_t>(3 * (f + 1));
    }
    const std::vector<std::uint8_t> types(nf, 5);  // VTK_TRIANGLE
    binary_array(s, "Int64", "connectivity", 1, connectivity.data(), connectivity.size() * sizeof(std::int64_t));
    binary_array(s, "Int64", "offsets", 1, offsets.data(), offsets.size() * sizeof(std::int64_t));
    binary_array(s, "UInt8", "types", 1, types.data(), types.size());
  }
  s += "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
  return s;
}

PolygonSoup parse_vtu(std::string_view text, const std::string& file, const ReadLimits& limits) {
  Xml xml(text, file);
  Tag tag;
  std::vector<std::string> stack;
  std::vector<Piece> pieces;
  size_t header_bytes = 4;
  bool root = false;
  std::string_view between;
  while (xml.next(tag, &between)) {
    if (tag.closing) {
      if (stack.empty() || stack.back() != tag.name)
        fail(file, "byte " + std::to_string(xml.offset()) + ": </" + printable(tag.name, 40) +
                       "> closes no open element; the file is damaged");
      stack.pop_back();
      continue;
    }
    if (!root) {
      if (tag.name != "VTKFile") fail(file, "is not a VTK XML file (its first element is <" + printable(tag.name, 40) + ">)");
      root = true;
      const std::string type = tag.attrs.count("type") ? tag.attrs["type"] : "";
      if (type != "UnstructuredGrid")
        fail(file, "is a VTK XML file of type '" + printable(type, 40) +
                       "'; balloon reads UnstructuredGrid (.vtu) files; save the mesh as one");
      if (tag.attrs.count("compressor"))
        fail(file, "its data is compressed (" + printable(tag.attrs["compressor"], 40) +
                       "), which balloon does not read; save it uncompressed (ParaView: File > Save Data, "
                       "Compressor Type None, Data Mode Ascii or Binary)");
      if (tag.attrs.count("byte_order") && tag.attrs["byte_order"] != "LittleEndian")
        fail(file, "is " + printable(tag.attrs["byte_order"], 40) + "; balloon reads LittleEndian VTU files");
      const std::string ht = tag.attrs.count("header_type") ? tag.attrs["header_type"] : "UInt32";
      if (ht == "UInt64") header_bytes = 8;
      else if (ht != "UInt32") fail(file, "has header_type '" + printable(ht, 40) + "'; VTU headers are UInt32 or UInt64");
    } else if (tag.name == "AppendedData") {
      fail(file, "keeps its arrays as appended data, which balloon does not read; save it with inline data "
                 "(ParaView: File > Save Data, Data Mode Ascii or Binary, Compressor Type None)");
    } else if (tag.name == "Piece") {
      Piece p;
      double np = 0, nc = 0;
      for (const auto& [key, out] : {std::pair<const char*, double*>{"NumberOfPoints", &np}, {"NumberOfCells", &nc}}) {
        const std::string v = tag.attrs.count(key) ? tag.attrs[key] : "0";
        const auto [ptr, ec] = std::from_chars(v.data(), v.data() + v.size(), *out);
        if (ec != std::errc() || ptr != v.data() + v.size() || !(*out >= 0) || *out != std::floor(*out) || *out > 4e9)
          fail(file, "Piece " + std::to_string(pieces.size()) + ": " + key + " is '" + printable(v, 40) + "', not a count");
      }
      p.points = static_cast<long>(np);
      p.cells = static_cast<long>(nc);
      pieces.push_back(std::move(p));
    } else if (tag.name == "DataArray") {
      Array a;
      a.section = stack.empty() ? "" : stack.back();
      a.name = tag.attrs.count("Name") ? tag.attrs["Name"] : "";
      a.type = tag.attrs.count("type") ? tag.attrs["type"] : "";
      a.format = tag.attrs.count("format") ? tag.attrs["format"] : "ascii";
      if (tag.attrs.count("NumberOfComponents") && !tag.attrs["NumberOfComponents"].empty()) {
        const std::string& v = tag.attrs["NumberOfComponents"];
        const auto [ptr, ec] = std::from_chars(v.data(), v.data() + v.size(), a.components);
        if (ec != std::errc() || ptr != v.data() + v.size() || a.components < 1 || a.components > 64)
          fail(file, "DataArray '" + printable(a.name, 60) + "': NumberOfComponents is '" + printable(v, 40) + "'");
      }
      const bool kept = !pieces.empty() && (a.section == "Points" || a.section == "Cells" || a.section == "PointData");
      if (!tag.self_closing) {
        Tag end;
        std::string_view content;
        if (!xml.next(end, &content) || !end.closing || end.name != "DataArray")
          fail(file, "DataArray '" + printable(a.name, 60) + "' is not closed by </DataArray>; the file is truncated or damaged");
        if (kept) read_values(a, content, header_bytes, file);  // field and cell data are not read
      }
      if (kept) pieces.back().arrays.push_back(std::move(a));
      continue;  // its closing tag is consumed
    }
    if (!tag.self_closing) stack.push_back(tag.name);
  }
  if (!root) fail(file, "is not a VTK XML file (no <VTKFile> element)");
  if (!stack.empty()) fail(file, "ends inside <" + printable(stack.back(), 40) + ">; the file is truncated");
  if (pieces.empty()) fail(file, "holds no <Piece>: no points and no cells");

  PolygonSoup soup;
  soup.format = "vtu";
  soup.parts = static_cast<int>(pieces.size());
  long nv = 0, ncells = 0;
  for (const Piece& p : pieces) {
    nv += p.points;
    ncells += p.cells;
  }
  if (nv > limits.max_vertices)
    fail(file, std::to_string(nv) + " vertices exceed the limit of " + std::to_string(limits.max_vertices) +
                   "; decimate the mesh or raise the limit");
  if (ncells > limits.max_faces)
    fail(file, std::to_string(ncells) + " cells exceed the limit of " + std::to_string(limits.max_faces) +
                   "; decimate the mesh or raise the limit");
  soup.V.resize(nv, 3);
  long base = 0;
  for (size_t pi = 0; pi < pieces.size(); ++pi) {
    const Piece& p = pieces[pi];
    const std::string where = pieces.size() > 1 ? "Piece " + std::to_string(pi) + ": " : "";
    const Array* pts = find_array(p, "Points", "");
    if (p.points > 0 && !pts) fail(file, where + "has " + std::to_string(p.points) + " points but no <Points> array");
    if (pts) {
      if (pts->components != 3)
        fail(file, where + "its points have " + std::to_string(pts->components) + " components; balloon reads 3 (x, y, z)");
      if (pts->values.size() != static_cast<size_t>(3 * p.points))
        fail(file, where + "the Points array holds " + std::to_string(pts->values.size()) + " numbers for " +
                       std::to_string(p.points) + " points (x, y, z each); the file is damaged");
      for (long i = 0; i < p.points; ++i)
        for (int k = 0; k < 3; ++k) {
          const double x = pts->values[static_cast<size_t>(3 * i + k)];
          if (!std::isfinite(x) || std::abs(x) > limits.max_coordinate)
            fail(file, where + "point " + std::to_string(i) + " has a coordinate that is not finite or beyond " +
                           std::to_string(static_cast<long long>(limits.max_coordinate)) + "; fix the file or its units");
          soup.V(base + i, k) = x;
        }
    }
    for (const Array& a : p.arrays) {
      if (a.section != "PointData" || a.name.empty()) continue;
      if (a.values.size() != static_cast<size_t>(a.components * p.points))
        fail(file, where + "point data '" + printable(a.name, 60) + "' holds " + std::to_string(a.values.size()) +
                       " numbers for " + std::to_string(p.points) + " points of " + std::to_string(a.components) +
                       " components; the file is damaged");
      if (pi == 0) {
        soup.point_data[a.name] = Eigen::MatrixXd(nv, a.components);
      } else if (!soup.point_data.count(a.name) || soup.point_data[a.name].cols() != a.components) {
        continue;  // not in every piece: dropped below
      }
      Eigen::MatrixXd& m = soup.point_data[a.name];
      for (long i = 0; i < p.points; ++i)
        for (int k = 0; k < a.components; ++k) m(base + i, k) = a.values[static_cast<size_t>(i * a.components + k)];
    }
    for (auto it = soup.point_data.begin(); it != soup.point_data.end();) {  // keep arrays every piece has
      bool here = false;
      for (const Array& a : p.arrays) here = here || (a.section == "PointData" && a.name == it->first);
      it = here ? std::next(it) : soup.point_data.erase(it);
    }
    if (p.cells == 0) {
      base += p.points;
      continue;
    }
    const Array* conn = find_array(p, "Cells", "connectivity");
    const Array* offs = find_array(p, "Cells", "offsets");
    const Array* types = find_array(p, "Cells", "types");
    if (!conn || !offs || !types)
      fail(file, where + "its <Cells> lack one of the arrays connectivity, offsets and types; the file is damaged");
    if (offs->values.size() != static_cast<size_t>(p.cells) || types->values.size() != static_cast<size_t>(p.cells))
      fail(file, where + "the offsets and types arrays must hold one value per cell (" + std::to_string(p.cells) +
                     "); the file is damaged");
    long begin = 0;
    for (long c = 0; c < p.cells; ++c) {
      const long end = whole(offs->values[static_cast<size_t>(c)], file, where + "offsets");
      if (end < begin || end > static_cast<long>(conn->values.size()))
        fail(file, where + "cell " + std::to_string(c) + ": its offset " + std::to_string(end) +
                       " is outside the connectivity (" + std::to_string(conn->values.size()) + " entries)");
      std::vector<int> corner;
      for (long k = begin; k < end; ++k) {
        const long i = whole(conn->values[static_cast<size_t>(k)], file, where + "connectivity");
        if (i >= p.points)
          fail(file, where + "cell " + std::to_string(c) + " refers to point " + std::to_string(i) + ", but the piece has " +
                         std::to_string(p.points) + " points");
        corner.push_back(static_cast<int>(base + i));
      }
      begin = end;
      const long type = whole(types->values[static_cast<size_t>(c)], file, where + "types");
      if ((type == 5 || type == 7 || type == 9) && corner.size() >= 3) {  // triangle, polygon, quad
        soup.polygons.push_back(std::move(corner));
      } else if (type == 8 && corner.size() == 4) {  // pixel: corners in x-y order
        soup.polygons.push_back({corner[0], corner[1], corner[3], corner[2]});
      } else if (type == 6 && corner.size() >= 3) {  // triangle strip
        for (size_t k = 0; k + 2 < corner.size(); ++k)
          soup.polygons.push_back(k % 2 == 0 ? std::vector<int>{corner[k], corner[k + 1], corner[k + 2]}
                                             : std::vector<int>{corner[k + 1], corner[k], corner[k + 2]});
      } else {
        ++soup.skipped_elements;  // vertices, lines, volume and higher-order cells
      }
    }
    base += p.points;
  }
  return soup;
}

}  // namespace balloon::detail
