#include "balloon/io/frame_writers.hpp"

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "balloon/errors.hpp"

namespace balloon {
namespace {

std::string number(double x) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", x);
  return b;
}

}  // namespace

/// frames.pc2 while it grows: a hidden temporary file beside it whose header's sample count is
/// patched after each sample is complete, renamed into place by commit().
class FrameWriter::Cache {
 public:
  Cache(std::string path, std::int32_t points) : path_(std::move(path)), points_(points) {
    namespace fs = std::filesystem;
    const fs::path target(path_);
    std::string tmpl = (target.parent_path() / ("." + target.filename().string() + ".XXXXXX")).string();
    fd_ = ::mkstemp(tmpl.data());
    if (fd_ < 0) throw IoError(printable(path_) + ": cannot be written (" + std::strerror(errno) + ")");
    tmp_ = tmpl;
    // char[12] "POINTCACHE2\0", int32 version 1, int32 points, float32 start frame, float32
    // sample rate (frames per sample), int32 samples; little-endian like the host.
    char header[32] = "POINTCACHE2";
    const std::int32_t version = 1, samples = 0;
    const float start = 0.0f, rate = 1.0f;
    std::memcpy(header + 12, &version, 4);
    std::memcpy(header + 16, &points_, 4);
    std::memcpy(header + 20, &start, 4);
    std::memcpy(header + 24, &rate, 4);
    std::memcpy(header + 28, &samples, 4);
    write_all(header, sizeof header);
  }
  ~Cache() { drop(); }

  void append(const Vertices& X) {
    if (lost_) throw IoError(printable(path_) + ": the cache was lost after an earlier write failed");
    if (fd_ < 0) throw IoError(printable(path_) + ": the cache is complete already; no sample can be added");
    std::vector<float> xyz(static_cast<size_t>(X.rows()) * 3);
    for (Eigen::Index i = 0; i < X.rows(); ++i)
      for (int k = 0; k < 3; ++k) xyz[static_cast<size_t>(i * 3 + k)] = static_cast<float>(X(i, k));
    write_all(xyz.data(), xyz.size() * sizeof(float));
    const std::int32_t samples = samples_ + 1;  // counted only once the sample is whole
    if (::pwrite(fd_, &samples, 4, 28) != 4) fail("write failed", errno);
    samples_ = samples;
  }

  void commit() {
    if (lost_ || fd_ < 0) return;
    if (::fsync(fd_) != 0 && errno != EINVAL) fail("write failed", errno);
    const mode_t mask = ::umask(0);
    ::umask(mask);
    if (::fchmod(fd_, 0666 & ~mask) != 0) fail("cannot set permissions", errno);
    const int fd = fd_;
    fd_ = -1;
    if (::close(fd) != 0) fail("write failed", errno);
    if (::rename(tmp_.c_str(), path_.c_str()) != 0) fail("cannot be put in place", errno);
    tmp_.clear();
  }

 private:
  void write_all(const void* data, size_t bytes) {
    const char* p = static_cast<const char*>(data);
    while (bytes > 0) {
      const ssize_t n = ::write(fd_, p, bytes);
      if (n < 0) {
        if (errno == EINTR) continue;
        fail("write failed", errno);
      }
      p += n;
      bytes -= static_cast<size_t>(n);
    }
  }
  void drop() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    if (!tmp_.empty()) ::unlink(tmp_.c_str());
  }
  [[noreturn]] void fail(const char* what, int err) {
    drop();
    lost_ = true;
    throw IoError(printable(path_) + ": " + what + " (" + std::strerror(err) + "); the cache was removed");
  }
  std::string path_, tmp_;
  std::int32_t points_;
  std::int32_t samples_ = 0;
  int fd_ = -1;
  bool lost_ = false;
};

FrameWriter::FrameWriter(std::string out_dir, FrameFormat format, Eigen::Index vertices, Faces F,
                         Eigen::VectorXi vertex_body, std::vector<std::string> body_names, double strain_colour_max)
    : out_dir_(std::move(out_dir)),
      format_(format),
      vertices_(vertices),
      F_(std::move(F)),
      body_(std::move(vertex_body)),
      names_(std::move(body_names)),
      colour_max_(strain_colour_max) {
  if (vertices_ < 0 || vertices_ > std::numeric_limits<std::int32_t>::max())
    throw InvalidInput("FrameWriter: " + std::to_string(vertices_) + " vertices");
  if (F_.size() > 0 && (F_.minCoeff() < 0 || F_.maxCoeff() >= vertices_))
    throw InvalidInput("FrameWriter: the faces index outside the " + std::to_string(vertices_) + " vertices");
  if (body_.size() != 0 && body_.size() != vertices_)
    throw InvalidInput("FrameWriter: vertex_body has " + std::to_string(body_.size()) + " entries for " +
                       std::to_string(vertices_) + " vertices");
}

FrameWriter::~FrameWriter() = default;

std::string FrameWriter::frame_stem(long i) {
  char b[32];
  std::snprintf(b, sizeof b, "frame_%06ld", i);
  return b;
}

void FrameWriter::write(const Frame& frame) {
  namespace fs = std::filesystem;
  const long index = frames();
  auto wrong = [&](const char* what, Eigen::Index rows) {
    throw InvalidInput("frame " + std::to_string(index) + ": " + what + " " + std::to_string(rows) +
                       " vertices, but the frames have " + std::to_string(vertices_) +
                       " (every frame keeps the envelope's vertices and their order)");
  };
  if (!frame.positions) throw InvalidInput("frame " + std::to_string(index) + ": no positions");
  if (frame.positions->rows() != vertices_) wrong("the positions have", frame.positions->rows());
  if (frame.strain && frame.strain->size() != vertices_) wrong("the strain has", frame.strain->size());
  if (frame.velocities && frame.velocities->rows() != vertices_) wrong("the velocities have", frame.velocities->rows());

  const bool tagged = body_.size() != 0;  // a scene with `bodies` (even one): PLY and OBJ tag them
  ExportOptions eo;
  eo.format = frame_mesh_format(format_);
  eo.comment = frame.comment;
  eo.vertex_strain = frame.strain;
  eo.normals = true;
  if (format_ == FrameFormat::Pc2) {
    if (index == 0) {
      // The mesh the cache deforms: the first frame, one object (Blender splits OBJ objects, and
      // the Mesh Cache modifier needs every vertex in one mesh), vertices in the frames' order.
      std::string bodies;
      if (body_.size() != 0) {
        for (Eigen::Index i = 0; i < body_.size();) {
          const int b = body_(i);
          Eigen::Index j = i;
          while (j < body_.size() && body_(j) == b) ++j;
          const std::string name = b >= 0 && static_cast<size_t>(b) < names_.size() ? names_[static_cast<size_t>(b)] : "";
          bodies += (bodies.empty() ? "; body " : ", body ") + std::to_string(b) + (name.empty() ? "" : " \"" + printable(name, 60) + "\"") +
                    ": vertices " + std::to_string(i + 1) + ".." + std::to_string(j);
          i = j;
        }
      }
      ExportOptions obj;
      obj.format = MeshFormat::Obj;
      obj.comment = "balloon envelope for frames.pc2 (" + std::to_string(vertices_) +
                    " vertices, in the cache's order; Z up, metres)" + bodies;
      const fs::path mesh = fs::path(out_dir_) / "envelope.obj";
      write_mesh(mesh.string(), *frame.positions, F_, obj);
      cache_ = std::make_unique<Cache>((fs::path(out_dir_) / "frames.pc2").string(), static_cast<std::int32_t>(vertices_));
    }
    if (!cache_) throw IoError(printable((fs::path(out_dir_) / "frames.pc2").string()) + ": the cache is already complete");
    cache_->append(*frame.positions);
    times_.push_back(frame.time);
    return;
  }
  Eigen::VectorXi zeros;  // VTU's `body` of a one-body scene
  if (format_ == FrameFormat::Vtu) {
    if (body_.size() == 0) zeros = Eigen::VectorXi::Zero(vertices_);
    eo.vertex_body = body_.size() != 0 ? &body_ : &zeros;
    eo.vertex_velocity = frame.velocities;
    eo.time = frame.time;
  } else if (format_ == FrameFormat::Glb) {
    eo.vertex_body = body_.size() != 0 ? &body_ : nullptr;
    eo.body_names = names_;
    eo.strain_colour_max = colour_max_;
  } else if (tagged) {
    eo.vertex_body = &body_;
  }
  const std::string file = frame_stem(index) + "." + mesh_format_extension(eo.format);
  write_mesh((fs::path(out_dir_) / file).string(), *frame.positions, F_, eo);
  if (format_ == FrameFormat::Vtu) {
    // The collection, whole after every frame: it lists only frames already on disk.
    std::string line = "    <DataSet timestep=\"" + number(frame.time) + "\" group=\"\" part=\"0\" file=\"" + file + "\"/>\n";
    const std::string text = "<?xml version=\"1.0\"?>\n"
                             "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
                             "  <Collection>\n" +
                             pvd_ + line + "  </Collection>\n</VTKFile>\n";
    write_file_atomically((fs::path(out_dir_) / "frames.pvd").string(), text);
    pvd_ += line;
  }
  times_.push_back(frame.time);
}

void FrameWriter::finish() {
  if (cache_) cache_->commit();
}

}  // namespace balloon
