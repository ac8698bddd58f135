#include "balloon/io/rig_output.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>

#include "balloon/errors.hpp"

namespace balloon {

std::string payload_columns(std::size_t count) {
  std::string h;
  for (std::size_t p = 0; p < count; ++p)
    for (const char* c : {"_x", "_y", "_z"}) h += ",payload" + std::to_string(p) + c;
  return h;
}

void append_payload_values(std::string& out, const std::vector<Eigen::Vector3d>& positions) {
  char buf[96];
  for (const Eigen::Vector3d& x : positions) {
    std::snprintf(buf, sizeof buf, ",%.9g,%.9g,%.9g", x.x(), x.y(), x.z());
    out += buf;
  }
}

std::string tethers_obj(const std::vector<Vertices>& polylines, const std::string& comment) {
  std::string out = "# " + comment + "\n";
  char buf[128];
  long next = 1;  // OBJ indices start at 1
  for (const Vertices& line : polylines) {
    for (Eigen::Index k = 0; k < line.rows(); ++k) {
      std::snprintf(buf, sizeof buf, "v %.9g %.9g %.9g\n", line(k, 0), line(k, 1), line(k, 2));
      out += buf;
    }
    out += "l";
    for (Eigen::Index k = 0; k < line.rows(); ++k) out += " " + std::to_string(next + k);
    out += "\n";
    next += line.rows();
  }
  return out;
}

void collider_lines(const Colliders& colliders, std::vector<Vertices>& lines) {
  for (const MeshCollider& m : colliders.meshes) {
    const TriMesh t(m.V, m.F);
    for (Eigen::Index e = 0; e < t.edges().rows(); ++e) {
      Vertices l(2, 3);
      l.row(0) = m.V.row(t.edges()(e, 0));
      l.row(1) = m.V.row(t.edges()(e, 1));
      lines.push_back(l);
    }
  }
}

std::vector<Vertices> read_tethers_obj(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw IoError("cannot read " + printable(path) + ": no such file or not readable");
  std::vector<Eigen::Vector3d> v;
  std::vector<Vertices> out;
  std::string line;
  long number = 0;
  auto bad = [&](const std::string& why) {
    throw InvalidInput(printable(path) + ", line " + std::to_string(number) + ": " + why +
                       " (a tethers file has 'v x y z' points and 'l i j ...' polylines)");
  };
  while (std::getline(in, line)) {
    ++number;
    std::istringstream ls(line);
    std::string tag;
    if (!(ls >> tag)) continue;
    if (tag == "v") {
      Eigen::Vector3d x;
      if (!(ls >> x.x() >> x.y() >> x.z()) || !x.allFinite())
        bad("a 'v' line needs three finite numbers");
      v.push_back(x);
    } else if (tag == "l") {
      std::vector<long> idx;
      long k = 0;
      while (ls >> k) idx.push_back(k);
      if (!ls.eof()) bad("an 'l' line holds whole point numbers only");
      if (idx.size() < 2) bad("an 'l' line needs at least two points");
      Vertices poly(static_cast<Eigen::Index>(idx.size()), 3);
      for (std::size_t q = 0; q < idx.size(); ++q) {
        if (idx[q] < 1 || idx[q] > static_cast<long>(v.size()))
          bad("point " + std::to_string(idx[q]) + " is not among the " + std::to_string(v.size()) +
              " points before it");
        poly.row(static_cast<Eigen::Index>(q)) =
            v[static_cast<std::size_t>(idx[q] - 1)].transpose();
      }
      out.push_back(poly);
    }
  }
  return out;
}

}  // namespace balloon
