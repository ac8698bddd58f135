#include "balloon/io/export.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>
#include <vector>
#include <sys/stat.h>
#include <unistd.h>

#include "balloon/errors.hpp"
#include "balloon/geometry/measures.hpp"
#include "io/mesh_formats.hpp"

namespace balloon {
namespace {

void append_number(std::string& s, double x) {
  char buf[32];
  const int n = std::snprintf(buf, sizeof buf, "%.17g", x);
  s.append(buf, static_cast<size_t>(n));
}

template <typename T>
void append_binary(std::string& s, T value) {
  char b[sizeof(T)];
  std::memcpy(b, &value, sizeof(T));  // little-endian host (x86_64, aarch64)
  s.append(b, sizeof(T));
}

std::string obj_text(const Vertices& V, const Faces& F, const ExportOptions& o) {
  std::string s;
  s.reserve(static_cast<size_t>(V.rows()) * 60 + static_cast<size_t>(F.rows()) * 24);
  s += "# balloon mesh\n";
  if (!o.comment.empty()) s += "# " + o.comment + "\n";
  auto vertex = [&](Eigen::Index i) {
    s += "v ";
    append_number(s, V(i, 0));
    s += ' ';
    append_number(s, V(i, 1));
    s += ' ';
    append_number(s, V(i, 2));
    s += '\n';
  };
  auto face = [&](Eigen::Index f) {
    s += "f " + std::to_string(F(f, 0) + 1) + ' ' + std::to_string(F(f, 1) + 1) + ' ' +
         std::to_string(F(f, 2) + 1) + '\n';
  };
  if (!o.vertex_body) {
    for (Eigen::Index i = 0; i < V.rows(); ++i) vertex(i);
    for (Eigen::Index f = 0; f < F.rows(); ++f) face(f);
    return s;
  }
  // One group per body: "o body_N", its vertices (contiguous), then its faces.
  const Eigen::VectorXi& body = *o.vertex_body;
  std::map<int, std::vector<Eigen::Index>> faces;
  for (Eigen::Index f = 0; f < F.rows(); ++f) faces[body(F(f, 0))].push_back(f);
  for (Eigen::Index i = 0; i < V.rows();) {
    const int b = body(i);
    s += "o body_" + std::to_string(b) + "\n";
    for (; i < V.rows() && body(i) == b; ++i) vertex(i);
    for (Eigen::Index f : faces[b]) face(f);
  }
  return s;
}

std::string ply_bytes(const Vertices& V, const Faces& F, const ExportOptions& o) {
  const bool binary = o.format == MeshFormat::PlyBinary;
  Eigen::MatrixXd N;
  if (o.normals) N = vertex_normals(V, F);
  std::string s = "ply\nformat ";
  s += binary ? "binary_little_endian 1.0\n" : "ascii 1.0\n";
  s += "comment written by balloon\n";
  if (!o.comment.empty()) s += "comment " + o.comment + "\n";
  s += "element vertex " + std::to_string(V.rows()) + "\n";
  s += "property double x\nproperty double y\nproperty double z\n";
  if (o.normals) s += "property double nx\nproperty double ny\nproperty double nz\n";
  if (o.vertex_strain) s += "property double strain\n";
  if (o.vertex_body) s += "property int body\n";
  s += "element face " + std::to_string(F.rows()) + "\n";
  s += "property list uchar int vertex_indices\nend_header\n";
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    double row[7];
    int n = 0;
    for (int k = 0; k < 3; ++k) row[n++] = V(i, k);
    if (o.normals)
      for (int k = 0; k < 3; ++k) row[n++] = N(i, k);
    if (o.vertex_strain) row[n++] = (*o.vertex_strain)(i);
    for (int k = 0; k < n; ++k) {
      if (binary) {
        append_binary(s, row[k]);
      } else {
        if (k) s += ' ';
        append_number(s, row[k]);
      }
    }
    if (o.vertex_body) {
      const int b = (*o.vertex_body)(i);
      if (binary) append_binary(s, static_cast<int32_t>(b));
      else s += ' ' + std::to_string(b);
    }
    if (!binary) s += '\n';
  }
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    if (binary) {
      append_binary(s, static_cast<unsigned char>(3));
      for (int k = 0; k < 3; ++k) append_binary(s, static_cast<int32_t>(F(f, k)));
    } else {
      s += "3 " + std::to_string(F(f, 0)) + ' ' + std::to_string(F(f, 1)) + ' ' +
           std::to_string(F(f, 2)) + '\n';
    }
  }
  return s;
}

}  // namespace

AtomicWriter::AtomicWriter(std::string path) : path_(std::move(path)) {
  namespace fs = std::filesystem;
  const fs::path target(path_);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::string tmpl = (dir / ("." + target.filename().string() + ".XXXXXX")).string();
  fd_ = ::mkstemp(tmpl.data());
  if (fd_ < 0) throw IoError(printable(path_) + ": cannot be written (" + std::strerror(errno) + ")");
  tmp_ = tmpl;
}

AtomicWriter::~AtomicWriter() {
  if (fd_ >= 0) {
    ::close(fd_);
    ::unlink(tmp_.c_str());
  }
}

void AtomicWriter::fail(const char* what, int err) {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  ::unlink(tmp_.c_str());
  throw IoError(printable(path_) + ": " + what + " (" + std::strerror(err) + "); nothing was written");
}

void AtomicWriter::write(const std::string& bytes) {
  buffer_ += bytes;
  if (buffer_.size() >= (1u << 16)) flush();
}

void AtomicWriter::flush() {
  size_t done = 0;
  while (done < buffer_.size()) {
    const ssize_t n = ::write(fd_, buffer_.data() + done, buffer_.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("write failed", errno);
    }
    done += static_cast<size_t>(n);
  }
  buffer_.clear();
}

void AtomicWriter::commit() {
  if (fd_ < 0) throw IoError(printable(path_) + ": already written");
  flush();
  if (::fsync(fd_) != 0 && errno != EINVAL) fail("write failed", errno);
  const mode_t mask = ::umask(0);
  ::umask(mask);
  if (::fchmod(fd_, 0666 & ~mask) != 0) fail("cannot set permissions", errno);
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp_.c_str());
    throw IoError(printable(path_) + ": write failed (" + std::strerror(err) + "); nothing was written");
  }
  if (::rename(tmp_.c_str(), path_.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp_.c_str());
    throw IoError(printable(path_) + ": cannot be put in place (" + std::strerror(err) + "); nothing was written");
  }
}

void write_file_atomically(const std::string& path, const std::string& contents) {
  AtomicWriter w(path);
  w.write(contents);
  w.commit();
}

void write_mesh(const std::string& path, const Vertices& V, const Faces& F, const ExportOptions& o) {
  require_index_valid(V, F);
  if (o.vertex_strain && o.vertex_strain->size() != V.rows())
    throw InvalidInput("vertex_strain has " + std::to_string(o.vertex_strain->size()) +
                       " entries for " + std::to_string(V.rows()) + " vertices");
  if (o.vertex_body) {
    const Eigen::VectorXi& body = *o.vertex_body;
    if (body.size() != V.rows())
      throw InvalidInput("vertex_body has " + std::to_string(body.size()) + " entries for " + std::to_string(V.rows()) +
                         " vertices");
    for (Eigen::Index i = 1; i < body.size(); ++i)
      if (body(i) < body(i - 1))
        throw InvalidInput("vertex_body must not decrease (each body's vertices together), but vertex " +
                           std::to_string(i) + " has body " + std::to_string(body(i)) + " after " +
                           std::to_string(body(i - 1)));
    for (Eigen::Index f = 0; f < F.rows(); ++f)
      if (body(F(f, 1)) != body(F(f, 0)) || body(F(f, 2)) != body(F(f, 0)))
        throw InvalidInput("face " + std::to_string(f) + " joins vertices of different bodies");
  }
  if (o.vertex_velocity && (o.vertex_velocity->rows() != V.rows() || o.vertex_velocity->cols() != 3))
    throw InvalidInput("vertex_velocity is " + std::to_string(o.vertex_velocity->rows()) + " by " +
                       std::to_string(o.vertex_velocity->cols()) + " for " + std::to_string(V.rows()) +
                       " vertices (wanted #V by 3)");
  switch (o.format) {
    case MeshFormat::Obj: write_file_atomically(path, obj_text(V, F, o)); break;
    case MeshFormat::Vtu: write_file_atomically(path, detail::vtu_bytes(V, F, o)); break;
    case MeshFormat::Glb: write_file_atomically(path, detail::glb_bytes(path, V, F, o)); break;
    case MeshFormat::PlyAscii:
    case MeshFormat::PlyBinary: write_file_atomically(path, ply_bytes(V, F, o)); break;
  }
}

MeshFormat mesh_format_for(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".obj" || ext == ".OBJ") return MeshFormat::Obj;
  if (ext == ".ply" || ext == ".PLY") return MeshFormat::PlyBinary;
  if (ext == ".vtu" || ext == ".VTU") return MeshFormat::Vtu;
  if (ext == ".glb" || ext == ".GLB") return MeshFormat::Glb;
  throw InvalidInput(printable(path) + ": balloon writes .obj, .ply, .vtu and .glb meshes, not '" + printable(ext) + "'");
}

const char* mesh_format_extension(MeshFormat format) {
  switch (format) {
    case MeshFormat::Obj: return "obj";
    case MeshFormat::Vtu: return "vtu";
    case MeshFormat::Glb: return "glb";
    case MeshFormat::PlyAscii:
    case MeshFormat::PlyBinary: return "ply";
  }
  return "ply";
}

std::string frame_file_name(long index, MeshFormat format) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "frame_%06ld.%s", index, mesh_format_extension(format));
  return buf;
}

}  // namespace balloon
